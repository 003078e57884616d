#pragma once
// A motion file (a driven muscle's length or angle, a limb's joint angle) fed to a MotionTrack
// as a punctual live stream would bring it: each step gets the samples up to its end, as
// float32 values (the wire's). One rule for `simulate` of a muscle and of a limb.

#include <cstddef>
#include <cstdint>
#include <string>

#include "formats/emg_recording.hpp"
#include "formats/motion_recording.hpp"
#include "sim/motion_track.hpp"

namespace myofem::cli {

struct FileMotion {
  io::MotionRecording file;
  size_t next = 0;

  /// Pushes the samples the step ending at `t_ns` (source clock) takes onto `track`.
  void cover(int64_t t_ns, MotionTrack* track);
};

/// The step ending at t takes the motion at t - one interval (held at the first sample before
/// it): the motion must start by the first step's end and reach the last's less an interval.
/// @throws std::runtime_error "MOTION: the motion runs from A to B s and the EMG from C to D s:
///   the motion must cover the EMG's time, on its clock".
void require_motion_covers_emg(const io::MotionRecording& motion, const io::EmgRecording& emg,
                               double step_s);

}  // namespace myofem::cli
