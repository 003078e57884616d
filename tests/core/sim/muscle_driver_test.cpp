// The driver every runner steps a muscle through: its sample schedule, and a run saved and
// resumed bit for bit, in another driver, with a preconditioner refresh in flight and a driven
// attachment's motion on its track.
#include "sim/muscle_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

constexpr double kRate = 2000;  // Hz
constexpr double kStep = 1e-3;  // s

TEST(SampleSchedule, EachStepTakesTheSamplesUpToItsEndAndIsStampedThere) {
  SampleSchedule s(kStep, kRate);
  s.begin(/*anchor_ns=*/5'000'000);
  EXPECT_FALSE(s.step_due());  // step 0 covers (0, 1 ms]: samples 0 and 1
  s.sample_fed();
  EXPECT_FALSE(s.step_due());
  s.sample_fed();
  ASSERT_TRUE(s.step_due());
  EXPECT_EQ(s.due_end_ns(), 6'000'000);
  s.step_taken();
  EXPECT_FALSE(s.step_due());
  EXPECT_EQ(s.due_end_ns(), 7'000'000);
  // A stream slower than the steps: 500 Hz at 1 ms, a sample every other step; both steps of
  // the interval after a sample take it.
  SampleSchedule slow(kStep, 500);
  slow.begin(0);
  slow.sample_fed();  // sample 0, at 0
  ASSERT_TRUE(slow.step_due());
  slow.step_taken();
  ASSERT_TRUE(slow.step_due());  // step 1, (1, 2 ms]: sample 1 is at 2 ms, not before its end
  slow.step_taken();
  EXPECT_FALSE(slow.step_due());
  // 7 s at 2 kHz is 7000 steps of 1 ms; a restarted timeline starts from step 0.
  EXPECT_EQ(s.steps_covering(14000), 7000);
  s.begin(0);
  EXPECT_EQ(s.step_index(), 0);
  EXPECT_EQ(s.samples_fed(), 0);
}

// A deterministic EMG-like signal (V): bursts of a 90 Hz carrier with a pseudo-random jitter,
// so the excitation swings and the preconditioner refreshes.
std::vector<double> burst_emg(int samples) {
  std::vector<double> emg(samples);
  uint32_t lcg = 12345;
  for (int n = 0; n < samples; ++n) {
    lcg = lcg * 1664525u + 1013904223u;
    const double noise = static_cast<double>(lcg >> 8) / (1 << 24) - 0.5;
    const double t = n / kRate;
    const double envelope = std::fmod(t, 0.4) < 0.2 ? 1e-3 : 5e-5;
    emg[n] = envelope * (std::sin(2 * M_PI * 90 * t) + 0.5 * noise);
  }
  return emg;
}

MuscleDefinition driven_insertion() {
  MuscleDefinition d = make_paper_definition();
  d.attachments[1].kind = AttachmentKind::kTranslation;
  return d;
}

// A 20 Hz motion sample stream: the insertion moving 2 mm back and forth at 1 Hz.
constexpr double kMotionRate = 20;
double motion_sample(int64_t i) { return 0.002 * std::sin(2 * M_PI * i / kMotionRate); }

// Feeds and takes one step, pushing the motion samples it needs first (as the daemon's motion
// feed and the offline runner's file do).
const MuscleOutputs& drive_step(MuscleDriver& d, const std::vector<double>& emg, size_t* next) {
  *next = d.feed_until_due(emg, *next);
  MotionTrack& track = d.motion();
  if (!track.begun()) track.begin(0, kMotionRate);
  while (!track.covers(d.due_end_ns())) track.push(motion_sample(track.samples_pushed()));
  return d.step();
}

