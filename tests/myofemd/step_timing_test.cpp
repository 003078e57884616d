// The step loop's timing rules, without threads, clocks or DDS.

#include "step_timing.hpp"

#include <gtest/gtest.h>

namespace myofem::daemon {
namespace {

constexpr double kStep = 1e-3, kRate = 2000;  // 1 ms steps, 2 kHz: two samples a step
constexpr int64_t kMs = 1'000'000;
constexpr int64_t kStale = 200 * kMs, kLag = 20 * kMs;

StepTiming make_timing() { return StepTiming(kStep, kRate, kStale, kLag); }

// Feeds `samples` of a frame that arrived at `arrival` until a step is due.
int feed(StepTiming& t, int samples, int64_t arrival) {
  int fed = 0;
  while (fed < samples && !t.step_due()) {
    t.sample_fed(arrival);
    ++fed;
  }
  return fed;
}

TEST(StepTiming, AFirstFrameStartsATimelineAndEachStepWaitsForItsSamples) {
  StepTiming t = make_timing();
  EXPECT_EQ(t.mode(), RunMode::kWaiting);
  EXPECT_FALSE(t.step_due());
  EXPECT_TRUE(t.begin_frame(false, /*t0_ns=*/5 * kMs, /*arrival_ns=*/kMs));
  EXPECT_EQ(t.mode(), RunMode::kStream);
  EXPECT_FALSE(t.begin_frame(false, 6 * kMs, kMs));  // the same timeline goes on
  // Step 0 covers (0, 1 ms]: samples 0 and 1 at 2 kHz (as offline).
  EXPECT_EQ(feed(t, 10, kMs), 2);
  ASSERT_TRUE(t.step_due());
  const StepTiming::StreamStep s = t.take_stream_step(kMs + 1, 1);
  EXPECT_FALSE(s.skip);
  EXPECT_EQ(s.source_ns, 6 * kMs);  // t0 + (k + 1) h
  EXPECT_EQ(s.arrival_ns, kMs);
  EXPECT_EQ(t.step_index(), 1);
  EXPECT_FALSE(t.step_due());
  EXPECT_EQ(feed(t, 10, kMs), 2);
  // A restart begins a new timeline at its first sample.
  EXPECT_TRUE(t.begin_frame(true, 100 * kMs, 2 * kMs));
  EXPECT_EQ(t.step_index(), 0);
}

TEST(StepTiming, DataOlderThanMaxLagIsSkippedUpToTheNewestFrame) {
  StepTiming t = make_timing();
  t.begin_frame(false, 0, 0);
  feed(t, 2, /*arrival=*/0);
  // 25 ms after its data arrived, with 5 frames behind it: catch up.
  EXPECT_TRUE(t.take_stream_step(25 * kMs, 5).skip);
  feed(t, 2, 0);
  EXPECT_TRUE(t.take_stream_step(25 * kMs, 3).skip);  // still catching up, newer data or not
  feed(t, 2, 24 * kMs);
  EXPECT_FALSE(t.take_stream_step(25 * kMs, 1).skip);  // the newest frame: step on from it
  feed(t, 2, 24 * kMs);
  EXPECT_FALSE(t.take_stream_step(30 * kMs, 1).skip);  // 6 ms old: within max_lag
}

TEST(StepTiming, WithoutSkipBehindEveryLateStreamStepIsTaken) {
  // daemon.deterministic: a step whose data waited past max_lag is taken all the same (the
  // run stays the offline run's; the queue, not the clock, bounds how far behind it gets).
  StepTiming t(kStep, kRate, kStale, kLag, /*skip_behind=*/false);
  t.begin_frame(false, 0, 0);
  for (int k = 0; k < 5; ++k) {
    feed(t, 2, /*arrival=*/0);
    ASSERT_TRUE(t.step_due());
    EXPECT_FALSE(t.take_stream_step(/*now_ns=*/1000 * kMs, /*frames_queued=*/5).skip) << k;
  }
  EXPECT_EQ(t.step_index(), 5);
}

TEST(StepTiming, SilenceGoesStaleThenStepsOnTheWallClockSkippingWhatItCannotCatch) {
  StepTiming t = make_timing();
  t.begin_frame(false, 0, /*arrival=*/0);
  EXPECT_EQ(t.wait_timeout_ns(kMs), 50 * kMs);                    // at most 50 ms
  EXPECT_EQ(t.wait_timeout_ns(kStale - 10 * kMs), 10 * kMs + 1);  // wakes as it goes stale
  StepTiming::WallStep w = t.wall_clock(kStale);
  EXPECT_FALSE(w.went_stale);  // exactly stale_timeout: not yet
  w = t.wall_clock(kStale + 1);
  EXPECT_TRUE(w.went_stale);
  EXPECT_TRUE(w.due);  // the first wall-clock step at once
  EXPECT_EQ(w.skipped, 0);
  EXPECT_EQ(t.mode(), RunMode::kStale);
  w = t.wall_clock(kStale + 1 + kMs / 2);
  EXPECT_FALSE(w.due);
  EXPECT_EQ(t.wait_timeout_ns(kStale + 1 + kMs / 2), kMs / 2);
  EXPECT_TRUE(t.wall_clock(kStale + 1 + kMs).due);
  // 50 ms late (> max_lag): 50 steps skipped, then one taken, on the h grid.
  w = t.wall_clock(kStale + 1 + 52 * kMs);
  EXPECT_TRUE(w.due);
  EXPECT_EQ(w.skipped, 50);
  EXPECT_FALSE(t.wall_clock(kStale + 1 + 52 * kMs + kMs / 2).due);
  EXPECT_TRUE(t.wall_clock(kStale + 1 + 53 * kMs).due);
  // The next frame starts a new timeline.
  EXPECT_TRUE(t.begin_frame(false, 0, kStale + 60 * kMs));
  EXPECT_EQ(t.mode(), RunMode::kStream);
}

TEST(StepTiming, PausedOrWaitingNeverStepsAndSleepsAtMostFiftyMilliseconds) {
  StepTiming t = make_timing();
  t.set_mode(RunMode::kPaused);
  EXPECT_FALSE(t.step_due());
  EXPECT_FALSE(t.wall_clock(10'000 * kMs).due);
  EXPECT_EQ(t.wait_timeout_ns(0), 50 * kMs);
  t.set_mode(RunMode::kWaiting);
  EXPECT_FALSE(t.wall_clock(10'000 * kMs).due);
}

}  // namespace
}  // namespace myofem::daemon
