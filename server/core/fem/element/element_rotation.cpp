#include "fem/element/element_rotation.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>

namespace myofem {

namespace {

// Closest proper rotation through the SVD (any F, inverted included).
Eigen::Matrix3d polar_by_svd(const Eigen::Matrix3d& F) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  // Singular values are sorted decreasing: flipping the last column makes det R = +1.
  if ((U * V.transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

}  // namespace

Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& F) {
  // Scaled Newton iteration X <- (g X + (g X)^-T) / 2, g = sqrt(|X^-1| / |X|) (Higham 1986):
  // quadratic convergence, about 6 iterations from an element's F, ~15x faster than the SVD.
  // It converges to the polar factor when det F > 0; otherwise use the SVD.
  if (!(F.determinant() > 0.0)) return polar_by_svd(F);
  Eigen::Matrix3d X = F;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Matrix3d inv_t = X.inverse().transpose();
    const double g = std::sqrt(std::sqrt(inv_t.squaredNorm() / X.squaredNorm()));
    const Eigen::Matrix3d next = 0.5 * (g * X + inv_t / g);
    const double change = (next - X).squaredNorm();
    X = next;
    if (change < 1e-26) return X;
  }
  return polar_by_svd(F);
}

}  // namespace myofem
