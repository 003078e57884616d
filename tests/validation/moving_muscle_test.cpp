// The muscle moves: the paper muscle with its insertion driven along the line of action (or both
// ends turned about a joint), against the Hill force-velocity curve, the static passive
// force-length curve, a quick release and frame indifference.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fiber/hill_curves.hpp"
#include "fiber/hill_muscle_tendon.hpp"
#include "mesh/tet_mesh.hpp"
#include "sim/force_velocity_ramps.hpp"
#include "sim/paper_experiments.hpp"
#include "sim/paper_muscle.hpp"
#include "validation/paper_config.hpp"

namespace myofem {
namespace {

constexpr double kOptimalLength = 0.10;  // m: the paper's contractile length (10 x 1 cm)

SimulatorConfig moving_config() { return test::paper_config_without_gravity(0.001); }

MuscleDefinition driven_insertion() {
  MuscleDefinition d = make_paper_definition();
  d.attachments[1].kind = AttachmentKind::kTranslation;
  return d;
}

// Moves the insertion by `change` (m) from where it is, at a constant speed over `seconds`.
void move_to(MuscleSimulator& sim, double change, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / sim.config().step));
  const double from = sim.motion();
  for (int k = 1; k <= steps; ++k) {
    sim.set_motion(from + (change - from) * k / steps);
    ASSERT_TRUE(sim.step(0.0).report.ok);
  }
}

TEST(MovingMuscle, RampsAtFullActivationFollowTheForceVelocityCurveWithin5Percent) {
  // sim/force_velocity_ramps.hpp: the active part of the steady ramp force over the isometric
  // force at the end length (the passive solid's share at the same lengths and speed taken out
  // of both), against fv at the fibers' measured rate.
  const SimulatorConfig c = moving_config();
  const MuscleDefinition d = driven_insertion();
  for (double speed_lopt : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0}) {
    const ForceVelocityPoint r = force_velocity_ramp(d, c, speed_lopt, kOptimalLength);
    std::printf(
        "ramp %+.1f l_opt/s: MTU %+.4f m/s, fibers %+.3f l_opt/s, force %.1f N, isometric "
        "%.1f N: ratio %.4f, fv %.4f\n",
        speed_lopt, r.mtu_speed, r.fiber_rate, r.force, r.iso_force, r.force_ratio, r.curve);
    EXPECT_TRUE(r.ok);
    const double speed = speed_lopt * kOptimalLength;  // m/s
    EXPECT_NEAR(r.mtu_speed, speed, 1e-6 * std::abs(speed));
    // The stiff tendons pass nearly all of the unit's speed to the fibers.
    EXPECT_NEAR(r.fiber_rate, speed_lopt, 0.25 * std::abs(speed_lopt));
    EXPECT_NEAR(r.force_ratio, r.curve, 0.05 * r.curve) << speed_lopt << " l_opt/s";
  }
}

TEST(MovingMuscle, The1DHillUnitRampedTheSameWayFollowsTheCurve) {
  // The classical unit, moved as the 3D insertion is. Lengthening faster than the eccentric
  // plateau's rate (0.6 l_opt/s here) has no steady state in 1D, so only +0.5 lengthens.
  const SimulatorConfig c = moving_config();
  HillMuscleTendonParams p;
  p.hill = c.hill;
  for (double speed_lopt : {-2.0, -1.0, -0.5, 0.5}) {
    const ForceVelocityPoint r = force_velocity_ramp_1d(p, c.step, speed_lopt);
    std::printf("1D ramp %+.1f l_opt/s: fibers %+.3f l_opt/s, ratio %.4f, fv %.4f\n", speed_lopt,
                r.fiber_rate, r.force_ratio, r.curve);
    EXPECT_NEAR(r.mtu_speed, speed_lopt * p.optimal_length, 1e-9);
    // The unit did move: its fibers take most of its speed (0.91-0.95 of it), not none.
    EXPECT_NEAR(r.fiber_rate, speed_lopt, 0.1 * std::abs(speed_lopt));
    EXPECT_NEAR(r.force_ratio, r.curve, 0.05 * r.curve) << speed_lopt << " l_opt/s";
  }
}

