#pragma once
// What a host's step loop steps: a lone muscle (its MuscleDriver) or a limb (its LimbDriver),
// the drivers the offline runs use. One StepLoop runs either, so a limb keeps a lone muscle's
// time model, commands and counters by the same code, and each of its muscles is published as a
// lone muscle is, with the joint's state beside them. Every call is the step thread's and, but
// for the constructors, allocates nothing.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "limb/limb_driver.hpp"
#include "sim/muscle_driver.hpp"

namespace myofem::daemon {

class StepTarget {
 public:
  virtual ~StepTarget() = default;

  /// Values per stream sample the step loop feeds (FrameIntake queues these channels).
  virtual size_t sample_width() const = 0;
  virtual void begin_timeline(int64_t anchor_ns) = 0;
  /// One stream sample: sample_width() values (V).
  virtual void feed(const float* sample) = 0;
  virtual bool step_due() const = 0;
  /// Source time (ns) of the due step's end.
  virtual int64_t due_end_ns() const = 0;
  /// The track a motion stream feeds (a driven muscle's attachments, a limb's joint angle);
  /// null: nothing follows a motion stream.
  virtual MotionTrack* motion() = 0;
  virtual void step() = 0;
  virtual void skip_step() = 0;
  virtual void step_without_stream() = 0;
  virtual void skip_without_stream(long steps) = 0;
  virtual void reset() = 0;
  /// Muscle k's MVC (V, > 0).
  virtual void set_mvc(size_t k, double mvc) = 0;
  virtual void set_activation_override(double a) = 0;

  virtual size_t muscle_count() const = 0;
  virtual MuscleDriver& muscle(size_t k) = 0;
  /// The limb, for its joint's outputs and loads after the last step; null for a lone muscle.
  virtual const LimbDriver* limb() const = 0;
};

/// A lone muscle: the stream's one channel (the intake's) drives it.
std::unique_ptr<StepTarget> muscle_target(MuscleDriver& driver);
/// A limb: every channel of the stream in frame order, each muscle taking its own.
/// @param driven whether the joint angle follows the motion stream (a driven limb).
std::unique_ptr<StepTarget> limb_target(LimbDriver& driver, size_t stream_channels, bool driven);

}  // namespace myofem::daemon
