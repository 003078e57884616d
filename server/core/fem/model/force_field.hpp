#pragma once
// Forces from outside the elastic solid that the implicit step treats implicitly, such as the
// contractile fibers: their forces and, when asked, their Jacobian.

#include <Eigen/Core>

#include "fem/sparse/block_sparse_matrix.hpp"

namespace myofem {

/// The scales of one ForceField::contribute pass, named, so that a swapped pair cannot change
/// the linearisation unseen: the implicit step's h f - h^2 K v and h^2 K + h D are
/// {.force = h, .kv = h * h, .k = h * h, .d = h}; the field's force alone is {.force = 1}.
struct ForceScales {
  double force = 0;  ///< of f(x, v) in the forces (s for an impulse, 1 for a force)
  double kv = 0;     ///< of -K v in the forces (K = -df/dx)
  double k = 0;      ///< of K in the matrix
  double d = 0;      ///< of D = -df/dv in the matrix
};

class ForceField {
 public:
  virtual ~ForceField() = default;

  /// At positions x (m) and velocities v (m/s), both 3 x nodes, adds into `forces` (N):
  ///   scales.force f(x, v) - scales.kv K v,   K = -df/dx,
  /// and, when `matrix` is given, scales.k K + scales.d D (D = -df/dv) into its blocks (the
  /// FemModel pattern, which must hold the field's node couplings). Must not allocate.
  virtual void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v,
                          const ForceScales& scales, Eigen::Matrix3Xd* forces,
                          BlockSparseMatrix* matrix) = 0;
};

/// Two fields as one (the fibers and a tendon into one implicit step).
class ForceFieldPair final : public ForceField {
 public:
  ForceFieldPair(ForceField& first, ForceField& second) : first_(first), second_(second) {}
  void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, const ForceScales& scales,
                  Eigen::Matrix3Xd* forces, BlockSparseMatrix* matrix) override {
    first_.contribute(x, v, scales, forces, matrix);
    second_.contribute(x, v, scales, forces, matrix);
  }

 private:
  ForceField& first_;
  ForceField& second_;
};

}  // namespace myofem
