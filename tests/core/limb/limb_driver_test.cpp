// LimbDriver: two muscles on one hinge, an agonist and its antagonist, each on its EMG channel;
// the joint's torque is its muscles', and a driven joint held at its rest angle is the
// isometric one, bit for bit. The limb's refusals name what is wrong.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <vector>

#include "limb/limb_driver.hpp"
#include "runtime/step_threads.hpp"
#include "sim/paper_muscle.hpp"
#include "validation/paper_config.hpp"

namespace myofem {
namespace {

constexpr double kRateHz = 1000;  // the EMG stream's (Hz)

Eigen::Vector3d centroid(const Eigen::Matrix3Xd& x, const std::vector<int>& nodes) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int n : nodes) c += x.col(n);
  return c / static_cast<double>(nodes.size());
}

// The paper muscle with its insertion pinned (the diameter of its disc parallel to x, as in
// JointLoad's moment-arm test), moved by `offset` (m).
LimbMuscle paper_muscle_at(const std::string& name, const Eigen::Vector3d& offset, int channel,
                           double step_s) {
  LimbMuscle m;
  m.muscle = make_paper_definition();
  m.muscle.name = name;
  std::vector<int> pin;
  for (int n : m.muscle.insertion().nodes)
    if (std::abs(m.muscle.mesh.rest(1, n)) < 1e-9) pin.push_back(n);
  m.muscle.attachments[1].nodes = pin;
  m.muscle.mesh.rest.colwise() += offset;
  for (auto& line : m.muscle.fibers.lines)
    for (Eigen::Vector3d& p : line) p += offset;
  m.config = test::paper_config_without_gravity(step_s);
  m.body_of_attachment = {"upper", "lower"};
  m.emg_channel = channel;
  return m;
}

// An elbow of two paper muscles 60 mm apart, the hinge midway: the first flexes (its torque
// about +x is positive, by the sign of its moment arm), the second extends.
LimbDefinition two_muscle_limb(double step_s = 0.001) {
  LimbDefinition limb;
  limb.name = "elbow";
  limb.bodies = {"upper", "lower"};
  limb.muscles.push_back(paper_muscle_at("flexor", Eigen::Vector3d::Zero(), 0, step_s));
  limb.muscles.push_back(paper_muscle_at("extensor", Eigen::Vector3d(0, 0.06, 0), 1, step_s));
  const MuscleDefinition& m = limb.muscles.front().muscle;
  limb.hinge.name = "elbow";
  limb.hinge.parent = "upper";
  limb.hinge.child = "lower";
  limb.hinge.axis = Eigen::Vector3d::UnitX();
  limb.hinge.centre = centroid(m.mesh.rest, m.insertion().nodes) + Eigen::Vector3d(0, 0.03, -0.02);
  return limb;
}

// Runs `seconds` of a two-channel stream, each muscle fully active or relaxed; with `angle`,
// the joint angle (rad) of each EMG sample pushed with it, as a punctual stream brings them
// (MotionTrack takes no sample ahead of the step that needs it). Returns the last outputs.
JointOutputs run(LimbDriver& limb, double seconds, bool flexor_on, bool extensor_on,
                 const std::function<double(long)>& angle = nullptr) {
  limb.muscle(0).set_activation_override(flexor_on ? 1.0 : 0.0);
  limb.muscle(1).set_activation_override(extensor_on ? 1.0 : 0.0);
  limb.begin_timeline(0);
  if (angle) limb.angle().begin(0, kRateHz);
  JointOutputs out;
  const float sample[2] = {0.0f, 0.0f};
  for (long n = 0; n < std::lround(seconds * kRateHz); ++n) {
    if (angle) limb.angle().push(angle(n));
    limb.feed(sample);
    while (limb.step_due()) {
      out = limb.step();
      EXPECT_TRUE(out.ok);
    }
  }
  return out;
}

TEST(LimbDriver, TheNetTorqueIsItsMusclesAndOpposedMusclesCoContract) {
  LimbDriver limb(two_muscle_limb(), kRateHz, 2);
  const JointOutputs flexing = run(limb, 0.2, true, false);
  const double flexor = limb.load(0).torque, extensor = limb.load(1).torque;
  EXPECT_GT(flexor, 20.0);             // N m: ~900 N at 30 mm
  EXPECT_LT(std::abs(extensor), 0.5);  // relaxed
  EXPECT_EQ(flexing.net_torque, flexor + extensor);
  EXPECT_NEAR(flexing.co_contraction, 2 * std::abs(extensor) / (flexor + std::abs(extensor)),
              1e-15);

  LimbDriver both(two_muscle_limb(), kRateHz, 2);
  const JointOutputs cocontracting = run(both, 0.2, true, true);
  std::printf("flexor alone %.3f N m (co-contraction %.3f); both %.3f + %.3f = %.4f N m, %.4f\n",
              flexor, flexing.co_contraction, both.load(0).torque, both.load(1).torque,
              cocontracting.net_torque, cocontracting.co_contraction);
  EXPECT_LT(both.load(1).torque, -20.0);
  EXPECT_EQ(cocontracting.net_torque, both.load(0).torque + both.load(1).torque);
  // The same muscle 30 mm either side of the axis: their torques cancel but for the mesh's own
  // slight sideways pull, the same in both (0.2 N of 900 N, 20 mm below the insertions: the
  // net -0.007 N m measured).
  EXPECT_LT(std::abs(cocontracting.net_torque), 0.01 * both.load(0).torque);
  EXPECT_GT(cocontracting.co_contraction, 0.99);
}

