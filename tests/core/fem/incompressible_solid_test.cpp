// The nearly incompressible material against analytic answers: a cylinder stretched along its
// axis keeps its volume (radius ratio lambda^-1/2), and a cantilever of nearly incompressible
// tissue bends as beam theory says, where the per-tet law locks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fem/integrate/static_solver.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "support/box_mesh.hpp"

namespace myofem {
namespace {

constexpr double kShearModulus = 1e4;  // Pa, about the paper muscle's passive stiffness scale

Material material(MaterialModel model, double nu) {
  return {.youngs_modulus = 2 * kShearModulus * (1 + nu), .poisson_ratio = nu, .model = model};
}

// A cylinder (the fusiform generator with one radius throughout: 12-sided sections, 5 rings)
// along +z, rollers on its proximal section (the centre fixed, one rim node sliding radially).
struct Cylinder {
  static constexpr double kRadius = 0.01, kLength = 0.12;  // m
  FusiformMuscle shape;
  std::vector<int> fixed;
  std::vector<SlidingNode> sliding;

  Cylinder() {
    FusiformParams p;
    p.belly_length = kLength;
    p.tendon_length = 0.01;
    p.belly_radius = p.junction_radius = p.tendon_radius = kRadius;
    p.tendon_segments = 1;
    p.belly_segments = 12;
    shape = make_fusiform_muscle(p);
    const Eigen::Matrix3d in_plane = Eigen::Vector3d(1, 1, 0).asDiagonal();
    for (int n : shape.section_nodes(0)) {
      const Eigen::Vector3d X = shape.mesh.rest.col(n);
      if (X.head<2>().norm() < 1e-12) {
        fixed.push_back(n);
      } else if (n == shape.node(0, shape.points_per_section - 1)) {
        const Eigen::Vector3d radial(X.x(), X.y(), 0);
        sliding.push_back({n, radial.normalized() * radial.normalized().transpose()});
      } else {
        sliding.push_back({n, in_plane});
      }
    }
  }
  int last_section() const { return shape.section_count - 1; }
  double section_z(int s) const { return shape.mesh.rest(2, shape.node(s, 0)); }
};

// Radius ratio and axial stretch of the cylinder's middle under an axial pull `force` (N) on
// its distal section.
struct Stretch {
  double stretch, radius_ratio, volume_ratio;
};

Stretch pull(const Cylinder& c, const Material& m, double force) {
  const FemModel model(c.shape.mesh, {.muscle = m, .tendon = m}, c.fixed,
                       {.rotation = RotationMethod::kPolar, .gravity = Eigen::Vector3d::Zero()},
                       c.sliding);
  StaticSolver solver(model, make_linear_solver(SolverKind::kCholmod), {.tolerance = 1e-7});
  FemState s = FemState::at_rest(model);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, model.node_count());
  // An equal share per end node, not an area-weighted traction: by St Venant's principle the
  // middle, where the test measures, is far enough from the end not to feel the difference.
  const auto end = c.shape.section_nodes(c.last_section());
  for (int n : end) f(2, n) = force / end.size();
  const StaticReport r = solver.solve(f, &s);
  EXPECT_TRUE(r.converged) << r.relative_residual << " after " << r.iterations;
  // The middle: sections a quarter of the length either side of the centre.
  const int mid = c.last_section() / 2, quarter = c.last_section() / 4;
  const double z0 = c.section_z(mid - quarter), z1 = c.section_z(mid + quarter);
  const double stretch =
      (s.x(2, c.shape.node(mid + quarter, 0)) - s.x(2, c.shape.node(mid - quarter, 0))) / (z1 - z0);
  double radius = 0;
  const int rim = c.shape.points_per_section - c.shape.params.sectors;
  for (int p = rim; p < c.shape.points_per_section; ++p) {
    const int n = c.shape.node(mid, p);
    radius +=
        (s.x.col(n) - s.x.col(c.shape.node(mid, 0))).head<2>().norm() / c.shape.params.sectors;
  }
  const double volume_ratio =
      mesh_volume(model.mesh(), s.x) / mesh_volume(model.mesh(), model.mesh().rest);
  std::printf("cylinder: stretch %.4f, radius ratio %.5f (lambda^-1/2 %.5f), V/V0 %.5f\n", stretch,
              radius / Cylinder::kRadius, 1 / std::sqrt(stretch), volume_ratio);
  return {stretch, radius / Cylinder::kRadius, volume_ratio};
}

TEST(IncompressibleSolid, AStretchedCylinderKeepsItsVolume) {
  const Cylinder c;
  // The area of the 12-sided section (m^2) and a pull that stretches it by about 30 %.
  const double area = 0.5 * 12 * std::sin(2 * M_PI / 12) * Cylinder::kRadius * Cylinder::kRadius;
  const double force = 0.9 * kShearModulus * area;
  const Stretch kept = pull(c, material(MaterialModel::kNearlyIncompressible, 0.4995), force);
  ASSERT_GT(kept.stretch, 1.2);
  EXPECT_NEAR(kept.radius_ratio, 1.0 / std::sqrt(kept.stretch), 0.005 / std::sqrt(kept.stretch))
      << "stretch " << kept.stretch;
  EXPECT_NEAR(kept.volume_ratio, 1.0, 0.005);
  // The paper's per-tet law at nu = 0.45 loses volume at this stretch: the check can fail.
  const Stretch lost = pull(c, material(MaterialModel::kCorotational, 0.45), force);
  EXPECT_GT(std::abs(lost.radius_ratio * std::sqrt(lost.stretch) - 1.0), 0.01)
      << "stretch " << lost.stretch << " radius ratio " << lost.radius_ratio;
}

// A cantilever along +z clamped at z = 0, loaded at its free end by a shear force along +x.
double tip_deflection(const Material& m, int nx, int ny, int nz, double load,
                      RotationMethod rotation = RotationMethod::kPolar) {
  constexpr double kH = 0.02, kL = 0.2;  // m: square section, length 10 h
  const TetMesh mesh = test::make_box_mesh(kH, kH, kL, nx, ny, nz);
  const FemModel model(mesh, {.muscle = m}, test::nodes_where(mesh, 2, 0.0),
                       {.rotation = rotation, .gravity = Eigen::Vector3d::Zero()});
  // 1e-4: the load is small (a linear response), and the rounding of the stiff volumetric
  // forces sits near it (measured on 6 x 6 x 60 cells: 1.6e-6 of it for the nodal term, 3e-5
  // for the per-tet law; Newton reached 3.5e-5 in two iterations, its next correction 4e-11 m
  // of a 6e-5 m deflection).
  // Without rotation the force is linear and has no initial-stress stiffness.
  StaticSolver solver(model, make_linear_solver(SolverKind::kCholmod),
                      {.tolerance = 1e-4,
                       .max_iterations = 20,
                       .geometric_stiffness = rotation != RotationMethod::kNone});
  FemState s = FemState::at_rest(model);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, mesh.node_count());
  const auto end = test::nodes_where(mesh, 2, kL);
  for (int node : end) f(0, node) = load / end.size();
  const StaticReport r = solver.solve(f, &s);
  EXPECT_TRUE(r.converged) << r.relative_residual << " after " << r.iterations;
  double tip = 0;
  for (int node : end) tip += (s.x(0, node) - mesh.rest(0, node)) / end.size();
  return tip;
}

