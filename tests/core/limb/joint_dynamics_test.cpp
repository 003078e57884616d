// The free mode's joint alone: a pendulum swings with the period and amplitude the pendulum
// equation gives, keeps its energy, accelerates uniformly under a constant torque, and a body
// without inertia is refused.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "limb/joint_dynamics.hpp"

namespace myofem {
namespace {

constexpr double kG = 9.81;  // m/s^2

Hinge x_hinge() {
  Hinge h;
  h.name = "elbow";
  h.parent = "upper";
  h.child = "forearm";
  h.axis = Eigen::Vector3d::UnitX();
  h.centre = Eigen::Vector3d(0.01, 0.02, 0.03);
  return h;
}

// A forearm-like pendulum: 1.5 kg, its centre of mass 0.2 m below the axis at rest, 0.01 kg m^2
// about that centre.
BodyInertia forearm() {
  BodyInertia b;
  b.mass = 1.5;
  b.centre_of_mass = x_hinge().centre + Eigen::Vector3d(0, -0.2, 0);
  b.inertia_about_axis = 0.01 + 1.5 * 0.2 * 0.2;
  return b;
}

// The complete elliptic integral of the first kind, K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
double elliptic_k(double k) {
  double a = 1, b = std::sqrt(1 - k * k);
  for (int i = 0; i < 30; ++i) {
    const double m = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = m;
  }
  return M_PI / (2 * a);
}

struct Swing {
  double period = 0, amplitude_min = 1e9, amplitude_max = 0, energy_error = 0;
};

// Released at rest from `angle0`, `seconds` at step `h`: the mean period between turning points
// at the top (interpolated), the amplitudes there, the largest relative energy error.
Swing swing(double angle0, double h, double seconds) {
  JointDynamics joint(x_hinge(), forearm(), Eigen::Vector3d(0, -kG, 0));
  joint.set_state({angle0, 0});
  const double e0 = joint.energy();
  Swing s;
  std::vector<double> tops;
  double t = 0;
  for (long k = 0; k < std::lround(seconds / h); ++k) {
    const JointState before = joint.state();
    joint.step(h, 0.0);
    t += h;
    const JointState& now = joint.state();
    s.energy_error = std::max(s.energy_error, std::abs(joint.energy() - e0) / std::abs(e0));
    if (before.velocity > 0 && now.velocity <= 0) {  // a turning point on the positive side
      const double w = before.velocity / (before.velocity - now.velocity);
      tops.push_back(t - h + w * h);
      s.amplitude_min = std::min(s.amplitude_min, std::max(before.angle, now.angle));
      s.amplitude_max = std::max(s.amplitude_max, std::max(before.angle, now.angle));
    }
  }
  if (tops.size() >= 2) s.period = (tops.back() - tops.front()) / (tops.size() - 1);
  return s;
}

TEST(JointDynamics, APassiveSwingHasThePendulumsPeriodAndAmplitude) {
  const BodyInertia b = forearm();
  for (double angle0 : {0.1, 1.0, 2.0}) {
    // T = 4 sqrt(I / (m g d)) K(sin(theta0 / 2)), exact for any amplitude.
    const double exact = 4 * std::sqrt(b.inertia_about_axis / (b.mass * kG * 0.2)) *
                         elliptic_k(std::sin(angle0 / 2));
    for (double h : {0.001, 0.005}) {
      const Swing s = swing(angle0, h, 10.0);
      std::printf(
          "from %.1f rad, h %.0f ms: period %.5f s (exact %.5f, %+.4f %%), amplitude "
          "%.5f-%.5f rad, energy within %.1e\n",
          angle0, h * 1e3, s.period, exact, 100 * (s.period - exact) / exact, s.amplitude_min,
          s.amplitude_max, s.energy_error);
      EXPECT_NEAR(s.period, exact, 0.01 * exact);
      // The top of a swing falls between steps: within a step's travel there (h^2 alpha / 2).
      EXPECT_NEAR(s.amplitude_min, angle0, 0.01 * angle0);
      EXPECT_NEAR(s.amplitude_max, angle0, 0.01 * angle0);
    }
  }
}

TEST(JointDynamics, APassiveSwingKeepsItsEnergy) {
  // Velocity Verlet is symplectic: the energy error oscillates at O((h omega)^2) and does not
  // grow, here over 60 s (about 40 swings).
  const Swing fine = swing(1.0, 0.001, 60.0), coarse = swing(1.0, 0.005, 60.0);
  EXPECT_LT(fine.energy_error, 2e-5);
  EXPECT_LT(coarse.energy_error, 5e-4);
  EXPECT_NEAR(coarse.energy_error / fine.energy_error, 25.0, 5.0);  // second order
}

TEST(JointDynamics, AConstantTorqueWithoutGravityTurnsTheJointUniformlyFaster) {
  JointDynamics joint(x_hinge(), forearm(), Eigen::Vector3d::Zero());
  const double torque = 0.5, inertia = forearm().inertia_about_axis;  // N m, kg m^2: 0.9 rad
  for (int k = 0; k < 500; ++k) joint.step(0.001, torque);
  // Verlet is exact under a constant acceleration.
  EXPECT_NEAR(joint.state().angle, 0.5 * torque / inertia * 0.25, 1e-12);
  EXPECT_NEAR(joint.state().velocity, torque / inertia * 0.5, 1e-12);
}

TEST(JointDynamics, GravityPullsTheBodyDownTowardsItsRestPose) {
  const JointDynamics joint(x_hinge(), forearm(), Eigen::Vector3d(0, -kG, 0));
  EXPECT_NEAR(joint.gravity_torque(0.0), 0.0, 1e-15);  // hanging straight down
  // Turned +pi/2 about x the centre of mass is at +z of the axis: gravity turns it back.
  EXPECT_NEAR(joint.gravity_torque(M_PI / 2), -1.5 * kG * 0.2, 1e-12);
  EXPECT_NEAR(joint.gravity_torque(-M_PI / 2), 1.5 * kG * 0.2, 1e-12);
}

TEST(JointDynamics, TheRangeIsAHardStop) {
  Hinge h = x_hinge();
  h.min_angle = -0.5;
  h.max_angle = 0.5;
  JointDynamics joint(h, forearm(), Eigen::Vector3d::Zero());
  // 2 N m pushes it to the limit in about 0.19 s (theta = tau t^2 / 2 I), and keeps it there.
  for (int k = 0; k < 500; ++k) joint.step(0.001, 2.0);
  EXPECT_EQ(joint.state().angle, 0.5);
  EXPECT_EQ(joint.state().velocity, 0.0);
  EXPECT_TRUE(joint.at_limit());
  // Pushed back the other way, it leaves the limit at once.
  joint.step(0.001, -2.0);
  EXPECT_LT(joint.state().angle, 0.5);
  EXPECT_LT(joint.state().velocity, 0.0);
  EXPECT_FALSE(joint.at_limit());
  // A pendulum whose swing stays inside the range never touches it.
  JointDynamics swing(h, forearm(), Eigen::Vector3d(0, -kG, 0));
  swing.set_state({0.4, 0.0});
  bool touched = false;
  for (int k = 0; k < 3000; ++k) {
    swing.step(0.001, 0.0);
    touched = touched || swing.at_limit();
  }
  EXPECT_FALSE(touched);
}

TEST(JointDynamics, ABodyWithoutInertiaIsRefused) {
  BodyInertia none = forearm();
  none.inertia_about_axis = 0;
  try {
    JointDynamics joint(x_hinge(), none, Eigen::Vector3d(0, -kG, 0));
    FAIL() << "a body without inertia was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "hinge 'elbow': body 'forearm': 'inertia' must be > 0 (kg m^2 about the axis): a "
              "body with no inertia cannot turn freely");
  }
}

}  // namespace
}  // namespace myofem