TEST(LimbDriver, ADrivenJointHeldAtItsRestAngleIsTheIsometricRunBitForBit) {
  LimbDriver isometric(two_muscle_limb(), kRateHz, 2);
  const JointOutputs held = run(isometric, 0.1, true, true);
  LimbDriver driven(two_muscle_limb(), kRateHz, 2);
  // 0.25 rad throughout: the angle is relative to the first sample, so the joint holds.
  const JointOutputs angled = run(driven, 0.1, true, true, [](long) { return 0.25; });
  EXPECT_EQ(angled.net_torque, held.net_torque);
  EXPECT_EQ(angled.angle, 0.0);
  for (size_t k = 0; k < 2; ++k)
    EXPECT_EQ(driven.muscle(k).simulator().state().x, isometric.muscle(k).simulator().state().x);
}

TEST(LimbDriver, MusclesSteppedOnTwoThreadsGiveTheBitsOfOne) {
  LimbDriver one(two_muscle_limb(), kRateHz, 2);
  const JointOutputs a = run(one, 0.1, true, true, [](long n) { return 0.2 * n / 100.0; });
  LimbDriver two(two_muscle_limb(), kRateHz, 2);
  StepThreads threads(2);
  two.set_tasks(threads);
  const JointOutputs b = run(two, 0.1, true, true, [](long n) { return 0.2 * n / 100.0; });
  EXPECT_EQ(a.net_torque, b.net_torque);
  EXPECT_EQ(a.co_contraction, b.co_contraction);
  for (size_t k = 0; k < 2; ++k)
    EXPECT_EQ(one.muscle(k).simulator().state().x, two.muscle(k).simulator().state().x);
}

