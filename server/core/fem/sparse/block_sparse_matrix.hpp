#pragma once
// Symmetric sparse matrix of 3x3 node blocks, upper triangle stored (block row I holds columns
// J >= I), the layout the FEM assembles into and the conjugate-gradient solver multiplies with.

#include <vector>

#include <Eigen/Core>

namespace myofem {

class BlockSparseMatrix {
 public:
  BlockSparseMatrix() = default;
  /// Builds the pattern from each block row's sorted, unique columns (each >= its row; the
  /// diagonal must be present). Values start at zero.
  explicit BlockSparseMatrix(const std::vector<std::vector<int>>& upper_columns);

  int block_rows() const { return static_cast<int>(row_start_.size()) - 1; }
  int rows() const { return 3 * block_rows(); }
  int block_count() const { return static_cast<int>(col_.size()); }

  /// Index of block (I, J), I <= J, or -1 if not in the pattern.
  int find(int I, int J) const;
  /// Index of the diagonal block of row I (the first in its row).
  int diagonal(int I) const { return row_start_[I]; }

  const std::vector<int>& row_start() const { return row_start_; }
  const std::vector<int>& columns() const { return col_; }

  /// Block `k` as a row-major 3x3 map.
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> block(int k) {
    return Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values_.data() + 9 * k);
  }
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> block(int k) const {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values_.data() + 9 * k);
  }
  /// All values, 9 per block, row-major blocks in pattern order.
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }

  /// y = A x for the full symmetric matrix. @pre x, y of size rows(), not aliased.
  void multiply(const double* x, double* y) const;

  /// Where each of this pattern's blocks sits in `wider`, a pattern that contains it (set-up:
  /// binary searches). @throws std::invalid_argument if `wider` lacks a block or differs in
  /// size.
  std::vector<int> blocks_in(const BlockSparseMatrix& wider) const;
  /// Adds this matrix's blocks into `wider`'s, block k into block `blocks_in_wider[k]` (from
  /// blocks_in()). Does not allocate.
  void add_into(const std::vector<int>& blocks_in_wider, BlockSparseMatrix* wider) const;

  /// The inverse of each 3x3 diagonal block into `out` (resized to block_rows(): no allocation
  /// once it has that size). @return false if one is not finite (a singular block).
  bool invert_diagonal_blocks(std::vector<Eigen::Matrix3d>* out) const;

  /// The diagonal of the full matrix (size rows()).
  Eigen::VectorXd diagonal_entries() const;

  /// The full symmetric matrix as a dense matrix (tests and small problems only).
  Eigen::MatrixXd to_dense() const;

 private:
  std::vector<int> row_start_{0};
  std::vector<int> col_;
  std::vector<double> values_;
};

}  // namespace myofem
