#include "fem/solve/deferred_factor.hpp"

#include <algorithm>
#include <stdexcept>

namespace myofem {

DeferredFactor::DeferredFactor(Recipe& recipe, int lag_solves, LateFactor late)
    : recipe_(recipe), lag_solves_(lag_solves), late_(late) {}

void DeferredFactor::set_source_pattern(const BlockSparseMatrix& source_pattern) {
  if (deferred()) snapshot_ = std::make_unique<BlockSparseMatrix>(source_pattern);
  active_source_ = std::make_unique<BlockSparseMatrix>(source_pattern);
  refresh_.store(kIdle, std::memory_order_release);
  stale_ = true;
}

void DeferredFactor::analyze_factors(const BlockSparseMatrix& factor_pattern) {
  active().analyze(factor_pattern);
  if (deferred())
    for (int i = 0; i < 3; ++i)
      if (i != active_) factors_[i].analyze(factor_pattern);
  probe_b_.assign(factor_pattern.rows(), 0.0);
  probe_x_.assign(factor_pattern.rows(), 0.0);
}

bool DeferredFactor::swap_due() {
  if (refresh_.load(std::memory_order_acquire) == kIdle || solves_ < swap_at_) return false;
  const long swapped = deferred_swaps_;
  swap_in_refresh();
  return deferred_swaps_ != swapped;
}

bool DeferredFactor::refactor(const BlockSparseMatrix& source) {
  ++inline_refactors_;
  // Never into the pinned factor (reset() returns to it), nor into one a refresh fills.
  if (active_ == pinned_) active_ = free_factor();
  const bool ok = recipe_.factorize(source, active(), Recipe::Thread::kSolving);
  std::copy(source.values().begin(), source.values().end(), active_source_->values().begin());
  stale_ = false;
  if (deferred() && !spare_allocated_) {
    // The spare's first factorisation allocates its numeric storage: do it here, at start-up,
    // not at the first deferred refresh in the step loop. So do the single-precision copy's
    // arrays, built on its first solve.
    spare_allocated_ = true;
    for (int i = 0; i < 3; ++i) {
      if (i == active_ || !recipe_.factorize(source, factors_[i], Recipe::Thread::kSolving))
        continue;
      factors_[i].solve_single(probe_b_.data(), probe_x_.data());
    }
  }
  return ok;
}

bool DeferredFactor::run_pending() {
  int expected = kRequested;
  if (!refresh_.compare_exchange_strong(expected, kWorking, std::memory_order_acq_rel))
    return false;
  // The target was chosen with the request; it is this thread's until it publishes it.
  const bool ok =
      recipe_.factorize(*snapshot_, factors_[refresh_target_], Recipe::Thread::kRefresh);
  refresh_.store(ok ? kReady : kIdle, std::memory_order_release);
  refresh_.notify_all();  // a swap waiting for it (LateFactor::kWait)
  return true;
}

void DeferredFactor::swap_in_refresh() {
  if (discard_refresh_) {
    // A refresh of the run before reset(): dropped once its thread is done with it. kWait waits
    // for that thread, so that when the next request comes does not depend on its timing.
    if (late_ == LateFactor::kWait) refresh_.wait(kWorking, std::memory_order_acquire);
    if (refresh_.load(std::memory_order_acquire) == kWorking) return;
    discard_refresh_ = false;
    refresh_.store(kIdle, std::memory_order_release);
    return;
  }
  if (late_ == LateFactor::kWait) {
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
  }
  swap_late_ = false;
  refresh_.store(kIdle, std::memory_order_release);
}

int DeferredFactor::spare() const {
  for (int i = 0; i < 3; ++i)
    if (i != active_ && i != pinned_) return i;
  return 0;  // unreachable: three factors, two excluded at most
}

int DeferredFactor::free_factor() const {
  const bool in_flight = refresh_.load(std::memory_order_acquire) != kIdle;
  for (int i = 0; i < 3; ++i)
    if (i != pinned_ && !(in_flight && i == refresh_target_)) return i;
  return 0;  // unreachable: three factors, two excluded at most
}

void DeferredFactor::pin() {
  if (deferred() && !stale_) pinned_ = active_;
}

void DeferredFactor::reset() {
  // A request nobody took is withdrawn; one being factorised is discarded when it is done.
  int expected = kRequested;
  if (!refresh_.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) {
    if (expected == kWorking) discard_refresh_ = true;
    if (expected == kReady) refresh_.store(kIdle, std::memory_order_release);
  }
  swap_late_ = false;
  solves_ = swap_at_ = 0;
  if (pinned_ >= 0) {
    active_ = pinned_;
    stale_ = false;
  } else {
    stale_ = true;
  }
}

void DeferredFactor::settle() {
  while (refresh_.load(std::memory_order_acquire) == kWorking)
    refresh_.wait(kWorking, std::memory_order_acquire);
  refresh_.store(kIdle, std::memory_order_release);
  discard_refresh_ = false;
}

void DeferredFactor::save(SolverMemory* m) const {
  m->stale = stale_;
  m->active_pinned = active_ == pinned_;
  if (!stale_ && !m->active_pinned) m->active_matrix = active_source_->values();
  const int state = refresh_.load(std::memory_order_acquire);
  m->refresh_requested = state != kIdle && !discard_refresh_;
  if (m->refresh_requested) m->refresh_matrix = snapshot_->values();
  m->solves = solves_;
  m->swap_at = swap_at_;
  m->swap_late = swap_late_;
  m->deferred_swaps = deferred_swaps_;
  m->inline_refactors = inline_refactors_;
  m->late_swaps = late_swaps_;
  m->waited_swaps = waited_swaps_;
}

void DeferredFactor::restore(const SolverMemory& m) {
  // A factorisation in flight on another thread owns the snapshot and its target: let it end.
  settle();
  if (!m.carried) {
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
    if (!recipe_.factorize(*active_source_, active(), Recipe::Thread::kSolving)) stale_ = true;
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
  deferred_swaps_ = m.deferred_swaps;
  inline_refactors_ = m.inline_refactors;
  late_swaps_ = m.late_swaps;
  waited_swaps_ = m.waited_swaps;
}

}  // namespace myofem
