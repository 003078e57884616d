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

/// Loads `config_path` (relative to the source tree unless absolute) with mesh.refine set to
/// `refine` (and fem.step_s to `step_s` when > 0), and the excitation of
/// data/emg/sample_emg.csv through its EMG chain.
MuscleRun load_muscle_run(const std::string& config_path, int refine, double step_s = 0);

/// Peak resident memory of this process (MB).
double peak_rss_mb();

}  // namespace myofem::bench
