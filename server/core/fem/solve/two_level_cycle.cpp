#include "fem/solve/two_level_cycle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace myofem {

void TwoLevelCycle::analyze(const BlockSparseMatrix& A, const Eigen::Matrix3Xd& positions) {
  if (positions.cols() != A.block_rows()) {
    throw std::invalid_argument("pcg-two-level: " + std::to_string(positions.cols()) +
                                " node positions for " + std::to_string(A.block_rows()) +
                                " block rows (set_node_positions before analyze)");
  }
  positions_ = positions;
  diagonal_inverse_.assign(A.block_rows(), Eigen::Matrix3d::Identity());
  lower_sum_.setZero(A.rows());
  residual_.setZero(A.rows());
  built_ = false;
}

void TwoLevelCycle::build(const BlockSparseMatrix& A, const TwoLevelOptions& options) {
  coarse_space_ =
      RigidBodyAggregation(A, positions_, options.strength, options.hops, options.smooth);
  coarse_rhs_.setZero(coarse_space_.coarse_pattern().rows());
  coarse_solution_.setZero(coarse_space_.coarse_pattern().rows());
  built_ = true;
}

bool TwoLevelCycle::update_smoother(const BlockSparseMatrix& A) {
  return A.invert_diagonal_blocks(&diagonal_inverse_);
}

void TwoLevelCycle::apply(const BlockSparseMatrix& A, CholmodFactor& coarse, const double* r,
                          double* z, ParallelTasks& tasks) {
  forward_from_zero(A, r, z);
  A.multiply(z, residual_.data());
  residual_ = Eigen::Map<const Eigen::VectorXd>(r, A.rows()) - residual_;
  coarse_space_.restrict_to(residual_.data(), coarse_rhs_.data());
  coarse.solve_single(coarse_rhs_.data(), coarse_solution_.data(), tasks);
  coarse_space_.prolong_add(coarse_solution_.data(), z);
  backward(A, r, z);
}

// x_I = D_I^-1 (b_I - sum_{J<I} A_IJ x_J), the x_J below I already new; with the upper
// triangle stored, A_IJ = A_JI^T is reached from row J, so each new x_I is pushed forward.
void TwoLevelCycle::forward_from_zero(const BlockSparseMatrix& A, const double* b, double* x) {
  const auto& rs = A.row_start();
  const auto& col = A.columns();
  lower_sum_.setZero();
  for (int I = 0; I < A.block_rows(); ++I) {
    const Eigen::Vector3d xi =
        diagonal_inverse_[I] *
        (Eigen::Map<const Eigen::Vector3d>(b + 3 * I) - lower_sum_.segment<3>(3 * I));
    Eigen::Map<Eigen::Vector3d>(x + 3 * I) = xi;
    for (int k = rs[I] + 1; k < rs[I + 1]; ++k)
      lower_sum_.segment<3>(3 * col[k]) += A.block(k).transpose() * xi;
  }
}

// x_I = D_I^-1 (b_I - sum_{J<I} A_IJ x_J - sum_{J>I} A_IJ x_J), I descending: the lower sum
// takes the x_J not yet updated (gathered once, before the sweep), the upper the new ones.
void TwoLevelCycle::backward(const BlockSparseMatrix& A, const double* b, double* x) {
  const auto& rs = A.row_start();
  const auto& col = A.columns();
  lower_sum_.setZero();
  for (int J = 0; J < A.block_rows(); ++J) {
    const Eigen::Map<const Eigen::Vector3d> xj(x + 3 * J);
    for (int k = rs[J] + 1; k < rs[J + 1]; ++k)
      lower_sum_.segment<3>(3 * col[k]) += A.block(k).transpose() * xj;
  }
  for (int I = A.block_rows() - 1; I >= 0; --I) {
    Eigen::Vector3d s = Eigen::Map<const Eigen::Vector3d>(b + 3 * I) - lower_sum_.segment<3>(3 * I);
    for (int k = rs[I] + 1; k < rs[I + 1]; ++k)
      s -= A.block(k) * Eigen::Map<const Eigen::Vector3d>(x + 3 * col[k]);
    Eigen::Map<Eigen::Vector3d>(x + 3 * I) = diagonal_inverse_[I] * s;
  }
}

}  // namespace myofem
