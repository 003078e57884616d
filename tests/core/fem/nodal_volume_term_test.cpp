// The nodal volume term of the nearly incompressible material: frame indifference, the patch
// test, its tangent against finite differences, and the element's deviatoric split.

#include <gtest/gtest.h>

#include <thread>

#include <Eigen/Geometry>

#include "fem/assembly/element_assembly.hpp"
#include "fem/integrate/implicit_euler.hpp"
#include "fem/model/nodal_volume_term.hpp"
#include "support/box_mesh.hpp"

namespace myofem {
namespace {

const Material kIncompressible{
    .youngs_modulus = 1e5, .poisson_ratio = 0.499, .model = MaterialModel::kNearlyIncompressible};

// A 2 x 2 x 3-cell box (72 tets), no node fixed, no gravity.
FemModel free_box(const Material& m = kIncompressible) {
  return FemModel(test::make_box_mesh(0.02, 0.02, 0.03, 2, 2, 3), {.muscle = m}, {},
                  {.gravity = Eigen::Vector3d::Zero()});
}

// Rest positions moved by a deterministic pseudo-random offset of `size` (m) per coordinate.
Eigen::Matrix3Xd perturbed(const FemModel& model, double size) {
  Eigen::Matrix3Xd x = model.mesh().rest;
  for (int n = 0; n < x.cols(); ++n)
    for (int i = 0; i < 3; ++i) x(i, n) += size * std::sin(12.9898 * n + 78.233 * i + 1.0);
  return x;
}

// A direction of node motion for finite differences: cos(a n + b i) for coordinate i of node n.
Eigen::Matrix3Xd direction(const FemModel& model, double a, double b) {
  Eigen::Matrix3Xd d(3, model.node_count());
  for (int n = 0; n < d.cols(); ++n)
    for (int i = 0; i < 3; ++i) d(i, n) = std::cos(a * n + b * i);
  return d;
}

TEST(NodalVolumeTerm, TheElementKeepsOnlyTheDeviatoricPart) {
  const LameParameters full = lame_parameters(kIncompressible);
  const LameParameters dev = element_lame_parameters(kIncompressible);
  EXPECT_DOUBLE_EQ(dev.mu, full.mu);
  EXPECT_DOUBLE_EQ(dev.lambda, -2.0 * full.mu / 3.0);
  // The two parts add up to the isotropic law: kappa = lambda + 2 mu / 3.
  EXPECT_NEAR(bulk_modulus(kIncompressible), full.lambda + 2.0 * full.mu / 3.0, 1e-9 * full.lambda);
  const Material corotational{.poisson_ratio = 0.3};
  EXPECT_DOUBLE_EQ(element_lame_parameters(corotational).lambda,
                   lame_parameters(corotational).lambda);
}

TEST(NodalVolumeTerm, OnlyNearlyIncompressibleRegionsWidenTheFullPattern) {
  const FemModel corotational = free_box({.poisson_ratio = 0.45});
  const FemModel incompressible = free_box();
  EXPECT_TRUE(NodalVolumeTerm(corotational).empty());
  ASSERT_FALSE(NodalVolumeTerm(incompressible).empty());
  EXPECT_GT(incompressible.full_pattern().block_count(), corotational.pattern().block_count());
  // The assembled part keeps the tets' pattern; without the term the full pattern is it.
  EXPECT_EQ(incompressible.pattern().block_count(), corotational.pattern().block_count());
  EXPECT_EQ(&corotational.full_pattern(), &corotational.pattern());
  // Every node pair of a patch is in the full pattern: nodes 0 and 2, (0, 0, 0) and (2, 0, 0),
  // share no tet but both lie in the patch of node 1, (1, 0, 0).
  EXPECT_GE(incompressible.full_pattern().find(0, 2), 0);
  EXPECT_LT(incompressible.pattern().find(0, 2), 0);
}

TEST(NodalVolumeTerm, ARigidMotionGivesNoForce) {
  const FemModel model = free_box();
  ElementAssembly assembly(model);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3Xd x = (R * model.mesh().rest).colwise() + Eigen::Vector3d(0.3, -0.1, 0.2);
  const Eigen::Matrix3Xd v = Eigen::Matrix3Xd::Zero(3, model.node_count());
  assembly.run(x, &v, {});
  // The force scale of a 1 % volume change of one cell: kappa * 0.01 * cell face area.
  const double scale = bulk_modulus(kIncompressible) * 0.01 * 1e-4;
  EXPECT_LT(assembly.forces().cwiseAbs().maxCoeff(), 1e-9 * scale);
  for (double r : assembly.volume_term().volume_ratios()) EXPECT_NEAR(r, 1.0, 1e-12);
}

TEST(NodalVolumeTerm, AUniformDeformationPassesThePatchTest) {
  // x = F X with det F = 1.03: every node sees v / V0 = det F, so the pressure is one value and
  // the forces on interior nodes cancel; the boundary forces are the traction -p J F^-T N dA.
  const FemModel model = free_box();
  Eigen::Matrix3d F;
  F << 1.02, 0.01, 0.0, -0.02, 1.0, 0.015, 0.005, 0.0, 1.01;
  NodalVolumeTerm term(model);
  const Eigen::Matrix3Xd x = F * model.mesh().rest;
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, model.node_count());
  term.add_forces(x, nullptr, 0.0, 1.0, &f);
  for (double r : term.volume_ratios()) EXPECT_NEAR(r, F.determinant(), 1e-12);
  const double p = bulk_modulus(kIncompressible) * (F.determinant() - 1.0);
  double largest = 0;
  for (int n = 0; n < model.node_count(); ++n) {
    const Eigen::Vector3d X = model.mesh().rest.col(n);
    const bool interior = X.x() > 1e-9 && X.x() < 0.02 - 1e-9 && X.y() > 1e-9 &&
                          X.y() < 0.02 - 1e-9 && X.z() > 1e-9 && X.z() < 0.03 - 1e-9;
    if (interior) {
      EXPECT_LT(f.col(n).norm(), 1e-9 * std::abs(p) * 1e-4) << "node " << n;
    }
    largest = std::max(largest, f.col(n).norm());
  }
  EXPECT_GT(largest, 0.01 * std::abs(p) * 1e-4);  // the boundary does feel the pressure
  // Their sum is zero (a closed surface) and their moment too (the pressure is isotropic).
  EXPECT_LT(f.rowwise().sum().norm(), 1e-9 * largest);
}

TEST(NodalVolumeTerm, TheTangentIsTheDerivativeOfTheForce) {
  const FemModel model = free_box();
  NodalVolumeTerm term(model);
  const Eigen::Matrix3Xd x = perturbed(model, 1e-3);
  const Eigen::Matrix3Xd dx = direction(model, 3.1, 1.7);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, model.node_count());
  term.add_forces(x, nullptr, 0.0, 1.0, &f);
  BlockSparseMatrix K = model.full_pattern();
  term.update_tangent(1.0);
  term.add_blocks(K.values().data());
  term.add_pressure_stiffness(x, 1.0, K.values().data());
  Eigen::Matrix3Xd Kdx(3, model.node_count());
  K.multiply(dx.data(), Kdx.data());
  // Central differences: -(f(x + h dx) - f(x - h dx)) / 2h = K dx + O(h^2).
  const double h = 1e-7;
  Eigen::Matrix3Xd fp = Eigen::Matrix3Xd::Zero(3, model.node_count()), fm = fp;
  term.add_forces(x + h * dx, nullptr, 0.0, 1.0, &fp);
  term.add_forces(x - h * dx, nullptr, 0.0, 1.0, &fm);
  const Eigen::Matrix3Xd fd = -(fp - fm) / (2 * h);
  EXPECT_LT((fd - Kdx).norm(), 1e-6 * Kdx.norm());
  // Without the pressure part the tangent is only the volume part: measurably different here.
  BlockSparseMatrix K0 = model.full_pattern();
  term.add_forces(x, nullptr, 0.0, 1.0, &f);
  term.update_tangent(1.0);
  term.add_blocks(K0.values().data());
  Eigen::Matrix3Xd K0dx(3, model.node_count());
  K0.multiply(dx.data(), K0dx.data());
  EXPECT_GT((fd - K0dx).norm(), 1e-4 * Kdx.norm());
}

