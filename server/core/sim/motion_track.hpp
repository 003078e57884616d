#pragma once
// A recorded motion resampled onto the step times, causally: the value for a step ending at t
// is the linear interpolation of the samples at t - dt (dt the motion's sample interval), so it
// uses only samples at or before t, as a live stream can, and it moves smoothly (no staircase of
// held samples for the step's velocity to jump on). Before the first sample's time plus dt it
// holds the first sample. What a driven attachment takes is the change from that first sample
// (MuscleSimulator::set_motion): the muscle starts at rest at the motion's first pose.

#include <vector>

namespace myofem {

class MotionTrack {
 public:
  /// `time_s` strictly increasing and evenly spaced (s), `value` one per time, in the unit the
  /// driven attachment takes (m or rad), `scale` applied to every value (e.g. degrees to rad).
  /// @throws std::invalid_argument for fewer than 2 samples or sizes that differ.
  MotionTrack(std::vector<double> time_s, std::vector<double> value, double scale = 1.0);

  /// The motion's change from its first sample at step end time t (s). Does not allocate.
  double change_at(double t) const;

  double start_s() const { return time_.front(); }
  double end_s() const { return time_.back(); }
  double interval_s() const { return interval_; }

 private:
  std::vector<double> time_, value_;
  double interval_ = 0;
};

}  // namespace myofem
