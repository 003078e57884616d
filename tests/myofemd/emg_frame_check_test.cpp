// Every policy of the daemon's EMG boundary (docs/wire-contract.md: "Bad EMG frames").

#include "myofemd/emg_frame_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace myofem::daemon {
namespace {

constexpr int64_t kFrameNs = 10'000'000;  // 20 samples at 2 kHz

struct Checker {
  EmgFrameCheck check{FrameCheckLimits{2, 2000, 100, 0.05, 500'000'000}};
  std::vector<float> samples = std::vector<float>(40, 0.001f);  // 20 per channel, 2 channels
  FrameView frame(uint64_t seq, int64_t t0) const {
    return {seq, t0, 2000, 2, samples.data(), samples.size()};
  }
  FrameVerdict offer(const FrameView& f, int64_t arrival) {
    const FrameVerdict v = check.check(f, arrival);
    if (v.accept) check.commit(f, arrival);
    return v;
  }
};

TEST(EmgFrameCheck, FirstFrameStartsATimelineAndContiguousFramesFollowIt) {
  Checker c;
  const FrameVerdict first = c.offer(c.frame(0, 5 * kFrameNs), 0);
  EXPECT_TRUE(first.accept && first.restart);
  const FrameVerdict next = c.offer(c.frame(1, 6 * kFrameNs), 1000);
  EXPECT_TRUE(next.accept);
  EXPECT_FALSE(next.restart);
  EXPECT_EQ(next.fill_samples, 0);
  // Source clocks jitter: a t0 within half a sample of the expected time is contiguous.
  EXPECT_EQ(c.offer(c.frame(2, 7 * kFrameNs + 240'000), 2000).fill_samples, 0);
}

TEST(EmgFrameCheck, MalformedFramesAreRejectedByReason) {
  Checker c;
  c.offer(c.frame(0, 0), 0);
  auto f = c.frame(1, kFrameNs);
  FrameView empty = f;
  empty.sample_count = 0;
  EXPECT_EQ(c.check.check(empty, 1).reason, RejectReason::kEmpty);
  std::vector<float> big(102, 0.f);
  FrameView large{1, kFrameNs, 2000, 2, big.data(), big.size()};
  EXPECT_EQ(c.check.check(large, 1).reason, RejectReason::kTooLarge);
  FrameView three = f;
  three.channel_count = 3;
  EXPECT_EQ(c.check.check(three, 1).reason, RejectReason::kChannelCount);
  FrameView odd = f;
  odd.sample_count = 39;
  EXPECT_EQ(c.check.check(odd, 1).reason, RejectReason::kChannelCount);
  FrameView rate = f;
  rate.sample_rate_hz = 1000;
  EXPECT_EQ(c.check.check(rate, 1).reason, RejectReason::kSampleRate);
  for (float bad : {std::nanf(""), INFINITY, -INFINITY}) {
    c.samples[13] = bad;
    const FrameVerdict v = c.check.check(c.frame(1, kFrameNs), 1);
    EXPECT_FALSE(v.accept);
    EXPECT_EQ(v.reason, RejectReason::kNonFinite);
  }
}

// Frames carry volts: a sample beyond any amplifier's range (10 V, the limit recordings are
// held to) is not a signal, and the frame is refused; up to the limit it is accepted.
TEST(EmgFrameCheck, ASampleBeyondAnyAmplifiersRangeIsRejected) {
  Checker c;
  c.offer(c.frame(0, 0), 0);
  for (float bad : {10.5f, -11.0f, 1e30f}) {
    c.samples[5] = bad;
    const FrameVerdict v = c.check.check(c.frame(1, kFrameNs), 1);
    EXPECT_FALSE(v.accept) << bad;
    EXPECT_EQ(v.reason, RejectReason::kOutOfRange) << bad;
  }
  c.samples[5] = -10.0f;
  EXPECT_TRUE(c.check.check(c.frame(1, kFrameNs), 1).accept);
  EXPECT_STREQ(reject_reason_name(RejectReason::kOutOfRange), "out_of_range");
}

TEST(EmgFrameCheck, RepeatedOrReorderedFramesAreRejectedAndLeaveTheTimelineAlone) {
  Checker c;
  c.offer(c.frame(0, 0), 0);
  c.offer(c.frame(1, kFrameNs), 1);
  EXPECT_EQ(c.offer(c.frame(1, 2 * kFrameNs), 2).reason, RejectReason::kSeqNotIncreasing);
  EXPECT_EQ(c.offer(c.frame(0, 2 * kFrameNs), 2).reason, RejectReason::kSeqNotIncreasing);
  EXPECT_EQ(c.offer(c.frame(2, kFrameNs), 2).reason, RejectReason::kTimeNotIncreasing);
  EXPECT_EQ(c.offer(c.frame(2, kFrameNs + kFrameNs / 2), 2).reason,
            RejectReason::kTimeNotIncreasing);
  // The next frame in order is contiguous: the rejections did not move the timeline.
  const FrameVerdict v = c.offer(c.frame(2, 2 * kFrameNs), 3);
  EXPECT_TRUE(v.accept);
  EXPECT_EQ(v.fill_samples, 0);
}

TEST(EmgFrameCheck, GapsAreFilledUpToMaxGapAndLongerOnesRestart) {
  Checker c;
  c.offer(c.frame(0, 0), 0);
  // One frame lost: 20 samples (10 ms) to fill.
  const FrameVerdict gap = c.offer(c.frame(2, 2 * kFrameNs), 1);
  EXPECT_TRUE(gap.accept);
  EXPECT_FALSE(gap.restart);
  EXPECT_EQ(gap.fill_samples, 20);
  // 100 samples (50 ms, max_gap_s) still fill; 101 start a new timeline.
  EXPECT_EQ(c.offer(c.frame(3, 3 * kFrameNs + 50'000'000), 2).fill_samples, 100);
  const FrameVerdict far = c.offer(c.frame(4, 4 * kFrameNs + 100'500'000), 3);
  EXPECT_TRUE(far.accept && far.restart);
  EXPECT_EQ(far.fill_samples, 0);
}

TEST(EmgFrameCheck, AFrameAfterTheStaleTimeoutStartsANewTimelineEvenWithOldNumbers) {
  Checker c;
  c.offer(c.frame(7, 70 * kFrameNs), 0);
  // A restarted publisher counts from 0 and replays the same file times.
  const FrameVerdict v = c.offer(c.frame(0, 0), 600'000'000);
  EXPECT_TRUE(v.accept && v.restart);
  // restart() (reset, resume) does the same at once.
  c.check.restart();
  EXPECT_TRUE(c.offer(c.frame(0, 0), 600'000'001).restart);
}

TEST(EmgFrameCheck, AFrameNotCommittedLeavesAGapForTheNext) {
  Checker c;
  c.offer(c.frame(0, 0), 0);
  EXPECT_TRUE(c.check.check(c.frame(1, kFrameNs), 1).accept);  // queue full: not committed
  EXPECT_EQ(c.offer(c.frame(2, 2 * kFrameNs), 2).fill_samples, 20);
}

}  // namespace
}  // namespace myofem::daemon
