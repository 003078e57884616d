#pragma once
// Rotation of a corotational tetrahedron: the rigid part of its motion from rest.

#include <Eigen/Core>

namespace myofem {

/// How each element's rotation is extracted every step.
enum class RotationMethod {
  kNone,   ///< R = I: the plain linear element (not rotation invariant), for comparison
  kQr,     ///< SOFA TetrahedronFEMForceField "large": frame of edges 0-1 and 0-2 (Gram-Schmidt)
  kPolar,  ///< rotation of the polar decomposition F = R S of the deformation gradient
};

/// Orthonormal frame (columns) built from edges e1 = x1 - x0 and e2 = x2 - x0: first axis along
/// e1, third along e1 x e2, second completing a right-handed frame. This is the QR
/// decomposition of [e1 e2 e1xe2] (SOFA's "large" method, Nesme et al. 2005).
/// @pre e1 and e2 not parallel. Inline: it runs once per element per step.
inline Eigen::Matrix3d edge_frame(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  const Eigen::Vector3d c{e1.y() * e2.z() - e1.z() * e2.y(), e1.z() * e2.x() - e1.x() * e2.z(),
                          e1.x() * e2.y() - e1.y() * e2.x()};
  Eigen::Matrix3d frame;
  frame.col(0) = e1 / e1.norm();
  frame.col(2) = c / c.norm();
  frame(0, 1) = frame(1, 2) * frame(2, 0) - frame(2, 2) * frame(1, 0);  // c x a
  frame(1, 1) = frame(2, 2) * frame(0, 0) - frame(0, 2) * frame(2, 0);
  frame(2, 1) = frame(0, 2) * frame(1, 0) - frame(1, 2) * frame(0, 0);
  return frame;
}

/// Rotation R of the polar decomposition F = R S, S symmetric positive definite, det R = +1.
/// For det F <= 0 (an inverted element) the closest proper rotation is returned (the smallest
/// singular direction is flipped).
Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& F);

}  // namespace myofem
