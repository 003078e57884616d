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
/// @pre e1 and e2 not parallel.
Eigen::Matrix3d edge_frame(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2);

/// Rotation R of the polar decomposition F = R S, S symmetric positive definite, det R = +1.
/// For det F <= 0 (an inverted element) the closest proper rotation is returned (the smallest
/// singular direction is flipped).
Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& F);

}  // namespace myofem
