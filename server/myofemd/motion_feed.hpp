#pragma once
// A driven muscle's motion in the step loop: the motion queue's samples pushed onto the
// driver's MotionTrack (MuscleDriver::motion) as the steps need them (never further ahead, the
// track's rule), and the decision whether a step whose sample has not come waits for it. The rule,
// in order:
//
//   covered  the queue brought every sample the step takes: it steps with them (as offline);
//   silent   no motion frame yet, or none for stale_timeout: it steps at once, holding the last
//            pose (a muscle driven by no stream must still follow its EMG in real time);
//   lagging  the stream is live and behind the EMG by less than max_lag: it waits up to
//            motion_wait for the sample, then steps holding the last pose (further behind, a
//            stream on another clock, it does not wait); once a step has held, the next ones
//            do not wait either until the samples cover a step again, so a stream that stopped
//            costs one wait, not one a step.
//
// A step that held says so (motion_stale, motion_holds). Gap samples (a frame later than the
// previous one's end, repaired by the intake) hold the last value; a restarted timeline keeps
// the track's reference, so the muscle's rest pose stays the first motion sample received.
// Allocates nothing; the step thread's alone.

#include <cstdint>

#include "myofemd/host_channels.hpp"
#include "sim/motion_track.hpp"

namespace myofem::daemon {

class MotionFeed {
 public:
  /// @param track the driver's (MuscleDriver::motion), which reads it at each step; it outlives
  /// the feed.
  MotionFeed(SpscQueue<SampleFrame>& queue, MotionTrack& track, int64_t stale_timeout_ns,
             int64_t wait_ns, int64_t max_lag_ns)
      : queue_(queue),
        track_(track),
        stale_timeout_ns_(stale_timeout_ns),
        wait_ns_(wait_ns),
        max_lag_ns_(max_lag_ns) {}

  /// Whether the step ending at `t_ns` (source clock) may be taken now (`now_ns` monotonic):
  /// its samples are in, or waiting for them is over or pointless. Pulls queued samples.
  bool ready(int64_t t_ns, int64_t now_ns);
  /// How long the loop may sleep before ready() could turn true without a new frame (ns).
  int64_t wait_left_ns(int64_t now_ns) const;
  /// The step ending at `t_ns` is taken now: whether it holds the last pose (its samples have
  /// not come). Ends the step's wait.
  bool take(int64_t t_ns);

 private:
  /// Pushes queued samples until the track covers `t_ns` or the queue runs dry.
  void pull(int64_t t_ns);

  SpscQueue<SampleFrame>& queue_;
  MotionTrack& track_;
  int64_t stale_timeout_ns_, wait_ns_, max_lag_ns_;
  SampleFrame* cur_ = nullptr;  // the frame being pushed, still in the queue
  size_t pos_ = 0;              // its next sample
  long fill_ = 0;               // gap samples still to hold before it
  float last_value_ = 0;
  double rate_hz_ = 1;           // the stream's (the intake checked it)
  int64_t last_arrival_ns_ = 0;  // of the latest frame pulled
  int64_t wait_since_ns_ = 0;    // when the due step began to wait (0: not waiting)
  bool held_ = false;            // the last step taken held the last pose
};

}  // namespace myofem::daemon
