#include "fiber/embedded_fibers.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "support/box_mesh.hpp"

namespace myofem {
namespace {

// A box 2 x 2 x 6 cm and one straight fiber along its axis, off the nodes (barycentric).
struct Fixture {
  TetMesh mesh = test::make_box_mesh(0.02, 0.02, 0.06, 2, 2, 6);
  std::vector<std::vector<Eigen::Vector3d>> fibers = {{{0.0071, 0.0093, 0.003},
                                                       {0.0071, 0.0093, 0.02},
                                                       {0.0071, 0.0093, 0.04},
                                                       {0.0071, 0.0093, 0.057}}};
};

TEST(EmbeddedFibers, BarycentricEmbeddingReproducesThePoints) {
  Fixture f;
  EmbeddedFibers fib(f.mesh, f.fibers, {});
  const Eigen::Matrix3Xd p = fib.point_positions(f.mesh.rest);
  for (int i = 0; i < 4; ++i) EXPECT_LT((p.col(i) - f.fibers[0][i]).norm(), 1e-15);
  EXPECT_EQ(fib.element_count(), 3);
  EXPECT_EQ(fib.fiber_count(), 1);
}

TEST(EmbeddedFibers, ForceIsActivationTimesF0OverNfAndInternal) {
  Fixture f;
  EmbeddedFibers fib(f.mesh, f.fibers, {.max_isometric_force = 300});
  fib.set_activation(0.5);
  Eigen::Matrix3Xd forces = Eigen::Matrix3Xd::Zero(3, f.mesh.node_count());
  const Eigen::Matrix3Xd v = Eigen::Matrix3Xd::Zero(3, f.mesh.node_count());
  fib.contribute(f.mesh.rest, v, {.force = 1.0}, &forces, nullptr);
  // At rest: eps = 0, eps_dot = 0, each element pulls with a F0 / Nf = 150 N.
  EXPECT_NEAR(fib.contractile_force(), 150.0, 1e-9);
  EXPECT_NEAR(fib.stats().strain_mean, 0.0, 1e-15);
  // Internal forces: no net force or moment on the body.
  EXPECT_LT(forces.rowwise().sum().norm(), 1e-9);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int n = 0; n < f.mesh.node_count(); ++n) moment += f.mesh.rest.col(n).cross(forces.col(n));
  EXPECT_LT(moment.norm(), 1e-9);
  // The end points are pulled toward each other along z: 150 N onto the first point's nodes.
  double fz_low = 0;
  for (int n = 0; n < f.mesh.node_count(); ++n)
    if (f.mesh.rest(2, n) < 0.011) fz_low += forces(2, n);
  EXPECT_NEAR(fz_low, 150.0, 1e-9);
}

TEST(EmbeddedFibers, JacobianIsMinusTheForceDerivative) {
  Fixture f;
  EmbeddedFibers fib(f.mesh, f.fibers, {}, 1.1);  // shortened: ascending limb, slope > 0
  fib.set_activation(0.8);
  const FemModel model(f.mesh, RegionMaterials{}, {}, {}, {}, fib.couplings());
  fib.bind(model);
  Eigen::Matrix3Xd x = f.mesh.rest;
  x.row(2) *= 0.98;
  x(0, 5) += 1e-4;
  const Eigen::Matrix3Xd v = Eigen::Matrix3Xd::Zero(3, f.mesh.node_count());
  BlockSparseMatrix K = model.pattern();
  Eigen::Matrix3Xd f0 = Eigen::Matrix3Xd::Zero(3, f.mesh.node_count());
  fib.contribute(x, v, {.force = 1.0, .k = 1.0}, &f0, &K);
  const Eigen::MatrixXd Kd = K.to_dense();
  const double d = 1e-8;
  double worst = 0, scale = Kd.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0);
  for (int j = 0; j < 3 * f.mesh.node_count(); ++j) {
    Eigen::Matrix3Xd xp = x, xm = x;
    xp(j % 3, j / 3) += d;
    xm(j % 3, j / 3) -= d;
    Eigen::Matrix3Xd fp = Eigen::Matrix3Xd::Zero(3, f.mesh.node_count()), fm = fp;
    fib.contribute(xp, v, {.force = 1.0}, &fp, nullptr);
    fib.contribute(xm, v, {.force = 1.0}, &fm, nullptr);
    const Eigen::Matrix3Xd df = (fp - fm) / (2 * d);
    for (int i = 0; i < 3 * f.mesh.node_count(); ++i)
      worst = std::max(worst, std::abs(-df(i % 3, i / 3) - Kd(i, j)));
  }
  EXPECT_LT(worst, 1e-5 * scale);
}

TEST(EmbeddedFibers, RejectsPointsOutsideTheMesh) {
  Fixture f;
  f.fibers[0][3] = {0.0, 0.0, 0.2};
  try {
    EmbeddedFibers(f.mesh, f.fibers, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fiber 0 point 3 lies outside the mesh"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace myofem
