#include "limb/hinge.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace myofem {

void validate_hinge(const Hinge& h) {
  const std::string where = "hinge '" + h.name + "': ";
  if (h.name.empty()) throw std::invalid_argument("a hinge needs a name");
  if (h.parent.empty() || h.child.empty() || h.parent == h.child)
    throw std::invalid_argument(where + "'parent' and 'child' must name two different bodies");
  if (!h.axis.allFinite() || std::abs(h.axis.norm() - 1.0) > 1e-9)
    throw std::invalid_argument(where + "'axis' must be a unit vector (its length is " +
                                std::to_string(h.axis.norm()) + ")");
  if (!h.centre.allFinite()) throw std::invalid_argument(where + "'centre' must be finite (m)");
  if (!(std::isfinite(h.min_angle) && std::isfinite(h.max_angle) && h.min_angle <= 0 &&
        h.max_angle >= 0))
    throw std::invalid_argument(where +
                                "the range must be finite with min <= 0 <= max (rad: the rest "
                                "pose, angle 0, is in it)");
}

Eigen::Matrix3d hinge_rotation(const Hinge& h, double angle) {
  return Eigen::AngleAxisd(angle, h.axis).toRotationMatrix();
}

Eigen::Vector3d hinge_point(const Hinge& h, double angle, const Eigen::Vector3d& rest_point) {
  return h.centre + hinge_rotation(h, angle) * (rest_point - h.centre);
}

}  // namespace myofem
