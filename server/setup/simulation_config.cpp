#include "setup/simulation_config.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <vector>

#include "setup/yaml_reader.hpp"

namespace myofem::io {

void RunConfig::fail(const std::exception& e) const { fail_at_key(path, lines, e); }

RunConfig load_run_config(const std::string& path, KeyLog* log) {
  RunConfig cfg;
  cfg.path = path;
  const YAML::Node root = load_yaml_map(path);
  YamlReader r(cfg.path, &cfg.lines, log);
  const std::set<std::string> sections = {"mesh",  "materials", "attachments", "fem",
                                          "fiber", "emg",       "activation",  "output"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!sections.count(key)) {
      std::string list;
      for (const auto& a : sections) list += (list.empty() ? "" : ", ") + a;
      r.fail(kv.first, "unknown section '" + key + "' (accepted: " + list + ")");
    }
  }
  SimulatorConfig& sim = cfg.sim;
  cfg.muscle.lines = &cfg.lines;
  read_muscle_spec(r, root, std::filesystem::path(path).parent_path().string(), &cfg.muscle);

  const YAML::Node fem = r.section(
      root, "fem", "fem",
      {"step_s", "rotation", "mass", "rayleigh_mass", "rayleigh_stiffness", "gravity", "solver",
       "newton_iterations", "refresh_iterations", "refresh_lag_s", "cg_tolerance", "threads"});
  r.number(fem, "step_s", "fem", &sim.step);
  // Choices are read present or not, so their defaults are the reader's (and logged).
  const std::string rot = r.choice(fem, "rotation", "fem", "qr", {"qr", "polar", "none"});
  sim.fem.rotation = rot == "qr"      ? RotationMethod::kQr
                     : rot == "polar" ? RotationMethod::kPolar
                                      : RotationMethod::kNone;
  sim.fem.mass = r.choice(fem, "mass", "fem", "lumped", {"lumped", "consistent"}) == "lumped"
                     ? MassKind::kLumped
                     : MassKind::kConsistent;
  r.number(fem, "rayleigh_mass", "fem", &sim.fem.rayleigh_mass);
  r.number(fem, "rayleigh_stiffness", "fem", &sim.fem.rayleigh_stiffness);
  if (fem && fem["gravity"]) {
    const std::array<double, 3> g = r.triple(fem, "gravity", "fem", "m/s^2");
    for (int i = 0; i < 3; ++i) sim.fem.gravity[i] = g[static_cast<size_t>(i)];
  }
  sim.solver =
      solver_kind_from_string(r.choice(fem, "solver", "fem", "pcg-factor",
                                       {"cholmod", "pcg-factor", "pcg-jacobi", "pcg-two-level"}));
  r.integer(fem, "newton_iterations", "fem", &sim.stepper.newton_iterations);
  r.integer(fem, "refresh_iterations", "fem", &sim.pcg.refresh_iterations);
  r.number(fem, "refresh_lag_s", "fem", &sim.refresh_lag_s);
  r.number(fem, "cg_tolerance", "fem", &sim.pcg.tolerance);
  r.integer(fem, "threads", "fem", &cfg.threads);
  if (fem && fem["threads"] && cfg.threads != 1 && cfg.threads != 2)
    r.fail(fem["threads"], "'fem.threads' = " + std::to_string(cfg.threads) +
                               ": accepted 1 or 2 (leave it out for the machine's default)");

  std::set<std::string> fiber_keys = {
      "max_isometric_force",  "fl_width", "shortening_shape", "max_velocity", "eccentric_plateau",
      "optimal_length_ratio", "jacobian"};
  fiber_keys.insert(std::begin(kFiberLayoutKeys), std::end(kFiberLayoutKeys));
  const YAML::Node fiber = r.section(root, "fiber", "fiber", fiber_keys);
  r.number(fiber, "max_isometric_force", "fiber", &sim.hill.max_isometric_force);
  r.number(fiber, "fl_width", "fiber", &sim.hill.fl_width);
  r.number(fiber, "shortening_shape", "fiber", &sim.hill.shortening_shape);
  r.number(fiber, "max_velocity", "fiber", &sim.hill.max_velocity);
  r.number(fiber, "eccentric_plateau", "fiber", &sim.hill.eccentric_plateau);
  r.number(fiber, "optimal_length_ratio", "fiber", &sim.optimal_length_ratio);
  r.boolean(fiber, "jacobian", "fiber", &sim.fiber_jacobian);

  const YAML::Node emg =
      r.section(root, "emg", "emg",
                {"channel", "highpass_order", "highpass_hz", "notch_hz", "notch_q", "lowpass_order",
                 "lowpass_hz", "mvc", "mvc_window_s"});
  r.get(emg, "channel", "emg", &cfg.channel, "a string");
  r.integer(emg, "highpass_order", "emg", &cfg.emg.highpass_order);
  r.number(emg, "highpass_hz", "emg", &cfg.emg.highpass_hz);
  r.number(emg, "notch_hz", "emg", &cfg.emg.notch_hz);
  r.number(emg, "notch_q", "emg", &cfg.emg.notch_q);
  r.integer(emg, "lowpass_order", "emg", &cfg.emg.lowpass_order);
  r.number(emg, "lowpass_hz", "emg", &cfg.emg.lowpass_hz);
  if (emg && emg["mvc"]) {
    const YAML::Node m = emg["mvc"];
    if (m.IsScalar() && m.as<std::string>() == "calibrate") {
      cfg.calibrate_mvc = true;
    } else {
      r.number(emg, "mvc", "emg", &cfg.emg.mvc);
      cfg.calibrate_mvc = false;
    }
  }
  if (emg && emg["mvc_window_s"]) {
    const YAML::Node w = emg["mvc_window_s"];
    try {
      if (!w.IsSequence() || w.size() != 2) throw YAML::BadConversion(w.Mark());
      cfg.mvc_window_start_s = w[0].as<double>();
      cfg.mvc_window_end_s = w[1].as<double>();
    } catch (const YAML::BadConversion&) {
      r.fail(w, "'emg.mvc_window_s' must be [start, end] in seconds");
    }
    if (!(cfg.mvc_window_end_s > cfg.mvc_window_start_s && cfg.mvc_window_start_s >= 0))
      r.fail(w, "'emg.mvc_window_s' must have 0 <= start < end (s)");
  }
  // Validator names for the same keys, so their messages find the line.
  for (const auto& [k, alias] :
       {std::pair{"emg.highpass_hz", "emg.highpass"}, std::pair{"emg.lowpass_hz", "emg.lowpass"},
        std::pair{"emg.notch_q", "emg.notch"}})
    if (cfg.lines.count(k)) cfg.lines[alias] = cfg.lines[k];

