// The real-time rule (docs/design.md), proved: the step loop never touches the heap.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fem/integrate/implicit_euler.hpp"
#include "runtime/step_threads.hpp"
#include "sim/muscle_simulator.hpp"
#include "sim/paper_muscle.hpp"
#include "support/malloc_counter.hpp"

namespace myofem {
namespace {

TEST(StepAllocation, CounterSeesAllocations) {
  test::MallocCounter counter;
  std::vector<double>* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(counter.count(), 2);
}

long allocations_over_steps(SolverKind kind, int steps) {
  PaperMuscle p = make_paper_muscle();
  ImplicitEulerStepper stepper(*p.model, make_linear_solver(kind));
  FemState s = FemState::at_rest(*p.model);
  Eigen::Matrix3Xd ext = Eigen::Matrix3Xd::Zero(3, p.model->node_count());
  const FusiformMuscle& m = p.muscle;
  auto step = [&](int k) {
    const double f = 500.0 * (1 - std::cos(0.01 * k));
    for (int i = 0; i < m.points_per_section; ++i) {
      ext(2, m.node(m.first_belly_section, i)) = f / m.points_per_section;
      ext(2, m.node(m.last_belly_section, i)) = -f / m.points_per_section;
    }
    return stepper.step(1e-3, ext, &s).ok;
  };
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(step(k));  // first factorisation, lazy buffers
  test::MallocCounter counter;
  bool ok = true;
  for (int k = 5; k < 5 + steps; ++k) ok = step(k) && ok;
  const long n = counter.count();
  EXPECT_TRUE(ok);
  return n;
}

TEST(StepAllocation, ThousandStepsWithFactorPreconditionedCgAllocateNothing) {
  EXPECT_EQ(allocations_over_steps(SolverKind::kPcgFactor, 1000), 0);
}

TEST(StepAllocation, TwoLevelCgAllocatesNothing) {
  // Its refreshes (the Galerkin product and the coarse factor) run inline here.
  EXPECT_EQ(allocations_over_steps(SolverKind::kPcgTwoLevel, 300), 0);
}

TEST(StepAllocation, RefactoringEveryStepAllocatesNothing) {
  EXPECT_EQ(allocations_over_steps(SolverKind::kCholmod, 20), 0);
}

TEST(StepAllocation, MuscleSimulatorStepWithFibersAllocatesNothing) {
  MuscleSimulator sim(make_paper_definition(), {});
  for (int k = 0; k < 5; ++k) sim.step(0.5);
  test::MallocCounter counter;
  for (int k = 0; k < 300; ++k) sim.step(k % 100 < 50 ? 1.0 : 0.0);
  EXPECT_EQ(counter.count(), 0);
}

// The nearly incompressible muscle: the nodal volume term's pass and its patch-wide tangent.
TEST(StepAllocation, NearlyIncompressibleMuscleStepAllocatesNothing) {
  RegionMaterials materials = paper_materials();
  materials.muscle.model = MaterialModel::kNearlyIncompressible;
  materials.muscle.poisson_ratio = 0.4995;
  MuscleSimulator sim(make_paper_definition(1, materials), {});
  for (int k = 0; k < 5; ++k) sim.step(0.5);
  test::MallocCounter counter;
  for (int k = 0; k < 300; ++k) sim.step(k % 100 < 50 ? 1.0 : 0.0);
  EXPECT_EQ(counter.count(), 0);
}

// Driven attachments: the insertion moved along the line of action, the origin turned.
TEST(StepAllocation, AMovingMuscleStepAllocatesNothing) {
  MuscleDefinition d = make_paper_definition();
  d.attachments[0].kind = AttachmentKind::kRotation;
  d.attachments[1].kind = AttachmentKind::kTranslation;
  MuscleSimulator sim(d, {});
  for (int k = 0; k < 5; ++k) sim.step(0.5);
  test::MallocCounter counter;
  for (int k = 0; k < 300; ++k) {
    sim.set_motion(1e-5 * k);  // m of length and rad of angle
    sim.step(k % 100 < 50 ? 1.0 : 0.0);
  }
  EXPECT_EQ(counter.count(), 0);
}

// A free tendon (sim/free_tendon.hpp) on a driven insertion: the strands in the implicit step
// beside the fibers, their pull read after it.
TEST(StepAllocation, AMuscleWithAFreeTendonStepAllocatesNothing) {
  MuscleDefinition d = make_paper_definition();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  for (int n : d.insertion().nodes) end += d.mesh.rest.col(n) / d.insertion().nodes.size();
  d.attachments[1].tendon = {.stiffness = 2e5, .anchor = end + 0.05 * d.line_of_action};
  d.attachments[1].kind = AttachmentKind::kTranslation;
  MuscleSimulator sim(d, {});
  for (int k = 0; k < 5; ++k) sim.step(0.5);
  test::MallocCounter counter;
  for (int k = 0; k < 300; ++k) {
    sim.set_motion(-1e-5 * k);  // m: the tendon taut, then slack
    sim.step(k % 100 < 50 ? 1.0 : 0.0);
  }
  EXPECT_EQ(counter.count(), 0);
}

// pcg-two-level through the simulator: the deferred refresh's snapshot and its Galerkin product.
TEST(StepAllocation, MuscleSimulatorStepWithTheTwoLevelSolverAllocatesNothing) {
  SimulatorConfig config;
  config.solver = SolverKind::kPcgTwoLevel;
  config.pcg.two_level.refresh_growth = 1;  // refresh whenever a solve needs more than the first
  MuscleSimulator sim(make_paper_definition(), config);
  for (int k = 0; k < 5; ++k) sim.step(0.5);
  const long refreshes = sim.background().counts().refreshes;
  test::MallocCounter counter;
  for (int k = 0; k < 300; ++k) sim.step(k % 100 < 50 ? 1.0 : 0.0);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(sim.background().counts().refreshes, refreshes);  // the refresh path ran
}

// Two threads: neither the caller nor the worker touches the heap in a step.
TEST(StepAllocation, MuscleSimulatorStepOnTwoThreadsAllocatesNothing) {
  StepThreads threads(2);
  MuscleSimulator sim(make_paper_definition(), {});
  sim.set_tasks(threads);
  for (int k = 0; k < 5; ++k) sim.step(0.5);
  test::MallocCounter counter(test::MallocCounter::kAllThreads);
  for (int k = 0; k < 300; ++k) sim.step(k % 100 < 50 ? 1.0 : 0.0);
  EXPECT_EQ(counter.count(), 0);
}

// The daemon's RESET command runs in its step loop: the reset and the steps after it (which
// start from the pinned rest preconditioner) must not allocate either.
TEST(StepAllocation, MuscleSimulatorResetAndTheStepsAfterItAllocateNothing) {
  MuscleSimulator sim(make_paper_definition(), {});
  for (int k = 0; k < 100; ++k) sim.step(k % 50 < 25 ? 1.0 : 0.0);
  test::MallocCounter counter;
  sim.reset();
  for (int k = 0; k < 100; ++k) sim.step(k % 50 < 25 ? 1.0 : 0.0);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace myofem
