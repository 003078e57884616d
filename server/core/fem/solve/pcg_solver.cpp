#include "fem/solve/pcg_solver.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/LU>

namespace myofem {

PcgSolver::PcgSolver(Preconditioner preconditioner, const PcgOptions& options)
    : kind_(preconditioner),
      options_(options),
      factor_(*this, options.refresh_lag_solves, options.late_factor) {}

std::string PcgSolver::name() const {
  switch (kind_) {
    case Preconditioner::kFactor:
      return "pcg-factor";
    case Preconditioner::kTwoLevel:
      return "pcg-two-level";
    case Preconditioner::kBlockJacobi:
      break;
  }
  return "pcg-jacobi";
}

void PcgSolver::set_matrix_free_term(const MatrixFreeTerm& term,
                                     const BlockSparseMatrix& full_pattern) {
  if (!takes_matrix_free_term())
    throw std::logic_error(name() + " does not take a matrix-free term");
  term_ = &term;
  full_ = full_pattern;
}

void PcgSolver::analyze(const BlockSparseMatrix& A) {
  const int n = A.rows();
  if (term_ != nullptr) in_full_ = A.blocks_in(full_);
  r_.resize(n);
  z_.resize(n);
  p_.resize(n);
  ap_.resize(n);
  block_inverse_.resize(A.block_rows());
  if (!uses_factor()) return;
  const BlockSparseMatrix& source = term_ != nullptr ? full_ : A;
  if (kind_ == Preconditioner::kTwoLevel)
    cycle_.analyze(A, positions_);  // its coarse pattern, to analyse, comes with A's values
  else
    factor_.analyze_factors(source);
  factor_.set_source_pattern(source);
}

void PcgSolver::prepare(const BlockSparseMatrix& A, SolveReport* report) {
  if (kind_ == Preconditioner::kBlockJacobi) {
    A.invert_diagonal_blocks(&block_inverse_);
    return;
  }
  if (kind_ == Preconditioner::kTwoLevel && !cycle_.update_smoother(A)) {
    report->ok = false;
    return;
  }
  if (factor_.swap_due()) report->refactored = true;
  if (factor_.stale()) refactor(A, report);
}

void PcgSolver::refactor(const BlockSparseMatrix& A, SolveReport* report) {
  report->refactored = true;
  // The first factorisation builds the two-level coarse space, once (before any refresh
  // thread can read it: a refresh is only requested after a solve).
  if (kind_ == Preconditioner::kTwoLevel && !cycle_.built()) {
    cycle_.build(A, options_.two_level);
    for (CoarseScratch* c : {&coarse_step_, &coarse_refresh_})
      *c = {cycle_.coarse_space().coarse_pattern(), cycle_.coarse_space().make_workspace()};
    factor_.analyze_factors(coarse_step_.matrix);
  }
  if (!factor_.refactor(factor_matrix(A, &full_))) report->ok = false;
}

const BlockSparseMatrix& PcgSolver::factor_matrix(const BlockSparseMatrix& A,
                                                  BlockSparseMatrix* full) const {
  if (term_ == nullptr) return A;
  std::fill(full->values().begin(), full->values().end(), 0.0);
  A.add_into(in_full_, full);
  term_->add_blocks(full->values().data());
  return *full;
}

void PcgSolver::multiply(const BlockSparseMatrix& A, const double* x, double* y) const {
  A.multiply(x, y);
  if (term_ != nullptr) term_->multiply_add(x, y);
}

bool PcgSolver::factorize(const BlockSparseMatrix& A, CholmodFactor& into, Thread thread) {
  if (kind_ != Preconditioner::kTwoLevel) return into.factorize(A);
  CoarseScratch& scratch = thread == Thread::kSolving ? coarse_step_ : coarse_refresh_;
  cycle_.coarse_space().galerkin(A, &scratch.matrix, scratch.work);
  return into.factorize(scratch.matrix);
}

void PcgSolver::apply_preconditioner(const BlockSparseMatrix& A, const double* r, double* z) {
  if (kind_ == Preconditioner::kFactor) {
    factor_.active().solve_single(r, z, *tasks_);
    return;
  }
  if (kind_ == Preconditioner::kTwoLevel) {
    cycle_.apply(A, factor_.active(), r, z, *tasks_);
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
  multiply(A, x.data(), ap_.data());
  r_ = b - ap_;
  double rn = r_.norm();
  int it = 0;
  if (rn > stop) {
    apply_preconditioner(A, r_.data(), z_.data());
    p_ = z_;
    double rz = r_.dot(z_);
    while (it < options_.max_iterations) {
      multiply(A, p_.data(), ap_.data());
      const double alpha = rz / p_.dot(ap_);
      x += alpha * p_;
      r_ -= alpha * ap_;
      ++it;
      rn = r_.norm();
      if (rn <= stop) break;
      apply_preconditioner(A, r_.data(), z_.data());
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
  factor_.count_solve();
  const int n = A.rows();
  const Eigen::Map<const Eigen::VectorXd> bv(b, n);
  Eigen::Map<Eigen::VectorXd> xv(x, n);
  prepare(A, &report);
  if (!report.ok) return report;
  report.iterations = iterate(A, bv, xv, &report.relative_residual);
  const bool real_time = options_.late_factor == LateFactor::kSkip && factor_.deferred();
  if (report.relative_residual > options_.tolerance && uses_factor() && !report.refactored &&
      !real_time) {
    // The preconditioner went stale mid-run: refresh it and finish from where CG stopped. Not
    // in a real-time host's step, which never factorises: there the solve fails (reported,
    // the simulator restarts from rest) and asks for a refresh below, off the step.
    refactor(A, &report);
    if (!report.ok) return report;
    report.iterations += iterate(A, bv, xv, &report.relative_residual);
  }
  if (kind_ == Preconditioner::kTwoLevel && (report.refactored || baseline_iterations_ < 0))
    baseline_iterations_ = report.iterations;
  if (uses_factor() && report.iterations > refresh_threshold()) {
    if (!factor_.deferred()) {
      factor_.invalidate();
    } else {
      factor_.request([&](BlockSparseMatrix& snapshot) {
        if (term_ != nullptr) {
          factor_matrix(A, &snapshot);
        } else {
          std::copy(A.values().begin(), A.values().end(), snapshot.values().begin());
        }
      });
    }
  }
  report.ok = report.relative_residual <= options_.tolerance;
  return report;
}

int PcgSolver::refresh_threshold() const {
  if (kind_ != Preconditioner::kTwoLevel) return options_.refresh_iterations;
  return std::max(options_.refresh_iterations,
                  static_cast<int>(options_.two_level.refresh_growth * baseline_iterations_));
}

void PcgSolver::pin_preconditioner() {
  if (uses_factor()) factor_.pin();
}

void PcgSolver::reset() {
  factor_.reset();
  baseline_iterations_ = -1;
}

SolverMemory PcgSolver::memory() const {
  SolverMemory m;
  if (!uses_factor()) return m;
  m.carried = true;
  factor_.save(&m);
  m.baseline_iterations = baseline_iterations_;
  return m;
}

void PcgSolver::restore(const SolverMemory& m) {
  if (!uses_factor()) return reset();
  // The two-level cycle's coarse space was built by the first solve (a simulator's at rest).
  factor_.restore(m);
  baseline_iterations_ = m.carried ? m.baseline_iterations : -1;
}

}  // namespace myofem
