#include "fem/element_rotation.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace myofem {

Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& F) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  // Singular values are sorted decreasing: flipping the last column makes det R = +1.
  if ((U * V.transpose()).determinant() < 0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

}  // namespace myofem