TEST(IncompressibleSolid, ANearlyIncompressibleCantileverBendsAsBeamTheorySays) {
  constexpr double kH = 0.02, kL = 0.2, nu = 0.499;
  const double E = 2 * kShearModulus * (1 + nu), G = kShearModulus;
  const double I = std::pow(kH, 4) / 12, A = kH * kH;
  const double load = 1e-3 * E * I / (kL * kL);  // N: a tip deflection of about L / 3000
  // Timoshenko: bending plus shear (k = 5/6 for a rectangle); shear is 1 % of it here.
  const double beam = load * std::pow(kL, 3) / (3 * E * I) + load * kL / (5.0 / 6.0 * G * A);
  // Linear tets are stiff in bending whatever the material (shear locking): it is the mesh
  // along the beam that brings them to beam theory (6 x 6 x 60 cells: 0.90, 12 x 6 x 120: 0.95,
  // 10 x 6 x 160: 0.952, 8 x 8 x 200: 0.950; the 3D clamp, which beam theory does not have,
  // stiffens it by a percent or two).
  constexpr int kAcross = 10, kDeep = 6, kAlong = 160;
  const double kept = tip_deflection(material(MaterialModel::kNearlyIncompressible, nu), kAcross,
                                     kDeep, kAlong, load);
  // The per-tet law as plain linear elasticity (no rotation: beam theory's own setting, and one
  // exact Newton step; corotated, its static iteration crawls at lambda = 500 mu).
  const double locked = tip_deflection(material(MaterialModel::kCorotational, nu), kAcross, kDeep,
                                       kAlong, load, RotationMethod::kNone);
  EXPECT_NEAR(kept / beam, 1.0, 0.05) << "kept " << kept << " m, beam " << beam << " m";
  EXPECT_LT(locked / beam, 0.5) << "locked " << locked << " m, beam " << beam << " m";
  std::printf("cantilever tip / beam theory: nearly incompressible %.4f, per-tet law %.4f\n",
              kept / beam, locked / beam);
}

}  // namespace
}  // namespace myofem
