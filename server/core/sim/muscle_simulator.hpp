#pragma once
// One object that owns a muscle's FEM model, fibers and activation state and advances them by
// one step of h given the excitation (the composition of the pipeline's stages). The muscle is a
// MuscleDefinition: the paper's spindle or any mesh with attachments and fibers.

#include <memory>
#include <variant>

#include "activation/first_order_activation.hpp"
#include "activation/neural_activation.hpp"
#include "fem/integrate/implicit_euler.hpp"
#include "fem/solve/linear_solver.hpp"
#include "fiber/embedded_fibers.hpp"
#include "sim/free_tendon.hpp"
#include "sim/muscle_definition.hpp"

namespace myofem {

enum class ActivationModel { kFirstOrder, kNeural };

/// How a muscle is simulated (the muscle itself is a MuscleDefinition).
struct SimulatorConfig {
  double step = 1e-3;  ///< h (s)
  FemOptions fem{};    ///< rotation, mass, damping, gravity
  SolverKind solver = SolverKind::kPcgFactor;
  /// Refresh the factor preconditioner past 3 CG iterations: the fibers' Jacobian (its
  /// force-velocity damping) moves the system far from the rest state as activation changes.
  /// pcg.refresh_lag_solves is set from refresh_lag_s.
  PcgOptions pcg{.refresh_iterations = 3};
  /// The refreshed factor replaces the old one this long (s of simulation, rounded up to whole
  /// steps) after the request, so a real-time host factorises it on another core (about 20 ms
  /// for the paper muscle) while the muscle steps on, with the result the offline runner gets
  /// by factorising at the swap. 0: refactor at the next step. Measured on 5 s of the bundled
  /// recording at h = 2 ms: 2.29 CG iterations per step (3 at most 6) with 30 ms and a refresh
  /// past 3 iterations, against 3.0 (up to 12) with 100 ms past 4.
  double refresh_lag_s = 0.03;
  StepperOptions stepper{};
  HillParams hill{};
  double optimal_length_ratio = 1.0;  ///< fibers' optimal length / rest length
  bool fiber_jacobian = true;         ///< add the fibers' Jacobian to the implicit step
  ActivationModel activation = ActivationModel::kFirstOrder;
  FirstOrderActivationParams first_order{};
  NeuralActivationParams neural{};
};

/// What one step produced (SI units).
struct MuscleOutputs {
  double time = 0;        ///< s, end of the step
  double excitation = 0;  ///< unitless
  double activation = 0;  ///< unitless
  /// N: the insertion's reaction along the line of action (the tendon force; a tied
  /// insertion's: its tendon's pull on the belly)
  double force = 0;
  /// N: the insertion's whole reaction (a tied insertion's: its tendon's whole pull)
  Eigen::Vector3d force_vector = Eigen::Vector3d::Zero();
  double contractile_force = 0;  ///< N: the fibers' force, sum of Fce / elements per fiber
  double axial_fiber_force = 0;  ///< N: the same, of the components along the line of action
  /// contractile strain (unitless) and rate (1/s: the fibers' mean velocity in optimal lengths
  /// per second)
  FiberStats fibers;
  double volume_ratio = 1;  ///< V / V0 (unitless)
  /// m: the muscle-tendon length, the insertion's centroid (a tied insertion's: its tendon's
  /// anchor) minus the origin's along the line of action (MuscleSimulator::rest_mtu_length() at
  /// rest), and its rate (m/s)
  double mtu_length = 0;
  double mtu_velocity = 0;
  StepReport report;
};

/// Everything a MuscleSimulator's next steps depend on besides its definition and config: the
/// FEM state, the stepper's warm start and solver memory, the activation dynamics, the clock,
/// the motion and the override. A copyable value (MuscleSimulator::save / restore).
struct SimulatorState {
  FemState fem;
  ImplicitEulerStepper::Memory stepper;
  std::variant<FirstOrderActivation, NeuralActivation> activation;
  double time = 0;                  ///< s
  double activation_override = -1;  ///< negative: the dynamics'
  double motion = 0;                ///< m or rad (set_motion)
  long failures = 0;
  MuscleOutputs outputs;  ///< the last step's
};

class MuscleSimulator {
 public:
  /// @throws std::invalid_argument for an invalid muscle (validate_muscle_definition) or
  ///   invalid parameters (naming them).
  MuscleSimulator(const MuscleDefinition& muscle, const SimulatorConfig& config);

  /// Advances one step h with excitation u in [0, 1]. Does not allocate. A failed step (solver,
  /// NaN or inverted elements) resets the state to rest and is reported in outputs.report.
  const MuscleOutputs& step(double excitation);

  /// Back to rest: positions, velocities, activation, time, and the solver's warm start and
  /// preconditioner, so that the next steps repeat those of a fresh simulator exactly.
  void reset();

  /// Advances the clock by `steps` steps without simulating them (a real-time host catching
  /// up: the state and activation stay as they are).
  void skip(long steps) { time_ += static_cast<double>(steps) * config_.step; }

  /// The implicit step's linear solver.
  const LinearSolver& linear_solver() const { return stepper_->solver(); }

  /// The preconditioner's refresh off the step (SimulatorConfig::refresh_lag_s) and its
  /// counters, for a host's refresh thread (runtime/RefreshWorker). Offline nothing runs it:
  /// the step factorises at the swap. A factor not ready at its swap is waited for
  /// (pcg.late_factor kWait, counted: waits; the run is offline's bit for bit) or swapped in
  /// later (kSkip, counted: late_swaps; the run then differs from offline, and the host says so).
  BackgroundRefresh& background() { return stepper_->solver().background(); }