void expect_a_saved_run_resumes_bit_for_bit(const SimulatorConfig& config) {
  constexpr int kStepsAfter = 300;  // a burst and a rest: the saved refresh's swap and more
  const EmgFilterParams emg_params{.mvc = 8e-4};
  const std::vector<double> emg = burst_emg(static_cast<int>(1.6 * kRate));
  MuscleDriver original(driven_insertion(), config, emg_params, kRate);
  original.begin_timeline(0);
  size_t next = 0;
  // Run until past 0.3 s with a refresh requested and not yet swapped in: the state to save
  // must carry its snapshot, and an active factor that is not the rest state's.
  long k = 0;
  for (; k < 1200; ++k) {
    ASSERT_TRUE(drive_step(original, emg, &next).report.ok) << k;
    if (k >= 300 && original.simulator().background().in_flight()) break;
  }
  ASSERT_LT(k, 1200) << "no refresh in flight to save";
  const long refreshes_at_save = original.simulator().background().counts().refreshes;
  ASSERT_GE(refreshes_at_save, 1);  // the active factor is a refreshed one
  const DriverState saved = original.save();
  const size_t next_at_save = next;

  std::vector<MuscleOutputs> after;
  for (int i = 0; i < kStepsAfter; ++i) after.push_back(drive_step(original, emg, &next));
  const Eigen::Matrix3Xd end_x = original.simulator().state().x;
  EXPECT_GT(original.simulator().background().counts().refreshes, refreshes_at_save + 1)
      << "the resumed steps should swap in the saved refresh and more";

  const auto expect_same_run = [&](MuscleDriver& d, const char* which) {
    size_t n = next_at_save;
    for (int i = 0; i < kStepsAfter; ++i) {
      const MuscleOutputs& o = drive_step(d, emg, &n);
      ASSERT_EQ(o.time, after[i].time) << which << " step " << i;
      ASSERT_EQ(o.excitation, after[i].excitation) << which << " step " << i;
      ASSERT_EQ(o.activation, after[i].activation) << which << " step " << i;
      ASSERT_EQ(o.force, after[i].force) << which << " step " << i;
      ASSERT_EQ(o.mtu_length, after[i].mtu_length) << which << " step " << i;
      ASSERT_EQ(o.report.solve.iterations, after[i].report.solve.iterations)
          << which << " step " << i;
    }
    EXPECT_TRUE(d.simulator().state().x == end_x) << which;
  };
  // Into another driver of the same muscle, fresh from its constructor...
  MuscleDriver resumed(driven_insertion(), config, emg_params, kRate);
  resumed.restore(saved);
  expect_same_run(resumed, "another driver");
  // ... and into the original, after it ran on.
  original.restore(saved);
  expect_same_run(original, "the same driver");
}

TEST(MuscleDriver, ASavedRunResumesBitForBitWithARefreshInFlight) {
  expect_a_saved_run_resumes_bit_for_bit({});
}

// The two-level preconditioner's coarse factor is restored by its Galerkin product.
TEST(MuscleDriver, ASavedTwoLevelRunResumesBitForBit) {
  SimulatorConfig config;
  config.solver = SolverKind::kPcgTwoLevel;
  config.pcg.two_level.refresh_growth = 1;  // refresh whenever a solve needs more than the first
  expect_a_saved_run_resumes_bit_for_bit(config);
}

TEST(MuscleDriver, RefusesTheStateOfAnotherMuscleOrStream) {
  MuscleDriver paper(make_paper_definition(), {}, {}, kRate);
  DriverState smaller = paper.save();  // as a muscle of ten nodes would have saved it
  smaller.simulator.fem.x.resize(3, 10);
  smaller.simulator.fem.v.resize(3, 10);
  EXPECT_THROW(paper.restore(smaller), std::invalid_argument);
  DriverState fewer_dofs = paper.save();
  fewer_dofs.simulator.stepper.dv.resize(10);
  EXPECT_THROW(paper.restore(fewer_dofs), std::invalid_argument);
  MuscleDriver slower(make_paper_definition(), {}, {}, 1000);
  EXPECT_THROW(slower.restore(paper.save()), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
