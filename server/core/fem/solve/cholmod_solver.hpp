#pragma once
// Direct solver: CHOLMOD sparse Cholesky, symbolic analysis once, numeric factorisation every
// solve.

#include <Eigen/Core>

#include "fem/solve/linear_solver.hpp"
#include "fem/sparse/cholmod_factor.hpp"

namespace myofem {

class CholmodSolver final : public LinearSolver {
 public:
  void analyze(const BlockSparseMatrix& A) override;
  SolveReport solve(const BlockSparseMatrix& A, const double* b, double* x) override;
  std::string name() const override { return "cholmod"; }

 private:
  CholmodFactor factor_;
  Eigen::VectorXd residual_;
};

}  // namespace myofem
