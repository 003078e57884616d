#include "fem/element/corotational_element.hpp"

#include <Eigen/LU>

namespace myofem {

CorotationalElement CorotationalElement::make(const Eigen::Matrix<double, 3, 4>& rest,
                                              const LameParameters& l) {
  CorotationalElement e;
  Eigen::Matrix3d dm;
  for (int k = 0; k < 3; ++k) dm.col(k) = rest.col(k + 1) - rest.col(0);
  e.dm_inv = dm.inverse();
  e.rest_frame_t = edge_frame(dm.col(0), dm.col(1)).transpose();
  e.volume = dm.determinant() / 6.0;
  e.lambda = l.lambda;
  e.mu = l.mu;
  return e;
}

Eigen::Matrix<double, 12, 12> CorotationalElement::stiffness_matrix(
    const Eigen::Matrix3d& R) const {
  const Eigen::Matrix<double, 3, 4> g = gradients();
  const Eigen::Matrix<double, 3, 4> r = R * g;
  Eigen::Matrix<double, 12, 12> K;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      Eigen::Matrix3d blk = Eigen::Matrix3d::Zero();
      add_stiffness_block(r, g, a, b, volume * lambda, volume * mu, &blk);
      K.block<3, 3>(3 * a, 3 * b) = blk;
    }
  }
  return K;
}

}  // namespace myofem
