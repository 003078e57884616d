#pragma once
// The YAML configuration of a simulation run (config/paper.yaml is the paper's muscle).
// Strict: unknown keys, wrong types and out-of-range values are errors naming the file, the
// line and the key; nothing runs on a half-read config.

#include <map>
#include <stdexcept>
#include <string>

#include "emg/emg_excitation.hpp"
#include "setup/key_log.hpp"
#include "setup/muscle_spec.hpp"
#include "sim/muscle_simulator.hpp"

namespace myofem::io {

struct RunConfig {
  std::string path;   ///< the file it was read from
  MuscleSpec muscle;  ///< the muscle: mesh, regions, attachments, fibers (muscle_loader.hpp)
  SimulatorConfig sim;
  EmgFilterParams emg;
  bool calibrate_mvc = true;        ///< emg.mvc: calibrate (peak envelope of the recording)
  std::string channel;              ///< emg.channel; empty: the recording's first
  double mvc_window_start_s = 0;    ///< emg.mvc_window_s[0]: calibration window start (s)
  double mvc_window_end_s = 1e300;  ///< emg.mvc_window_s[1]; past the end: to the end
  double surface_rate_hz = 30;      ///< output.surface_rate_hz: .vtu frames per simulated second
  /// fem.threads: threads of the step's element pass and preconditioner solve, 1 or 2; 0 (the
  /// key left out) lets the host take what the machine has, up to 2. Same results either way.
  int threads = 0;
  std::map<std::string, int> lines;  ///< key path -> line, for messages

  /// Rethrows `e` (a validator's message naming a key) as "FILE:LINE: message" with the line of
  /// the key it names.
  [[noreturn]] void fail(const std::exception& e) const;
};

/// Reads and validates everything that does not depend on the EMG (whose sample rate checks the
/// filter cutoffs: see RunConfig::fail).
/// @throws std::runtime_error "FILE:LINE: ..." for YAML syntax errors, unknown keys (listing
/// the accepted ones), wrong types and out-of-range values.
/// `log`, when given, records the keys the reader accepts and the defaults it keeps
/// (key_log.hpp's KeyLog: the configuration reference is checked against it).
RunConfig load_run_config(const std::string& path, KeyLog* log = nullptr);

}  // namespace myofem::io
