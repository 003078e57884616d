#pragma once
// The reception thread's handling of one EMG frame (or motion frame: one channel), without DDS:
// checked (EmgFrameCheck), its muscle's channel copied into the step loop's queue, and counted
// by outcome. Its own piece so
// that the path every frame off the network takes can be driven (and fuzzed) byte by byte.

#include <cstdint>
#include <vector>

#include "myofemd/emg_frame_check.hpp"
#include "myofemd/host_channels.hpp"

namespace myofem::daemon {

class FrameIntake {
 public:
  /// `channel`: the muscle's channel in each frame's interleaved samples, < limits.channel_count.
  FrameIntake(const FrameCheckLimits& limits, int channel)
      : FrameIntake(limits, std::vector<int>{channel}) {}
  /// `channels`: those the host takes of each frame, each < limits.channel_count, queued in this
  /// order (a limb: every channel of the stream).
  FrameIntake(const FrameCheckLimits& limits, std::vector<int> channels)
      : check_(limits), channels_(std::move(channels)) {}

  /// Checks `f` (arrived at `arrival_ns`, monotonic) and queues its channels' samples on `emg`,
  /// or counts why not in `counters.rejected` (a full queue as kQueueFull, the timeline not
  /// advanced, so the next frame repairs the gap). Accepted frames, samples, gaps and restarts
  /// are counted too, and frames never received (seq numbers the stream skipped, in
  /// `counters.frames_lost`; a stream starting over at a lower seq loses none). Allocates
  /// nothing. Called by one thread, the queue's producer.
  /// @returns whether the frame was queued.
  bool offer(const FrameView& f, int64_t arrival_ns, SpscQueue<SampleFrame>& emg,
             StreamCounters& counters);

 private:
  /// Counts the seq numbers skipped before `seq` (not for the first frame, nor for one that
  /// starts a new timeline below the last seq: a new publisher).
  void count_lost(uint64_t seq, bool new_timeline, StreamCounters& counters);

  EmgFrameCheck check_;
  std::vector<int> channels_;
  bool seen_any_ = false;
  uint64_t highest_seq_ = 0;  ///< the highest seq received on the current timeline
};

}  // namespace myofem::daemon
