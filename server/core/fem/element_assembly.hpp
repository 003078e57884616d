#pragma once
// One pass over the elements: corotational forces, optionally the system matrix
//   A = mass_scale M + stiffness_scale K(R)
// on the free-node pattern. Shared by the implicit stepper and the static solver. Buffers are
// sized at construction; a pass never allocates.

#include <Eigen/Core>

#include "fem/block_sparse_matrix.hpp"
#include "fem/fem_model.hpp"

namespace myofem {

class ElementAssembly {
 public:
  explicit ElementAssembly(const FemModel& model);

  /// Sets forces() = force_scale * sum_e f_e(F(x) + c L(v), R(x)), i.e. the elastic force plus
  /// -c K(R) v (pass v = nullptr for c = 0), over all nodes including fixed ones. When
  /// `assemble` is true also sets matrix() = mass_scale M + stiffness_scale K(R).
  /// @return the number of elements with det F <= 0 (inverted or flat) at x.
  int run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c, double force_scale,
          bool assemble, double mass_scale, double stiffness_scale);

  /// Same force over `elements` only (no matrix), into forces(), which is zeroed first.
  int run_subset(const std::vector<int>& elements, const Eigen::Matrix3Xd& x,
                 const Eigen::Matrix3Xd* v, double c);

  /// Number of elements with det F <= 0 at positions x.
  int count_inverted(const Eigen::Matrix3Xd& x) const;

  /// Subtracts scale * M w from forces() (all nodes).
  void subtract_mass_times(const Eigen::Matrix3Xd& w, double scale);

  Eigen::Matrix3Xd& forces() { return forces_; }
  const BlockSparseMatrix& matrix() const { return matrix_; }

 private:
  int element(int e, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c,
              double force_scale, bool assemble, double stiffness_scale);

  const FemModel& model_;
  Eigen::Matrix3Xd forces_;
  BlockSparseMatrix matrix_;
};

}  // namespace myofem
