#pragma once
// The paper muscle as `myofemd simulate` runs it (config/paper.yaml, the bundled recording, its
// fibers), for benchmarks: the excitation of every step computed up front, so that a timed
// loop holds nothing but the simulator's steps.

#include <memory>
#include <string>
#include <vector>

#include "io/simulation_config.hpp"
#include "sim/muscle_simulator.hpp"

namespace myofem::bench {

struct MuscleRun {
  io::RunConfig config;
  std::unique_ptr<MuscleSimulator> simulator;
  std::vector<double> excitation;  ///< per step of config.sim.step, the recording's length
};

/// Settings a benchmark may override (each only when given).
struct MuscleOverrides {
  std::string solver;              ///< fem.solver, when non-empty
  int refresh_iterations = 0;      ///< fem.refresh_iterations, when > 0
  double amg_strength = -1;        ///< TwoLevelOptions::strength, when >= 0
  int amg_hops = 0;                ///< TwoLevelOptions::hops, when > 0
  bool amg_smooth = false;         ///< TwoLevelOptions::smooth, when true
  double amg_refresh_growth = -1;  ///< TwoLevelOptions::refresh_growth, when >= 0
};

/// Loads `config_path` (relative to the source tree unless absolute) with mesh.refine set to
/// `refine` (and fem.step_s to `step_s` when > 0), and the excitation of
/// data/emg/sample_emg.csv through its EMG chain, with `overrides` applied.
MuscleRun load_muscle_run(const std::string& config_path, int refine, double step_s = 0,
                          const MuscleOverrides& overrides = {});

/// Peak resident memory of this process (MB).
double peak_rss_mb();

}  // namespace myofem::bench
