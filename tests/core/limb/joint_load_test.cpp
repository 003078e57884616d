// A limb's joint loads: an attachment's torque about a hinge and its moment arm, from the 3D
// reactions where they act; the co-contraction index; the hinge's checks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "limb/hinge.hpp"
#include "limb/joint_load.hpp"
#include "sim/muscle_simulator.hpp"
#include "sim/paper_muscle.hpp"
#include "validation/paper_config.hpp"

namespace myofem {
namespace {

Hinge skew_hinge() {
  Hinge h;
  h.name = "elbow";
  h.parent = "humerus";
  h.child = "forearm";
  h.axis = Eigen::Vector3d(1, 2, 2) / 3.0;
  h.centre = Eigen::Vector3d(0.1, -0.2, 0.3);
  return h;
}

TEST(JointLoad, AForceAlongALineHasTheLinesDistanceFromTheAxisAsMomentArm) {
  const Hinge h = skew_hinge();
  // A line normal to the axis, 37 mm from it: through centre + d w, along u (u, w, axis
  // orthonormal), with the force spread unevenly over five nodes on it.
  const Eigen::Vector3d u = h.axis.unitOrthogonal();
  const Eigen::Vector3d w = h.axis.cross(u);
  const double d = 0.037;
  Eigen::Matrix3Xd x(3, 5), reactions(3, 5);
  const double share[5] = {0.1, 0.3, 0.2, 0.25, 0.15};
  std::vector<int> nodes;
  for (int j = 0; j < 5; ++j) {
    x.col(j) = h.centre + d * w + (0.01 * j - 0.02) * u + 0.004 * j * h.axis;
    reactions.col(j) = -share[j] * 120.0 * u;  // 120 N on the body along u
    nodes.push_back(j);
  }
  const AttachmentLoad load = attachment_load(x, reactions, nodes, h);
  EXPECT_NEAR((load.force - 120.0 * u).norm(), 0.0, 1e-12);
  // (d w) x (F u) . axis = d F (w x u) . axis = -d F.
  EXPECT_NEAR(load.torque, -d * 120.0, 1e-12);
  EXPECT_NEAR(load.moment_arm, -d, 1e-14);
  // A component along the axis turns nothing: the torque stays, the arm is over the whole force.
  for (int j = 0; j < 5; ++j) reactions.col(j) -= share[j] * 50.0 * h.axis;
  const AttachmentLoad skewed = attachment_load(x, reactions, nodes, h);
  EXPECT_NEAR(skewed.torque, -d * 120.0, 1e-12);
  EXPECT_NEAR(skewed.moment_arm, -d * 120.0 / 130.0, 1e-14);
}

TEST(JointLoad, AForceThroughTheAxisOrWithoutMagnitudeTurnsNothing) {
  const Hinge h = skew_hinge();
  Eigen::Matrix3Xd x(3, 1), reactions(3, 1);
  x.col(0) = h.centre + 0.2 * h.axis;
  reactions.col(0) = Eigen::Vector3d(3, -4, 5);
  EXPECT_NEAR(attachment_load(x, reactions, {0}, h).torque, 0.0, 1e-14);
  reactions.setZero();
  const AttachmentLoad none = attachment_load(x, reactions, {0}, h);
  EXPECT_EQ(none.torque, 0.0);
  EXPECT_EQ(none.moment_arm, 0.0);
}

TEST(JointLoad, CoContractionIsTwiceTheSmallerSideOverBoth) {
  EXPECT_EQ(co_contraction_index({}), 0.0);
  EXPECT_EQ(co_contraction_index({12.0, 3.0}), 0.0);  // flexors alone
  EXPECT_DOUBLE_EQ(co_contraction_index({10.0, -10.0}), 1.0);
  EXPECT_DOUBLE_EQ(co_contraction_index({6.0, 2.0, -4.0}), 2.0 * 4.0 / 12.0);
}

TEST(Hinge, RefusesWhatIsNotAHingeNamingTheField) {
  const auto refused = [](Hinge h, const char* field) {
    try {
      validate_hinge(h);
      ADD_FAILURE() << "accepted a hinge with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  Hinge h = skew_hinge();
  EXPECT_NO_THROW(validate_hinge(h));
  Hinge zero_axis = h;
  zero_axis.axis.setZero();
  refused(zero_axis, "'axis'");
  Hinge same_body = h;
  same_body.child = same_body.parent;
  refused(same_body, "'child'");
  Hinge rest_out_of_range = h;
  rest_out_of_range.min_angle = 0.1;
  refused(rest_out_of_range, "range");
  Hinge nan_centre = h;
  nan_centre.centre.x() = std::nan("");
  refused(nan_centre, "'centre'");
}

TEST(Hinge, TurnsAPointAboutTheAxisThroughTheCentre) {
  const Hinge h = skew_hinge();
  const Eigen::Vector3d p(0.3, 0.1, -0.2);
  const Eigen::Vector3d q = hinge_point(h, 0.7, p);
  EXPECT_NEAR((q - h.centre).norm(), (p - h.centre).norm(), 1e-15);  // same radius
  EXPECT_NEAR((q - p).dot(h.axis), 0.0, 1e-15);                      // in the normal plane
  EXPECT_NEAR((hinge_point(h, -0.7, q) - p).norm(), 0.0, 1e-15);
}

Eigen::Vector3d centroid(const Eigen::Matrix3Xd& x, const std::vector<int>& nodes) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int n : nodes) c += x.col(n);
  return c / static_cast<double>(nodes.size());
}

// A hinge about x through `centre` (m), the insertion of `d` turning with its child.
Hinge insertion_on_x_hinge(const Eigen::Vector3d& centre, MuscleDefinition* d) {
  Hinge h;
  h.name = "hinge";
  h.parent = "upper";
  h.child = "lower";
  h.axis = Eigen::Vector3d::UnitX();
  h.centre = centre;
  d->attachments[1].kind = AttachmentKind::kRotation;
  d->attachments[1].joint_axis = h.axis;
  d->attachments[1].joint_center = h.centre;
  return h;
}

// The muscle fully active, turned to `angle` (rad) in 0.3 s without jerk, then held 0.2 s.
void hold_active_at(double angle, MuscleSimulator* sim) {
  sim->set_activation_override(1.0);
  for (int k = 1; k <= 500; ++k) {
    const double s = std::min(1.0, k / 300.0);
    sim->set_motion(angle * (s - std::sin(2 * M_PI * s) / (2 * M_PI)));
    ASSERT_TRUE(sim->step(1.0).report.ok) << "angle " << angle << " step " << k;
  }
}

// The paper's muscle across a hinge: its insertion turns with the child body about an axis
// 30 mm off the muscle's line, the muscle fully active and held at each angle from 0 to 1 rad.
// The moment arm from its 3D load against the perpendicular distance of the line through the
// two attachments' centroids from the axis, the textbook moment arm of a straight muscle: within
// 0.25 % (measured). With the whole tendon disc clamped instead of pinned, the hinge bends the
// tendon and the disc passes a couple to the bone: 26.8 mm against the line's 34.3 mm at 0.3 rad.
TEST(JointLoad, AStraightMuscleAcrossAHingeHasItsGeometricMomentArm) {
  MuscleDefinition d = make_paper_definition();
  // The insertion pinned: its disc's nodes on the diameter parallel to the axis, which carry
  // no couple about it (a whole disc, clamped, bends the tendon as the hinge turns it).
  std::vector<int> pin;
  for (int n : d.insertion().nodes)
    if (std::abs(d.mesh.rest(1, n) - 0.0) < 1e-9) pin.push_back(n);
  ASSERT_EQ(pin.size(), 11u);
  d.attachments[1].nodes = pin;
  const Eigen::Vector3d insertion = centroid(d.mesh.rest, d.insertion().nodes);
  const Hinge h = insertion_on_x_hinge(insertion + Eigen::Vector3d(0, 0.03, -0.02), &d);  // m
  const SimulatorConfig c = test::paper_config_without_gravity(0.001);
  const int insertion_column = d.fixed_column(1);
  for (double angle : {0.0, 0.3, 0.6, 1.0}) {
    MuscleSimulator sim(d, c);
    hold_active_at(angle, &sim);
    if (HasFatalFailure()) return;
    const Eigen::Matrix3Xd& x = sim.state().x;
    const AttachmentLoad load =
        attachment_load(x, sim.reactions().middleCols(insertion_column, d.insertion().nodes.size()),
                        d.insertion().nodes, h);
    const Eigen::Vector3d a = centroid(x, d.origin().nodes), b = centroid(x, d.insertion().nodes);
    const Eigen::Vector3d line = (b - a).normalized();
    const double geometric = -(h.centre - a).dot(h.axis.cross(line).normalized());
    std::printf(
        "angle %.1f rad: force %.1f N, torque %.3f N m, moment arm %.3f mm, the line's %.3f mm "
        "(%.2f %%), force off the line %.2f deg\n",
        angle, load.force.norm(), load.torque, 1e3 * load.moment_arm, 1e3 * geometric,
        100 * (load.moment_arm - geometric) / geometric,
        std::acos(std::min(1.0, std::abs(load.force.normalized().dot(line)))) * 180 / M_PI);
    EXPECT_GT(load.force.norm(), 400.0);  // N: the active muscle pulls (F0 about 1 kN)
    EXPECT_NEAR(load.moment_arm, geometric, 0.01 * std::abs(geometric)) << "angle " << angle;
  }
}

// The paper's muscle with a free tendon to a point on the child, 40 mm on from its insertion
// disc: the tendon's line from the disc to that point, not the belly's, sets the moment arm.
// The moment arm from the tendon's 3D pull at its anchor against the perpendicular distance from
// the axis of the line from the disc's centroid to the anchor, the muscle fully active and held
// at each angle.
TEST(JointLoad, AFreeTendonsLineSetsTheMomentArm) {
  MuscleDefinition d = make_paper_definition();
  const Eigen::Vector3d disc = centroid(d.mesh.rest, d.insertion().nodes);
  // The axis 30 mm off the muscle's line (m).
  const Hinge h = insertion_on_x_hinge(disc + Eigen::Vector3d(0, 0.03, 0.02), &d);
  d.attachments[1].tendon = {.stiffness = 2e5, .anchor = disc + 0.04 * d.line_of_action};
  const SimulatorConfig c = test::paper_config_without_gravity(0.001);
  for (double angle : {0.0, 0.4, 0.8}) {
    MuscleSimulator sim(d, c);
    hold_active_at(angle, &sim);
    if (HasFatalFailure()) return;
    const Eigen::Vector3d anchor = sim.tendon()->anchor();
    const AttachmentLoad load = tendon_load(*sim.tendon(), sim.state().x, h);
    const Eigen::Vector3d end = centroid(sim.state().x, d.insertion().nodes);
    const Eigen::Vector3d line = (anchor - end).normalized();
    const double geometric = -(h.centre - end).dot(h.axis.cross(line).normalized());
    std::printf(
        "angle %.1f rad: force %.1f N, torque %.3f N m, moment arm %.3f mm, the line's "
        "%.3f mm (%.2f %%)\n",
        angle, load.force.norm(), load.torque, 1e3 * load.moment_arm, 1e3 * geometric,
        100 * (load.moment_arm - geometric) / geometric);
    EXPECT_GT(load.force.norm(), 400.0);  // N
    EXPECT_NEAR(load.moment_arm, geometric, 0.01 * std::abs(geometric)) << "angle " << angle;
  }
}

}  // namespace
}  // namespace myofem