  const YAML::Node act =
      r.section(root, "activation", "activation",
                {"model", "tau_activation_ms", "tau_deactivation_ms", "min_activation", "gamma1",
                 "gamma2", "reference_rate_hz", "delay_ms", "shape"});
  sim.activation =
      r.choice(act, "model", "activation", "first_order", {"first_order", "neural"}) == "neural"
          ? ActivationModel::kNeural
          : ActivationModel::kFirstOrder;
  r.number(act, "tau_activation_ms", "activation", &sim.first_order.tau_activation_ms);
  r.number(act, "tau_deactivation_ms", "activation", &sim.first_order.tau_deactivation_ms);
  r.number(act, "min_activation", "activation", &sim.first_order.min_activation);
  r.number(act, "gamma1", "activation", &sim.neural.gamma1);
  r.number(act, "gamma2", "activation", &sim.neural.gamma2);
  r.number(act, "reference_rate_hz", "activation", &sim.neural.reference_rate_hz);
  r.number(act, "delay_ms", "activation", &sim.neural.delay_ms);
  r.number(act, "shape", "activation", &sim.neural.shape);
  // The validators say activation.first_order.x / activation.neural.x.
  for (const char* k : {"tau_activation_ms", "tau_deactivation_ms", "min_activation"})
    if (cfg.lines.count(std::string("activation.") + k))
      cfg.lines[std::string("activation.first_order.") + k] =
          cfg.lines[std::string("activation.") + k];
  for (const char* k : {"gamma1", "gamma2", "reference_rate_hz", "delay_ms", "shape"})
    if (cfg.lines.count(std::string("activation.") + k))
      cfg.lines[std::string("activation.neural.") + k] = cfg.lines[std::string("activation.") + k];

  const YAML::Node out = r.section(root, "output", "output", {"surface_rate_hz"});
  r.number(out, "surface_rate_hz", "output", &cfg.surface_rate_hz);

  // Ranges that do not need the EMG's sample rate.
  try {
    for (const RegionSpec& region : cfg.muscle.regions)
      validate_material(region.material, "materials." + region.name);
    if (!(sim.step > 0 && sim.step <= 0.05))
      throw std::invalid_argument("fem.step_s = " + std::to_string(sim.step) +
                                  ": accepted range is (0, 0.05] s");
    if (!(sim.fem.rayleigh_mass >= 0))
      throw std::invalid_argument("fem.rayleigh_mass: must be >= 0 (1/s)");
    if (!(sim.fem.rayleigh_stiffness >= 0))
      throw std::invalid_argument("fem.rayleigh_stiffness: must be >= 0 (s)");
    if (sim.stepper.newton_iterations < 0 || sim.stepper.newton_iterations > 50)
      throw std::invalid_argument("fem.newton_iterations: accepted range is 0..50");
    if (!(sim.pcg.tolerance >= 1e-12 && sim.pcg.tolerance <= 1e-2))
      throw std::invalid_argument("fem.cg_tolerance: accepted 1e-12..1e-2 (relative residual)");
    if (!(sim.refresh_lag_s >= 0 && sim.refresh_lag_s <= 10))
      throw std::invalid_argument("fem.refresh_lag_s = " + std::to_string(sim.refresh_lag_s) +
                                  ": accepted 0..10 s");
    if (sim.pcg.refresh_iterations < 1)
      throw std::invalid_argument("fem.refresh_iterations = " +
                                  std::to_string(sim.pcg.refresh_iterations) + ": must be >= 1");
    validate_hill(sim.hill, "fiber");
    if (!(sim.optimal_length_ratio > 0.5 && sim.optimal_length_ratio < 2))
      throw std::invalid_argument("fiber.optimal_length_ratio: accepted range is (0.5, 2)");
    if (!cfg.calibrate_mvc && !(cfg.emg.mvc > 0))
      throw std::invalid_argument("emg.mvc = " + std::to_string(cfg.emg.mvc) +
                                  ": must be > 0 or 'calibrate'");
    const double fs_step = 1.0 / sim.step;
    if (sim.activation == ActivationModel::kNeural)
      validate_neural_activation(sim.neural, fs_step);
    else
      validate_first_order_activation(sim.first_order, fs_step);
    if (!(cfg.surface_rate_hz > 0 && cfg.surface_rate_hz <= 1000))
      throw std::invalid_argument("output.surface_rate_hz: accepted range is (0, 1000] Hz");
  } catch (const std::invalid_argument& e) {
    cfg.fail(e);
  }
  return cfg;
}

}  // namespace myofem::io