TEST(NodalVolumeTerm, TheForceIsMinusTheEnergyGradientAndDampingIsMinusCKv) {
  const FemModel model = free_box();
  NodalVolumeTerm term(model);
  const Eigen::Matrix3Xd x = perturbed(model, 1e-3);
  const Eigen::Matrix3Xd dx = direction(model, 2.3, -0.7);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, model.node_count());
  term.add_forces(x, nullptr, 0.0, 1.0, &f);
  const double h = 1e-7;
  const double dU = (term.energy(x + h * dx) - term.energy(x - h * dx)) / (2 * h);
  EXPECT_NEAR(-dU, (f.array() * dx.array()).sum(), 1e-6 * std::abs(dU));
  // With velocities v and c: the force gains -c K v, K the volume part of the tangent.
  const double c = 0.01;
  Eigen::Matrix3Xd fd = Eigen::Matrix3Xd::Zero(3, model.node_count());
  term.add_forces(x, &dx, c, 1.0, &fd);
  BlockSparseMatrix K = model.full_pattern();
  term.update_tangent(1.0);
  term.add_blocks(K.values().data());
  Eigen::Matrix3Xd Kv(3, model.node_count());
  K.multiply(dx.data(), Kv.data());
  EXPECT_LT((fd - f + c * Kv).norm(), 1e-9 * (c * Kv).norm());
}

