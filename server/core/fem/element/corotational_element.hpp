#pragma once
// Corotational linear tetrahedron (Nesme et al. 2005; SOFA TetrahedronFEMForceField): the
// element's rotation R is removed before the linear law and put back after, so
//   f = -R K0 (R^T x - x0),   K(R) = R K0 R^T.
// With shape-function gradients g_a (rest frame) and r_a = R g_a, the force and stiffness reduce
// to 3x3 algebra, no 12x12 matrix is stored:
//   H = R^T F - I,  eps = sym(H),  sigma = lambda tr(eps) I + 2 mu eps,  f_a = -V R sigma g_a,
//   K_ab = V (lambda r_a r_b^T + mu r_b r_a^T + mu (g_a . g_b) I).

#include <array>

#include <Eigen/Core>

#include "fem/element/element_rotation.hpp"
#include "fem/element/material.hpp"

namespace myofem {

/// Rest-state data of one tetrahedron, fixed at model build.
struct CorotationalElement {
  Eigen::Matrix3d dm_inv;        ///< inverse of the rest edge matrix [X1-X0 X2-X0 X3-X0] (1/m)
  Eigen::Matrix3d rest_frame_t;  ///< transpose of edge_frame() at rest (for RotationMethod::kQr)
  double volume = 0;             ///< rest volume V (m^3)
  double lambda = 0;             ///< Lamé lambda (Pa)
  double mu = 0;                 ///< shear modulus (Pa)

  /// Builds the element from its four rest positions (columns, m) and material.
  /// @pre positive rest volume.
  static CorotationalElement make(const Eigen::Matrix<double, 3, 4>& rest, const LameParameters& l);

  /// Shape-function gradients g_0..g_3 (columns, 1/m) in the rest frame; they sum to zero.
  Eigen::Matrix<double, 3, 4> gradients() const {
    Eigen::Matrix<double, 3, 4> g;
    g.rightCols<3>() = dm_inv.transpose();
    g.col(0) = -g.rightCols<3>().rowwise().sum();
    return g;
  }

  /// Deformation gradient F = Ds Dm^-1 of current edges `ds` = [x1-x0 x2-x0 x3-x0].
  Eigen::Matrix3d deformation_gradient(const Eigen::Matrix3d& ds) const { return ds * dm_inv; }

  /// The element's rotation for current edges `ds` and deformation gradient `F`.
  Eigen::Matrix3d rotation(const Eigen::Matrix3d& ds, const Eigen::Matrix3d& F,
                           RotationMethod method) const {
    switch (method) {
      case RotationMethod::kQr:
        return edge_frame(ds.col(0), ds.col(1)) * rest_frame_t;
      case RotationMethod::kPolar:
        return polar_rotation(F);
      case RotationMethod::kNone:
        break;
    }
    return Eigen::Matrix3d::Identity();
  }

  /// Stress (Pa) in the element's rotated frame: sigma = lambda tr(eps) I + 2 mu eps with
  /// eps = sym(R^T F - I).
  Eigen::Matrix3d stress(const Eigen::Matrix3d& F, const Eigen::Matrix3d& R) const {
    const Eigen::Matrix3d H = R.transpose() * F - Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d eps = 0.5 * (H + H.transpose());
    Eigen::Matrix3d sigma = (2.0 * mu) * eps;
    sigma.diagonal().array() += lambda * eps.trace();
    return sigma;
  }

  /// Elastic forces (N, columns = nodes) for the "effective" deformation gradient `F` and
  /// rotation `R`: f = -R K0 (R^T x - x0). Passing F + c L (L the velocity gradient) adds the
  /// stiffness-proportional term -c K(R) v, which is how damping enters.
  Eigen::Matrix<double, 3, 4> forces(const Eigen::Matrix3d& F, const Eigen::Matrix3d& R) const {
    const Eigen::Matrix3d sigma = stress(F, R);
    Eigen::Matrix<double, 3, 4> f;
    f.rightCols<3>() = (-volume) * (R * sigma) * dm_inv.transpose();
    f.col(0) = -f.rightCols<3>().rowwise().sum();
    return f;
  }

  /// Block (a, b) of K(R) = R K0 R^T, scaled by `s`, added into `out`.
  /// `r` = R * gradients(), `g` = gradients().
  static void add_stiffness_block(const Eigen::Matrix<double, 3, 4>& r,
                                  const Eigen::Matrix<double, 3, 4>& g, int a, int b,
                                  double s_lambda, double s_mu, Eigen::Matrix3d* out) {
    *out += s_lambda * r.col(a) * r.col(b).transpose() + s_mu * r.col(b) * r.col(a).transpose();
    out->diagonal().array() += s_mu * g.col(a).dot(g.col(b));
  }

  /// The full 12x12 stiffness K(R) (node-major dofs), for tests and reference.
  Eigen::Matrix<double, 12, 12> stiffness_matrix(const Eigen::Matrix3d& R) const;
};

}  // namespace myofem
