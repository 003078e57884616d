#include "limb/joint_load.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace myofem {

AttachmentLoad attachment_load(const Eigen::Matrix3Xd& x,
                               const Eigen::Ref<const Eigen::Matrix3Xd>& reactions,
                               const std::vector<int>& nodes, const Hinge& hinge) {
  AttachmentLoad load;
  for (size_t j = 0; j < nodes.size(); ++j) {
    const Eigen::Vector3d f = -reactions.col(static_cast<Eigen::Index>(j));
    load.force += f;
    load.torque += (x.col(nodes[j]) - hinge.centre).cross(f).dot(hinge.axis);
  }
  const double magnitude = load.force.norm();
  load.moment_arm = magnitude > 0 ? load.torque / magnitude : 0.0;
  return load;
}

AttachmentLoad tendon_load(const FreeTendon& tendon, const Eigen::Matrix3Xd& x,
                           const Hinge& hinge) {
  AttachmentLoad load;
  load.force = -tendon.force_on_muscle(x);
  load.torque = tendon.torque_on_bone(x, hinge.centre, hinge.axis);
  const double magnitude = load.force.norm();
  load.moment_arm = magnitude > 0 ? load.torque / magnitude : 0.0;
  return load;
}

double co_contraction_index(const std::vector<double>& torques) {
  double positive = 0, negative = 0;
  for (double t : torques) (t > 0 ? positive : negative) += std::abs(t);
  const double total = positive + negative;
  return total > 0 ? 2 * std::min(positive, negative) / total : 0.0;
}

}  // namespace myofem
