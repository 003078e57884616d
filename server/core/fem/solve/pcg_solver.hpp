#pragma once
// Preconditioned conjugate gradient, warm-started from the caller's guess.

#include <vector>

#include <Eigen/Core>

#include "fem/solve/deferred_factor.hpp"
#include "fem/solve/linear_solver.hpp"
#include "fem/solve/two_level_cycle.hpp"

namespace myofem {

/// Preconditioners of the PCG solver.
enum class Preconditioner {
  kBlockJacobi,  ///< inverse of each node's 3x3 diagonal block
  kFactor,       ///< CHOLMOD factor of an earlier matrix, refreshed when CG slows down
  /// Two-level: Gauss-Seidel on the current matrix around a rigid-body aggregation coarse space
  /// whose Galerkin matrix's factor is refreshed as kFactor's is (two_level_cycle.hpp).
  kTwoLevel,
};

class PcgSolver final : public LinearSolver, private DeferredFactor::Recipe {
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

  /// Forces a refactorisation of the factor preconditioner on the next solve.
  void invalidate_preconditioner() { factor_.invalidate(); }

  /// The factor's refresh off the step (PcgOptions::refresh_lag_solves > 0): a solve that needs
  /// more than refresh_iterations requests one; deferred_factor.hpp says how it is swapped in.
  /// Thread-safe between one solving thread and one factorising thread.
  BackgroundRefresh& background() override { return factor_; }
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
  long deferred_refreshes() const { return factor_.deferred_swaps(); }
  long inline_refactors() const { return factor_.inline_refactors(); }

 private:
  /// The preconditioner for A: block inverses, the smoother, a due swap or a refactorisation.
  void prepare(const BlockSparseMatrix& A, SolveReport* report);
  /// A refactorisation of the factor, inline (the first one builds the two-level coarse space).
  void refactor(const BlockSparseMatrix& A, SolveReport* report);
  void apply_preconditioner(const BlockSparseMatrix& A, const double* r, double* z);
  /// y = (A + term) x.
  void multiply(const BlockSparseMatrix& A, const double* x, double* y) const;
  /// What a factor is of: A, or with a term A + term assembled into `full` (returned).
  const BlockSparseMatrix& factor_matrix(const BlockSparseMatrix& A, BlockSparseMatrix* full) const;
  /// DeferredFactor::Recipe: A itself, or (kTwoLevel) its Galerkin matrix, formed in the
  /// calling thread's own scratch.
  bool factorize(const BlockSparseMatrix& A, CholmodFactor& into, Thread thread) override;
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
  DeferredFactor factor_;
  // With a matrix-free term: it, the full pattern's matrix the solving thread factorises, and
  // where A's blocks sit in it.
  const MatrixFreeTerm* term_ = nullptr;
  BlockSparseMatrix full_;
  std::vector<int> in_full_;
  int baseline_iterations_ = -1;  // kTwoLevel: the first solve's with this factor (-1: none)
  std::vector<Eigen::Matrix3d> block_inverse_;
  Eigen::Matrix3Xd positions_;  // kTwoLevel: the block rows' rest positions (m)
  TwoLevelCycle cycle_;
  /// kTwoLevel: where one thread forms Galerkin matrices.
  struct CoarseScratch {
    BlockSparseMatrix matrix;
    RigidBodyAggregation::Workspace work;
  };
  CoarseScratch coarse_step_, coarse_refresh_;  // the solving thread's, the refresh thread's
  Eigen::VectorXd r_, z_, p_, ap_;
  ParallelTasks* tasks_ = &inline_tasks();
};

}  // namespace myofem
