#pragma once
// The free mode's joint: the child body turning about the hinge under the muscles' torque, an
// external torque and gravity, I theta'' = tau_muscles + tau_external + tau_gravity(theta), with
// I the body's moment of inertia about the axis.
//
// The coupling with the FEM muscles is staggered: a step advances the joint under the muscles'
// torque of the last step (held over the step), then the muscles step to the new angle. The
// joint's own integrator is velocity Verlet (symplectic, second order: a passive swing keeps its
// energy to O(h^2) with no drift). Being explicit in the muscles' torque, the coupling is stable
// while h < 2 sqrt(I / k), k the muscles' torque stiffness dtau/dtheta (N m/rad); see
// server/core/limb/README.md for what that allows.

#include <Eigen/Core>

#include "limb/hinge.hpp"

namespace myofem {

/// The child body's mass properties, for the free mode.
struct BodyInertia {
  double mass = 0;                                           ///< kg
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  ///< m, in the rest pose
  /// kg m^2, about the hinge axis (through its centre): the body's own about its centre of mass
  /// plus mass times the squared distance of that centre from the axis.
  double inertia_about_axis = 0;
};

struct JointState {
  double angle = 0;     ///< rad from the rest pose
  double velocity = 0;  ///< rad/s
};

class JointDynamics {
 public:
  /// @throws std::invalid_argument unless inertia_about_axis > 0 and mass >= 0, finite ("a body
  ///   with no inertia cannot turn freely"), and gravity finite.
  JointDynamics(const Hinge& hinge, const BodyInertia& body, const Eigen::Vector3d& gravity);

  /// Gravity's torque about the axis at `angle` (N m).
  double gravity_torque(double angle) const;
  /// Advances the joint by `h` (s) under `applied` (N m: the muscles' and the external torque,
  /// held over the step) and gravity. The hinge's range is a hard stop: a step that would leave
  /// it ends at the limit with the velocity into it taken away (an inelastic stop: the bone's
  /// contact absorbs it). Does not allocate.
  void step(double h, double applied);
  /// Kinetic plus gravitational potential energy (J), the potential zero in the rest pose.
  double energy() const;

  const JointState& state() const { return state_; }
  /// Whether the last step ended at a limit of the range.
  bool at_limit() const { return at_limit_; }
  void set_state(const JointState& state) { state_ = state; }

 private:
  double acceleration(double angle, double applied) const;

  Hinge hinge_;
  BodyInertia body_;
  Eigen::Vector3d gravity_;
  JointState state_;
  bool at_limit_ = false;
};

}  // namespace myofem
