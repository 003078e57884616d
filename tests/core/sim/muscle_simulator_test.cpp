#include "sim/muscle_simulator.hpp"
#include "sim/paper_muscle.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "fem/solve/pcg_solver.hpp"

#include "sim/paper_experiments.hpp"

namespace myofem {
namespace {

TEST(MuscleSimulator, IsometricContractionPullsOnTheTendonsAndSwellsTheBelly) {
  MuscleSimulator sim(make_paper_definition(), {});
  const double r0 = max_belly_radius(sim);
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(sim.step(1.0).report.ok) << k;
  const MuscleOutputs& out = sim.outputs();
  EXPECT_GT(out.activation, 0.99);
  // Fibers at their optimal length pull with close to F0; the tendon carries most of it (the
  // belly's passive stiffness resists the rest), never more.
  EXPECT_GT(out.contractile_force, 900.0);
  EXPECT_LE(out.contractile_force, 1000.0);
  EXPECT_GT(out.force, 0.8 * out.contractile_force);
  EXPECT_LT(out.force, out.contractile_force);
  // Shortening fibers, swelling belly, nearly conserved volume (nu = 0.45).
  EXPECT_LT(out.fibers.strain_mean, 0.0);
  EXPECT_GT(max_belly_radius(sim), r0);
  EXPECT_NEAR(out.volume_ratio, 1.0, 0.02);
}

// Fibers a million times the paper's F0 crush the belly: the first step whose result is not a
// deformation (inverted elements or NaN) reports it and leaves the muscle at rest, at once, and
// the muscle steps on from there.
TEST(MuscleSimulator, ADivergedStepIsCaughtWithinTheStepAndLeavesTheMuscleAtRest) {
  constexpr double kAbsurdForce = 1e9;  // N; the paper's fibers: 1000 N
  SimulatorConfig config;
  config.hill.max_isometric_force = kAbsurdForce;
  // Explicit fibers: their whole force loads the first step (with the Jacobian, the
  // force-velocity curve would hold the collapse to 10 optimal lengths per second).
  config.fiber_jacobian = false;
  MuscleSimulator sim(make_paper_definition(), config);
  sim.set_activation_override(1.0);
  int failed_at = -1;
  for (int k = 0; k < 100 && failed_at < 0; ++k)
    if (!sim.step(1.0).report.ok) failed_at = k;
  ASSERT_EQ(failed_at, 0) << kAbsurdForce << " N fibers: not caught in the first step";
  EXPECT_TRUE(sim.outputs().report.inverted_elements > 0 || !sim.outputs().report.solve.ok);
  EXPECT_EQ((sim.state().x - sim.model().mesh().rest).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(sim.state().v.cwiseAbs().maxCoeff(), 0.0);
  sim.set_activation_override(0.0);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(sim.step(0.0).report.ok) << k;
  EXPECT_LT(std::abs(sim.outputs().force), 1.0);  // N: at rest, bar the gravity's sag
}

TEST(MuscleSimulator, RelaxedMuscleCarriesNoTendonForce) {
  MuscleSimulator sim(make_paper_definition(), {.fem = {.gravity = Eigen::Vector3d::Zero()}});
  for (int k = 0; k < 50; ++k) sim.step(0.0);
  EXPECT_NEAR(sim.outputs().force, 0.0, 1e-6);
  EXPECT_NEAR(sim.outputs().activation, 0.0, 1e-12);
}

TEST(MuscleSimulator, FiberJacobianKeepsFastFullContractionPhysicalAtLargeSteps) {
  // Full activation switched on and off every 50 ms (activation override), h = 10 and 20 ms.
  // With the fibers' Jacobian in the step the tendon force stays within [0, F0]. Treated
  // explicitly (their force at the start of the step as a load) the same runs stay finite but
  // overshoot: measured 1006 N at 10 ms and 1027 N at 20 ms (above F0 = 1000 N, which an
  // isometric muscle at a <= 1 and shortening fibers cannot reach), and the tendon pushes
  // (-2 N, -8 N) on relaxation. That is when the Jacobian is needed.
  for (double h : {0.01, 0.02}) {
    for (bool jacobian : {true, false}) {
      MuscleSimulator sim(make_paper_definition(), {.step = h, .fiber_jacobian = jacobian});
      double lo = 1e9, hi = -1e9;
      for (int k = 0; k < static_cast<int>(0.6 / h); ++k) {
        sim.set_activation_override(static_cast<int>(k * h / 0.05 + 1e-9) % 2 == 0 ? 1.0 : 0.0);
        ASSERT_TRUE(sim.step(0.0).report.ok) << "h " << h << " step " << k;
        lo = std::min(lo, sim.outputs().force);
        hi = std::max(hi, sim.outputs().force);
      }
      if (jacobian) {
        EXPECT_GE(lo, -1.0) << "h " << h;
        EXPECT_LE(hi, 1000.0) << "h " << h;
        EXPECT_GT(hi, 700.0) << "h " << h;
      } else {
        EXPECT_GT(hi, 1000.0) << "explicit fibers no longer overshoot at h " << h
                              << ": update the comment above";
      }
    }
  }
}

// The deferred preconditioner refresh is what lets the daemon keep 20 ms factorisations off its
// step loop. Its swap is fixed in solves, so the trajectory is the same bit for bit whether a
// second thread factorises (the daemon) or the solver does at the swap (the offline runner),
// as long as the factor is ready in time; and after reset() a simulator repeats its first
// steps exactly.
void expect_deferred_refresh_on_another_thread_gives_the_same_bits(const SimulatorConfig& config) {
  const auto drive = [](MuscleSimulator& sim, int k) {
    return sim.step(k % 200 < 100 ? 0.9 : 0.05);  // bursts: the CG slows, refreshes follow
  };
  SimulatorConfig never_waits = config;
  never_waits.pcg.late_factor = LateFactor::kSkip;
  MuscleSimulator inline_sim(make_paper_definition(), config),
      threaded_sim(make_paper_definition(), never_waits);
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    while (!stop) {
      if (!threaded_sim.background().run_pending()) std::this_thread::yield();
    }
  });
  std::vector<double> first_forces;
  for (int k = 0; k < 600; ++k) {
    const MuscleOutputs a = drive(inline_sim, k);
    const MuscleOutputs b = drive(threaded_sim, k);
    ASSERT_TRUE(a.report.ok && b.report.ok);
    ASSERT_EQ(a.force, b.force) << "step " << k;
    ASSERT_EQ(a.fibers.strain_mean, b.fibers.strain_mean) << "step " << k;
    ASSERT_EQ(a.report.solve.iterations, b.report.solve.iterations) << "step " << k;
    first_forces.push_back(a.force);
    // This host waits for the refresh thread between steps (the step itself never does), so
    // no factor comes late.
    while (threaded_sim.background().in_flight()) std::this_thread::yield();
  }
  stop = true;
  worker.join();
  const auto counts = threaded_sim.background().counts();
  EXPECT_GE(counts.refreshes, 2);  // refreshes did happen, off the thread
  EXPECT_EQ(counts.late_swaps, 0);
  EXPECT_EQ(inline_sim.background().counts().refreshes, counts.refreshes);

