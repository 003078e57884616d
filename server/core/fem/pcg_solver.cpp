#include "fem/pcg_solver.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/LU>

namespace myofem {

PcgSolver::PcgSolver(Preconditioner preconditioner, const PcgOptions& options)
    : kind_(preconditioner), options_(options) {}

std::string PcgSolver::name() const {
  switch (kind_) {
    case Preconditioner::kFactor:
      return "pcg-factor";
    case Preconditioner::kTwoLevel:
      return "pcg-amg";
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
  if (uses_factor()) {
    if (kind_ == Preconditioner::kTwoLevel)
      cycle_.analyze(A, positions_);  // its coarse pattern, to analyse, comes with A's values
    else
      analyze_factors(term_ != nullptr ? full_ : A);
    if (options_.refresh_lag_solves > 0)
      snapshot_ = std::make_unique<BlockSparseMatrix>(term_ != nullptr ? full_ : A);
    active_source_ = std::make_unique<BlockSparseMatrix>(term_ != nullptr ? full_ : A);
  }
  refresh_.store(kIdle, std::memory_order_release);
  stale_ = true;
}

void PcgSolver::analyze_factors(const BlockSparseMatrix& A) {
  active().analyze(A);
  if (options_.refresh_lag_solves > 0)
    for (int i = 0; i < 3; ++i)
      if (i != active_) factors_[i].analyze(A);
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
  if (refresh_.load(std::memory_order_acquire) != kIdle && solves_ >= swap_at_)
    swap_in_refresh(report);
  if (stale_) {
    report->refactored = true;
    ++inline_refactors_;
    // Never into the pinned factor (reset() returns to it), nor into one a refresh fills.
    if (active_ == pinned_) active_ = free_factor();
    // The first factorisation builds the two-level coarse space, once (before any refresh
    // thread can read it: a refresh is only requested after a solve).
    if (kind_ == Preconditioner::kTwoLevel && !cycle_.built()) {
      cycle_.build(A, options_.amg);
      for (CoarseScratch* c : {&coarse_step_, &coarse_refresh_})
        *c = {cycle_.coarse_space().coarse_pattern(), cycle_.coarse_space().make_workspace()};
      analyze_factors(coarse_step_.matrix);
    }
    const BlockSparseMatrix& F = factor_matrix(A, &full_);
    if (!factorize_into(active_, F, coarse_step_)) report->ok = false;
    std::copy(F.values().begin(), F.values().end(), active_source_->values().begin());
    stale_ = false;
    if (options_.refresh_lag_solves > 0 && !spare_allocated_) {
      // The spare's first factorisation allocates its numeric storage: do it here, at start-up,
      // not at the first deferred refresh in the step loop.
      // So do the single-precision copy's arrays, built on its first solve.
      spare_allocated_ = true;
      r_.setZero();
      for (int i = 0; i < 3; ++i) {
        if (i == active_ || !factorize_into(i, F, coarse_step_)) continue;
        factors_[i].solve_single(r_.data(), z_.data());
      }
    }
  }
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

bool PcgSolver::factorize_into(int target, const BlockSparseMatrix& A, CoarseScratch& scratch) {
  if (kind_ != Preconditioner::kTwoLevel) return factors_[target].factorize(A);
  cycle_.coarse_space().galerkin(A, &scratch.matrix, scratch.work);
  return factors_[target].factorize(scratch.matrix);
}

void PcgSolver::apply_preconditioner(const BlockSparseMatrix& A, const double* r, double* z) {
  if (kind_ == Preconditioner::kFactor) {
    active().solve_single(r, z, *tasks_);
    return;
  }
  if (kind_ == Preconditioner::kTwoLevel) {
    cycle_.apply(A, active(), r, z, *tasks_);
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
  ++solves_;
  const int n = A.rows();
  const Eigen::Map<const Eigen::VectorXd> bv(b, n);
  Eigen::Map<Eigen::VectorXd> xv(x, n);
  prepare(A, &report);
  if (!report.ok) return report;
  report.iterations = iterate(A, bv, xv, &report.relative_residual);
  const bool real_time =
      options_.late_factor == LateFactor::kSkip && options_.refresh_lag_solves > 0;
  if (report.relative_residual > options_.tolerance && uses_factor() && !report.refactored &&
      !real_time) {
    // The preconditioner went stale mid-run: refresh it and finish from where CG stopped. Not
    // in a real-time host's step, which never factorises: there the solve fails (reported,
    // the simulator restarts from rest) and asks for a refresh below, off the step.
    stale_ = true;
    prepare(A, &report);
    if (!report.ok) return report;
    report.iterations += iterate(A, bv, xv, &report.relative_residual);
  }
  if (kind_ == Preconditioner::kTwoLevel && (report.refactored || baseline_iterations_ < 0))
    baseline_iterations_ = report.iterations;
  if (uses_factor() && report.iterations > refresh_threshold()) {
    if (options_.refresh_lag_solves <= 0) {
      stale_ = true;
    } else if (refresh_.load(std::memory_order_acquire) == kIdle) {
      // Idle: no thread holds the snapshot or the spare, and a discarded refresh is over.
      if (term_ != nullptr) {
        factor_matrix(A, snapshot_.get());
      } else {
        std::copy(A.values().begin(), A.values().end(), snapshot_->values().begin());
      }
      swap_at_ = solves_ + options_.refresh_lag_solves;
      refresh_target_ = spare();
      discard_refresh_ = false;
      refresh_.store(kRequested, std::memory_order_release);
    }
  }
  report.ok = report.relative_residual <= options_.tolerance;
  return report;
}

bool PcgSolver::run_pending() {
  int expected = kRequested;
  if (!refresh_.compare_exchange_strong(expected, kWorking, std::memory_order_acq_rel))
    return false;
  // The target was chosen with the request; it is this thread's until it publishes it.
  const bool ok = factorize_into(refresh_target_, *snapshot_, coarse_refresh_);
  refresh_.store(ok ? kReady : kIdle, std::memory_order_release);
  refresh_.notify_all();  // a swap waiting for it (LateFactor::kWait)
  return true;
}

void PcgSolver::swap_in_refresh(SolveReport* report) {
  if (discard_refresh_) {
    // A refresh of the run before reset(): dropped once its thread is done with it.
    if (refresh_.load(std::memory_order_acquire) == kWorking) return;
    discard_refresh_ = false;
    refresh_.store(kIdle, std::memory_order_release);
    return;
  }
  if (options_.late_factor == LateFactor::kWait) {
    run_pending();  // inline, unless another thread has it: then wait for that thread
    if (refresh_.load(std::memory_order_acquire) == kWorking) {
      ++waited_swaps_;
      refresh_.wait(kWorking, std::memory_order_acquire);
    }
  }
  const int state = refresh_.load(std::memory_order_acquire);
  if (state == kRequested || state == kWorking) {
    if (!swap_late_) ++late_swaps_;
    swap_late_ = true;
    return;  // keep the old factor; try again at the next solve
  }
  if (state == kReady) {
    active_ = refresh_target_;
    active_source_->values().swap(snapshot_->values());  // no copy: the next request refills it
    ++deferred_swaps_;
    report->refactored = true;
  }
  swap_late_ = false;
  refresh_.store(kIdle, std::memory_order_release);
}

int PcgSolver::refresh_threshold() const {
  if (kind_ != Preconditioner::kTwoLevel) return options_.refresh_iterations;
  return std::max(options_.refresh_iterations,
                  static_cast<int>(options_.amg.refresh_growth * baseline_iterations_));
}

int PcgSolver::spare() const {
  for (int i = 0; i < 3; ++i)
    if (i != active_ && i != pinned_) return i;
  return 0;  // unreachable: three factors, two excluded at most
}

int PcgSolver::free_factor() const {
  const bool in_flight = refresh_.load(std::memory_order_acquire) != kIdle;
  for (int i = 0; i < 3; ++i)
    if (i != pinned_ && !(in_flight && i == refresh_target_)) return i;
  return 0;  // unreachable: three factors, two excluded at most
}

void PcgSolver::pin_preconditioner() {
  if (uses_factor() && options_.refresh_lag_solves > 0 && !stale_) pinned_ = active_;
}

void PcgSolver::reset() {
  // A request nobody took is withdrawn; one being factorised is discarded when it is done.
  int expected = kRequested;
  if (!refresh_.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) {
    if (expected == kWorking) discard_refresh_ = true;
    if (expected == kReady) refresh_.store(kIdle, std::memory_order_release);
  }
  swap_late_ = false;
  solves_ = swap_at_ = 0;
  baseline_iterations_ = -1;
  if (pinned_ >= 0) {
    active_ = pinned_;
    stale_ = false;
  } else {
    stale_ = true;
  }
}

}  // namespace myofem

namespace myofem {

SolverMemory PcgSolver::memory() const {
  SolverMemory m;
  if (!uses_factor()) return m;
  m.carried = true;
  m.stale = stale_;
  m.active_pinned = active_ == pinned_;
  if (!stale_ && !m.active_pinned) m.active_matrix = active_source_->values();
  const int state = refresh_.load(std::memory_order_acquire);
  m.refresh_requested = state != kIdle && !discard_refresh_;
  if (m.refresh_requested) m.refresh_matrix = snapshot_->values();
  m.solves = solves_;
  m.swap_at = swap_at_;
  m.swap_late = swap_late_;
  m.baseline_iterations = baseline_iterations_;
  m.deferred_swaps = deferred_swaps_;
  m.inline_refactors = inline_refactors_;
  m.late_swaps = late_swaps_;
  m.waited_swaps = waited_swaps_;
  return m;
}

void PcgSolver::restore(const SolverMemory& m) {
  // A factorisation in flight on another thread owns the snapshot and its target: let it end.
  while (refresh_.load(std::memory_order_acquire) == kWorking)
    refresh_.wait(kWorking, std::memory_order_acquire);
  refresh_.store(kIdle, std::memory_order_release);
  discard_refresh_ = false;
  if (!m.carried || !uses_factor()) {
    reset();
    return;
  }
  const auto same_size = [](const std::vector<double>& v, const BlockSparseMatrix* into) {
    if (into == nullptr || v.size() != into->values().size())
      throw std::invalid_argument("PcgSolver::restore: the memory is of another matrix pattern");
  };
  stale_ = m.stale;
  if (!stale_ && m.active_pinned && pinned_ >= 0) {
    active_ = pinned_;
  } else if (!stale_) {
    same_size(m.active_matrix, active_source_.get());
    active_ = free_factor();
    std::copy(m.active_matrix.begin(), m.active_matrix.end(), active_source_->values().begin());
    // The two-level cycle's coarse space was built by the first solve (a simulator's at rest).
    if (!factorize_into(active_, *active_source_, coarse_step_)) stale_ = true;
  }
  if (m.refresh_requested) {
    same_size(m.refresh_matrix, snapshot_.get());
    std::copy(m.refresh_matrix.begin(), m.refresh_matrix.end(), snapshot_->values().begin());
    refresh_target_ = spare();
    refresh_.store(kRequested, std::memory_order_release);
  }
  solves_ = m.solves;
  swap_at_ = m.swap_at;
  swap_late_ = m.swap_late;
  baseline_iterations_ = m.baseline_iterations;
  deferred_swaps_ = m.deferred_swaps;
  inline_refactors_ = m.inline_refactors;
  late_swaps_ = m.late_swaps;
  waited_swaps_ = m.waited_swaps;
}

}  // namespace myofem
