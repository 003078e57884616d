#pragma once
// A driven attachment's motion as a stream of uniformly spaced samples on the EMG source clock,
// turned into the change each step takes (MuscleSimulator::set_motion). One rule serves the
// offline runner (which pushes a file's samples as a punctual stream would bring them) and the
// live daemon (which pushes a topic's), so the two give the same bits:
//
//   causal   the step ending at t takes the linear interpolation of the samples at t - dt (dt
//            the sample interval), so every sample it uses is at or before t, and it moves
//            smoothly (no staircase of held samples for the step's velocity to jump on);
//   indexed  sample n of a timeline is at anchor + n dt; the step's place among them is
//            p = (t - anchor) / dt - 1, computed from integer nanoseconds, so two hosts with the
//            same anchor, rate, samples and step times compute the same double;
//   held     before a timeline's first sample plus dt, its first sample; a sample not yet
//            pushed (the stream lags): the latest one, and covers() says so;
//   relative the change is from the first sample ever pushed (the muscle starts at rest at the
//            motion's first pose); a new timeline (after a gap or a silence) keeps it.

#include <cstdint>

namespace myofem {

class MotionTrack {
 public:
  /// Starts a timeline: the next sample pushed is at `anchor_ns` (source clock), the ones after
  /// it `1 / rate_hz` apart. Keeps the reference. @pre rate_hz > 0.
  void begin(int64_t anchor_ns, double rate_hz);
  /// The timeline's next sample (m of muscle-tendon length or rad of angle). @pre begun.
  void push(double value);

  bool begun() const { return begun_; }
  /// Samples pushed since the timeline began: the index of the next one.
  int64_t samples_pushed() const { return count_; }
  /// Whether the step ending at `t_ns` has every sample it takes (false before begin()).
  bool covers(int64_t t_ns) const { return missing(t_ns) == 0; }
  /// How many samples the step ending at `t_ns` still needs (1 before begin()): how far the
  /// stream lags, in sample intervals.
  long missing(int64_t t_ns) const;
  /// The change from the reference for the step ending at `t_ns` (0 before any sample). Does
  /// not allocate.
  double change_at(int64_t t_ns) const;

 private:
  /// The step's place on the timeline, p above: sample floor(p) and the next are taken.
  double place(int64_t t_ns) const;

  bool begun_ = false, have_reference_ = false;
  int64_t anchor_ns_ = 0;
  double rate_hz_ = 0;
  double reference_ = 0;
  double first_ = 0;                // the timeline's sample 0
  double previous_ = 0, last_ = 0;  // its samples count - 2 and count - 1
  int64_t count_ = 0;               // samples pushed on this timeline
};

}  // namespace myofem
