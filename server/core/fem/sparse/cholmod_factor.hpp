#pragma once
// RAII CHOLMOD Cholesky factor of a BlockSparseMatrix: symbolic analysis once, numeric
// factorisation on demand, and solves into persistent workspaces (cholmod_solve2), so the step
// loop never allocates.

#include <vector>

#include "fem/sparse/block_sparse_matrix.hpp"
#include "fem/sparse/supernodal_solve.hpp"

struct cholmod_common_struct;
struct cholmod_sparse_struct;
struct cholmod_factor_struct;
struct cholmod_dense_struct;

namespace myofem {

class CholmodFactor {
 public:
  CholmodFactor();
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  /// Symbolic analysis for `A`'s pattern; allocates all workspaces. The fill-reducing ordering
  /// puts a separator of A's graph last (two_way_ordering.hpp), so that the float solve can
  /// run on two threads; it is the same ordering whatever the threads.
  void analyze(const BlockSparseMatrix& A);
  /// Numeric factorisation of A's current values. Returns false if A is not positive definite.
  bool factorize(const BlockSparseMatrix& A);
  /// x = A^-1 b with the last factor. @pre factorize() succeeded.
  void solve(const double* b, double* x);
  /// The same through a single-precision copy of the factor (a preconditioner's accuracy, about
  /// 1e-7 relative times the condition number, at a fraction of the cost); falls back to
  /// solve() when the factor is not supernodal. The float solve's subtrees run as `tasks`.
  void solve_single(const double* b, double* x, ParallelTasks& tasks = inline_tasks());
  /// The float copy's split over two threads (after a solve_single).
  const SupernodalSolve& single() const { return single_; }

  /// Entries in the factor L (after factorize()).
  double factor_nonzeros() const;

 private:
  cholmod_factor_struct* analyze_two_way(const std::vector<int>& block_parts);

  cholmod_common_struct* common_;
  cholmod_sparse_struct* matrix_ = nullptr;
  cholmod_factor_struct* factor_ = nullptr;
  cholmod_dense_struct* rhs_ = nullptr;
  cholmod_dense_struct* sol_ = nullptr;
  cholmod_dense_struct* work_y_ = nullptr;
  cholmod_dense_struct* work_e_ = nullptr;
  std::vector<int> value_of_entry_;  // CSC entry -> index into BlockSparseMatrix::values()
  SupernodalSolve single_;
  bool single_current_ = false;   // the float copy holds the last factorisation
  bool single_analysed_ = false;  // ... or at least its structure, of the current analysis
};

}  // namespace myofem
