// The reception path of one EMG frame: check, de-interleave, queue, count.
#include "myofemd/frame_intake.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace myofem::daemon {
namespace {

constexpr int64_t kFrameNs = 10'000'000;  // 20 samples at 2 kHz

SpscQueue<SampleFrame> queue_of(size_t slots, size_t samples_per_slot) {
  return SpscQueue<SampleFrame>(slots, [&] {
    SampleFrame s;
    s.samples.resize(samples_per_slot);
    return s;
  });
}

// Three channels, 20 samples each, interleaved: channel c of sample i is (100 c + i) mV.
float sample_of(int c, int i) { return static_cast<float>(100 * c + i) * 1e-3f; }
std::vector<float> interleaved() {
  std::vector<float> v(60);
  for (int i = 0; i < 20; ++i)
    for (int c = 0; c < 3; ++c) v[i * 3 + c] = sample_of(c, i);
  return v;
}

const FrameCheckLimits kLimits{3, 2000, 60, 0.05, 500'000'000};

TEST(FrameIntake, QueuesTheMusclesChannelOfAnAcceptedFrame) {
  auto q = queue_of(4, 20);
  StreamCounters counters;
  FrameIntake intake(kLimits, /*channel=*/2);
  const std::vector<float> s = interleaved();
  ASSERT_TRUE(intake.offer({1, 0, 2000, 3, s.data(), s.size()}, 0, q, counters));
  SampleFrame* slot = q.front();
  ASSERT_NE(slot, nullptr);
  EXPECT_TRUE(slot->restart);
  ASSERT_EQ(slot->count, 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(slot->samples[i], sample_of(2, i)) << i;
  EXPECT_EQ(counters.frames_accepted.load(), 1u);
  EXPECT_EQ(counters.samples_accepted.load(), 20u);
  EXPECT_EQ(counters.stream_restarts.load(), 1u);
}

TEST(FrameIntake, RejectionsAreCountedByReasonAndQueueNothing) {
  auto q = queue_of(4, 20);
  StreamCounters counters;
  FrameIntake intake(kLimits, 0);
  std::vector<float> s = interleaved();
  s[7] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(intake.offer({1, 0, 2000, 3, s.data(), s.size()}, 0, q, counters));
  EXPECT_FALSE(intake.offer({2, 0, 2000, 2, s.data(), s.size()}, 0, q, counters));
  EXPECT_EQ(counters.rejected[static_cast<int>(RejectReason::kNonFinite)].load(), 1u);
  EXPECT_EQ(counters.rejected[static_cast<int>(RejectReason::kChannelCount)].load(), 1u);
  EXPECT_EQ(q.front(), nullptr);
}

TEST(FrameIntake, AFullQueueDropsTheFrameAndTheNextOneRepairsItsGap) {
  auto q = queue_of(1, 20);
  StreamCounters counters;
  FrameIntake intake(kLimits, 0);
  const std::vector<float> s = interleaved();
  ASSERT_TRUE(intake.offer({1, 0, 2000, 3, s.data(), s.size()}, 0, q, counters));
  EXPECT_FALSE(intake.offer({2, kFrameNs, 2000, 3, s.data(), s.size()}, 1, q, counters));
  EXPECT_EQ(counters.rejected[static_cast<int>(RejectReason::kQueueFull)].load(), 1u);
  q.pop();
  ASSERT_TRUE(intake.offer({3, 2 * kFrameNs, 2000, 3, s.data(), s.size()}, 2, q, counters));
  EXPECT_EQ(q.front()->fill, 20);  // frame 2's samples, as zeros
  EXPECT_EQ(counters.gaps_filled.load(), 1u);
  EXPECT_EQ(counters.samples_filled.load(), 20u);
  EXPECT_EQ(counters.frames_lost.load(), 0u);  // frame 2 arrived: rejected, not lost
}

// Frames are offered with their seq, t0 (consecutive frames of kFrameNs) and arrival time.
struct Frames {
  SpscQueue<SampleFrame> q = queue_of(64, 20);
  StreamCounters counters;
  FrameIntake intake{kLimits, 0};
  std::vector<float> s = interleaved();
  bool offer(uint64_t seq, int64_t index, int64_t arrival_ns) {
    const bool queued =
        intake.offer({seq, index * kFrameNs, 2000, 3, s.data(), s.size()}, arrival_ns, q, counters);
    while (q.front() != nullptr) q.pop();
    return queued;
  }
};

TEST(FrameIntake, SeqNumbersTheStreamSkippedAreCountedAsLostFrames) {
  Frames f;
  ASSERT_TRUE(f.offer(1, 0, 0));
  ASSERT_TRUE(f.offer(2, 1, kFrameNs));
  ASSERT_TRUE(f.offer(5, 4, 4 * kFrameNs));  // 3 and 4 never came: a gap, filled
  ASSERT_TRUE(f.offer(6, 5, 5 * kFrameNs));
  EXPECT_EQ(f.counters.frames_lost.load(), 2u);
  EXPECT_EQ(f.counters.gaps_filled.load(), 1u);
}

TEST(FrameIntake, ThePublisherResumingAfterACutCountsWhatTheCutLost) {
  Frames f;
  ASSERT_TRUE(f.offer(1, 0, 0));
  ASSERT_TRUE(f.offer(2, 1, kFrameNs));
  // 5 s later (stale), the same stream resumes at frame 500: a new timeline, 497 frames lost.
  constexpr int64_t kCutNs = 5'000'000'000;
  ASSERT_TRUE(f.offer(500, 499, kCutNs));
  ASSERT_TRUE(f.offer(501, 500, kCutNs + kFrameNs));
  EXPECT_EQ(f.counters.frames_lost.load(), 497u);
  EXPECT_EQ(f.counters.stream_restarts.load(), 2u);
}

TEST(FrameIntake, ANewPublisherStartingOverLosesNothing) {
  Frames f;
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(f.offer(100 + k, k, k * kFrameNs));
  constexpr int64_t kLaterNs = 2'000'000'000;  // past the stale timeout
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(f.offer(k, k, kLaterNs + k * kFrameNs));
  EXPECT_EQ(f.counters.frames_lost.load(), 0u);
  EXPECT_EQ(f.counters.stream_restarts.load(), 2u);
}

TEST(FrameIntake, ASlotSmallerThanTheFrameIsNeverOverrun) {
  auto q = queue_of(2, 10);  // sized for 10 samples per channel; the frame has 20
  StreamCounters counters;
  FrameIntake intake(kLimits, 0);
  const std::vector<float> s = interleaved();
  EXPECT_FALSE(intake.offer({1, 0, 2000, 3, s.data(), s.size()}, 0, q, counters));
  EXPECT_EQ(counters.rejected[static_cast<int>(RejectReason::kTooLarge)].load(), 1u);
}

}  // namespace
}  // namespace myofem::daemon
