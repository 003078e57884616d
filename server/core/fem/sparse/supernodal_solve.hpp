#pragma once
// Triangular solves with a copy of a CHOLMOD supernodal factor held in single precision.
//
// As a preconditioner the factor needs no more than float accuracy, and the solve is bound by
// reading the factor: half the bytes and 8-wide AVX2 lanes make it several times faster than
// CHOLMOD's double solve, which for this size spends much of its time in per-supernode BLAS
// calls. Solves into persistent buffers: no allocation.
//
// Two threads: below the top of the factor's elimination tree (the nested-dissection
// separators, a chain of supernodes) the tree splits into independent subtrees, dealt into two
// groups of about equal work. Forward, each group solves its subtrees and gathers its updates
// of the top's rows in its own buffer; the buffers are applied in group order, then the top is
// solved. Backward, the top first, then both groups. One thread runs the same operations in
// the same order, so the result is the same bits.

#include <array>
#include <vector>

#include "fem/parallel/parallel_tasks.hpp"

struct cholmod_factor_struct;

namespace myofem {

class SupernodalSolve {
 public:
  /// Copies the numeric factor L (L L^T = P A P^T) of a supernodal CHOLMOD factor.
  /// Returns false (and keeps nothing) if the factor is not supernodal LL^T.
  bool load(const cholmod_factor_struct* L);
  /// Copies the values of a refactorisation of the factor last loaded (the same analysis:
  /// structure and split stay). Does not allocate. @pre load(L') succeeded for L's analysis.
  void load_values(const cholmod_factor_struct* L);
  /// x = A^-1 b through the float factor (b, x of size n, may not alias); the subtrees as two
  /// `tasks`.
  void solve(const double* b, double* x, ParallelTasks& tasks = inline_tasks()) const;
  bool loaded() const { return n_ > 0; }
  /// Share of the factor's entries in the two groups (0: the whole solve is serial), and the
  /// larger group's share of that.
  double parallel_share() const { return parallel_share_; }
  double larger_group_share() const { return larger_group_share_; }

 private:
  void split_tree();
  // One supernode: its columns [first_column, first_column + columns), its `rows` row indices
  // (the triangle's, then those below) and its values, column-major with leading dimension rows.
  struct Supernode {
    int first_column, columns, rows;
    const int* row_index;
    const float* values;
  };
  Supernode supernode(int s) const;
  // One supernode's forward step: its triangle, then its updates of the rows below, those at or
  // past top_column_ into `top_updates` (nullptr: into y).
  void forward(int s, float* work, float* top_updates) const;
  void backward(int s, float* work) const;

  int n_ = 0;
  std::vector<int> super_, pi_, px_, rows_, perm_;
  std::vector<float> values_;
  // The split: supernodes of each group in increasing order; the top is [top_, nsuper), its
  // columns [top_column_, n); below_top_[s]: how many of s's rows below its triangle precede
  // top_column_.
  std::array<std::vector<int>, 2> groups_;
  int top_ = 0, top_column_ = 0;
  std::vector<int> below_top_;
  double parallel_share_ = 0, larger_group_share_ = 0;
  mutable std::vector<float> y_;
  mutable std::array<std::vector<float>, 2> work_, top_updates_;
};

}  // namespace myofem
