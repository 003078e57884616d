// The motion on the step times: causal, smooth, relative to its first sample, held when the
// stream lags, the same bits from the same samples whichever host pushes them.

#include "sim/motion_track.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace myofem {
namespace {

constexpr int64_t kMs = 1'000'000;  // ns

// Pushes samples of `value(n)` until `track` covers `t_ns`, as the offline runner does.
template <class F>
void feed_until(MotionTrack& track, int64_t t_ns, int* next, F value) {
  while (!track.covers(t_ns)) track.push(value((*next)++));
}

TEST(MotionTrack, InterpolatesOneSampleLateAndGivesTheChangeFromTheStart) {
  // 100 Hz samples of l = 0.22 + 0.05 t (m) on a clock that starts at 5 s: the step ending at
  // t takes the line at t - 10 ms.
  const auto length = [](int n) { return 0.22 + 0.05 * 0.01 * n; };
  MotionTrack track;
  EXPECT_FALSE(track.covers(5000 * kMs));
  EXPECT_EQ(track.change_at(5000 * kMs), 0.0);  // nothing yet: the rest pose
  track.begin(5000 * kMs, 100.0);
  int next = 0;
  feed_until(track, 5008 * kMs, &next, length);
  EXPECT_EQ(next, 1);                           // before the first sample plus dt: one needed
  EXPECT_EQ(track.change_at(5008 * kMs), 0.0);  // and held
  feed_until(track, 5500 * kMs, &next, length);
  EXPECT_EQ(next, 51);  // samples 49 and 50 (5.49 and 5.50 s), none later than t
  EXPECT_NEAR(track.change_at(5500 * kMs), 0.05 * 0.49, 1e-15);
  feed_until(track, 5500 * kMs + kMs / 2, &next, length);
  EXPECT_NEAR(track.change_at(5500 * kMs + kMs / 2), 0.05 * 0.4905, 1e-15);  // between: the line
}

TEST(MotionTrack, HoldsTheLatestSampleWhileTheStreamLagsAndKeepsItsReferenceOnANewTimeline) {
  MotionTrack track;
  track.begin(0, 100.0);
  track.push(1.0);
  track.push(1.5);
  EXPECT_TRUE(track.covers(19 * kMs));
  EXPECT_NEAR(track.change_at(15 * kMs), 0.25, 1e-15);
  EXPECT_FALSE(track.covers(20 * kMs));       // sample 2 (at 20 ms) has not come
  EXPECT_EQ(track.change_at(30 * kMs), 0.5);  // the latest held
  track.begin(1000 * kMs, 100.0);             // after a gap: a new timeline, no sample yet
  EXPECT_FALSE(track.covers(1000 * kMs));
  EXPECT_EQ(track.change_at(1005 * kMs), 0.5);  // still the latest
  track.push(3.0);
  EXPECT_EQ(track.change_at(1005 * kMs), 2.0);  // from the first sample ever, 1.0
}

TEST(MotionTrack, StepsLongerThanTheSampleIntervalTakeTheirOwnTwoSamples) {
  // 1 kHz motion, 5 ms steps: each step skips samples and still interpolates the pair at t - dt.
  const auto length = [](int n) { return 1e-4 * n * n; };
  MotionTrack track;
  track.begin(0, 1000.0);
  int next = 0;
  for (int k = 0; k < 40; ++k) {
    const int64_t t = (k + 1) * 5 * kMs;
    feed_until(track, t, &next, length);
    const int64_t n = (k + 1) * 5;  // the sample at t
    // Samples up to the one at t - dt and the next; none later than t (index n).
    ASSERT_GE(next, n);
    ASSERT_LE(next, n + 1);
    EXPECT_NEAR(track.change_at(t), length(static_cast<int>(n - 1)), 1e-15) << "step " << k;
  }
}

}  // namespace
}  // namespace myofem