TEST(MovingMuscle, ASlowPassiveStretchGivesFig5sStaticPassiveForceWithin2Percent) {
  // Stretched at 0.5 mm/s (0.005 l_opt/s) with no activation, through the muscle-tendon lengths
  // of Fig. 5's points 1.02 and 1.05 (myofemd paper: both ends moved apart, settled). The solid's
  // stiffness damping adds beta K v, beta (0.1 s) times the speed over the stretch: 1.1 % and
  // 0.5 % of the elastic force there.
  SimulatorConfig c = moving_config();
  c.step = 0.005;  // s: the biceps' live step; 22 s of stretch
  const MuscleDefinition d = driven_insertion();
  constexpr double kSpeed = 0.0005;  // m/s
  const std::vector<double> stretches = {1.02, 1.05};
  // Fig. 5's muscle has both ends fixed (a driven insertion would go back to its motion's pose).
  const std::vector<SettledPoint> fig5 =
      sweep_initial_length(make_paper_definition(), c, stretches, 0.0);
  MuscleSimulator slow(d, c);
  slow.set_activation_override(0.0);
  for (size_t i = 0; i < stretches.size(); ++i) {
    const double change = (stretches[i] - 1.0) * slow.rest_mtu_length();
    move_to(slow, change, (change - slow.motion()) / kSpeed);
    ASSERT_TRUE(fig5[i].settled);
    std::printf("passive stretch %.2f (+%.1f mm): moving %.2f N, Fig. 5 %.2f N\n", stretches[i],
                1e3 * change, slow.outputs().force, fig5[i].tendon_force);
    EXPECT_GT(fig5[i].tendon_force, 10.0);  // N: the stretched solid pulls back
    EXPECT_NEAR(slow.outputs().force, fig5[i].tendon_force, 0.02 * fig5[i].tendon_force)
        << stretches[i];
  }
}

TEST(MovingMuscle, AQuickReleaseDropsTheForceThenItRecovers) {
  // At full activation, isometric, the insertion moves 2 mm (2 % of l_opt) toward the origin in
  // one step: the tendons and fibers shorten at once, the force falls, and the fibers' shortening
  // (force-velocity) brings it back to the isometric force of the new length.
  SimulatorConfig c = moving_config();
  // A length step in one 1 ms step moves the insertion at 2 m/s: the paper's stiffness damping
  // (beta = 0.1 s) would meet it with 50 kN and buckle the tendons; a tenth of a millisecond
  // keeps the solid's own viscosity out of what this checks.
  c.fem.rayleigh_stiffness = 1e-4;
  const MuscleDefinition d = driven_insertion();
  constexpr double kRelease = -0.002;  // m
  MuscleSimulator sim(d, c);
  const double before = settle(sim, 1.0).tendon_force;
  sim.set_motion(kRelease);
  const double dropped = sim.step(0.0).force;
  double lowest = dropped;
  for (int k = 0; k < 20; ++k) lowest = std::min(lowest, sim.step(0.0).force);
  const double recovered = settle(sim, 1.0).tendon_force;
  MuscleSimulator held(d, c);
  move_to(held, kRelease, 0.2);
  const double isometric = settle(held, 1.0).tendon_force;
  std::printf(
      "quick release: %.1f N -> %.1f N (lowest %.1f), recovers to %.1f N (isometric there %.1f)\n",
      before, dropped, lowest, recovered, isometric);
  EXPECT_LT(lowest, 0.7 * before);
  EXPECT_NEAR(recovered, isometric, 0.01 * isometric);
  EXPECT_GT(recovered, 0.9 * before);
}

