#include "limb/joint_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace myofem {

JointDynamics::JointDynamics(const Hinge& hinge, const BodyInertia& body,
                             const Eigen::Vector3d& gravity)
    : hinge_(hinge), body_(body), gravity_(gravity) {
  validate_hinge(hinge_);
  if (!(std::isfinite(body.inertia_about_axis) && body.inertia_about_axis > 0))
    throw std::invalid_argument("hinge '" + hinge.name + "': body '" + hinge.child +
                                "': 'inertia' must be > 0 (kg m^2 about the axis): a body with "
                                "no inertia cannot turn freely");
  if (!(std::isfinite(body.mass) && body.mass >= 0) || !body.centre_of_mass.allFinite())
    throw std::invalid_argument("hinge '" + hinge.name + "': body '" + hinge.child +
                                "': 'mass' must be >= 0 (kg) and its centre finite (m)");
  if (!gravity.allFinite()) throw std::invalid_argument("gravity must be finite (m/s^2)");
}

double JointDynamics::gravity_torque(double angle) const {
  const Eigen::Vector3d arm =
      hinge_rotation(hinge_, angle) * (body_.centre_of_mass - hinge_.centre);
  return arm.cross(body_.mass * gravity_).dot(hinge_.axis);
}

double JointDynamics::acceleration(double angle, double applied) const {
  return (applied + gravity_torque(angle)) / body_.inertia_about_axis;
}

void JointDynamics::step(double h, double applied) {
  const double half = state_.velocity + 0.5 * h * acceleration(state_.angle, applied);
  state_.angle += h * half;
  state_.velocity = half + 0.5 * h * acceleration(state_.angle, applied);
  at_limit_ = false;
  if (state_.angle > hinge_.max_angle) {
    state_ = {hinge_.max_angle, std::min(state_.velocity, 0.0)};
    at_limit_ = true;
  } else if (state_.angle < hinge_.min_angle) {
    state_ = {hinge_.min_angle, std::max(state_.velocity, 0.0)};
    at_limit_ = true;
  }
}

double JointDynamics::energy() const {
  const Eigen::Vector3d at_rest = body_.centre_of_mass;
  const Eigen::Vector3d now = hinge_point(hinge_, state_.angle, at_rest);
  return 0.5 * body_.inertia_about_axis * state_.velocity * state_.velocity -
         body_.mass * gravity_.dot(now - at_rest);
}

}  // namespace myofem
