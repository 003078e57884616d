// Steps per second of the implicit FEM step on the paper's muscle and its refinements.
// Set-up (issue 2): muscle E = 1 MPa, tendon E = 400 MPa, nu = 0.45, rho = 1060 kg/m^3,
// alpha = beta = 0.1, h = 1 ms, both tendon ends fixed, gravity on; the fibers' load is
// stood in for by 61 pulls between the belly's junction sections, cycling 0 -> 1000 N -> 0
// once per simulated second so every step sees a changing state. Each step's linear system
// is solved to a relative residual of 1e-6.
//
//   build/bench/step_benchmark --benchmark_filter=Paper
//
// BM_PaperMuscle is the muscle a user runs: config/paper.yaml with its 61 fibers (their
// Jacobian in the step), driven by the bundled recording, on 1 or 2 threads.
//
//   build/bench/step_benchmark --benchmark_filter=PaperMuscle

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "bench/muscle_run.hpp"
#include "fem/integrate/implicit_euler.hpp"
#include "runtime/step_threads.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

using bench::peak_rss_mb;

void run_steps(benchmark::State& state, int refine, SolverKind solver, RotationMethod rotation) {
  PaperMuscle p = make_paper_muscle(refine, {.rotation = rotation});
  ImplicitEulerStepper stepper(*p.model, make_linear_solver(solver, {.max_iterations = 20000}));
  FemState s = FemState::at_rest(*p.model);
  Eigen::Matrix3Xd ext = Eigen::Matrix3Xd::Zero(3, p.model->node_count());
  const double h = 1e-3;
  long k = 0;
  double iterations = 0, worst = 0, refactors = 0;
  auto step = [&] {
    const double t = k * h;
    set_junction_pulls(p, s.x, 500.0 * (1 - std::cos(2 * std::numbers::pi * t)), &ext);
    const StepReport r = stepper.step(h, ext, &s);
    ++k;
    return r;
  };
  for (int i = 0; i < 20; ++i) step();  // warm-up: first factorisation, caches
  long timed = 0;
  for (auto _ : state) {
    const StepReport r = step();
    if (!r.ok) {
      state.SkipWithError("step failed");
      break;
    }
    iterations += r.solve.iterations;
    refactors += r.solve.refactored;
    worst = std::max(worst, r.solve.relative_residual);
    ++timed;
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(timed), benchmark::Counter::kIsRate);
  state.counters["cg_iters"] = iterations / std::max<long>(timed, 1);
  state.counters["refactor_per_step"] = refactors / std::max<long>(timed, 1);
  state.counters["max_rel_residual"] = worst;
  state.counters["tets"] = p.model->element_count();
  state.counters["dofs"] = p.model->free_dof_count();
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void BM_PaperStep(benchmark::State& state) {
  run_steps(state, 1, static_cast<SolverKind>(state.range(0)),
            static_cast<RotationMethod>(state.range(1)));
  state.SetLabel(to_string(static_cast<SolverKind>(state.range(0))) +
                 (state.range(1) == int(RotationMethod::kQr) ? "/qr" : "/polar"));
}
BENCHMARK(BM_PaperStep)
    ->ArgNames({"solver", "rotation"})
    ->ArgsProduct({{int(SolverKind::kCholmod), int(SolverKind::kPcgFactor),
                    int(SolverKind::kPcgJacobi)},
                   {int(RotationMethod::kQr), int(RotationMethod::kPolar)}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void BM_RefinedStep(benchmark::State& state) {
  run_steps(state, static_cast<int>(state.range(0)), static_cast<SolverKind>(state.range(1)),
            RotationMethod::kQr);
  state.SetLabel("refine " + std::to_string(state.range(0)) + " " +
                 to_string(static_cast<SolverKind>(state.range(1))));
}
BENCHMARK(BM_RefinedStep)
    ->ArgNames({"refine", "solver"})
    ->Args({2, int(SolverKind::kPcgFactor)})
    ->Args({2, int(SolverKind::kCholmod)})
    ->Args({4, int(SolverKind::kPcgFactor)})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);

// The first kMuscleSteps steps of the bundled recording (its first contractions), from rest.
constexpr long kMuscleSteps = 4000;

// The paper muscle's configs by the benchmark's `material` argument: 0 the paper's corotational
// solid, 1 its nearly incompressible belly (the same muscle otherwise).
constexpr const char* kPaperConfigs[] = {"config/paper.yaml", "config/paper-incompressible.yaml"};

void BM_PaperMuscle(benchmark::State& state) {
  bench::MuscleRun run = bench::load_muscle_run(kPaperConfigs[state.range(1)], 1);
  StepThreads threads(static_cast<int>(state.range(0)));
  MuscleSimulator& sim = run.simulator();
  sim.set_tasks(threads);
  const long refreshes_before = sim.background().counts().refreshes;
  long k = 0;
  double iterations = 0, worst = 0;
  for (auto _ : state) {
    const MuscleOutputs& out = run.step();
    ++k;
    if (!out.report.ok) {
      state.SkipWithError("step failed");
      break;
    }
    iterations += out.report.solve.iterations;
    worst = std::max(worst, out.report.solve.relative_residual);
  }
  const double simulated_s = static_cast<double>(k) * sim.config().step;
  state.counters["steps_per_s"] = benchmark::Counter(double(k), benchmark::Counter::kIsRate);
  state.counters["cg_iters"] = iterations / std::max<long>(k, 1);
  state.counters["refreshes_per_s"] =
      (sim.background().counts().refreshes - refreshes_before) / simulated_s;
  state.counters["max_rel_residual"] = worst;
  state.counters["threads"] = threads.threads();
  state.counters["peak_rss_MB"] = peak_rss_mb();
}
BENCHMARK(BM_PaperMuscle)
    ->ArgNames({"threads", "material"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Iterations(kMuscleSteps)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace myofem

BENCHMARK_MAIN();