  /// Threads for the step's element pass and preconditioner solve (default: the caller's
  /// alone). A step gives the same bits with one thread or two. @pre `tasks` outlives this.
  void set_tasks(ParallelTasks& tasks) { stepper_->set_tasks(tasks); }

  /// Overrides the activation (unitless, [0, 1]) for the next steps (tests, Fig. 3-5); a
  /// negative value returns to the activation dynamics.
  void set_activation_override(double a) { override_ = a; }

  /// The motion of the driven attachments from the next step on: its change since the start,
  /// m of muscle-tendon length for a translation (the insertion moves that far along the line
  /// of action), rad of joint angle for a rotation (each rotation attachment turns that far
  /// about its axis). Each step ends with them at the pose of the value then set, moved there
  /// at the velocity that does it (positions and velocities consistent: a change that ramps
  /// gives its rate, one that jumps a quick release). reset() returns to 0. No effect without
  /// driven attachments. Does not allocate.
  void set_motion(double change) { motion_ = change; }
  double motion() const { return motion_; }
  /// The muscle-tendon length at rest (m; see MuscleOutputs::mtu_length).
  double rest_mtu_length() const { return rest_mtu_length_; }

  /// The simulator as it is, to restore() later or into another simulator of the same
  /// definition and config: the steps after restore() repeat those after save() bit for bit.
  /// Allocates (not for a real-time step); a refresh thread may run meanwhile.
  SimulatorState save() const;
  /// Back to `state` (refactorising the preconditioner it names; allocates). A refresh being
  /// factorised on another thread is waited for and dropped. The fibers' per-element figures
  /// (fibers()) are the last step's until the next step. @throws std::invalid_argument for a
  /// state of another model.
  void restore(const SimulatorState& state);

  const MuscleOutputs& outputs() const { return out_; }
  /// The supports' forces on the muscle at its fixed nodes after the last step (N): column i at
  /// node MuscleDefinition::fixed_nodes()[i], so attachment k's nodes are the columns from the
  /// sizes of the held attachments before k on (MuscleDefinition::fixed_column; a tied one has
  /// none: its load is its tendon's, tendon()). What a limb sums into
  /// its attachments' loads (limb/joint_load.hpp).
  const Eigen::Matrix3Xd& reactions() const { return stepper_->reactions(); }
  const FemState& state() const { return state_; }
  FemState& mutable_state() { return state_; }
  const MuscleDefinition& muscle() const { return muscle_; }
  const FemModel& model() const { return *model_; }
  EmbeddedFibers& fibers() { return *fibers_; }
  /// A tied insertion's tendon (MuscleDefinition's AttachmentTendon), or null: its anchor and
  /// its pull, which outputs().force_vector holds after a step.
  const FreeTendon* tendon() const { return tendon_.get(); }
  const SimulatorConfig& config() const { return config_; }

 private:
  double activate(double u);
  /// Pose of a point of `a` at `rest` (m: a driven node's, or its tendon's anchor) for motion
  /// change `change` (m or rad); `turn` is the rotation by `change` about a's joint axis
  /// (unused for a translation), made once per attachment.
  Eigen::Vector3d driven_position(const Attachment& a, const Eigen::Matrix3d& turn,
                                  const Eigen::Vector3d& rest, double change) const;
  /// The tendon's anchor to its pose for motion_.
  void place_tendon_anchor();
  /// The tendon's anchor (m), or zero without a tendon.
  Eigen::Vector3d tendon_end() const;
  /// The rotation of `a` by `change` (identity for a translation).
  static Eigen::Matrix3d turn_of(const Attachment& a, double change);
  /// Sets the driven nodes' velocities that bring them to their pose for motion_ in one step.
  void drive_attachments();
  /// Places the driven nodes at their pose for motion_, at rest (after a failed step's reset);
  /// a driven insertion's free nodes follow it, stretched along the line of action.
  void place_attachments();
  /// The centroid of `nodes` in `x` projected on the line of action (m, or m/s for velocities).
  double axial_centroid(const std::vector<int>& nodes, const Eigen::Matrix3Xd& x) const;
  /// The insertion's axial centroid (a tied one's: its tendon's end, `tendon_end`, a position
  /// or a velocity) minus the origin's: the muscle-tendon length for positions (m), its rate for
  /// velocities (m/s).
  double mtu_separation(const Eigen::Matrix3Xd& x, const Eigen::Vector3d& tendon_end) const;

  SimulatorConfig config_;
  MuscleDefinition muscle_;
  std::unique_ptr<EmbeddedFibers> fibers_;  // before model_: build() fills it
  std::unique_ptr<FemModel> model_;
  std::unique_ptr<ImplicitEulerStepper> stepper_;
  std::unique_ptr<FreeTendon> tendon_;  // a tied insertion's
  std::unique_ptr<ForceFieldPair> fibers_and_tendon_;
  Eigen::Vector3d anchor_velocity_ = Eigen::Vector3d::Zero();  // m/s, over the last step
  std::variant<FirstOrderActivation, NeuralActivation> activation_;
  FemState state_;
  Eigen::Matrix3Xd no_external_;
  double rest_volume_ = 0, time_ = 0, override_ = -1;
  double motion_ = 0, rest_mtu_length_ = 0;
  long failures_ = 0;
  MuscleOutputs out_;
};

}  // namespace myofem
