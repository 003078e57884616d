#pragma once
// Steps a limb: one MuscleDriver per muscle, each fed its channel of the limb's EMG stream and
// every one the same joint angle, all stepped together, and after each step the muscles' loads
// on the hinge's child and the joint's torque. A live host and an offline run drive a limb
// through this, as they drive a muscle through MuscleDriver, so the two agree by construction.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "limb/joint_dynamics.hpp"
#include "limb/joint_load.hpp"
#include "limb/limb_definition.hpp"
#include "sim/muscle_driver.hpp"

namespace myofem {

/// What one step of a limb produced (SI units).
struct JointOutputs {
  double time = 0;              ///< s, the step's end
  double angle = 0;             ///< rad: the joint angle from the rest pose at the step's end
  double angular_velocity = 0;  ///< rad/s, over the step
  double net_torque = 0;        ///< N m: the muscles' torques on the child about the axis
  double co_contraction = 0;    ///< co_contraction_index of the muscles' torques
  bool ok = true;               ///< every muscle's step converged
  /// The angle is at an end of the hinge's range: a driven angle beyond it was held there (a
  /// live stream's value past the range: the bone's stop, not the stream's), or the free joint
  /// stopped against it.
  bool at_limit = false;
};

/// Everything a LimbDriver's next steps depend on besides its limb: every muscle's driver state,
/// the free joint's state, the last outputs (the free mode's next step takes their torque) and
/// the external torque. A copyable value (LimbDriver::save / restore).
struct LimbState {
  std::vector<DriverState> muscles;
  MotionTrack angle;  ///< the joint angle's samples so far
  bool free = false;
  JointState joint;
  double external_torque = 0;
  JointOutputs outputs;
};

class LimbDriver {
 public:
  /// The limb at rest, for an EMG stream of `channels` channels at `sample_rate_hz` (Hz), each
  /// muscle through its own EMG chain (LimbMuscle::emg).
  /// @throws std::invalid_argument as validate_limb, MuscleDriver do.
  LimbDriver(const LimbDefinition& limb, double sample_rate_hz, int channels);

  /// A new EMG timeline for every muscle (MuscleDriver::begin_timeline).
  void begin_timeline(int64_t anchor_ns);
  /// One sample of the stream (V, `channels` values): each muscle takes its channel. Does not
  /// allocate.
  void feed(std::span<const float> sample);
  /// The due step has all its samples (every muscle's schedule is the same).
  bool step_due() const { return muscles_.front()->step_due(); }
  int64_t due_end_ns() const { return muscles_.front()->due_end_ns(); }
  /// Every muscle's due step, then the joint's outputs. Does not allocate.
  const JointOutputs& step();
  /// Skips the due step (a real-time host catching up): every muscle's clock advances and the
  /// angle goes to the track's for its end (a free joint holds); nothing is simulated. Does not
  /// allocate.
  void skip_step();
  /// A step outside the timeline with zero excitation (a host whose stream fell silent steps on
  /// the wall clock): a driven joint holds its angle, a free one turns on. Does not allocate.
  const JointOutputs& step_without_stream();
  /// Advances every muscle's clock by `steps` steps outside the timeline, simulating nothing.
  void skip_without_stream(long steps);
  /// Every muscle and its EMG chain back to rest, and the joint to its rest pose (a free one at
  /// rest, unmoving); the angle track keeps its samples and reference.
  void reset();
  /// Muscle k's MVC (MuscleDriver::set_mvc). @throws std::invalid_argument unless mvc > 0.
  void set_mvc(size_t k, double mvc) { muscles_[k]->set_mvc(mvc); }
  /// Every muscle's activation overridden (MuscleSimulator::set_activation_override).
  void set_activation_override(double a) {
    for (auto& m : muscles_) m->set_activation_override(a);
  }

  /// The joint angle's samples (rad from the rest pose), on the EMG's clock: a host pushes them
  /// here as a driven muscle's motion (MotionTrack's rules), and every muscle's step takes the
  /// one angle this track gives for its end, held inside the hinge's range (JointOutputs::
  /// at_limit says when it was held). Without any the joint holds its rest pose: isometric.
  MotionTrack& angle() { return angle_; }
  const MotionTrack& angle() const { return angle_; }

  /// The free mode: from the next step the joint turns under its muscles' torque, the external
  /// torque and gravity (JointDynamics: staggered, each step the joint first under the last
  /// step's muscle torque, then the muscles to its new angle); any angle stream is ignored.
  /// Starts from the joint's present angle at rest. @throws std::invalid_argument as
  /// JointDynamics does.
  void set_free(const BodyInertia& child, const Eigen::Vector3d& gravity);
  /// N m about the hinge axis on the child besides the muscles' (a measured load, a hand-held
  /// weight's not in the body's mass), from the next step on. Free mode only.
  void set_external_torque(double torque) { external_torque_ = torque; }

  /// Threads across the muscles: each muscle's step is one task of `tasks`, its own element
  /// pass inline. The same bits with one thread or two. @pre `tasks` outlives this.
  void set_tasks(ParallelTasks& tasks) { tasks_ = &tasks; }

  /// The limb as it is (allocates; not for a real-time step), and back to it: the steps after
  /// restore() repeat those after save() bit for bit. The loads read the last step's until the
  /// next. @throws std::invalid_argument for a state of another limb (muscle count, or free
  /// against not: set_free first).
  LimbState save() const;
  void restore(const LimbState& state);

  size_t muscle_count() const { return muscles_.size(); }
  MuscleDriver& muscle(size_t k) { return *muscles_[k]; }
  const MuscleDriver& muscle(size_t k) const { return *muscles_[k]; }
  /// Muscle k's load on the hinge's child after the last step: its attachments there, summed.
  const AttachmentLoad& load(size_t k) const { return loads_[k]; }
  const JointOutputs& outputs() const { return out_; }
  const LimbDefinition& limb() const { return limb_; }

 private:
  /// Muscle k's step (its stream's due step, or one at zero excitation outside it) and its
  /// load on the child (a task: touches muscle k's data alone).
  void step_muscle(size_t k, bool on_stream);
  /// The joint to the step's angle, every muscle's step, then the joint's outputs.
  const JointOutputs& step_all(bool on_stream);
  /// The driven angle track's for the due step's end, inside the hinge's range; sets at_limit_.
  double driven_angle();

  LimbDefinition limb_;
  std::vector<std::unique_ptr<MuscleDriver>> muscles_;
  std::vector<std::vector<size_t>> on_child_;  // per muscle, its attachments on the child
  std::vector<AttachmentLoad> loads_;
  std::vector<double> torques_;
  std::vector<char> stepped_ok_;  // per muscle, its last step converged (one writer each)
  ParallelTasks* tasks_ = &inline_tasks();
  int channels_;
  MotionTrack angle_;
  double angle_now_ = 0;   // rad: the due step's angle, which every muscle's task takes
  bool at_limit_ = false;  // the due step's angle is at an end of the range
  std::optional<JointDynamics> joint_;
  double external_torque_ = 0;
  JointOutputs out_;
};

}  // namespace myofem
