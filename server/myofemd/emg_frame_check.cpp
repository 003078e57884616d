#include "myofemd/emg_frame_check.hpp"

#include <cmath>

namespace myofem::daemon {

const char* reject_reason_name(RejectReason r) {
  switch (r) {
    case RejectReason::kNonFinite:
      return "non_finite";
    case RejectReason::kChannelCount:
      return "channel_count";
    case RejectReason::kSampleRate:
      return "sample_rate";
    case RejectReason::kTooLarge:
      return "too_large";
    case RejectReason::kEmpty:
      return "empty";
    case RejectReason::kSeqNotIncreasing:
      return "seq_not_increasing";
    case RejectReason::kTimeNotIncreasing:
      return "time_not_increasing";
    case RejectReason::kQueueFull:
      return "queue_full";
    case RejectReason::kOutOfRange:
      return "out_of_range";
    case RejectReason::kCount:
      break;
  }
  return "unknown";
}

FrameVerdict EmgFrameCheck::check(const FrameView& f, int64_t arrival_ns) const {
  FrameVerdict v;
  const auto reject = [&](RejectReason r) {
    v.reason = r;
    return v;
  };
  if (f.sample_count == 0) return reject(RejectReason::kEmpty);
  if (f.sample_count > static_cast<size_t>(limits_.max_frame_samples))
    return reject(RejectReason::kTooLarge);
  if (f.channel_count != static_cast<uint32_t>(limits_.channel_count) ||
      f.sample_count % f.channel_count != 0)
    return reject(RejectReason::kChannelCount);
  if (!(std::abs(f.sample_rate_hz - limits_.sample_rate_hz) <= 1e-9 * limits_.sample_rate_hz))
    return reject(RejectReason::kSampleRate);
  for (size_t i = 0; i < f.sample_count; ++i) {
    if (!std::isfinite(f.samples[i])) return reject(RejectReason::kNonFinite);
    if (std::abs(f.samples[i]) > limits_.max_abs_sample) return reject(RejectReason::kOutOfRange);
  }

  v.accept = true;
  if (!have_timeline_ || arrival_ns - last_arrival_ns_ > limits_.stale_timeout_ns) {
    v.restart = true;
    return v;
  }
  v.accept = false;
  if (f.seq <= last_seq_) return reject(RejectReason::kSeqNotIncreasing);
  const double period_ns = 1e9 / limits_.sample_rate_hz;
  const double late_ns = static_cast<double>(f.t0_ns) - next_t_ns_;
  if (late_ns < -0.5 * period_ns) return reject(RejectReason::kTimeNotIncreasing);
  v.accept = true;
  const double missing = std::floor(late_ns / period_ns + 0.5);
  if (missing >= 1) {
    if (missing > limits_.max_gap_s * limits_.sample_rate_hz)
      v.restart = true;
    else
      v.fill_samples = static_cast<long>(missing);
  }
  return v;
}

void EmgFrameCheck::commit(const FrameView& f, int64_t arrival_ns) {
  have_timeline_ = true;
  last_seq_ = f.seq;
  const double per_channel = static_cast<double>(f.sample_count / f.channel_count);
  next_t_ns_ = static_cast<double>(f.t0_ns) + per_channel * 1e9 / limits_.sample_rate_hz;
  last_arrival_ns_ = arrival_ns;
}

}  // namespace myofem::daemon
