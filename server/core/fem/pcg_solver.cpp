#include "fem/pcg_solver.hpp"

#include <Eigen/LU>

namespace myofem {

PcgSolver::PcgSolver(Preconditioner preconditioner, const PcgOptions& options)
    : kind_(preconditioner), options_(options) {}

std::string PcgSolver::name() const {
  return kind_ == Preconditioner::kFactor ? "pcg-factor" : "pcg-jacobi";
}

void PcgSolver::analyze(const BlockSparseMatrix& A) {
  const int n = A.rows();
  r_.resize(n);
  z_.resize(n);
  p_.resize(n);
  ap_.resize(n);
  block_inverse_.resize(A.block_rows());
  if (kind_ == Preconditioner::kFactor) factor_.analyze(A);
  stale_ = true;
}

void PcgSolver::prepare(const BlockSparseMatrix& A, SolveReport* report) {
  if (kind_ == Preconditioner::kBlockJacobi) {
    for (int I = 0; I < A.block_rows(); ++I) block_inverse_[I] = A.block(A.diagonal(I)).inverse();
    return;
  }
  if (stale_) {
    report->refactored = true;
    if (!factor_.factorize(A)) report->ok = false;
    stale_ = false;
  }
}

void PcgSolver::apply_preconditioner(const double* r, double* z) {
  if (kind_ == Preconditioner::kFactor) {
    factor_.solve_single(r, z);
    return;
  }
  for (size_t I = 0; I < block_inverse_.size(); ++I) {
    Eigen::Map<Eigen::Vector3d>(z + 3 * I) =
        block_inverse_[I] * Eigen::Map<const Eigen::Vector3d>(r + 3 * I);
  }
}

int PcgSolver::iterate(const BlockSparseMatrix& A, const Eigen::Map<const Eigen::VectorXd>& b,
                       Eigen::Map<Eigen::VectorXd>& x, double* rel) {
  const double bn = b.norm();
  if (bn == 0) {
    x.setZero();
    *rel = 0;
    return 0;
  }
  const double stop = options_.tolerance * bn;
  A.multiply(x.data(), ap_.data());
  r_ = b - ap_;
  double rn = r_.norm();
  int it = 0;
  if (rn > stop) {
    apply_preconditioner(r_.data(), z_.data());
    p_ = z_;
    double rz = r_.dot(z_);
    while (it < options_.max_iterations) {
      A.multiply(p_.data(), ap_.data());
      const double alpha = rz / p_.dot(ap_);
      x += alpha * p_;
      r_ -= alpha * ap_;
      ++it;
      rn = r_.norm();
      if (rn <= stop) break;
      apply_preconditioner(r_.data(), z_.data());
      const double rz_next = r_.dot(z_);
      p_ = z_ + (rz_next / rz) * p_;
      rz = rz_next;
    }
  }
  *rel = rn / bn;
  return it;
}

SolveReport PcgSolver::solve(const BlockSparseMatrix& A, const double* b, double* x) {
  SolveReport report;
  const int n = A.rows();
  const Eigen::Map<const Eigen::VectorXd> bv(b, n);
  Eigen::Map<Eigen::VectorXd> xv(x, n);
  prepare(A, &report);
  if (!report.ok) return report;
  report.iterations = iterate(A, bv, xv, &report.relative_residual);
  if (report.relative_residual > options_.tolerance && kind_ == Preconditioner::kFactor &&
      !report.refactored) {
    // The preconditioner went stale mid-run: refresh it and finish from where CG stopped.
    stale_ = true;
    prepare(A, &report);
    if (!report.ok) return report;
    report.iterations += iterate(A, bv, xv, &report.relative_residual);
  }
  if (kind_ == Preconditioner::kFactor && report.iterations > options_.refresh_iterations)
    stale_ = true;
  report.ok = report.relative_residual <= options_.tolerance;
  return report;
}

}  // namespace myofem
