#pragma once
// The cross-product matrix [w]x of a vector: [w]x u = w x u. The rigid-body modes of the
// two-level preconditioner and the volume Hessian of the nearly incompressible term use it.

#include <Eigen/Core>

namespace myofem {

/// [w]x = [[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]] (skew-symmetric).
inline Eigen::Matrix3d cross_product_matrix(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

}  // namespace myofem
