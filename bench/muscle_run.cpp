#include "bench/muscle_run.hpp"

#include <filesystem>
#include <fstream>

#include "formats/emg_recording.hpp"
#include "setup/muscle_loader.hpp"

namespace myofem::bench {

MuscleRun load_muscle_run(const std::string& config_path, int refine, double step_s,
                          const MuscleOverrides& overrides) {
  const std::filesystem::path source(MYOFEM_SOURCE_DIR);
  MuscleRun run;
  const std::filesystem::path path(config_path);
  run.config = io::load_run_config((path.is_absolute() ? path : source / path).string());
  run.config.muscle.refine = refine;
  if (step_s > 0) run.config.sim.step = step_s;
  PcgOptions& pcg = run.config.sim.pcg;
  if (!overrides.solver.empty()) run.config.sim.solver = solver_kind_from_string(overrides.solver);
  if (overrides.refresh_iterations > 0) pcg.refresh_iterations = overrides.refresh_iterations;
  if (overrides.two_level_strength >= 0) pcg.two_level.strength = overrides.two_level_strength;
  if (overrides.two_level_hops > 0) pcg.two_level.hops = overrides.two_level_hops;
  if (overrides.two_level_smooth) pcg.two_level.smooth = true;
  if (overrides.two_level_refresh_growth >= 0)
    pcg.two_level.refresh_growth = overrides.two_level_refresh_growth;
  const io::EmgRecording rec = io::read_emg((source / "data/emg/sample_emg.csv").string());
  run.emg = rec.data[0];
  const double fs = rec.sample_rate_hz;
  run.config.emg.mvc = calibrate_mvc(run.config.emg, fs, run.emg, 0, run.emg.size());
  run.driver = std::make_unique<MuscleDriver>(io::load_muscle(run.config).definition,
                                              run.config.sim, run.config.emg, fs);
  run.driver->begin_timeline(0);
  return run;
}

const MuscleOutputs& MuscleRun::step() {
  if (next >= emg.size() && !driver->step_due()) {
    next = 0;
    driver->begin_timeline(0);
  }
  next = driver->feed_until_due(emg, next);
  return driver->step();
}

double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

}  // namespace myofem::bench
