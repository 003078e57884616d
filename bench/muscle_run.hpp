#pragma once
// The paper muscle as `myofemd simulate` runs it (config/paper.yaml, the bundled recording, its
// fibers, through the same MuscleDriver), for benchmarks. Feeding a step's samples to the EMG
// chain costs about 15 ns (7 ns a sample with the notch, two samples a step at 2 kHz and 1 ms;
// measured on the 2-core VM) against a step's milliseconds: a timed step is the driver's step.

#include <memory>
#include <string>
#include <vector>

#include "setup/simulation_config.hpp"
#include "sim/muscle_driver.hpp"

namespace myofem::bench {

struct MuscleRun {
  io::RunConfig config;
  std::vector<double> emg;  ///< the recording's channel (V)
  std::unique_ptr<MuscleDriver> driver;
  size_t next = 0;  ///< the next sample of `emg` to feed

  /// Steps of config.sim.step the recording covers.
  long recording_steps() const {
    return driver->schedule().steps_covering(static_cast<long>(emg.size()));
  }
  /// Feeds the next step's samples and takes it; past the recording's end, starts it again on a
  /// new timeline (the muscle goes on from its state).
  const MuscleOutputs& step();
  MuscleSimulator& simulator() { return driver->simulator(); }
};

/// Settings a benchmark may override (each only when given).
struct MuscleOverrides {
  std::string solver;                    ///< fem.solver, when non-empty
  int refresh_iterations = 0;            ///< fem.refresh_iterations, when > 0
  double two_level_strength = -1;        ///< TwoLevelOptions::strength, when >= 0
  int two_level_hops = 0;                ///< TwoLevelOptions::hops, when > 0
  bool two_level_smooth = false;         ///< TwoLevelOptions::smooth, when true
  double two_level_refresh_growth = -1;  ///< TwoLevelOptions::refresh_growth, when >= 0
};

/// Loads `config_path` (relative to the source tree unless absolute) with mesh.refine set to
/// `refine` (and fem.step_s to `step_s` when > 0), driven by data/emg/sample_emg.csv (its MVC
/// calibrated over the whole recording), with `overrides` applied.
MuscleRun load_muscle_run(const std::string& config_path, int refine, double step_s = 0,
                          const MuscleOverrides& overrides = {});

/// Peak resident memory of this process (MB).
double peak_rss_mb();

}  // namespace myofem::bench
