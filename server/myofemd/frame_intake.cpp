#include "myofemd/frame_intake.hpp"

namespace myofem::daemon {

bool FrameIntake::offer(const FrameView& f, int64_t arrival_ns, SpscQueue<SampleFrame>& emg,
                        StreamCounters& counters) {
  const FrameVerdict verdict = check_.check(f, arrival_ns);
  count_lost(f.seq, verdict.restart, counters);
  auto& rejected = counters.rejected;
  if (!verdict.accept) {
    rejected[static_cast<int>(verdict.reason)].fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  // The check has made sample_count a whole multiple of channel_count, at most the frame cap
  // the slots are sized by; a slot smaller than the frame is refused, never overrun.
  const size_t per_channel = f.sample_count / f.channel_count;
  SampleFrame* s = emg.begin_push();
  const size_t width = channels_.size();
  if (s == nullptr || per_channel * width > s->samples.size() || s->width != width) {
    const RejectReason why = s == nullptr ? RejectReason::kQueueFull : RejectReason::kTooLarge;
    rejected[static_cast<int>(why)].fetch_add(1, std::memory_order_relaxed);
    return false;  // not committed: the next frame is repaired as a gap
  }
  s->restart = verdict.restart;
  s->fill = verdict.fill_samples;
  s->t0_ns = f.t0_ns;
  s->sample_rate_hz = f.sample_rate_hz;
  s->arrival_ns = arrival_ns;
  s->count = per_channel;
  for (size_t i = 0; i < per_channel; ++i)
    for (size_t j = 0; j < width; ++j)
      s->samples[i * width + j] =
          f.samples[i * f.channel_count + static_cast<size_t>(channels_[j])];
  emg.end_push();
  check_.commit(f, arrival_ns);
  counters.frames_accepted.fetch_add(1, std::memory_order_relaxed);
  counters.samples_accepted.fetch_add(per_channel, std::memory_order_relaxed);
  if (verdict.restart) counters.stream_restarts.fetch_add(1, std::memory_order_relaxed);
  if (verdict.fill_samples > 0) {
    counters.gaps_filled.fetch_add(1, std::memory_order_relaxed);
    counters.samples_filled.fetch_add(static_cast<uint64_t>(verdict.fill_samples),
                                      std::memory_order_relaxed);
  }
  return true;
}

void FrameIntake::count_lost(uint64_t seq, bool new_timeline, StreamCounters& counters) {
  if (seen_any_ && seq > highest_seq_ + 1)
    counters.frames_lost.fetch_add(seq - highest_seq_ - 1, std::memory_order_relaxed);
  if (!seen_any_ || seq > highest_seq_ || new_timeline) highest_seq_ = seq;
  seen_any_ = true;
}

}  // namespace myofem::daemon
