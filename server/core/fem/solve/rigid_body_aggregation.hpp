#pragma once
// The coarse space of a two-level preconditioner for elasticity, built from the matrix alone (so
// it serves any imported mesh): the nodes are grouped into aggregates (a root and the nodes
// within a few strong connections of it, after Vanek, Mandel & Brezina 1996), and each
// aggregate carries the six rigid-body modes of its nodes (three translations, three rotations
// about its centroid), the near-null space of an elastic solid. The prolongation P maps an
// aggregate's 6 mode amplitudes to the displacements of its nodes: T, one 3x6 block per node,
// or optionally T smoothed by one damped Jacobi step (more blocks per node). The coarse matrix
// is the Galerkin product P^T A P, 6 x 6 per aggregate pair, stored as a BlockSparseMatrix of
// 3x3 blocks (two block rows per aggregate) so the CHOLMOD factor and its two-thread float
// solve serve it unchanged.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "fem/sparse/block_sparse_matrix.hpp"

namespace myofem {

class RigidBodyAggregation {
 public:
  RigidBodyAggregation() = default;
  /// Aggregates the block rows of `pattern` (values unused) whose node rest positions (m) are
  /// the columns of `positions`, and builds the coarse pattern and the Galerkin map.
  /// An aggregate whose nodes are collinear (its six modes not independent) is merged into a
  /// neighbouring one. Allocates; done once, before the step loop.
  /// @throws std::invalid_argument if positions has not one column per block row, or a
  ///   connected component of the graph is too small to carry six modes.
  /// With `strength` > 0 the aggregates follow the strong connections only,
  /// ||A_IJ|| > strength sqrt(||A_II|| ||A_JJ||) (Frobenius norms), which needs A's values; 0
  /// aggregates by the pattern alone. An aggregate is a root and the nodes within `hops` strong
  /// connections of it (1: its neighbours; 2: theirs too, about 5 times fewer aggregates).
  /// `smooth`: P = (I - omega D^-1 A) T with A's values, omega = 4 / (3 lambda_max(D^-1 A))
  /// (lambda_max by power iteration): a block for each aggregate next to a node, and a coarse
  /// matrix coupling aggregates up to three apart; without it P = T, one block per node, the
  /// coarse matrix as sparse as the aggregates' adjacency.
  /// @throws std::invalid_argument also for hops < 1.
  RigidBodyAggregation(const BlockSparseMatrix& pattern, const Eigen::Matrix3Xd& positions,
                       double strength = 0.0, int hops = 1, bool smooth = false);

  int aggregate_count() const { return static_cast<int>(aggregate_size_.size()); }
  /// Aggregate of block row I.
  int aggregate_of(int I) const { return aggregate_of_[I]; }
  /// The coarse matrix's pattern (2 block rows per aggregate, values zero).
  const BlockSparseMatrix& coarse_pattern() const { return coarse_pattern_; }

  /// What one thread's galerkin() works in: each thread that forms coarse matrices (the
  /// solving one, a refresh thread) has its own.
  struct Workspace {
    std::vector<Eigen::Matrix<double, 6, 6>> coarse;  // Ac by aggregate pair
    std::vector<Eigen::Matrix<double, 3, 6>> row;     // (A P) of one fine row, by aggregate
    std::vector<int> slot, touched;                   // where in `row` an aggregate is (-1)
  };
  /// A workspace sized for this coarse space. Allocates.
  Workspace make_workspace() const;

  /// Ac = P^T A P for A of the fine pattern's values. Does not allocate; threads may call it
  /// at once, each with its own `work` and `Ac`.
  /// @pre Ac has coarse_pattern()'s pattern; `work` from make_workspace().
  void galerkin(const BlockSparseMatrix& A, BlockSparseMatrix* Ac, Workspace& work) const;
  /// rc = P^T r (rc of size 6 x aggregate_count()). Does not allocate.
  void restrict_to(const double* r, double* rc) const;
  /// x += P ec. Does not allocate.
  void prolong_add(const double* ec, double* x) const;

 private:
  using Block36 = Eigen::Matrix<double, 3, 6>;
  using Block66 = Eigen::Matrix<double, 6, 6>;

  void build_modes(const Eigen::Matrix3Xd& positions);
  /// P = (I - omega D^-1 A) T (the constructor's `smooth`). @pre P's pattern is smoothable.
  void smooth(const BlockSparseMatrix& A);
  /// P's pattern from `neighbours` (the rows each node's P row reaches beyond its own
  /// aggregate), A P's from the full graph `full`, and the coarse pattern from both.
  void build_patterns(const BlockSparseMatrix& pattern,
                      const std::vector<std::vector<int>>& neighbours,
                      const std::vector<std::vector<int>>& full);
  /// Index of aggregate pair (a, b), a <= b, in coarse_ (binary search in row a).
  int coarse_index(int a, int b) const;

  std::vector<int> aggregate_of_;
  std::vector<int> aggregate_size_;
  std::vector<Block36> mode_;  // T's block of each fine block row
  // P by block rows: row I's aggregates p_aggregate_[p_start_[I] ..] and their blocks.
  std::vector<int> p_start_, p_aggregate_;
  std::vector<Block36> p_block_;
  // The fine matrix's blocks below the diagonal by row: row I's (J < I) at lower_block_, the
  // stored block (J, I) to be transposed.
  std::vector<int> lower_start_, lower_column_, lower_block_;
  // Ac by aggregate pairs (upper, a <= b), and each pair's four 3x3 blocks in coarse_pattern_
  // (-1 below the diagonal).
  std::vector<int> coarse_start_, coarse_column_;
  std::vector<std::array<int, 4>> coarse_blocks_;
  BlockSparseMatrix coarse_pattern_;
};

}  // namespace myofem
