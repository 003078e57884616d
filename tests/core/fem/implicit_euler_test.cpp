#include "fem/integrate/implicit_euler.hpp"

#include <gtest/gtest.h>

#include "fem/integrate/static_solver.hpp"
#include "sim/paper_muscle.hpp"
#include "support/box_mesh.hpp"

namespace myofem {
namespace {

Eigen::Matrix3Xd contraction_load(const PaperMuscle& p, const Eigen::Matrix3Xd& x, double f) {
  Eigen::Matrix3Xd ext(3, x.cols());
  set_junction_pulls(p, x, f, &ext);
  return ext;
}

double kinetic_energy(const FemModel& model, const FemState& s) {
  double k = 0;
  for (int n = 0; n < model.node_count(); ++n)
    k += 0.5 * model.node_mass()[n] * s.v.col(n).squaredNorm();
  return k;
}

TEST(ImplicitEuler, DampedFreeVibrationNeverGainsEnergy) {
  // A cantilever released from a bent static shape, no gravity: kinetic + elastic energy must
  // never grow (backward Euler and Rayleigh damping only dissipate).
  const TetMesh mesh = test::make_box_mesh(0.02, 0.02, 0.1, 2, 2, 10);
  for (RotationMethod rot : {RotationMethod::kQr, RotationMethod::kPolar}) {
    for (double h : {1e-3, 0.02}) {
      const FemModel model(mesh, {.muscle = {.youngs_modulus = 1e5}},
                           test::nodes_where(mesh, 2, 0.0),
                           {.rotation = rot,
                            .rayleigh_mass = 0.1,
                            .rayleigh_stiffness = 0.001,
                            .gravity = Eigen::Vector3d::Zero()});
      FemState s = FemState::at_rest(model);
      Eigen::Matrix3Xd tip = Eigen::Matrix3Xd::Zero(3, mesh.node_count());
      for (int n : test::nodes_where(mesh, 2, 0.1)) tip(0, n) = 0.01;
      // Any bent shape will do as the initial condition: no need for a tight equilibrium.
      StaticSolver statics(model, make_linear_solver(SolverKind::kCholmod), {.tolerance = 1e-5});
      const StaticReport sr = statics.solve(tip, &s);
      ASSERT_TRUE(sr.converged) << sr.relative_residual << " after " << sr.iterations;
      ASSERT_GT((s.x - mesh.rest).cwiseAbs().maxCoeff(), 0.005);  // visibly bent: 5% of the length

      // The once-linearised step leaves out the rotation's derivative from its tangent; at
      // h = 20 ms and this beam's large rotations it can gain energy (about 5% on the first
      // step with the polar element). Converged backward Euler (Newton) minimises the
      // incremental potential and cannot.
      ImplicitEulerStepper stepper(
          model, make_linear_solver(SolverKind::kCholmod),
          {.newton_iterations = h > 0.01 ? 30 : 0, .newton_tolerance = 1e-10});
      ElementAssembly energy(model);
      const Eigen::Matrix3Xd none = Eigen::Matrix3Xd::Zero(3, mesh.node_count());
      double e_prev = energy.elastic_energy(s.x);
      const double e0 = e_prev;
      for (int k = 0; k < 300; ++k) {
        ASSERT_TRUE(stepper.step(h, none, &s).ok);
        const double e = energy.elastic_energy(s.x) + kinetic_energy(model, s);
        ASSERT_TRUE(std::isfinite(e));
        ASSERT_LE(e, e_prev * (1 + 1e-9) + 1e-15 * e0)
            << "step " << k << " h " << h << " rotation " << int(rot);
        e_prev = e;
      }
      EXPECT_LT(e_prev, 0.9 * e0);
    }
  }
}

TEST(ImplicitEuler, LargeStepsStayStableOnThePaperMuscle) {
  PaperMuscle p = make_paper_muscle();
  ImplicitEulerStepper stepper(*p.model, make_linear_solver(SolverKind::kPcgFactor));
  FemState s = FemState::at_rest(*p.model);
  for (int k = 0; k < 50; ++k) {
    // Full contraction switched on and off every 5 steps (0.1 s).
    const double f = (k / 5) % 2 == 0 ? 1000.0 : 0.0;
    const StepReport r = stepper.step(0.02, contraction_load(p, s.x, f), &s);
    ASSERT_TRUE(r.ok) << "step " << k;
    ASSERT_LT(r.solve.relative_residual, 1e-6);
  }
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_LT((s.x - p.model->mesh().rest).cwiseAbs().maxCoeff(), 0.05);
}

TEST(ImplicitEuler, ReactionsAtBothEndsAgreeAtEquilibrium) {
  PaperMuscle p = make_paper_muscle();
  const FemModel& model = *p.model;
  // Static equilibrium under gravity and a 500 N contraction (dead load, directions at rest).
  StaticSolver statics(model, make_linear_solver(SolverKind::kCholmod));
  FemState s = FemState::at_rest(model);
  const Eigen::Matrix3Xd load = contraction_load(p, s.x, 500.0);
  const StaticReport sr = statics.solve(load, &s);
  ASSERT_TRUE(sr.converged) << sr.relative_residual;
  EXPECT_LT(sr.iterations, 30);
  const Eigen::Vector3d prox = statics.reaction_sum(p.proximal_end);
  const Eigen::Vector3d dist = statics.reaction_sum(p.distal_end);
  EXPECT_GT(dist.z(), 100.0);  // the tendon pulls: the support holds it back along +z
  EXPECT_NEAR(dist.z(), -prox.z(), 1e-6 * dist.z());
  // Vertical: the supports carry the weight.
  const double weight = model.node_mass().sum() * 9.81;
  EXPECT_NEAR(prox.y() + dist.y(), weight, 1e-6 * weight);

  // The dynamic stepper, run long enough, settles to the same reactions.
  ImplicitEulerStepper stepper(model, make_linear_solver(SolverKind::kPcgFactor));
  FemState d = FemState::at_rest(model);
  for (int k = 0; k < 600; ++k) ASSERT_TRUE(stepper.step(0.005, load, &d).ok);
  EXPECT_NEAR(stepper.reaction_sum(p.distal_end).z(), dist.z(), 1e-3 * dist.z());
  EXPECT_NEAR(stepper.reaction_sum(p.proximal_end).z(), prox.z(), 1e-3 * dist.z());
}

TEST(ImplicitEuler, NewtonIterationsSolveTheNonlinearStep) {
  // With Newton iterations the step satisfies M (v' - v) = h f(x + h v', v') to tolerance; the
  // once-linearised step leaves a residual.
  PaperMuscle p = make_paper_muscle(1, {.rotation = RotationMethod::kPolar});
  const FemModel& model = *p.model;
  auto residual = [&](int newton) {
    ImplicitEulerStepper stepper(model, make_linear_solver(SolverKind::kCholmod),
                                 {.newton_iterations = newton, .newton_tolerance = 1e-12});
    FemState s = FemState::at_rest(model);
    const Eigen::Matrix3Xd load = contraction_load(p, s.x, 1000.0);
    const StepReport r = stepper.step(0.02, load, &s);
    EXPECT_TRUE(r.ok);
    // Check the step equation at the result with a fresh assembly.
    ElementAssembly a(model);
    const double h = 0.02;
    a.run(s.x, &s.v,
          {.damping = model.options().rayleigh_stiffness,
           .force = h,
           .assemble = false,
           .mass = 0,
           .stiffness = 0});
    a.subtract_mass_times(s.v, h * model.options().rayleigh_mass + 1.0);
    double g = 0, scale = 0;
    for (int n : model.free_nodes()) {
      const Eigen::Vector3d f =
          a.forces().col(n) + h * (load.col(n) + model.gravity_forces().col(n));
      g += f.squaredNorm();
      scale += (h * load.col(n)).squaredNorm();
    }
    return std::sqrt(g / scale);
  };
  const double once = residual(0), newton = residual(8);
  EXPECT_LT(newton, 1e-6);
  EXPECT_LT(newton, 1e-2 * once);
}

}  // namespace
}  // namespace myofem
