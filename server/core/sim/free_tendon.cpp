#include "sim/free_tendon.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace myofem {

FreeTendon::FreeTendon(const FemModel& model, std::vector<int> nodes, const Eigen::Vector3d& anchor,
                       double stiffness)
    : nodes_(std::move(nodes)), rest_anchor_(anchor), anchor_(anchor), stiffness_(stiffness) {
  if (nodes_.empty()) throw std::invalid_argument("tendon: no node to tie");
  if (!(stiffness > 0 && std::isfinite(stiffness)))
    throw std::invalid_argument("tendon: stiffness " + std::to_string(stiffness) +
                                " N/m: accepted > 0");
  if (!anchor.allFinite()) throw std::invalid_argument("tendon: the anchor is not finite");
  each_ = stiffness / static_cast<double>(nodes_.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int n : nodes_) {
    if (n < 0 || n >= model.node_count() || model.free_index(n) < 0)
      throw std::invalid_argument("tendon: node " + std::to_string(n) +
                                  " is not a free node of the mesh");
    centroid += model.mesh().rest.col(n);
  }
  centroid /= static_cast<double>(nodes_.size());
  const double length = (anchor - centroid).norm();
  if (!(length > 1e-9))
    throw std::invalid_argument(
        "tendon: the anchor lies on the end's centroid: a tendon needs "
        "a length");
  for (int n : nodes_) {
    offset_.push_back(model.mesh().rest.col(n) - centroid);
    slack_.push_back(length);  // every strand: the end's centroid to the anchor, at rest
    diagonal_block_.push_back(model.node_pair_slot(n, n) >> 1);
  }
}

Eigen::Vector3d FreeTendon::pull(size_t i, const Eigen::Matrix3Xd& x) const {
  const Eigen::Vector3d d = anchor_ + offset_[i] - x.col(nodes_[i]);
  const double l = d.norm();
  return l > slack_[i] ? Eigen::Vector3d((each_ * (l - slack_[i]) / l) * d)
                       : Eigen::Vector3d::Zero();
}

Eigen::Vector3d FreeTendon::force_on_muscle(const Eigen::Matrix3Xd& x) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < nodes_.size(); ++i) sum += pull(i, x);
  return sum;
}

double FreeTendon::torque_on_bone(const Eigen::Matrix3Xd& x, const Eigen::Vector3d& centre,
                                  const Eigen::Vector3d& axis) const {
  double sum = 0;
  for (size_t i = 0; i < nodes_.size(); ++i)
    sum += (anchor_ + offset_[i] - centre).cross(-pull(i, x)).dot(axis);
  return sum;
}

void FreeTendon::contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v,
                            const ForceScales& scales, Eigen::Matrix3Xd* forces,
                            BlockSparseMatrix* matrix) {
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const int n = nodes_[i];
    const Eigen::Vector3d d = anchor_ + offset_[i] - x.col(n);
    const double l = d.norm();
    if (!(l > slack_[i])) continue;  // slack: no force, no stiffness
    const Eigen::Vector3d u = d / l;
    const double tension = each_ * (l - slack_[i]);  // N
    const Eigen::Matrix3d uu = u * u.transpose();
    const Eigen::Matrix3d K = each_ * uu + (tension / l) * (Eigen::Matrix3d::Identity() - uu);
    forces->col(n) += scales.force * tension * u - scales.kv * (K * v.col(n));
    if (matrix == nullptr) continue;
    matrix->block(diagonal_block_[i]) += scales.k * K;
  }
}

}  // namespace myofem
