#pragma once
// One interface for the linear solvers of the implicit step: A x = b with A symmetric positive
// definite on the free degrees of freedom, its pattern fixed, its values new every step.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/model/matrix_free_term.hpp"
#include "fem/parallel/parallel_tasks.hpp"
#include "fem/solve/background_refresh.hpp"
#include "fem/sparse/block_sparse_matrix.hpp"

namespace myofem {

/// What one solve achieved.
struct SolveReport {
  int iterations = 0;            ///< CG iterations, or 1 for a direct solve
  double relative_residual = 0;  ///< ||A x - b|| / ||b|| (unitless); 0 when b = 0
  bool refactored = false;       ///< a numeric factorisation ran in this solve
  bool ok = true;                ///< false on a factorisation failure or non-convergence
};

/// What a solver carries from one solve to the next (its preconditioner), as a value: restored
/// into a solver of the same kind, options and pattern, the next solves give the bits the saved
/// solver's would have given. Empty for a solver that carries nothing (a direct solve).
struct SolverMemory {
  bool carried = false;  ///< the solver carries a preconditioner (the fields below mean something)
  bool stale = true;     ///< the next solve factorises afresh
  /// The active factor is the pinned one (PcgSolver::pin_preconditioner), else it is of
  /// active_matrix: the values of the matrix it was factorised from (its pattern the solver's).
  bool active_pinned = false;
  std::vector<double> active_matrix;
  /// A deferred refresh was requested and not yet swapped in: the snapshot it factorises, and
  /// the solve that swaps it in (counted like `solves`).
  bool refresh_requested = false;
  std::vector<double> refresh_matrix;
  long solves = 0, swap_at = 0;
  bool swap_late = false;
  int baseline_iterations = -1;
  long deferred_swaps = 0, inline_refactors = 0, late_swaps = 0, waited_swaps = 0;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// Prepares for matrices of `A`'s pattern (symbolic analysis, workspaces). Called once, before
  /// the step loop; may allocate.
  virtual void analyze(const BlockSparseMatrix& A) = 0;
  /// Solves A x = b for A's current values. `x` holds the initial guess on entry (iterative
  /// solvers warm-start from it) and the solution on return. Does not allocate.
  /// @pre analyze() was called with this pattern; b and x of size A.rows().
  virtual SolveReport solve(const BlockSparseMatrix& A, const double* b, double* x) = 0;
  virtual std::string name() const = 0;
  /// Forgets everything learnt from earlier solves (preconditioners), as if just analysed, or
  /// back to the pinned preconditioner.
  virtual void reset() {}
  /// The current preconditioner becomes the one reset() returns to (a host pins its rest
  /// state's, so that no run starts with a factorisation and every run after reset() starts
  /// alike); solvers without one ignore it.
  virtual void pin_preconditioner() {}
  /// The solver's work off the step (a deferred preconditioner refresh) and its counters; a
  /// solver with none returns an object that is never pending. Lives as long as the solver.
  virtual BackgroundRefresh& background() {
    static NoBackgroundRefresh none;  // stateless: shared by every solver without work
    return none;
  }
  /// What the next solves depend on besides A and b (may allocate: not for the step loop).
  virtual SolverMemory memory() const { return {}; }
  /// Back to `memory` (refactorising what it names; may allocate). A refresh being factorised
  /// on another thread is waited for and dropped. @pre `memory` came from a solver of this
  /// kind, options and pattern, or is empty (then: as reset()).
  virtual void restore(const SolverMemory& memory) {
    (void)memory;
    reset();
  }
  /// Threads for the solve's parallel parts (default: the caller's alone); the result is the
  /// same bits whatever `tasks` has. @pre `tasks` outlives the solver.
  virtual void set_tasks(ParallelTasks& tasks) { (void)tasks; }
  /// The rest position (m) of each block row's node, one column per block row, for solvers
  /// that build a coarse space from the geometry (pcg-two-level); others ignore it. Call before
  /// analyze().
  virtual void set_node_positions(const Eigen::Matrix3Xd& positions) { (void)positions; }
  /// Whether set_matrix_free_term() is supported (pcg-factor: its products take the term
  /// matrix-free and only its factor needs the term's blocks).
  virtual bool takes_matrix_free_term() const { return false; }
  /// Every later solve is of (A + term) x = b: products add term.multiply_add(), factors are of
  /// A + term on `full_pattern` (A's pattern widened by the term's couplings). Call before
  /// analyze(), which still takes A's pattern. @pre takes_matrix_free_term(); `term` outlives
  /// the solver and holds the current matrix's part whenever solve() is called.
  virtual void set_matrix_free_term(const MatrixFreeTerm& term,
                                    const BlockSparseMatrix& full_pattern) {
    (void)term;
    (void)full_pattern;
  }
};

enum class SolverKind {
  kCholmod,      ///< CHOLMOD sparse Cholesky, refactored every step
  kPcgJacobi,    ///< CG with 3x3 block-Jacobi preconditioner
  kPcgFactor,    ///< CG preconditioned by a CHOLMOD factor of an earlier matrix, refreshed
                 ///< when the iteration count says it has gone stale
  kPcgTwoLevel,  ///< CG preconditioned by a two-level cycle (Gauss-Seidel and a rigid-body
                 ///< aggregation coarse space, its factor refreshed like pcg-factor's)
};

/// The two-level preconditioner's coarse space (pcg-two-level; rigid_body_aggregation.hpp). The
/// defaults are the best measured on the paper muscle and its refine-2 mesh at 10 ms steps
/// with fibers (bench/scaling --solver pcg-two-level, docs/performance.md).
struct TwoLevelOptions {
  /// Aggregate along the connections with ||A_IJ|| > strength sqrt(||A_II|| ||A_JJ||) (0:
  /// all): the tendons' flat elements couple far more strongly across their thickness than
  /// along the muscle, and aggregates blind to that leave CG at 94 iterations per step (at
  /// 0.2: 26; one-hop aggregates, docs/performance.md).
  double strength = 0.3;
  /// A root's aggregate reaches this many strong connections: 2 makes the coarse level far
  /// smaller (refine 2: 351 -> 192 MB, 135 -> 75 ms per step) for a few more iterations.
  int hops = 2;
  /// Smooth the prolongation (smoothed aggregation): at strength 0.1, 54 -> 39 iterations,
  /// but a coarse matrix coupling aggregates three apart, whose factor outgrows the fine
  /// level's (refine 2: 871 MB).
  bool smooth = false;
  /// Ask for a refreshed coarse factor once a solve needs more than this many times the
  /// iterations of the first solve with the current one (and more than refresh_iterations;
  /// 0: past refresh_iterations alone, as pcg-factor).
  /// The smoother follows the matrix every step, so a stale coarse factor costs little
  /// (refine 1, 2 s of the recording, one-hop aggregates: 25.7 CG iterations per step and no
  /// refresh at 2; 23.1 at 0, refreshing 16.5 times a second): only a drift this large is
  /// worth a refactorisation.
  double refresh_growth = 2.0;
};

/// What a deferred refresh's swap does when its factor is not ready (PcgOptions::late_factor).
enum class LateFactor {
  /// The swap gets it: it factorises the snapshot there, inline, unless another thread is at
  /// it, and then waits for that thread (counted: PcgSolver::waited_swaps). The run is the
  /// offline run's, bit for bit, whatever the threads' timing (offline, no thread is at it).
  kWait,
  /// The step keeps the old factor and swaps the new one in at the first solve after it is
  /// ready, counting the swap as late (PcgSolver::late_swaps): the step never waits for
  /// another thread, and the run differs from offline from the late swap on.
  kSkip,
};

/// Settings of the iterative solvers.
struct PcgOptions {
  double tolerance = 1e-6;  ///< stop at ||r|| / ||b|| <= tolerance
  int max_iterations = 5000;
  /// kPcgFactor: refactor the preconditioner on the next solve once a solve needs more than this
  /// many iterations.
  int refresh_iterations = 12;
  /// kPcgFactor: 0 refactors at the next solve. L > 0 refreshes off the step path: the matrix
  /// is copied when a solve needs more than refresh_iterations, and the factor of that copy
  /// replaces the old one exactly L solves later, so the result does not depend on when the
  /// factorisation ran (another thread: background().run_pending(); else inline at the swap).
  /// A solve that does not converge with the old factor refactors at once, unless late_factor
  /// is kSkip (a real-time host's): then it fails, and a refresh is requested off the step.
  int refresh_lag_solves = 0;
  /// With refresh_lag_solves > 0: what the swap does when its factor is not ready.
  LateFactor late_factor = LateFactor::kWait;
  /// pcg-two-level's coarse space.
  TwoLevelOptions two_level{};
};

/// Builds a solver. @throws std::invalid_argument for non-positive tolerance or iteration limits.
std::unique_ptr<LinearSolver> make_linear_solver(SolverKind kind, const PcgOptions& options = {});

/// "cholmod", "pcg-jacobi", "pcg-factor", "pcg-two-level".
std::string to_string(SolverKind kind);
/// Inverse of to_string. @throws std::invalid_argument listing the accepted names.
SolverKind solver_kind_from_string(const std::string& name);

}  // namespace myofem
