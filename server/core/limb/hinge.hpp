#pragma once
// A hinge: the child body turns about one axis fixed in the parent body (the elbow's flexion
// axis, the knee's to first order). The joint angle is the child's rotation from the limb's
// rest pose, the pose its meshes were built in, positive by the right-hand rule about the axis.

#include <string>

#include <Eigen/Core>

namespace myofem {

struct Hinge {
  std::string name;
  std::string parent, child;  ///< body names: the child turns, the parent holds the axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   ///< unit, in the mesh frame
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< a point on the axis (m)
  double min_angle = -3.14159265358979;              ///< rad, the range of motion
  double max_angle = 3.14159265358979;               ///< rad
};

/// Checks a hinge: a name, two different bodies, a unit axis (within 1e-9), a finite centre,
/// min_angle <= 0 <= max_angle (the rest pose is in range) and finite.
/// @throws std::invalid_argument "hinge 'NAME': ..." naming the field and what is accepted.
void validate_hinge(const Hinge& hinge);

/// The rotation that turns the child by `angle` (rad) about the axis (through the centre:
/// p' = centre + R (p - centre)).
Eigen::Matrix3d hinge_rotation(const Hinge& hinge, double angle);

/// Where `rest_point` (m) on the child lies at `angle`.
Eigen::Vector3d hinge_point(const Hinge& hinge, double angle, const Eigen::Vector3d& rest_point);

}  // namespace myofem
