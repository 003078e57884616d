// How a step's cost grows with the mesh: the paper muscle (config/paper.yaml, its fibers on)
// at mesh.refine N, driven from rest by the first seconds of the bundled recording (4 s: its first
// burst). One mesh per process, so that the peak memory is that mesh's. Prints one CSV row (with
// --header, the header first); bench/scaling.sh runs refine 1, 2 and 4 into one file.
//
//   build/bench/scaling --refine 2 [--step 0.01] [--seconds 4] [--threads 2] [--header]
//                       [--config config/paper.yaml] [--solver pcg-two-level] [--refresh-iterations
//                       N]
//                       [--two-level-strength 0.3] [--two-level-hops 2] [--two-level-smooth]
//                       [--two-level-refresh-growth 2]

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench/muscle_run.hpp"
#include "runtime/step_threads.hpp"

int main(int argc, char** argv) {
  using namespace myofem;
  int refine = 1, threads = StepThreads::machine_default();
  double step_s = 0.01, seconds = 4.0;  // the first burst: onset, hold, release
  bool header = false;
  std::string config = "config/paper.yaml";
  CLI::App app{"scaling: ms per step, CG iterations, refreshes and memory of one mesh"};
  app.add_option("--refine", refine, "mesh.refine of the paper muscle (1, 2, 4)")
      ->capture_default_str();
  app.add_option("--step", step_s, "h (s)")->capture_default_str();
  app.add_option("--seconds", seconds, "Simulated seconds of the recording")->capture_default_str();
  app.add_option("--threads", threads, "Step threads, 1 or 2")->capture_default_str();
  app.add_flag("--header", header, "Print the CSV header first");
  app.add_option("--config", config, "Simulation config (relative to the source tree)")
      ->capture_default_str();
  std::string solver;
  int refresh_iterations = 0;
  app.add_option("--solver", solver, "Override fem.solver (pcg-factor, pcg-two-level, ...)");
  double two_level_strength = -1;
  bool two_level_smooth = false;
  app.add_option("--two-level-strength", two_level_strength,
                 "pcg-two-level: aggregation strength threshold");
  int two_level_hops = 0;
  app.add_option("--two-level-hops", two_level_hops,
                 "pcg-two-level: an aggregate's reach in strong connections");
  app.add_flag("--two-level-smooth", two_level_smooth, "pcg-two-level: smoothed aggregation");
  double two_level_refresh_growth = -1;
  app.add_option("--two-level-refresh-growth", two_level_refresh_growth,
                 "pcg-two-level: refresh once CG needs this many times its first count (0: past "
                 "--refresh-iterations alone)");
  app.add_option("--refresh-iterations", refresh_iterations,
                 "Override fem.refresh_iterations (refresh past this many CG iterations)");
  CLI11_PARSE(app, argc, argv);

  const auto t0 = std::chrono::steady_clock::now();
  bench::MuscleOverrides overrides{.solver = solver,
                                   .refresh_iterations = refresh_iterations,
                                   .two_level_strength = two_level_strength,
                                   .two_level_hops = two_level_hops,
                                   .two_level_smooth = two_level_smooth,
                                   .two_level_refresh_growth = two_level_refresh_growth};
  bench::MuscleRun run = bench::load_muscle_run(config, refine, step_s, overrides);
  StepThreads pool(threads);
  MuscleSimulator& sim = run.simulator();
  sim.set_tasks(pool);
  const double startup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long steps =
      std::min<long>(static_cast<long>(seconds / step_s + 0.5), run.recording_steps());
  const long refreshes_before = sim.background().counts().refreshes;
  std::vector<double> ms(steps);
  double iterations = 0, peak_force = 0;
  long failed = 0;
  for (long k = 0; k < steps; ++k) {
    const auto a = std::chrono::steady_clock::now();
    const MuscleOutputs& out = run.step();
    ms[k] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
    iterations += out.report.solve.iterations;
    failed += !out.report.ok;
    peak_force = std::max(peak_force, out.force);
  }
  double total_ms = 0;
  for (double m : ms) total_ms += m;
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  if (header)
    std::printf(
        "refine,tets,free_dofs,threads,step_s,steps,startup_s,ms_per_step_mean,ms_per_step_median,"
        "steps_per_s,cg_iterations_per_step,refreshes_per_s,peak_rss_mb,peak_force_n,"
        "failed_steps,solver\n");
  std::printf("%d,%d,%d,%d,%g,%ld,%.2f,%.3f,%.3f,%.1f,%.2f,%.2f,%.0f,%.1f,%ld,%s\n", refine,
              sim.model().element_count(), sim.model().free_dof_count(), pool.threads(), step_s,
              steps, startup_s, total_ms / steps, sorted[steps / 2], 1e3 * steps / total_ms,
              iterations / steps,
              (sim.background().counts().refreshes - refreshes_before) / (steps * step_s),
              bench::peak_rss_mb(), peak_force, failed, to_string(run.config.sim.solver).c_str());
  return failed == 0 ? 0 : 1;
}
