#pragma once
// Preconditioned conjugate gradient, warm-started from the caller's guess.

#include <atomic>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "fem/cholmod_factor.hpp"
#include "fem/linear_solver.hpp"
#include "fem/two_level_cycle.hpp"

namespace myofem {

/// Preconditioners of the PCG solver.
enum class Preconditioner {
  kBlockJacobi,  ///< inverse of each node's 3x3 diagonal block
  kFactor,       ///< CHOLMOD factor of an earlier matrix, refreshed when CG slows down
  /// Two-level: Gauss-Seidel on the current matrix around a rigid-body aggregation coarse space
  /// whose Galerkin matrix's factor is refreshed as kFactor's is (two_level_cycle.hpp).
  kTwoLevel,
};

class PcgSolver final : public LinearSolver, private BackgroundRefresh {
 public:
  PcgSolver(Preconditioner preconditioner, const PcgOptions& options);
  void analyze(const BlockSparseMatrix& A) override;
  SolveReport solve(const BlockSparseMatrix& A, const double* b, double* x) override;
  std::string name() const override;
  void set_tasks(ParallelTasks& tasks) override { tasks_ = &tasks; }
  void set_node_positions(const Eigen::Matrix3Xd& positions) override { positions_ = positions; }
  bool takes_matrix_free_term() const override { return kind_ == Preconditioner::kFactor; }
  /// @throws std::logic_error unless takes_matrix_free_term().
  void set_matrix_free_term(const MatrixFreeTerm& term,
                            const BlockSparseMatrix& full_pattern) override;

  /// Forces a refactorisation of the kFactor preconditioner on the next solve.
  void invalidate_preconditioner() { stale_ = true; }

  /// Deferred refresh (PcgOptions::refresh_lag_solves = L > 0): when a solve needs more than
  /// refresh_iterations, solve() copies the matrix into a snapshot (no allocation) and raises
  /// background().pending(); another thread may then call background().run_pending(), which
  /// touches only the snapshot and a spare factor. The L-th solve after the request swaps the
  /// fresh factor in. If it is not ready then, PcgOptions::late_factor decides: kWait
  /// factorises it there, inline, or waits for the thread that is factorising it (a waited
  /// swap); kSkip keeps the old factor and swaps the new one in at the first solve after it is
  /// ready (a late swap). Thread-safe between one solving thread and one factorising thread.
  /// The counters are the factor preconditioners' (refreshes inline or deferred).
  BackgroundRefresh& background() override { return *this; }
  /// With deferred refresh: the current factor becomes the one reset() returns to (a host
  /// pins the factor of its rest state, so no run starts with a 20 ms factorisation and every
  /// run after reset() starts alike). Without it, reset() refactors at the next solve.
  void pin_preconditioner() override;
  /// Back to the pinned factor; a refresh in progress on the other thread is discarded when
  /// it completes (reset() does not wait for it).
  void reset() override;
  /// The factor's source (the matrix it is of, or the pinned one), a requested refresh's
  /// snapshot and the swap schedule: what a restored solver refactorises to continue bit for
  /// bit. Callable while a refresh thread factorises (it reads what that thread only reads).
  SolverMemory memory() const override;
  void restore(const SolverMemory& memory) override;
  /// Factors swapped in by deferred refreshes and refactorisations done inside solve().
  long deferred_refreshes() const { return deferred_swaps_; }
  long inline_refactors() const { return inline_refactors_; }

 private:
  // BackgroundRefresh: the deferred refresh's side for the factorising thread.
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

  void prepare(const BlockSparseMatrix& A, SolveReport* report);
  /// Symbolic analysis of the factors (the active one, and the refresh's with a lag) for A.
  void analyze_factors(const BlockSparseMatrix& A);
  void apply_preconditioner(const BlockSparseMatrix& A, const double* r, double* z);
  /// y = (A + term) x.
  void multiply(const BlockSparseMatrix& A, const double* x, double* y) const;
  /// What a factor is of: A, or with a term A + term assembled into `full` (returned).
  const BlockSparseMatrix& factor_matrix(const BlockSparseMatrix& A, BlockSparseMatrix* full) const;
  /// kTwoLevel: where one thread forms Galerkin matrices (the solving thread and the
  /// refresh thread each have one).
  struct CoarseScratch {
    BlockSparseMatrix matrix;
    RigidBodyAggregation::Workspace work;
  };
  /// Factorises what the preconditioner keeps of `A` into factors_[target]: A itself, or
  /// (kTwoLevel) its Galerkin matrix, formed in `scratch` (the calling thread's own).
  bool factorize_into(int target, const BlockSparseMatrix& A, CoarseScratch& scratch);
  bool uses_factor() const { return kind_ != Preconditioner::kBlockJacobi; }
  /// Iterations past which a solve asks for a fresh factor: PcgOptions::refresh_iterations,
  /// and for kTwoLevel at least TwoLevelOptions::refresh_growth times those of the first solve
  /// with the current factor.
  int refresh_threshold() const;
  /// One CG run from x; returns iterations, sets *rel to the final relative residual.
  int iterate(const BlockSparseMatrix& A, const Eigen::Map<const Eigen::VectorXd>& b,
              Eigen::Map<Eigen::VectorXd>& x, double* rel);

  Preconditioner kind_;
  PcgOptions options_;
  enum : int { kIdle, kRequested, kWorking, kReady };
  void swap_in_refresh(SolveReport* report);
  CholmodFactor& active() { return factors_[active_]; }
  int spare() const;
  int free_factor() const;  // neither pinned nor the target of a refresh in flight

  // The active one and, with deferred refresh, a spare and a pinned one (pin_preconditioner).
  CholmodFactor factors_[3];
  int active_ = 0, pinned_ = -1;
  int refresh_target_ = 0;  // the factor a requested refresh fills (set before kRequested)
  bool stale_ = true;
  bool spare_allocated_ = false;
  std::unique_ptr<BlockSparseMatrix> snapshot_;
  // The values the active factor is of (a matrix of the factors' pattern), for memory(); the
  // swap exchanges it with the snapshot's, an inline refactorisation copies into it.
  std::unique_ptr<BlockSparseMatrix> active_source_;
  // With a matrix-free term: it, the full pattern's matrix the solving thread factorises, and
  // where A's blocks sit in it.
  const MatrixFreeTerm* term_ = nullptr;
  BlockSparseMatrix full_;
  std::vector<int> in_full_;
  std::atomic<int> refresh_{kIdle};
  long solves_ = 0, swap_at_ = 0;
  long deferred_swaps_ = 0, inline_refactors_ = 0, late_swaps_ = 0, waited_swaps_ = 0;
  bool swap_late_ = false;        // the due swap was late: take the factor once it is ready
  int baseline_iterations_ = -1;  // kTwoLevel: the first solve's with this factor (-1: none)
  bool discard_refresh_ = false;  // reset() during a refresh: drop its factor when it is done
  std::vector<Eigen::Matrix3d> block_inverse_;
  Eigen::Matrix3Xd positions_;  // kTwoLevel: the block rows' rest positions (m)
  TwoLevelCycle cycle_;
  CoarseScratch coarse_step_, coarse_refresh_;  // the solving thread's, the refresh thread's
  Eigen::VectorXd r_, z_, p_, ap_;
  ParallelTasks* tasks_ = &inline_tasks();
};

}  // namespace myofem
