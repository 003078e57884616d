#pragma once
// One pass over the elements: corotational forces, optionally the system matrix
//   A = mass_scale M + stiffness_scale K(R)
// on the free-node pattern. Shared by the implicit stepper and the static solver. Buffers are
// sized at construction; a pass never allocates.

#include <Eigen/Core>

#include "fem/batched_element_pass.hpp"
#include "fem/block_sparse_matrix.hpp"
#include "fem/fem_model.hpp"

namespace myofem {

class ElementAssembly {
 public:
  explicit ElementAssembly(const FemModel& model);

  /// Threads for the element pass (default: the caller's alone). The result is the same bits
  /// whatever `tasks` has. @pre `tasks` outlives this assembly.
  void set_tasks(ParallelTasks& tasks) { tasks_ = &tasks; }

  /// Sets forces() = force_scale * sum_e f_e(F(x) + c L(v), R(x)), i.e. the elastic force plus
  /// -c K(R) v (pass v = nullptr for c = 0), over all nodes including fixed ones. When
  /// `assemble` is true also sets matrix() = mass_scale M + stiffness_scale K(R).
  /// @return the number of elements with det F <= 0 (inverted or flat) at x.
  /// With `geometric` the matrix also gets the initial-stress (geometric) stiffness
  /// K_sigma,ab = V (g_a^T sigma g_b) I of each element's current stress: the tension
  /// stiffening (a taut tendon's lateral stiffness T/L) that K(R) alone leaves out.
  int run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c, double force_scale,
          bool assemble, double mass_scale, double stiffness_scale, bool geometric = false);

  /// Same force over `elements` only (no matrix), into forces(), which is zeroed first.
  int run_subset(const std::vector<int>& elements, const Eigen::Matrix3Xd& x,
                 const Eigen::Matrix3Xd* v, double c);

  /// Applies the sliding-node projection to matrix() and to `rhs` (free dofs):
  /// A_IJ <- P_I A_IJ P_J, A_II += I - P_I, b_I <- P_I b_I. Solutions then satisfy P x = x.
  void project_sliding(double* rhs);

  /// Elastic energy (J) of the corotational law at positions x:
  /// sum_e V (mu eps:eps + lambda/2 tr(eps)^2), eps = sym(R^T F - I).
  double elastic_energy(const Eigen::Matrix3Xd& x) const;

  /// Number of elements with det F <= 0 at positions x.
  int count_inverted(const Eigen::Matrix3Xd& x) const;

  /// Subtracts scale * M w from forces() (all nodes).
  void subtract_mass_times(const Eigen::Matrix3Xd& w, double scale);

  Eigen::Matrix3Xd& forces() { return forces_; }
  const BlockSparseMatrix& matrix() const { return matrix_; }
  BlockSparseMatrix& matrix() { return matrix_; }

 private:
  int element(int e, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c);

  const FemModel& model_;
  Eigen::Matrix3Xd forces_;
  BlockSparseMatrix matrix_;
  BatchedElementPass batched_;
  ParallelTasks* tasks_ = &inline_tasks();
};

}  // namespace myofem
