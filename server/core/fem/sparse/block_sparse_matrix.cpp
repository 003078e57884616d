#include "fem/sparse/block_sparse_matrix.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace myofem {

BlockSparseMatrix::BlockSparseMatrix(const std::vector<std::vector<int>>& upper_columns) {
  row_start_.assign(1, 0);
  for (size_t I = 0; I < upper_columns.size(); ++I) {
    const auto& cols = upper_columns[I];
    if (cols.empty() || cols.front() != static_cast<int>(I)) {
      throw std::invalid_argument("BlockSparseMatrix: each row must start with its diagonal");
    }
    col_.insert(col_.end(), cols.begin(), cols.end());
    row_start_.push_back(static_cast<int>(col_.size()));
  }
  values_.assign(9 * col_.size(), 0.0);
}

int BlockSparseMatrix::find(int I, int J) const {
  const auto begin = col_.begin() + row_start_[I], end = col_.begin() + row_start_[I + 1];
  const auto it = std::lower_bound(begin, end, J);
  return (it != end && *it == J) ? static_cast<int>(it - col_.begin()) : -1;
}

void BlockSparseMatrix::multiply(const double* x, double* y) const {
  const int n = block_rows();
  std::fill(y, y + 3 * n, 0.0);
  const double* a = values_.data();
  for (int I = 0; I < n; ++I) {
    const double x0 = x[3 * I], x1 = x[3 * I + 1], x2 = x[3 * I + 2];
    // Diagonal block: full 3x3 product.
    const double* d = a + 9 * row_start_[I];
    double y0 = d[0] * x0 + d[1] * x1 + d[2] * x2;
    double y1 = d[3] * x0 + d[4] * x1 + d[5] * x2;
    double y2 = d[6] * x0 + d[7] * x1 + d[8] * x2;
    // Off-diagonal blocks act twice: B x_J into row I, B^T x_I into row J.
    for (int k = row_start_[I] + 1; k < row_start_[I + 1]; ++k) {
      const double* b = a + 9 * k;
      const int J = col_[k];
      const double z0 = x[3 * J], z1 = x[3 * J + 1], z2 = x[3 * J + 2];
      y0 += b[0] * z0 + b[1] * z1 + b[2] * z2;
      y1 += b[3] * z0 + b[4] * z1 + b[5] * z2;
      y2 += b[6] * z0 + b[7] * z1 + b[8] * z2;
      y[3 * J] += b[0] * x0 + b[3] * x1 + b[6] * x2;
      y[3 * J + 1] += b[1] * x0 + b[4] * x1 + b[7] * x2;
      y[3 * J + 2] += b[2] * x0 + b[5] * x1 + b[8] * x2;
    }
    y[3 * I] += y0;
    y[3 * I + 1] += y1;
    y[3 * I + 2] += y2;
  }
}

std::vector<int> BlockSparseMatrix::blocks_in(const BlockSparseMatrix& wider) const {
  if (wider.block_rows() != block_rows())
    throw std::invalid_argument("BlockSparseMatrix::blocks_in: the patterns differ in size");
  std::vector<int> out(col_.size());
  for (int I = 0; I < block_rows(); ++I) {
    for (int k = row_start_[I]; k < row_start_[I + 1]; ++k) {
      out[k] = wider.find(I, col_[k]);
      if (out[k] < 0)
        throw std::invalid_argument("BlockSparseMatrix::blocks_in: block (" + std::to_string(I) +
                                    ", " + std::to_string(col_[k]) +
                                    ") is not in the wider pattern");
    }
  }
  return out;
}

void BlockSparseMatrix::add_into(const std::vector<int>& blocks_in_wider,
                                 BlockSparseMatrix* wider) const {
  double* out = wider->values_.data();
  for (size_t k = 0; k < blocks_in_wider.size(); ++k) {
    const double* from = values_.data() + 9 * k;
    double* to = out + 9 * blocks_in_wider[k];
    for (int i = 0; i < 9; ++i) to[i] += from[i];
  }
}

bool BlockSparseMatrix::invert_diagonal_blocks(std::vector<Eigen::Matrix3d>* out) const {
  out->resize(block_rows());
  bool finite = true;
  for (int I = 0; I < block_rows(); ++I) {
    (*out)[I] = block(diagonal(I)).inverse();
    finite = finite && (*out)[I].allFinite();
  }
  return finite;
}

Eigen::VectorXd BlockSparseMatrix::diagonal_entries() const {
  Eigen::VectorXd d(rows());
  for (int I = 0; I < block_rows(); ++I) {
    const auto b = block(diagonal(I));
    for (int i = 0; i < 3; ++i) d[3 * I + i] = b(i, i);
  }
  return d;
}

Eigen::MatrixXd BlockSparseMatrix::to_dense() const {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows(), rows());
  for (int I = 0; I < block_rows(); ++I) {
    for (int k = row_start_[I]; k < row_start_[I + 1]; ++k) {
      const int J = col_[k];
      A.block<3, 3>(3 * I, 3 * J) = block(k);
      if (J != I) A.block<3, 3>(3 * J, 3 * I) = block(k).transpose();
    }
  }
  return A;
}

}  // namespace myofem
