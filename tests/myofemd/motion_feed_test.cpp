// A driven muscle's motion in the step loop: the intake's motion frames through the queue to
// the step's change, and when a step waits for its sample and when it holds.
#include "myofemd/motion_feed.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "myofemd/frame_intake.hpp"

namespace myofem::daemon {
namespace {

constexpr int64_t kMs = 1'000'000;  // ns
constexpr int64_t kStaleNs = 500 * kMs, kWaitNs = 20 * kMs, kMaxLagNs = 100 * kMs;

// A motion stream at 100 Hz, one sample per frame, through the daemon's own intake.
struct MotionStream {
  SpscQueue<SampleFrame> queue{16, [] {
                                 SampleFrame s;
                                 s.samples.resize(4);
                                 return s;
                               }};
  StreamCounters counters;
  FrameIntake intake{FrameCheckLimits{.channel_count = 1,
                                      .sample_rate_hz = 100,
                                      .max_frame_samples = 4,
                                      .max_gap_s = 1.0,
                                      .stale_timeout_ns = kStaleNs,
                                      .max_abs_sample = 10.0},
                     0};
  MotionTrack track;  // the driver's, which the step reads
  MotionFeed feed{queue, track, kStaleNs, kWaitNs, kMaxLagNs};
  uint64_t seq = 0;

  // The step ending at t_ns taken: the change the driver's step reads, and whether it held.
  double take(int64_t t_ns, bool* held) {
    *held = feed.take(t_ns);
    return track.change_at(t_ns);
  }

  bool send(int64_t t0_ns, float value, int64_t arrival_ns) {
    return intake.offer({seq++, t0_ns, 100.0, 1, &value, 1}, arrival_ns, queue, counters);
  }
};

TEST(MotionFeed, AStepWithItsSamplesTakesTheirInterpolationAndOneWithoutWaitsThenHolds) {
  MotionStream m;
  // Lengths 0.20, 0.21 m at 0 and 10 ms, arrived by 10 ms.
  ASSERT_TRUE(m.send(0, 0.20f, 0));
  ASSERT_TRUE(m.send(10 * kMs, 0.21f, 10 * kMs));
  bool held = true;
  ASSERT_TRUE(m.feed.ready(15 * kMs, 15 * kMs));
  EXPECT_NEAR(m.take(15 * kMs, &held), 0.005, 1e-8);  // halfway, less the first
  EXPECT_FALSE(held);
  // The step ending at 25 ms needs the 20 ms sample: the stream is live, so it waits...
  EXPECT_FALSE(m.feed.ready(25 * kMs, 25 * kMs));
  EXPECT_EQ(m.feed.wait_left_ns(25 * kMs), kWaitNs);
  EXPECT_FALSE(m.feed.ready(25 * kMs, 25 * kMs + kWaitNs - 1));
  // ... and the sample that comes in time is taken.
  ASSERT_TRUE(m.send(20 * kMs, 0.25f, 30 * kMs));
  ASSERT_TRUE(m.feed.ready(25 * kMs, 30 * kMs));
  EXPECT_NEAR(m.take(25 * kMs, &held), 0.03, 1e-7);  // 0.21 + 0.5 (0.25 - 0.21) - 0.20
  EXPECT_FALSE(held);
  // The 30 ms sample never comes: after the wait, the step holds the latest sample.
  EXPECT_FALSE(m.feed.ready(35 * kMs, 35 * kMs));
  ASSERT_TRUE(m.feed.ready(35 * kMs, 35 * kMs + kWaitNs));
  EXPECT_NEAR(m.take(35 * kMs, &held), 0.05, 1e-7);
  EXPECT_TRUE(held);
  // Held once, the next steps do not wait; the stream's next sample ends the hold.
  ASSERT_TRUE(m.feed.ready(40 * kMs, 40 * kMs));
  m.take(40 * kMs, &held);
  EXPECT_TRUE(held);
  ASSERT_TRUE(m.send(30 * kMs, 0.26f, 41 * kMs));
  ASSERT_TRUE(m.send(40 * kMs, 0.27f, 41 * kMs));
  ASSERT_TRUE(m.feed.ready(45 * kMs, 45 * kMs));
  EXPECT_NEAR(m.take(45 * kMs, &held), 0.065, 1e-7);
  EXPECT_FALSE(held);
  EXPECT_FALSE(m.feed.ready(55 * kMs, 55 * kMs));  // covered again: waits again
}

TEST(MotionFeed, NoStreamOrASilentOneOrOneFarBehindIsNotWaitedFor) {
  MotionStream m;
  bool held = false;
  ASSERT_TRUE(m.feed.ready(5 * kMs, 5 * kMs));  // nothing ever came: step at rest, at once
  EXPECT_EQ(m.take(5 * kMs, &held), 0.0);
  EXPECT_TRUE(held);
  ASSERT_TRUE(m.send(0, 0.20f, 0));
  ASSERT_TRUE(m.send(10 * kMs, 0.22f, 10 * kMs));
  // Silent for longer than the stale timeout: no wait.
  ASSERT_TRUE(m.feed.ready(30 * kMs, 10 * kMs + kStaleNs + 1));
  EXPECT_NEAR(m.take(30 * kMs, &held), 0.02, 1e-7);
  EXPECT_TRUE(held);
  // Live, but 21 samples (210 ms) behind the step, more than max_lag: a stream on another
  // clock, not a late frame; no wait.
  ASSERT_TRUE(m.send(20 * kMs, 0.22f, 300 * kMs));
  ASSERT_TRUE(m.feed.ready(230 * kMs, 300 * kMs));
}

TEST(MotionFeed, AGapHoldsTheLastValueAndKeepsTheTimeline) {
  MotionStream m;
  ASSERT_TRUE(m.send(0, 0.20f, 0));
  ASSERT_TRUE(m.send(10 * kMs, 0.21f, 10 * kMs));
  // Frames at 20 and 30 ms lost; the 40 ms one repaired: two samples held at 0.21.
  ASSERT_TRUE(m.send(40 * kMs, 0.30f, 40 * kMs));
  EXPECT_EQ(m.counters.gaps_filled.load(), 1u);
  bool held = true;
  ASSERT_TRUE(m.feed.ready(35 * kMs, 40 * kMs));
  EXPECT_NEAR(m.take(35 * kMs, &held), 0.01, 1e-7);  // between two held samples
  EXPECT_FALSE(held);
  ASSERT_TRUE(m.feed.ready(45 * kMs, 45 * kMs));
  EXPECT_NEAR(m.take(45 * kMs, &held), 0.01 + 0.5 * 0.09, 1e-7);  // 30 ms -> 40 ms
}

}  // namespace
}  // namespace myofem::daemon
