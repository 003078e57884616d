// Every rule a command meets on arrival (docs/wire-contract.md, the paragraph "Commands").
#include "myofemd/command_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "msgs/topics.hpp"

namespace myofem::daemon {
namespace {

const CommandScope kScope{"biceps", "emg0", 1, {"left", "right"}};

TEST(CommandCheck, AcceptsEachKindWithinItsRange) {
  EXPECT_EQ(command_refusal({myofem_msg_dds__RESET, 0, nullptr}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__PAUSE, 0, nullptr}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__RESUME, 0, nullptr}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__SET_MVC, 1e-3, nullptr}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__SET_MVC, 1e-3, "1"}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__SET_MVC, 1e-3, "right"}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__ACTIVATION_OVERRIDE, 1.0, nullptr}, kScope), "");
  EXPECT_EQ(command_refusal({myofem_msg_dds__ACTIVATION_OVERRIDE, -1.0, nullptr}, kScope), "");
}

TEST(CommandCheck, ALimbsSetMvcGoesToTheMuscleWhoseChannelItNames) {
  const std::vector<CommandScope> limb = {{"biceps", "emg0", 0, {"emg1", "emg2"}},
                                          {"triceps", "emg0", 1, {"emg1", "emg2"}}};
  size_t muscle = 99;
  EXPECT_EQ(command_route({myofem_msg_dds__SET_MVC, 1e-3, "emg2"}, limb, "elbow", &muscle), "");
  EXPECT_EQ(muscle, 1u);
  EXPECT_EQ(command_route({myofem_msg_dds__SET_MVC, 1e-3, "0"}, limb, "elbow", &muscle), "");
  EXPECT_EQ(muscle, 0u);
  EXPECT_EQ(command_route({myofem_msg_dds__SET_MVC, 1e-3, nullptr}, limb, "elbow", &muscle),
            "SET_MVC on limb 'elbow' names the channel of one of its muscles: 0 (biceps), 1 "
            "(triceps)");
  EXPECT_EQ(command_route({myofem_msg_dds__SET_MVC, 1e-3, "emg7"}, limb, "elbow", &muscle),
            "limb 'elbow' has no muscle on channel 'emg7' of stream 'emg0' (its channels: 0 "
            "(biceps), 1 (triceps))");
  EXPECT_EQ(command_route({myofem_msg_dds__SET_MVC, -1, "emg1"}, limb, "elbow", &muscle),
            "SET_MVC value (V) must be > 0");
  // The others are the whole limb's, checked as a muscle's.
  muscle = 99;
  EXPECT_EQ(command_route({myofem_msg_dds__PAUSE, 0, nullptr}, limb, "elbow", &muscle), "");
  EXPECT_EQ(muscle, 0u);
  EXPECT_EQ(
      command_route({myofem_msg_dds__ACTIVATION_OVERRIDE, 2, nullptr}, limb, "elbow", &muscle),
      "ACTIVATION_OVERRIDE value must be <= 1 (negative: off)");
  // One muscle: its own rules, an empty channel its own.
  const std::vector<CommandScope> lone = {limb.front()};
  EXPECT_EQ(command_route({myofem_msg_dds__SET_MVC, 1e-3, nullptr}, lone, "biceps", &muscle), "");
}

TEST(CommandCheck, RefusesWithAReasonTheClientCanActOn) {
  EXPECT_EQ(command_refusal({99, 0, nullptr}, kScope),
            "kind 99: accepted RESET, SET_MVC, PAUSE, RESUME, ACTIVATION_OVERRIDE");
  EXPECT_EQ(command_refusal({-1, 0, nullptr}, kScope).rfind("kind -1:", 0), 0u);
  EXPECT_EQ(command_refusal({myofem_msg_dds__RESET, NAN, nullptr}, kScope), "value must be finite");
  EXPECT_EQ(command_refusal({myofem_msg_dds__SET_MVC, 0, nullptr}, kScope),
            "SET_MVC value (V) must be > 0");
  EXPECT_EQ(command_refusal({myofem_msg_dds__SET_MVC, 1e-3, "left"}, kScope),
            "muscle 'biceps' is driven by channel 1 of stream 'emg0', not 'left'");
  EXPECT_EQ(command_refusal({myofem_msg_dds__ACTIVATION_OVERRIDE, 1.5, nullptr}, kScope),
            "ACTIVATION_OVERRIDE value must be <= 1 (negative: off)");
  // A channel index beyond the labels the stream sent names nothing.
  const CommandScope unlabelled{"biceps", "emg0", 5, {}};
  EXPECT_EQ(command_refusal({myofem_msg_dds__SET_MVC, 1e-3, "5"}, unlabelled), "");
  EXPECT_NE(command_refusal({myofem_msg_dds__SET_MVC, 1e-3, "x"}, unlabelled), "");
}

}  // namespace
}  // namespace myofem::daemon
