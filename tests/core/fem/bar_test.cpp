// A box bar under axial load, against the analytic solutions of linear elasticity.

#include <gtest/gtest.h>

#include "fem/integrate/static_solver.hpp"
#include "support/box_mesh.hpp"

namespace myofem {
namespace {

constexpr double kL = 0.10, kW = 0.02;  // m

// Nodal forces of a uniform traction t (Pa, vector) on the face z = kL of a box mesh whose
// nx x ny cells split each face square into two triangles: each triangle gives A/3 t to each of
// its corners. The Kuhn split cuts every face square along the same diagonal.
Eigen::Matrix3Xd end_traction(const TetMesh& mesh, int nx, int ny, int nz,
                              const Eigen::Vector3d& t) {
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, mesh.node_count());
  auto id = [&](int i, int j) { return i + (nx + 1) * (j + (ny + 1) * nz); };
  const double tri_area = 0.5 * (kW / nx) * (kW / ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      for (int n : {id(i, j), id(i + 1, j), id(i + 1, j + 1)}) f.col(n) += tri_area / 3 * t;
      for (int n : {id(i, j), id(i + 1, j + 1), id(i, j + 1)}) f.col(n) += tri_area / 3 * t;
    }
  return f;
}

// Rollers on the face z = 0: every node keeps z = 0; the node at the origin is fixed and the
// one at (kW, 0, 0) slides along x only, which removes the rigid modes without restraining the
// lateral (Poisson) contraction.
FemModel roller_bar(const TetMesh& mesh, const Material& mat,
                    RotationMethod rotation = RotationMethod::kPolar) {
  std::vector<SlidingNode> sliding;
  std::vector<int> fixed;
  const Eigen::Matrix3d in_plane = Eigen::Vector3d(1, 1, 0).asDiagonal();
  const Eigen::Matrix3d along_x = Eigen::Vector3d(1, 0, 0).asDiagonal();
  for (int n : test::nodes_where(mesh, 2, 0.0)) {
    const Eigen::Vector3d p = mesh.rest.col(n);
    if (p.norm() < 1e-12) {
      fixed.push_back(n);
    } else if (std::abs(p.y()) < 1e-12 && std::abs(p.x() - kW) < 1e-12) {
      sliding.push_back({n, along_x});
    } else {
      sliding.push_back({n, in_plane});
    }
  }
  return FemModel(mesh, {.muscle = mat}, fixed,
                  {.rotation = rotation, .gravity = Eigen::Vector3d::Zero()}, sliding);
}

TEST(Bar, AxialTractionGivesFLOverEAAndPoissonContraction) {
  const Material mat{.youngs_modulus = 1e6, .poisson_ratio = 0.3};
  const double F = 2.0;  // N, total
  for (int n : {2, 4}) {
    const int nz = 5 * n;
    const TetMesh mesh = test::make_box_mesh(kW, kW, kL, n, n, nz);
    const FemModel model = roller_bar(mesh, mat);
    StaticSolver solver(model, make_linear_solver(SolverKind::kCholmod));
    FemState s = FemState::at_rest(model);
    const StaticReport r = solver.solve(end_traction(mesh, n, n, nz, {0, 0, F / (kW * kW)}), &s);
    ASSERT_TRUE(r.converged) << r.relative_residual;
    const double strain = F / (mat.youngs_modulus * kW * kW);
    // Linear tets reproduce this homogeneous state exactly on any mesh (patch test).
    for (int node = 0; node < mesh.node_count(); ++node) {
      const Eigen::Vector3d X = mesh.rest.col(node), u = s.x.col(node) - X;
      ASSERT_NEAR(u.z(), strain * X.z(), 1e-6 * strain * kL);
      ASSERT_NEAR(u.x(), -mat.poisson_ratio * strain * X.x(), 1e-6 * strain * kL);
      ASSERT_NEAR(u.y(), -mat.poisson_ratio * strain * X.y(), 1e-6 * strain * kL);
    }
  }
}

TEST(Bar, HangingBarConvergesToTheAnalyticProfileUnderRefinement) {
  // Body force g along +z, rollers at z = 0, nu = 0: the section-mean axial displacement is
  // u_z(z) = rho g (L z - z^2 / 2) / E, which linear tets only approximate: the error must fall
  // under refinement. (The single-diagonal Kuhn mesh is anisotropic, so the bar also tilts a
  // little; the tilt is zero in the section mean and shrinks with the mesh too.)
  const Material mat{.youngs_modulus = 1e5, .poisson_ratio = 0.0, .density = 1000};
  const double g = 9.81;
  std::vector<double> errors;
  for (int n : {1, 2, 4}) {
    const int nz = 5 * n;
    const TetMesh mesh = test::make_box_mesh(kW, kW, kL, n, n, nz);
    FemModel base = roller_bar(mesh, mat);
    const FemModel model(mesh, {.muscle = mat}, base.fixed_nodes(),
                         {.rotation = RotationMethod::kPolar, .gravity = Eigen::Vector3d(0, 0, g)},
                         base.sliding_nodes());
    StaticSolver solver(model, make_linear_solver(SolverKind::kCholmod));
    FemState s = FemState::at_rest(model);
    ASSERT_TRUE(solver.solve(Eigen::Matrix3Xd::Zero(3, mesh.node_count()), &s).converged);
    double err = 0;
    const double tip = mat.density * g * kL * kL / (2 * mat.youngs_modulus);
    for (int k = 0; k <= nz; ++k) {
      const double z = kL * k / nz;
      const auto level = test::nodes_where(mesh, 2, z);
      double mean = 0;
      for (int node : level) mean += (s.x(2, node) - z) / level.size();
      const double exact = mat.density * g * (kL * z - 0.5 * z * z) / mat.youngs_modulus;
      err = std::max(err, std::abs(mean - exact) / tip);
    }
    errors.push_back(err);
  }
  EXPECT_LT(errors[0], 0.05);
  EXPECT_LT(errors[1], 0.5 * errors[0]);
  EXPECT_LT(errors[2], 0.5 * errors[1]);
  EXPECT_LT(errors[2], 0.01);
}

TEST(Bar, ClampedBarElongatesByAboutFLOverEA) {
  // Fully clamped end: the clamp stiffens the bar slightly (it blocks the Poisson contraction
  // there), so the elongation approaches F L / (E A) from below, within a few percent.
  const Material mat{.youngs_modulus = 1e6, .poisson_ratio = 0.3};
  const double F = 2.0;
  const int n = 4, nz = 20;
  const TetMesh mesh = test::make_box_mesh(kW, kW, kL, n, n, nz);
  const FemModel model(mesh, {.muscle = mat}, test::nodes_where(mesh, 2, 0.0),
                       {.gravity = Eigen::Vector3d::Zero()});
  StaticSolver solver(model, make_linear_solver(SolverKind::kCholmod));
  FemState s = FemState::at_rest(model);
  ASSERT_TRUE(solver.solve(end_traction(mesh, n, n, nz, {0, 0, F / (kW * kW)}), &s).converged);
  double mean = 0;
  const auto end = test::nodes_where(mesh, 2, kL);
  for (int node : end) mean += (s.x(2, node) - kL) / end.size();
  const double expected = F * kL / (mat.youngs_modulus * kW * kW);
  EXPECT_LT(mean, expected);
  EXPECT_GT(mean, 0.95 * expected);
  // The reaction at the clamp balances the load.
  EXPECT_NEAR(solver.reaction_sum(model.fixed_nodes()).z(), -F, 1e-6 * F);
}

}  // namespace
}  // namespace myofem