// Two threads, each running its task on the caller's request (the halves at once).
class ThreadPairTasks final : public ParallelTasks {
 public:
  int threads() const override { return 2; }
  void run(int count, TaskRef task) override {
    std::thread other([&] { task(count - 1); });
    for (int i = 0; i + 1 < count; ++i) task(i);
    other.join();
  }
};

// The box held at its z = 0 face, under `gravity` (m/s^2).
FemModel held_box(const Eigen::Vector3d& gravity) {
  const TetMesh mesh = test::make_box_mesh(0.02, 0.02, 0.03, 2, 2, 3);
  std::vector<int> fixed;
  for (int n = 0; n < mesh.node_count(); ++n)
    if (mesh.rest(2, n) < 1e-9) fixed.push_back(n);
  return FemModel(mesh, {.muscle = kIncompressible}, fixed, {.gravity = gravity});
}

TEST(NodalVolumeTerm, TheMatrixFreeProductIsTheAssembledBlocksProduct) {
  // Fixed nodes drop out of the patches' products as they drop out of the blocks.
  const FemModel model = held_box(Eigen::Vector3d::Zero());
  NodalVolumeTerm term(model);
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, model.node_count());
  term.add_forces(perturbed(model, 1e-3), nullptr, 0.0, 1.0, &f);
  const double scale = 0.37;  // a step's h^2 + h beta, say
  term.update_tangent(scale);
  BlockSparseMatrix K = model.full_pattern();
  term.add_blocks(K.values().data());
  const int n = model.free_dof_count();
  Eigen::VectorXd x(n), blocks(n), matrix_free = Eigen::VectorXd::Constant(n, 0.5);
  for (int i = 0; i < n; ++i) x[i] = std::cos(1.3 * i + 0.2);
  K.multiply(x.data(), blocks.data());
  term.multiply_add(x.data(), matrix_free.data());  // adds to what y holds
  EXPECT_GT(blocks.norm(), 0.0);
  EXPECT_LT((matrix_free.array() - 0.5 - blocks.array()).matrix().norm(), 1e-12 * blocks.norm());
  // Two threads give the same bits.
  ThreadPairTasks two;
  NodalVolumeTerm threaded(model);
  threaded.set_tasks(two);
  Eigen::Matrix3Xd f2 = Eigen::Matrix3Xd::Zero(3, model.node_count());
  threaded.add_forces(perturbed(model, 1e-3), nullptr, 0.0, 1.0, &f2);
  threaded.update_tangent(scale);
  Eigen::VectorXd y2 = Eigen::VectorXd::Constant(n, 0.5);
  threaded.multiply_add(x.data(), y2.data());
  EXPECT_EQ(y2, matrix_free);
}

TEST(NodalVolumeTerm, AStepWithTheTangentMatrixFreeMatchesTheStepWithItAssembled) {
  // pcg-factor applies the volume tangent matrix-free; CHOLMOD factorises the full-pattern
  // system each step. Both solve the same system: 50 steps of a box bending under a sideways
  // 200 g agree to the CG tolerance.
  const FemModel model = held_box(Eigen::Vector3d(2000.0, 0.0, 0.0));
  ImplicitEulerStepper matrix_free(
      model, make_linear_solver(SolverKind::kPcgFactor, {.tolerance = 1e-10}));
  ImplicitEulerStepper assembled(model, make_linear_solver(SolverKind::kCholmod));
  FemState a = FemState::at_rest(model), b = a;
  const Eigen::Matrix3Xd none = Eigen::Matrix3Xd::Zero(3, model.node_count());
  constexpr double kStep = 1e-3;  // s
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(matrix_free.step(kStep, none, &a).ok);
    ASSERT_TRUE(assembled.step(kStep, none, &b).ok);
  }
  const double moved = (b.x - model.mesh().rest).norm();
  EXPECT_GT(moved, 1e-4);  // it did bend (m)
  EXPECT_LT((a.x - b.x).norm(), 1e-7 * moved);
}

}  // namespace
}  // namespace myofem
