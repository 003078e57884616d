// A free tendon (sim/free_tendon.hpp): its tangent is the derivative of its force, it carries
// the belly's pull in series (stretched by force / stiffness), and a joint that shortens the
// unit slackens it instead of crushing the belly.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "sim/free_tendon.hpp"
#include "sim/muscle_simulator.hpp"
#include "sim/paper_muscle.hpp"
#include "validation/paper_config.hpp"

namespace myofem {
namespace {

Eigen::Vector3d centroid(const Eigen::Matrix3Xd& x, const std::vector<int>& nodes) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int n : nodes) c += x.col(n);
  return c / static_cast<double>(nodes.size());
}

// The paper's muscle with its insertion disc tied to a point `length` (m) on along its axis.
MuscleDefinition tied_paper_muscle(double length, double stiffness) {
  MuscleDefinition d = make_paper_definition();
  const Eigen::Vector3d end = centroid(d.mesh.rest, d.insertion().nodes);
  d.attachments[1].tendon = {.stiffness = stiffness, .anchor = end + length * d.line_of_action};
  return d;
}

TEST(FreeTendon, ItsTangentIsTheDerivativeOfItsForce) {
  const MuscleDefinition d = tied_paper_muscle(0.05, 2e5);
  const FemModel model(d.mesh, d.tet_materials(), d.fixed_nodes());
  FreeTendon tendon(model, d.insertion().nodes, d.insertion().tendon.anchor, 2e5);
  tendon.set_anchor(d.insertion().tendon.anchor + Eigen::Vector3d(0.004, -0.002, 0.01));  // taut
  Eigen::Matrix3Xd x = d.mesh.rest;
  const Eigen::Matrix3Xd v = Eigen::Matrix3Xd::Zero(3, x.cols());
  BlockSparseMatrix K = model.pattern();
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, x.cols());
  tendon.contribute(x, v, {.force = 1.0, .k = 1.0}, &f, &K);
  double worst = 0, scale = 0;
  for (int n : d.insertion().nodes) {
    const auto block = K.block(model.node_pair_slot(n, n) >> 1);
    for (int j = 0; j < 3; ++j) {
      const double e = 1e-7;  // m
      Eigen::Matrix3Xd plus = Eigen::Matrix3Xd::Zero(3, x.cols()), minus = plus;
      x(j, n) += e;
      tendon.contribute(x, v, {.force = 1.0}, &plus, nullptr);
      x(j, n) -= 2 * e;
      tendon.contribute(x, v, {.force = 1.0}, &minus, nullptr);
      x(j, n) += e;
      const Eigen::Vector3d numeric = -(plus.col(n) - minus.col(n)) / (2 * e);  // -df/dx_j
      worst = std::max(worst, (numeric - block.col(j)).norm());
      scale = std::max(scale, block.col(j).norm());
    }
  }
  EXPECT_GT(scale, 1e3);  // N/m: the springs are taut
  EXPECT_LT(worst, 1e-6 * scale) << "largest tangent error " << worst << " N/m";
  EXPECT_NEAR((tendon.force_on_muscle(x) - f.rowwise().sum()).norm(), 0.0, 1e-9);
}

TEST(FreeTendon, InSeriesWithTheActiveBellyItStretchesByTheForceOverItsStiffness) {
  const double k = 2e5;  // N/m
  const MuscleDefinition d = tied_paper_muscle(0.05, k);
  MuscleSimulator sim(d, test::paper_config_without_gravity(0.001));
  ASSERT_NE(sim.tendon(), nullptr);
  sim.set_activation_override(1.0);
  for (int s = 0; s < 600; ++s) ASSERT_TRUE(sim.step(1.0).report.ok) << "step " << s;
  const MuscleOutputs& o = sim.outputs();
  // The tendon's stretch: its end's centroid from the anchor, against the rest 50 mm.
  const double stretch =
      (sim.tendon()->anchor() - centroid(sim.state().x, d.insertion().nodes)).norm() - 0.05;
  std::printf("tendon force %.1f N, stretch %.4f mm (F / k %.4f mm)\n", o.force, 1e3 * stretch,
              1e3 * o.force / k);
  EXPECT_GT(o.force, 300.0);  // N: the active muscle pulls (F0 about 1 kN)
  EXPECT_NEAR(stretch, o.force / k, 0.01 * o.force / k);
  // The pull is along the axis, as the belly's: the strands are parallel to it.
  EXPECT_LT(o.force_vector.cross(d.line_of_action).norm(), 1e-3 * o.force);
}

TEST(FreeTendon, AJointThatShortensTheUnitSlackensItAndLeavesTheBellyUncrushed) {
  // The anchor driven 30 mm toward the origin over 0.1 s: far past the tendon's slack.
  MuscleDefinition d = tied_paper_muscle(0.05, 2e5);
  d.attachments[1].kind = AttachmentKind::kTranslation;
  MuscleSimulator sim(d, test::paper_config_without_gravity(0.001));
  for (int s = 1; s <= 200; ++s) {
    sim.set_motion(-0.03 * std::min(1.0, s / 100.0));
    ASSERT_TRUE(sim.step(0.0).report.ok) << "step " << s;
  }
  EXPECT_EQ(sim.outputs().force, 0.0);  // slack: no pull at all
  EXPECT_NEAR(sim.outputs().volume_ratio, 1.0, 1e-3);
  EXPECT_NEAR(sim.outputs().mtu_length, sim.rest_mtu_length() - 0.03, 1e-9);  // to the anchor
}

TEST(FreeTendon, ARestoredMuscleRepeatsItsStepsBitForBitWithItsTendonWhereItWas) {
  // Driven: the tendon's point moves, so restore() must put it back at the saved motion's pose.
  MuscleDefinition d = tied_paper_muscle(0.05, 2e5);
  d.attachments[1].kind = AttachmentKind::kTranslation;
  MuscleSimulator sim(d, test::paper_config_without_gravity(0.001));
  const auto run = [&](int from, int steps, std::vector<double>* forces) {
    for (int s = from; s < from + steps; ++s) {
      sim.set_motion(0.004 * std::sin(s * 0.02));  // m
      forces->push_back(sim.step(0.6).force);
    }
  };
  std::vector<double> first, again;
  run(0, 60, &first);
  const SimulatorState saved = sim.save();
  const Eigen::Vector3d anchor = sim.tendon()->anchor();
  first.clear();
  run(60, 60, &first);
  sim.restore(saved);
  EXPECT_EQ(sim.tendon()->anchor(), anchor);
  run(60, 60, &again);
  EXPECT_EQ(first, again);
  EXPECT_GT(first.back(), 100.0);  // N: the tendon pulls
}

TEST(FreeTendon, RefusesATendonItCannotBuild) {
  const MuscleDefinition ok = tied_paper_muscle(0.05, 2e5);
  const auto refused = [](MuscleDefinition d, const std::string& says) {
    try {
      validate_attachments(d);
      ADD_FAILURE() << "accepted; expected: " << says;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  MuscleDefinition origin = ok;
  origin.attachments[0].tendon = origin.attachments[1].tendon;
  refused(origin, "only the insertion takes a tendon");
  MuscleDefinition on_node = ok;
  on_node.attachments[1].tendon.anchor = centroid(on_node.mesh.rest, on_node.insertion().nodes);
  refused(on_node, "the anchor lies on the attachment's centroid");
  MuscleDefinition nan = ok;
  nan.attachments[1].tendon.stiffness = std::nan("");
  refused(nan, "accepted > 0");
}

}  // namespace
}  // namespace myofem
