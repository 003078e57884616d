#include "fem/solve/cholmod_solver.hpp"

namespace myofem {

void CholmodSolver::analyze(const BlockSparseMatrix& A) {
  factor_.analyze(A);
  residual_.resize(A.rows());
}

SolveReport CholmodSolver::solve(const BlockSparseMatrix& A, const double* b, double* x) {
  SolveReport report{.iterations = 1, .refactored = true};
  if (!factor_.factorize(A)) {
    report.ok = false;
    return report;
  }
  factor_.solve(b, x);
  const int n = A.rows();
  A.multiply(x, residual_.data());
  const Eigen::Map<const Eigen::VectorXd> bv(b, n);
  residual_ -= bv;
  const double bn = bv.norm();
  report.relative_residual = bn > 0 ? residual_.norm() / bn : 0.0;
  return report;
}

}  // namespace myofem
