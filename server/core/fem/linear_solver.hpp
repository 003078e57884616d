#pragma once
// One interface for the linear solvers of the implicit step: A x = b with A symmetric positive
// definite on the free degrees of freedom, its pattern fixed, its values new every step.

#include <memory>
#include <string>

#include "fem/block_sparse_matrix.hpp"
#include "fem/parallel_tasks.hpp"

namespace myofem {

/// What one solve achieved.
struct SolveReport {
  int iterations = 0;            ///< CG iterations, or 1 for a direct solve
  double relative_residual = 0;  ///< ||A x - b|| / ||b|| (unitless); 0 when b = 0
  bool refactored = false;       ///< a numeric factorisation ran in this solve
  bool ok = true;                ///< false on a factorisation failure or non-convergence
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
  /// Forgets everything learnt from earlier solves (preconditioners), as if just analysed.
  virtual void reset() {}
  /// Threads for the solve's parallel parts (default: the caller's alone); the result is the
  /// same bits whatever `tasks` has. @pre `tasks` outlives the solver.
  virtual void set_tasks(ParallelTasks& tasks) { (void)tasks; }
};

enum class SolverKind {
  kCholmod,    ///< CHOLMOD sparse Cholesky, refactored every step
  kPcgJacobi,  ///< CG with 3x3 block-Jacobi preconditioner
  kPcgFactor,  ///< CG preconditioned by a CHOLMOD factor of an earlier matrix, refreshed
               ///< when the iteration count says it has gone stale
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
  /// factorisation ran (another thread: PcgSolver::factorize_pending; else inline at the swap).
  /// A solve that does not converge with the old factor still refactors at once.
  int refresh_lag_solves = 0;
  /// With refresh_lag_solves > 0: a factor not ready at its swap is not waited for. false (an
  /// offline runner): the swap factorises it then, inline. true (a real-time host, whose own
  /// thread factorises): the step keeps the old factor and swaps the new one in at the first
  /// solve after it is ready, counting the swap as late (the run then differs from offline).
  bool refresh_never_waits = false;
};

/// Builds a solver. @throws std::invalid_argument for non-positive tolerance or iteration limits.
std::unique_ptr<LinearSolver> make_linear_solver(SolverKind kind, const PcgOptions& options = {});

/// "cholmod", "pcg-jacobi", "pcg-factor".
std::string to_string(SolverKind kind);
/// Inverse of to_string. @throws std::invalid_argument listing the accepted names.
SolverKind solver_kind_from_string(const std::string& name);

}  // namespace myofem