  inline_sim.reset();
  for (int k = 0; k < 300; ++k) ASSERT_EQ(drive(inline_sim, k).force, first_forces[k]) << k;
}

TEST(MuscleSimulator, DeferredRefreshOnAnotherThreadGivesTheSameTrajectoryBitForBit) {
  expect_deferred_refresh_on_another_thread_gives_the_same_bits({});
}

// The two-level solver's coarse factor takes the same path (its Galerkin product formed on the
// refresh thread, in that thread's own workspace).
TEST(MuscleSimulator, TwoLevelDeferredRefreshOnAnotherThreadGivesTheSameTrajectoryBitForBit) {
  SimulatorConfig config;
  config.solver = SolverKind::kPcgTwoLevel;
  config.pcg.two_level.refresh_growth = 1;  // refresh whenever a solve needs more than the first
  expect_deferred_refresh_on_another_thread_gives_the_same_bits(config);
}

// A refresh thread later than its swap: with LateFactor::kWait (the daemon's deterministic
// mode) the swap waits for it, counts the wait, and the trajectory is still the inline run's.
TEST(MuscleSimulator, ASwapThatWaitsForASlowRefreshThreadKeepsTheTrajectoryBitForBit) {
  const auto drive = [](MuscleSimulator& sim, int k) {
    return sim.step(k % 200 < 100 ? 0.9 : 0.05);
  };
  SimulatorConfig config;              // late_factor kWait by default
  config.refresh_lag_s = config.step;  // the swap is the very next step after the request
  MuscleSimulator inline_sim(make_paper_definition(), config),
      threaded_sim(make_paper_definition(), config);
  for (int k = 0; k < 600; ++k) {
    const MuscleOutputs a = drive(inline_sim, k);
    const MuscleOutputs b = drive(threaded_sim, k);
    ASSERT_TRUE(a.report.ok && b.report.ok);
    ASSERT_EQ(a.force, b.force) << "step " << k;
    ASSERT_EQ(a.report.solve.iterations, b.report.solve.iterations) << "step " << k;
    if (!threaded_sim.background().pending()) continue;
    // A thread takes the request; the next step (its swap) comes while that thread factorises
    // (a few ms on the paper mesh, against microseconds from here to the swap), and waits.
    std::thread worker([&] { threaded_sim.background().run_pending(); });
    while (threaded_sim.background().pending()) std::this_thread::yield();
    const MuscleOutputs a2 = drive(inline_sim, ++k);
    const MuscleOutputs b2 = drive(threaded_sim, k);
    worker.join();
    ASSERT_EQ(a2.force, b2.force) << "step " << k;
    ASSERT_TRUE(b2.report.solve.refactored) << "the swap took the thread's factor";
  }
  const auto counts = threaded_sim.background().counts();
  EXPECT_GE(counts.refreshes, 3);
  EXPECT_EQ(counts.late_swaps, 0);
  EXPECT_EQ(inline_sim.background().counts().refreshes, counts.refreshes);
  EXPECT_EQ(inline_sim.background().counts().waits, 0);  // alone: it factorised inline
  // Each swap found the thread at work, unless that thread finished before the step began
  // (a preemption of milliseconds between two lines): the swaps waited at least once.
  EXPECT_GE(counts.waits, 1);
}

// A solve that does not converge on the old factor refactors inline; right after reset() the
// active factor is the pinned rest-state one, which that refactorisation must leave alone, or
// every run after the next reset() would start from another factor.
// A real-time host's step never factorises (LateFactor::kSkip): a solve that does not converge
// with the old factor fails, reported, and asks for a refresh off the step; with kWait (offline,
// deterministic) it refactorises inline and converges.
TEST(MuscleSimulator, ARealTimeStepNeverRefactorisesInsideItself) {
  const auto run = [](LateFactor late, long* failed) {
    SimulatorConfig config;
    config.pcg.late_factor = late;
    config.pcg.max_iterations = 2;  // the rest state's factor, stale under contraction, needs more
    MuscleSimulator sim(make_paper_definition(), config);
    const long refreshes_at_start = sim.background().counts().refreshes;
    *failed = 0;
    for (int k = 0; k < 60; ++k) {
      const MuscleOutputs& out = sim.step(0.9);
      if (!out.report.ok) ++*failed;
      if (late == LateFactor::kSkip) {
        EXPECT_FALSE(out.report.solve.refactored) << k;
      }
    }
    return sim.background().counts().refreshes - refreshes_at_start;
  };
  long failed = 0;
  // Nobody factorises the requested refresh: no factor is ever swapped in, none made inline.
  EXPECT_EQ(run(LateFactor::kSkip, &failed), 0);
  EXPECT_GT(failed, 0);
  EXPECT_GE(run(LateFactor::kWait, &failed), 1);
  EXPECT_EQ(failed, 0);
}

TEST(MuscleSimulator, AnInlineRefactorisationLeavesThePinnedRestFactorAlone) {
  SimulatorConfig few_iterations;
  few_iterations.pcg.max_iterations = 2;  // onsets need more: their solves refactor inline
  MuscleSimulator sim(make_paper_definition(), few_iterations);
  const auto run = [&] {
    std::vector<double> forces;
    for (int k = 0; k < 150; ++k) forces.push_back(sim.step(k < 75 ? 1.0 : 0.0).force);
    return forces;
  };
  const std::vector<double> first = run();
  sim.reset();
  EXPECT_EQ(run(), first);
}

// When the refresh thread is late, the step does not wait: it keeps the old factor (CG takes
// more iterations to the same tolerance), counts the swap as late, and takes the new factor at
// the first step after it is ready.
TEST(MuscleSimulator, ALateRefreshIsNotWaitedForButCountedAndSwappedInWhenReady) {
  SimulatorConfig never_waits;
  never_waits.pcg.late_factor = LateFactor::kSkip;
  MuscleSimulator sim(make_paper_definition(), never_waits);
  const long refreshes = sim.background().counts().refreshes;  // the rest state's, pinned
  for (int k = 0; k < 400 && !sim.background().pending(); ++k) ASSERT_TRUE(sim.step(0.9).report.ok);
  ASSERT_TRUE(sim.background().pending()) << "no refresh was requested";
  // Nobody factorises: the swap's step (30 steps on) and those after it keep the old factor.
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(sim.step(0.9).report.ok);
  EXPECT_EQ(sim.background().counts().late_swaps, 1);
  EXPECT_EQ(sim.background().counts().refreshes, refreshes);
  EXPECT_TRUE(sim.background().pending());
  // Now a refresh thread does it; the next step swaps it in.
  EXPECT_TRUE(sim.background().run_pending());
  EXPECT_TRUE(sim.step(0.9).report.solve.refactored);
  EXPECT_EQ(sim.background().counts().refreshes, refreshes + 1);
  EXPECT_EQ(sim.background().counts().late_swaps, 1);
}

}  // namespace
}  // namespace myofem