TEST(MovingMuscle, AJumpThatFailsTheStepRestartsTheMuscleAtItsNewLengthNotCrushed) {
  // The insertion 10 cm (45 % of the unit) toward the origin in one step, at 100 m/s, and held
  // there: the crushed unit buckles, and steps fail (inverted or diverged). Each is reported,
  // every state is finite, and each restart is the rest shape shortened to the motion's length:
  // no element inverted (the insertion's nodes alone at the pose would crush its elements, and
  // every step after would fail).
  const MuscleDefinition d = driven_insertion();
  MuscleSimulator sim(d, moving_config());
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim.step(0.5).report.ok);
  constexpr double kJump = -0.1;  // m
  sim.set_motion(kJump);
  int failed = 0, last_failed = -1, inverted_at_restart = 0;
  double volume_after_failure = 1;
  for (int k = 0; k < 200; ++k) {
    const MuscleOutputs& o = sim.step(0.5);
    ASSERT_TRUE(std::isfinite(o.force) && std::isfinite(o.volume_ratio)) << "step " << k;
    if (!o.report.ok) {
      ++failed;
      last_failed = k;
      volume_after_failure = o.volume_ratio;
      EXPECT_NEAR(o.mtu_length, sim.rest_mtu_length() + kJump, 1e-12) << "at the motion's pose";
      for (const Tet& t : sim.model().mesh().tets)
        inverted_at_restart += signed_volume(sim.state().x, t) <= 0;
    }
  }
  std::printf(
      "a 10 cm jump: %d failed steps in 200, the last %d steps after it; V/V0 %.3f at "
      "the restart\n",
      failed, last_failed, volume_after_failure);
  EXPECT_GE(failed, 1) << "45 % shorter is more than the paper muscle takes";
  EXPECT_LE(failed, 20) << "the restarts take: most steps succeed";
  EXPECT_EQ(inverted_at_restart, 0);
  EXPECT_LT(volume_after_failure, 0.6);  // restarted shortened along the axis, not yet bulged
  EXPECT_NEAR(sim.outputs().mtu_length, sim.rest_mtu_length() + kJump, 1e-12);
}

// Both attachments of the paper muscle turned about one joint axis (or the insertion alone),
// 0.6 rad in 1 s from rest to rest; the largest insertion reaction (N) on the way.
double largest_force_turning(bool both_ends, SimulatorConfig c) {
  MuscleDefinition d = make_paper_definition();
  for (size_t i = both_ends ? 0 : 1; i < 2; ++i) {
    d.attachments[i].kind = AttachmentKind::kRotation;
    d.attachments[i].joint_axis = Eigen::Vector3d::UnitX();
    d.attachments[i].joint_center = Eigen::Vector3d(0.0, 0.0, -0.05);
  }
  MuscleSimulator sim(d, c);
  sim.set_activation_override(0.0);
  double largest = 0;
  const int steps = static_cast<int>(std::lround(1.0 / c.step));
  for (int k = 1; k <= steps; ++k) {
    // theta = 0.6 (s - sin(2 pi s) / 2 pi), s = t / 1 s: no jerk at either end.
    const double s = static_cast<double>(k) / steps;
    sim.set_motion(0.6 * (s - std::sin(2 * M_PI * s) / (2 * M_PI)));
    const MuscleOutputs& out = sim.step(0.0);
    EXPECT_TRUE(out.report.ok);
    largest = std::max(largest, out.force_vector.norm());
  }
  return largest;
}

TEST(MovingMuscle, TurningBothEndsTogetherMakesNoForceButTheStepsOwnError) {
  // A rigid motion strains nothing: the corotational solid and the fibers are frame
  // indifferent. The step is not quite: x += h v moves each node along a chord, and a chord
  // velocity field (R_h - I) x / h has a symmetric part, a radial strain rate -h w^2 / 2, which
  // the stiffness damping (beta K v, and the step's own h K v) meets with a stress. So the
  // reaction of a turned muscle is that error alone: it vanishes as h (beta + h) -> 0, while
  // turning the insertion alone bends the muscle whatever the step.
  SimulatorConfig c = moving_config();
  c.step = 0.005;
  const double bent = largest_force_turning(false, c);
  const double coarse = largest_force_turning(true, c);  // h 5 ms, beta 0.1 s
  c.step = 0.001;
  const double fine = largest_force_turning(true, c);
  c.fem.rayleigh_stiffness = 0.0;
  const double undamped = largest_force_turning(true, c);
  std::printf(
      "turned 0.6 rad: insertion alone %.1f N; both ends %.2f N (h 5 ms), %.2f N (h 1 ms), "
      "%.3f N (h 1 ms, beta 0)\n",
      bent, coarse, fine, undamped);
  // h (beta + h): 0.525e-3 -> 0.101e-3 -> 1e-6 s^2.
  EXPECT_NEAR(coarse / fine, 0.525 / 0.101, 0.2 * 0.525 / 0.101);
  EXPECT_LT(undamped, 1.0);  // N, a thousandth of F0
  EXPECT_GT(bent, 100 * undamped);
}

}  // namespace
}  // namespace myofem
