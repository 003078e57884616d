#pragma once
// The factor preconditioners' factors and their refresh (pcg-factor, pcg-two-level's coarse level):
// three CHOLMOD factors (the active one, a spare a refresh fills, the pinned rest factor), the
// matrix the active one is of, and the request / factorise / swap cycle between the solving
// thread and one refresh thread. PcgSolver runs CG with it; it knows nothing of CG.
//
// The cycle (refresh_lag_solves = L > 0): a solve that needs too many iterations request()s a
// refresh, copying the matrix into a snapshot (no allocation), which raises pending(); another
// thread may then run_pending(), which touches only the snapshot and the spare. The L-th solve
// after the request swaps the fresh factor in (swap_due). If it is not ready then,
// LateFactor decides: kWait factorises it there, inline, or waits for the thread that is at it
// (a waited swap); kSkip keeps the old factor and swaps the new one in at the first solve after
// it is ready (a late swap). States: idle -> requested -> working -> ready -> idle (swapped).
// With L = 0 there is one factor, refactorised inline whenever it is stale.

#include <atomic>
#include <memory>
#include <vector>

#include "fem/solve/background_refresh.hpp"
#include "fem/solve/linear_solver.hpp"
#include "fem/sparse/block_sparse_matrix.hpp"
#include "fem/sparse/cholmod_factor.hpp"

namespace myofem {

class DeferredFactor final : public BackgroundRefresh {
 public:
  /// What a factor is of, made on the calling thread: the matrix itself (pcg-factor) or its
  /// coarse Galerkin product (pcg-two-level), each thread with its own scratch.
  class Recipe {
   public:
    enum class Thread { kSolving, kRefresh };
    /// Factorises what is kept of `A` into `into`; false when it is not positive definite.
    virtual bool factorize(const BlockSparseMatrix& A, CholmodFactor& into, Thread thread) = 0;

   protected:
    ~Recipe() = default;
  };

  /// `recipe` outlives this.
  DeferredFactor(Recipe& recipe, int lag_solves, LateFactor late);

  bool deferred() const { return lag_solves_ > 0; }

  /// The matrices factors are made from have `source_pattern` (snapshot and active source are
  /// allocated on it); the factors themselves have `factor_pattern` (analysed, each of them).
  /// Either may be called again; analyse_factors() alone when only the factors' pattern is
  /// known later (pcg-two-level's coarse level, built by the first factorisation). Allocates.
  void set_source_pattern(const BlockSparseMatrix& source_pattern);
  void analyze_factors(const BlockSparseMatrix& factor_pattern);

  /// Counts a solve (the swap schedule counts in solves).
  void count_solve() { ++solves_; }
  /// Swaps a due refresh in; true when a fresh factor became active.
  bool swap_due();
  /// The next solve must refactorise (refactor()).
  bool stale() const { return stale_; }
  void invalidate() { stale_ = true; }
  /// Factorises `source` (of the source pattern) inline into a factor neither pinned nor being
  /// refreshed, which becomes the active one. At the first call with a lag, also the other
  /// factors, so that a refresh in the step loop finds their numeric storage allocated.
  /// Returns false when `source` is not positive definite.
  bool refactor(const BlockSparseMatrix& source);
  /// Asks for a refresh unless one is in flight: `fill(snapshot)` writes the matrix to
  /// factorise into the snapshot (of the source pattern), swapped in `lag` solves from now.
  template <class Fill>
  void request(Fill&& fill) {
    if (refresh_.load(std::memory_order_acquire) != kIdle) return;
    // Idle: no thread holds the snapshot or the spare, and a discarded refresh is over.
    fill(*snapshot_);
    swap_at_ = solves_ + lag_solves_;
    refresh_target_ = spare();
    discard_refresh_ = false;
    refresh_.store(kRequested, std::memory_order_release);
  }

  CholmodFactor& active() { return factors_[active_]; }

  /// With a lag: the current factor becomes the one reset() returns to. Without, nothing.
  void pin();
  /// Back to the pinned factor (or stale without one); a refresh in progress on the other
  /// thread is discarded when it completes (reset() does not wait for it).
  void reset();
  /// Writes the factors' part of a solver's memory (sources, snapshot, schedule, counters).
  void save(SolverMemory* memory) const;
  /// Back to `memory`, refactorising its matrices (allocates); an empty one (not carried) is
  /// reset(). Waits for a refresh in flight on the other thread and drops it.
  /// @throws std::invalid_argument when its matrices are not of the source pattern.
  void restore(const SolverMemory& memory);

  /// Factors swapped in by deferred refreshes, refactorisations done inline.
  long deferred_swaps() const { return deferred_swaps_; }
  long inline_refactors() const { return inline_refactors_; }

  // BackgroundRefresh: the refresh thread's side.
  bool pending() const override { return refresh_.load(std::memory_order_acquire) == kRequested; }
  bool in_flight() const override {
    const int state = refresh_.load(std::memory_order_acquire);
    return state == kRequested || state == kWorking;
  }
  /// Factorises the pending snapshot into the spare factor; false when none was pending. A
  /// snapshot that is not positive definite is dropped (the old factor stays).
  bool run_pending() override;
  PreconditionerCounts counts() const override {
    return {.refreshes = deferred_swaps_ + inline_refactors_,
            .late_swaps = late_swaps_,
            .waits = waited_swaps_};
  }

 private:
  enum : int { kIdle, kRequested, kWorking, kReady };
  void swap_in_refresh();
  int spare() const;
  int free_factor() const;  // neither pinned nor the target of a refresh in flight
  /// Waits for a factorisation in flight on the other thread, then idle.
  void settle();

  Recipe& recipe_;
  int lag_solves_;
  LateFactor late_;
  CholmodFactor factors_[3];
  int active_ = 0, pinned_ = -1;
  int refresh_target_ = 0;  // the factor a requested refresh fills (set before kRequested)
  bool stale_ = true;
  bool spare_allocated_ = false;
  std::unique_ptr<BlockSparseMatrix> snapshot_;
  // The values the active factor is of, for save(); the swap exchanges it with the snapshot's,
  // an inline refactorisation copies into it.
  std::unique_ptr<BlockSparseMatrix> active_source_;
  std::vector<double> probe_b_, probe_x_;  // a first float solve of each factor, at start-up
  std::atomic<int> refresh_{kIdle};
  long solves_ = 0, swap_at_ = 0;
  long deferred_swaps_ = 0, inline_refactors_ = 0, late_swaps_ = 0, waited_swaps_ = 0;
  bool swap_late_ = false;        // the due swap was late: take the factor once it is ready
  bool discard_refresh_ = false;  // reset() during a refresh: drop its factor when it is done
};

}  // namespace myofem