TEST(LimbDriver, ADrivenJointTurnsEveryMusclesInsertionTogether) {
  LimbDriver limb(two_muscle_limb(), kRateHz, 2);
  // 0.3 rad over 0.2 s, 1.5 rad/s.
  const JointOutputs out = run(limb, 0.2, false, false, [](long n) { return 0.3 * n / 200.0; });
  // The step ending at t takes the sample at t - dt (MotionTrack): that of sample 199.
  EXPECT_NEAR(out.angle, 0.3 * 199 / 200.0, 1e-12);
  EXPECT_NEAR(out.angular_velocity, 1.5, 1e-9);  // rad/s
  const LimbDefinition& d = limb.limb();
  for (size_t k = 0; k < 2; ++k) {
    const MuscleDefinition& m = limb.muscle(k).simulator().muscle();
    const Eigen::Vector3d rest = centroid(m.mesh.rest, m.insertion().nodes);
    const Eigen::Vector3d now = centroid(limb.muscle(k).simulator().state().x, m.insertion().nodes);
    EXPECT_NEAR((now - hinge_point(d.hinge, out.angle, rest)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((centroid(limb.muscle(k).simulator().state().x, m.origin().nodes) -
                 centroid(m.mesh.rest, m.origin().nodes))
                    .norm(),
                0.0, 1e-15);  // the origins hold
  }
}

TEST(LimbDriver, ADrivenAngleBeyondTheRangeIsHeldAtItsEndAndSaidSo) {
  LimbDefinition d = two_muscle_limb();
  d.hinge.max_angle = 0.1;  // rad
  LimbDriver limb(d, kRateHz, 2);
  // 0.3 rad over 0.2 s: past 0.1 rad after a third of it (a stream the offline run would refuse,
  // a live one brings).
  limb.muscle(0).set_activation_override(0.0);
  limb.muscle(1).set_activation_override(0.0);
  limb.begin_timeline(0);
  limb.angle().begin(0, kRateHz);
  const float sample[2] = {0.0f, 0.0f};
  long held = 0, free_steps = 0;
  for (long n = 0; n < 200; ++n) {
    limb.angle().push(0.3 * static_cast<double>(n) / 200.0);
    limb.feed(sample);
    while (limb.step_due()) {
      const JointOutputs& out = limb.step();
      EXPECT_TRUE(out.ok);
      EXPECT_LE(out.angle, 0.1);
      if (out.at_limit) {
        EXPECT_EQ(out.angle, 0.1);
        ++held;
      } else {
        EXPECT_LT(out.angle, 0.1);
        ++free_steps;
      }
    }
  }
  EXPECT_GT(held, 120);  // steps 67-199
  EXPECT_GT(free_steps, 60);
  // Every insertion stands where the range's end puts it.
  const MuscleDefinition& m = limb.muscle(0).simulator().muscle();
  EXPECT_NEAR((centroid(limb.muscle(0).simulator().state().x, m.insertion().nodes) -
               hinge_point(d.hinge, 0.1, centroid(m.mesh.rest, m.insertion().nodes)))
                  .norm(),
              0.0, 1e-12);
}

// Free: the forearm hanging (with a hand-held weight: 15 kg, its centre 0.3 m beyond the hinge,
// down being +z here, along the arm) released at the rest pose with the flexor fully active.
// The joint and the muscles are coupled staggered; at 1 ms and at 5 ms the swing settles where
// the flexor's torque holds the weight up (m g L sin(theta) = its ~27 N m at about 0.6 rad), and
// the two steps agree on where.
TEST(LimbDriver, AFreeForearmSettlesWhereItsFlexorHoldsTheWeight) {
  std::vector<double> settled;
  for (double h : {0.001, 0.005}) {
    const LimbDefinition d = two_muscle_limb(h);
    LimbDriver limb(d, kRateHz, 2);
    BodyInertia forearm;
    forearm.mass = 15;
    forearm.centre_of_mass = d.hinge.centre + Eigen::Vector3d(0, 0, 0.3);
    forearm.inertia_about_axis = 0.01 + 15 * 0.3 * 0.3;
    const Eigen::Vector3d gravity(0, 0, 9.81);
    limb.set_free(forearm, gravity);
    const JointOutputs out = run(limb, 4.0, true, false);
    const JointDynamics weight(d.hinge, forearm, gravity);
    const double held = weight.gravity_torque(out.angle);
    std::printf("h %.0f ms: settled at %.4f rad, %.2e rad/s; muscles %.3f N m, gravity %.3f N m\n",
                h * 1e3, out.angle, out.angular_velocity, out.net_torque, held);
    EXPECT_LT(std::abs(out.angular_velocity), 0.01);            // rad/s: at rest
    EXPECT_NEAR(out.net_torque, -held, 0.01 * std::abs(held));  // the torques balance
    EXPECT_LT(held, -15.0);                                     // and the weight pulls
    settled.push_back(out.angle);
  }
  EXPECT_NEAR(settled[0], settled[1], 0.01 * std::abs(settled[0]));
}

TEST(LimbDriver, ASavedFreeLimbResumesBitForBit) {
  const LimbDefinition d = two_muscle_limb();
  BodyInertia forearm;
  forearm.mass = 15;
  forearm.centre_of_mass = d.hinge.centre + Eigen::Vector3d(0, 0, 0.3);
  forearm.inertia_about_axis = 0.01 + 15 * 0.3 * 0.3;
  const Eigen::Vector3d gravity(0, 0, 9.81);
  LimbDriver first(d, kRateHz, 2);
  first.set_free(forearm, gravity);
  first.set_external_torque(1.5);
  first.muscle(0).set_activation_override(1.0);
  first.muscle(1).set_activation_override(0.2);
  first.begin_timeline(0);
  const float sample[2] = {0.0f, 0.0f};
  const auto steps = [&](LimbDriver& limb, int count) {
    for (int n = 0; n < count; ++n) {
      limb.feed(sample);
      while (limb.step_due()) ASSERT_TRUE(limb.step().ok);
    }
  };
  steps(first, 150);  // swinging: the joint moves and the muscles' torque changes
  const LimbState saved = first.save();
  EXPECT_GT(std::abs(saved.joint.velocity), 0.1);
  steps(first, 100);
  LimbDriver second(d, kRateHz, 2);
  second.set_free(forearm, gravity);
  second.restore(saved);
  steps(second, 100);
  EXPECT_EQ(second.outputs().angle, first.outputs().angle);
  EXPECT_EQ(second.outputs().net_torque, first.outputs().net_torque);
  for (size_t k = 0; k < 2; ++k)
    EXPECT_EQ(second.muscle(k).simulator().state().x, first.muscle(k).simulator().state().x);
  LimbDriver held(d, kRateHz, 2);
  EXPECT_THROW(held.restore(saved), std::invalid_argument);  // not free
}

TEST(LimbDriver, RefusesALimbThatDoesNotHoldTogetherNamingWhat) {
  const auto refused = [](LimbDefinition limb, int channels, const char* what) {
    try {
      validate_limb(limb, channels);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const LimbDefinition good = two_muscle_limb();
  EXPECT_NO_THROW(validate_limb(good, 2));
  LimbDefinition unknown_body = good;
  unknown_body.muscles[1].body_of_attachment[0] = "scapula";
  refused(unknown_body, 2, "attachment 'origin': body 'scapula' is not one of the limb's bodies");
  LimbDefinition two_clocks = good;
  two_clocks.muscles[1].config.step = 0.002;
  refused(two_clocks, 2, "a limb's muscles step on one clock");
  LimbDefinition zero_axis = good;
  zero_axis.hinge.axis.setZero();
  refused(zero_axis, 2, "'axis' must be a unit vector");
  LimbDefinition no_crossing = good;
  no_crossing.muscles[0].body_of_attachment = {"lower", "lower"};
  refused(no_crossing, 2, "it must cross the joint");
  refused(good, 1, "EMG channel 1: the stream has channels 0 to 0");
}

}  // namespace
}  // namespace myofem
