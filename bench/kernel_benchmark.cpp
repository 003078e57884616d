// The pieces of one implicit step on the paper's muscle, timed apart: element assembly,
// matrix-vector product, CHOLMOD numeric factorisation and one factor solve. The element pass
// and the float solve take the thread count (1, 2) as their argument.
//
//   build/bench/kernel_benchmark

#include <benchmark/benchmark.h>

#include "fem/assembly/element_assembly.hpp"
#include "fem/model/fem_state.hpp"
#include "fem/sparse/cholmod_factor.hpp"
#include "runtime/step_threads.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

struct Fixture {
  PaperMuscle p = make_paper_muscle();
  ElementAssembly a{*p.model};
  FemState s = FemState::at_rest(*p.model);
  Eigen::VectorXd b, x;
  Fixture() {
    s.x.row(2) *= 1.001;  // a little strain everywhere
    a.run(s.x, &s.v,
          {.damping = 0.101,
           .force = 1e-3,
           .assemble = true,
           .mass = 1.0001,
           .stiffness = 1e-4 + 1e-6});
    b = Eigen::VectorXd::Random(p.model->free_dof_count());
    x = Eigen::VectorXd::Zero(b.size());
  }
};

void BM_PaperAssembly(benchmark::State& state) {
  Fixture f;
  StepThreads threads(static_cast<int>(state.range(0)));
  f.a.set_tasks(threads);
  for (auto _ : state) {
    f.a.run(f.s.x, &f.s.v,
            {.damping = 0.101,
             .force = 1e-3,
             .assemble = true,
             .mass = 1.0001,
             .stiffness = 1e-4 + 1e-6});
    benchmark::DoNotOptimize(f.a.matrix().values().data());
  }
}
BENCHMARK(BM_PaperAssembly)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_PaperForcesOnly(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    f.a.run(f.s.x, &f.s.v,
            {.damping = 0.101, .force = 1e-3, .assemble = false, .mass = 0, .stiffness = 0});
    benchmark::DoNotOptimize(f.a.forces().data());
  }
}
BENCHMARK(BM_PaperForcesOnly)->Unit(benchmark::kMicrosecond);

void BM_PaperMultiply(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    f.a.matrix().multiply(f.b.data(), f.x.data());
    benchmark::DoNotOptimize(f.x.data());
  }
}
BENCHMARK(BM_PaperMultiply)->Unit(benchmark::kMicrosecond);

void BM_PaperFactorize(benchmark::State& state) {
  Fixture f;
  CholmodFactor c;
  c.analyze(f.a.matrix());
  for (auto _ : state) benchmark::DoNotOptimize(c.factorize(f.a.matrix()));
  state.counters["factor_nnz"] = c.factor_nonzeros();
}
BENCHMARK(BM_PaperFactorize)->Unit(benchmark::kMillisecond);

void BM_PaperFactorSolve(benchmark::State& state) {
  Fixture f;
  CholmodFactor c;
  c.analyze(f.a.matrix());
  c.factorize(f.a.matrix());
  for (auto _ : state) {
    c.solve(f.b.data(), f.x.data());
    benchmark::DoNotOptimize(f.x.data());
  }
  state.counters["factor_nnz"] = c.factor_nonzeros();
}
BENCHMARK(BM_PaperFactorSolve)->Unit(benchmark::kMicrosecond);

void BM_PaperFactorSolveSingle(benchmark::State& state) {
  Fixture f;
  CholmodFactor c;
  StepThreads threads(static_cast<int>(state.range(0)));
  c.analyze(f.a.matrix());
  c.factorize(f.a.matrix());
  c.solve_single(f.b.data(), f.x.data());  // converts the factor once
  for (auto _ : state) {
    c.solve_single(f.b.data(), f.x.data(), threads);
    benchmark::DoNotOptimize(f.x.data());
  }
  state.counters["parallel_share"] = c.single().parallel_share();
  state.counters["larger_group"] = c.single().larger_group_share();
}
BENCHMARK(BM_PaperFactorSolveSingle)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace myofem

BENCHMARK_MAIN();
