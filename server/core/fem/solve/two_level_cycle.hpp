#pragma once
// One application of the two-level preconditioner: a symmetric V-cycle of block Gauss-Seidel
// smoothing on the fine matrix (its current values: the smoother follows every change of the
// system, the fibers' included) around a coarse-space correction through the rigid-body
// aggregation (rigid_body_aggregation.hpp) and a CHOLMOD factor of its Galerkin matrix (which
// may lag behind the fine matrix; the PCG solver refreshes it as it does the full factor).

#include <vector>

#include <Eigen/Core>

#include "fem/parallel/parallel_tasks.hpp"
#include "fem/solve/linear_solver.hpp"
#include "fem/solve/rigid_body_aggregation.hpp"
#include "fem/sparse/block_sparse_matrix.hpp"
#include "fem/sparse/cholmod_factor.hpp"

namespace myofem {

class TwoLevelCycle {
 public:
  /// Keeps the block rows' rest positions (m, one column each) and sizes the workspaces for
  /// A's pattern. Allocates.
  void analyze(const BlockSparseMatrix& A, const Eigen::Matrix3Xd& positions);
  /// Builds the coarse space from A's values as `options` say (rigid_body_aggregation.hpp).
  /// Called with the first matrix the solver sees. Allocates.
  /// @throws std::invalid_argument as RigidBodyAggregation does.
  void build(const BlockSparseMatrix& A, const TwoLevelOptions& options);
  bool built() const { return built_; }
  const RigidBodyAggregation& coarse_space() const { return coarse_space_; }

  /// Inverts A's 3x3 diagonal blocks for the smoother; call when A's values change.
  /// @return false if a diagonal block is singular (A is not positive definite).
  bool update_smoother(const BlockSparseMatrix& A);

  /// z = M^-1 r, M symmetric positive definite for A positive definite: forward Gauss-Seidel
  /// from z = 0, the coarse correction with `coarse` (a factor of a Galerkin matrix of this
  /// coarse space), backward Gauss-Seidel. Does not allocate.
  /// @pre update_smoother(A) since A last changed; r, z of size A.rows(), not aliased.
  void apply(const BlockSparseMatrix& A, CholmodFactor& coarse, const double* r, double* z,
             ParallelTasks& tasks);

 private:
  void forward_from_zero(const BlockSparseMatrix& A, const double* b, double* x);
  void backward(const BlockSparseMatrix& A, const double* b, double* x);

  Eigen::Matrix3Xd positions_;
  RigidBodyAggregation coarse_space_;
  bool built_ = false;
  std::vector<Eigen::Matrix3d> diagonal_inverse_;
  Eigen::VectorXd lower_sum_;  // the strict lower triangle's product, gathered column-wise
  Eigen::VectorXd residual_, coarse_rhs_, coarse_solution_;
};

}  // namespace myofem
