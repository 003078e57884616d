// The recorded motion on the step times: causal, smooth, relative to its start.

#include "sim/motion_track.hpp"

#include <gtest/gtest.h>

namespace myofem {
namespace {

TEST(MotionTrack, InterpolatesOneSampleLateAndGivesTheChangeFromTheStart) {
  // 100 Hz samples of l = 0.22 + 0.05 t (m): the step at t gets the line at t - 10 ms.
  std::vector<double> t, l;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(5.0 + 0.01 * i);  // on a recording clock that starts at 5 s
    l.push_back(0.22 + 0.05 * 0.01 * i);
  }
  const MotionTrack track(t, l);
  EXPECT_DOUBLE_EQ(track.interval_s(), 0.01);
  EXPECT_EQ(track.change_at(5.0), 0.0);  // before a sample and its interval: held at 0
  EXPECT_EQ(track.change_at(5.008), 0.0);
  EXPECT_NEAR(track.change_at(5.5), 0.05 * 0.49, 1e-15);
  EXPECT_NEAR(track.change_at(5.5005), 0.05 * 0.4905, 1e-15);  // between samples: the line
  EXPECT_NEAR(track.change_at(7.0), 0.05 * 1.0, 1e-15);        // past the end: the last
  // Degrees in, radians out.
  const MotionTrack angle({0.0, 1.0, 2.0}, {10.0, 20.0, 40.0}, 3.14159265358979 / 180.0);
  EXPECT_NEAR(angle.change_at(2.5), 20.0 * 3.14159265358979 / 180.0, 1e-12);  // 30 - 10 deg
  EXPECT_THROW(MotionTrack({0.0}, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
