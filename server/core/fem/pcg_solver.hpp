#pragma once
// Preconditioned conjugate gradient, warm-started from the caller's guess.

#include <vector>

#include <Eigen/Core>

#include "fem/cholmod_factor.hpp"
#include "fem/linear_solver.hpp"

namespace myofem {

/// Preconditioners of the PCG solver.
enum class Preconditioner {
  kBlockJacobi,  ///< inverse of each node's 3x3 diagonal block
  kFactor,       ///< CHOLMOD factor of an earlier matrix, refreshed when CG slows down
};

class PcgSolver final : public LinearSolver {
 public:
  PcgSolver(Preconditioner preconditioner, const PcgOptions& options);
  void analyze(const BlockSparseMatrix& A) override;
  SolveReport solve(const BlockSparseMatrix& A, const double* b, double* x) override;
  std::string name() const override;

  /// Forces a refactorisation of the kFactor preconditioner on the next solve.
  void invalidate_preconditioner() { stale_ = true; }

 private:
  void prepare(const BlockSparseMatrix& A, SolveReport* report);
  void apply_preconditioner(const double* r, double* z);
  /// One CG run from x; returns iterations, sets *rel to the final relative residual.
  int iterate(const BlockSparseMatrix& A, const Eigen::Map<const Eigen::VectorXd>& b,
              Eigen::Map<Eigen::VectorXd>& x, double* rel);

  Preconditioner kind_;
  PcgOptions options_;
  CholmodFactor factor_;
  bool stale_ = true;
  std::vector<Eigen::Matrix3d> block_inverse_;
  Eigen::VectorXd r_, z_, p_, ap_;
};

}  // namespace myofem
