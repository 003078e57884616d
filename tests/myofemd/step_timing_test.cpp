// The step loop's timing rules, without threads, clocks or DDS. Which samples make a step due
// is the driver's (SampleSchedule, as offline): here beside the timing, as the loop pairs them.

#include "myofemd/step_timing.hpp"

#include <gtest/gtest.h>

#include "sim/sample_schedule.hpp"

namespace myofem::daemon {
namespace {

constexpr double kStep = 1e-3, kRate = 2000;  // 1 ms steps, 2 kHz: two samples a step
constexpr int64_t kMs = 1'000'000;
constexpr int64_t kStale = 200 * kMs, kLag = 20 * kMs;

StepTiming make_timing() { return StepTiming(kStep, kStale, kLag); }

// The loop's question: streaming, and the driver's due step has its samples.
bool step_due(const StepTiming& t, const SampleSchedule& s) {
  return t.streaming() && s.step_due();
}

// Feeds `samples` of a frame that arrived at `arrival` until a step is due.
int feed(StepTiming& t, SampleSchedule& s, int samples, int64_t arrival) {
  int fed = 0;
  while (fed < samples && !step_due(t, s)) {
    s.sample_fed();
    t.sample_fed(arrival);
    ++fed;
  }
  return fed;
}

// A frame taken from the queue, beginning a timeline on the schedule when the timing says so.
bool begin_frame(StepTiming& t, SampleSchedule& s, bool restart, int64_t t0_ns, int64_t arrival) {
  const bool fresh = t.begin_frame(restart, arrival);
  if (fresh) s.begin(t0_ns);
  return fresh;
}

TEST(StepTiming, AFirstFrameStartsATimelineAndEachStepWaitsForItsSamples) {
  StepTiming t = make_timing();
  SampleSchedule sched(kStep, kRate);
  EXPECT_EQ(t.mode(), RunMode::kWaiting);
  EXPECT_FALSE(step_due(t, sched));
  EXPECT_TRUE(begin_frame(t, sched, false, /*t0_ns=*/5 * kMs, /*arrival=*/kMs));
  EXPECT_EQ(t.mode(), RunMode::kStream);
  EXPECT_FALSE(begin_frame(t, sched, false, 6 * kMs, kMs));  // the same timeline goes on
  // Step 0 covers (0, 1 ms]: samples 0 and 1 at 2 kHz (as offline).
  EXPECT_EQ(feed(t, sched, 10, kMs), 2);
  ASSERT_TRUE(step_due(t, sched));
  EXPECT_EQ(sched.due_end_ns(), 6 * kMs);  // t0 + (k + 1) h
  const StepTiming::StreamStep s = t.take_stream_step(kMs + 1, 1);
  sched.step_taken();
  EXPECT_FALSE(s.skip);
  EXPECT_EQ(s.arrival_ns, kMs);
  EXPECT_EQ(sched.step_index(), 1);
  EXPECT_FALSE(step_due(t, sched));
  EXPECT_EQ(feed(t, sched, 10, kMs), 2);
  // A restart begins a new timeline at its first sample.
  EXPECT_TRUE(begin_frame(t, sched, true, 100 * kMs, 2 * kMs));
  EXPECT_EQ(sched.step_index(), 0);
  EXPECT_EQ(sched.due_end_ns(), 101 * kMs);
}

TEST(StepTiming, DataOlderThanMaxLagIsSkippedUpToTheNewestFrame) {
  StepTiming t = make_timing();
  SampleSchedule sched(kStep, kRate);
  begin_frame(t, sched, false, 0, 0);
  const auto next = [&](int64_t arrival, int64_t now, size_t queued) {
    feed(t, sched, 2, arrival);
    sched.step_taken();
    return t.take_stream_step(now, queued).skip;
  };
  // 25 ms after its data arrived, with 5 frames behind it: catch up.
  EXPECT_TRUE(next(/*arrival=*/0, 25 * kMs, 5));
  EXPECT_TRUE(next(0, 25 * kMs, 3));          // still catching up, newer data or not
  EXPECT_FALSE(next(24 * kMs, 25 * kMs, 1));  // the newest frame: step on from it
  EXPECT_FALSE(next(24 * kMs, 30 * kMs, 1));  // 6 ms old: within max_lag
}

TEST(StepTiming, WithoutSkipBehindEveryLateStreamStepIsTaken) {
  // daemon.deterministic: a step whose data waited past max_lag is taken all the same (the
  // run stays the offline run's; the queue, not the clock, bounds how far behind it gets).
  StepTiming t(kStep, kStale, kLag, /*skip_behind=*/false);
  SampleSchedule sched(kStep, kRate);
  begin_frame(t, sched, false, 0, 0);
  for (int k = 0; k < 5; ++k) {
    feed(t, sched, 2, /*arrival=*/0);
    ASSERT_TRUE(step_due(t, sched));
    EXPECT_FALSE(t.take_stream_step(/*now_ns=*/1000 * kMs, /*frames_queued=*/5).skip) << k;
    sched.step_taken();
  }
  EXPECT_EQ(sched.step_index(), 5);
}

TEST(StepTiming, SilenceGoesStaleThenStepsOnTheWallClockSkippingWhatItCannotCatch) {
  StepTiming t = make_timing();
  t.begin_frame(false, /*arrival=*/0);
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
  EXPECT_TRUE(t.begin_frame(false, kStale + 60 * kMs));
  EXPECT_EQ(t.mode(), RunMode::kStream);
}

TEST(StepTiming, PausedOrWaitingNeverStepsAndSleepsAtMostFiftyMilliseconds) {
  StepTiming t = make_timing();
  t.set_mode(RunMode::kPaused);
  EXPECT_FALSE(t.streaming());
  EXPECT_FALSE(t.wall_clock(10'000 * kMs).due);
  EXPECT_EQ(t.wait_timeout_ns(0), 50 * kMs);
  t.set_mode(RunMode::kWaiting);
  EXPECT_FALSE(t.wall_clock(10'000 * kMs).due);
}

}  // namespace
}  // namespace myofem::daemon
