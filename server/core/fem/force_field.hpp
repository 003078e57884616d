#pragma once
// Forces from outside the elastic solid that the implicit step treats implicitly, such as the
// contractile fibers: their forces and, when asked, their Jacobian.

#include <Eigen/Core>

#include "fem/block_sparse_matrix.hpp"

namespace myofem {

class ForceField {
 public:
  virtual ~ForceField() = default;

  /// At positions x (m) and velocities v (m/s), both 3 x nodes, adds into `forces` (N):
  ///   force_scale f(x, v) - kv_scale K v,   K = -df/dx,
  /// and, when `matrix` is given, k_scale K + d_scale D (D = -df/dv) into its blocks (the
  /// FemModel pattern, which must hold the field's node couplings). Must not allocate.
  virtual void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, double force_scale,
                          double kv_scale, double k_scale, double d_scale, Eigen::Matrix3Xd* forces,
                          BlockSparseMatrix* matrix) = 0;
};

}  // namespace myofem
