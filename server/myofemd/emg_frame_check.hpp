#pragma once
// The daemon's boundary for EMG frames: what it accepts, repairs or rejects (the policies the
// docs/wire-contract.md lists), decided per frame before anything reaches the step loop.
//
//   reject  empty, too_large, channel_count, sample_rate, non_finite: the frame is malformed;
//           out_of_range: a sample beyond any amplifier's range (|x| > kMaxSampleVolts, the
//           limit recordings are held to: frames carry volts; a motion stream has its own);
//           seq_not_increasing (a repeat or a reordering), time_not_increasing (t0 before the
//           end of the previous frame, by more than half a sample): replaying them would feed
//           samples twice or out of order.
//   repair  a gap (t0 later than the previous frame's end by at least one sample, up to
//           max_gap_s): the missing samples are filled with zeros, so the EMG timeline and the
//           simulation clock stay aligned.
//   restart the first frame, a frame after stale_timeout of silence, or after a gap longer than
//           max_gap_s: a new timeline; its first sample belongs to the next step.
//
// Pure logic (no DDS, no clock: arrival times come in), so every policy has a unit test.

#include <cstddef>
#include <cstdint>

namespace myofem::daemon {

enum class RejectReason : int {
  kNonFinite,
  kChannelCount,
  kSampleRate,
  kTooLarge,
  kEmpty,
  kSeqNotIncreasing,
  kTimeNotIncreasing,
  kQueueFull,
  kOutOfRange,
  kCount
};

/// "non_finite", "channel_count", ... (the ServerStatus_ field names).
const char* reject_reason_name(RejectReason r);

struct FrameCheckLimits {
  int channel_count = 1;
  double sample_rate_hz = 2000;
  int max_frame_samples = 4096;  ///< all channels
  double max_gap_s = 1.0;
  int64_t stale_timeout_ns = 500'000'000;
  /// |sample| above this is out_of_range: io::kMaxSampleVolts for EMG (volts), the motion
  /// stream's own bound for its metres or radians.
  double max_abs_sample = 10.0;
};

struct FrameVerdict {
  bool accept = false;
  RejectReason reason = RejectReason::kCount;  ///< when !accept
  bool restart = false;                        ///< a new timeline starts with this frame
  long fill_samples = 0;                       ///< zeros to insert before it (per channel)
};

/// Frame header as it came off the wire.
struct FrameView {
  uint64_t seq = 0;
  int64_t t0_ns = 0;
  double sample_rate_hz = 0;
  uint32_t channel_count = 0;
  const float* samples = nullptr;
  size_t sample_count = 0;  ///< all channels
};

class EmgFrameCheck {
 public:
  explicit EmgFrameCheck(const FrameCheckLimits& limits) : limits_(limits) {}

  /// The verdict on `f`, arrived at `arrival_ns` (any monotonic clock). Changes nothing: call
  /// commit() once the frame is queued, so a frame dropped later leaves a gap to repair.
  FrameVerdict check(const FrameView& f, int64_t arrival_ns) const;
  /// Advances the timeline past an accepted frame.
  void commit(const FrameView& f, int64_t arrival_ns);
  /// Forgets the timeline: the next valid frame restarts (reset, resume).
  void restart() { have_timeline_ = false; }

 private:
  FrameCheckLimits limits_;
  bool have_timeline_ = false;
  uint64_t last_seq_ = 0;
  double next_t_ns_ = 0;  // source time just past the last accepted frame's last sample
  int64_t last_arrival_ns_ = 0;
};

}  // namespace myofem::daemon
