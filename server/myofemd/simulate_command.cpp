// `myofemd simulate`: an EMG recording through the config's muscle, as fast as the machine
// allows, bit-for-bit repeatable. Samples enter the EMG chain rounded to float32, the wire
// contract's precision (24 bits, more than any EMG converter), and the state is written with
// 17 significant digits, so a replay of the same file through `myofemd run` gives the same
// numbers exactly. A --motion file's values enter as float32 too, pushed to the motion track as
// the live stream's would be.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "common/installed_paths.hpp"
#include "formats/emg_recording.hpp"
#include "formats/motion_recording.hpp"
#include "formats/vtk_writer.hpp"
#include "mesh/surface_extraction.hpp"
#include "myofemd/commands.hpp"
#include "myofemd/emg_mvc.hpp"
#include "myofemd/limb_simulate.hpp"
#include "myofemd/motion_file.hpp"
#include "runtime/step_threads.hpp"
#include "setup/limb_config.hpp"
#include "setup/muscle_loader.hpp"
#include "setup/simulation_config.hpp"
#include "sim/muscle_driver.hpp"

namespace myofem::cli {
namespace {

// Exit status of a run that finished with failed steps (its files are written).
constexpr int kFailedStepsExit = 3;

struct SimulateOptions {
  std::string config = default_path("config/paper.yaml");
  std::string emg;
  std::string out = "out/simulate";
  std::string channel;
  std::string motion, motion_column;
  double volts_per_unit = 0;  // of a file in counts or of unstated unit; 0: as the file is
  double step_s = 0;          // overrides the config's fem.step_s (0: keep it)
};

// The motion of `o.motion`, on the recording's clock: it must cover the steps' times. Lengths
// are taken in m, angles in rad (an OpenSim file's degrees converted).
std::unique_ptr<FileMotion> load_motion(const SimulateOptions& o, const MuscleDefinition& muscle,
                                        const io::EmgRecording& rec, double step_s) {
  bool turns = false, slides = false;
  for (const Attachment& a : muscle.attachments) {
    turns = turns || a.kind == AttachmentKind::kRotation;
    slides = slides || a.kind == AttachmentKind::kTranslation;
  }
  if (!turns && !slides)
    throw std::runtime_error("--motion " + o.motion + ": no attachment of " + o.config +
                             " is driven (attachments.<name>.kind: driven)");
  if (turns && slides)
    throw std::runtime_error(o.config +
                             ": driven attachments take one motion, a length or an angle: "
                             "translation and rotation together are not accepted");
  auto feed = std::make_unique<FileMotion>();
  feed->file = io::read_motion(o.motion, o.motion_column,
                               slides ? io::MotionKind::kLength : io::MotionKind::kAngle);
  const io::MotionRecording& m = feed->file;
  if (slides && m.in_degrees)
    throw std::runtime_error(o.motion + ": column '" + m.column +
                             "' is in degrees, but the insertion is driven by a length (m)");
  require_motion_covers_emg(m, rec, step_s);
  return feed;
}

void run_simulate(const SimulateOptions& o) {
  namespace fs = std::filesystem;
  if (io::is_limb_config(o.config)) {
    if (!o.channel.empty())
      throw std::invalid_argument("--channel: a limb's muscles name their channels in " + o.config);
    return run_limb_simulate({.config = o.config,
                              .emg = o.emg,
                              .out = o.out,
                              .angle = o.motion,
                              .angle_column = o.motion_column,
                              .volts_per_unit = o.volts_per_unit,
                              .step_s = o.step_s});
  }
  io::RunConfig cfg = io::load_run_config(o.config);
  if (o.step_s != 0) {
    // As the daemon's muscles[].step_s does: the live step, for an offline run equal to it.
    if (!(o.step_s > 0 && o.step_s <= 0.05))
      throw std::invalid_argument("--step-s " + std::to_string(o.step_s) +
                                  ": accepted (0, 0.05] s");
    cfg.sim.step = o.step_s;
  }
  io::EmgRecording rec = io::read_emg(o.emg);
  if (o.volts_per_unit != 0) {
    io::to_volts(&rec, o.volts_per_unit);
  } else if (const std::string other = io::channels_not_in_volts(rec);
             !other.empty() && !rec.units.empty() && !rec.units.front().empty()) {
    // The MVC normalises units away, so the run is the same in counts; a live replay sends
    // volts, though, rounded to float32 after the conversion, and equals this run only with it.
    std::cerr << "note: " << o.emg << ": channel " << other
              << ", not volts: to equal a live run of it (myofem-replay --volts-per-unit V), give "
                 "the same --volts-per-unit here\n";
  }
  const std::string channel_name =
      !o.channel.empty() ? o.channel : (!cfg.channel.empty() ? cfg.channel : rec.channels.front());
  const std::vector<double>& emg = rec.data[rec.channel(channel_name)];
  const double fs_emg = rec.sample_rate_hz;
  try {
    validate_emg_params(cfg.emg, fs_emg, "emg");
  } catch (const std::invalid_argument& e) {
    cfg.fail(e);
  }
  cfg.emg.mvc = run_mvc(cfg, rec, emg, channel_name);

  fs::create_directories(o.out);
  const io::LoadedMuscle muscle = io::load_muscle(cfg);
  for (const std::string& w : muscle.warnings) std::cerr << "warning: " << w << "\n";
  std::unique_ptr<FileMotion> motion;
  if (!o.motion.empty()) motion = load_motion(o, muscle.definition, rec, cfg.sim.step);
  // The daemon's own driver: the same samples, rounded to float32 (the wire's precision), to the
  // same steps, as a live replay of the file.
  MuscleDriver driver(muscle.definition, cfg.sim, cfg.emg, fs_emg);
  MuscleSimulator& sim = driver.simulator();
  StepThreads threads(cfg.threads > 0 ? cfg.threads : StepThreads::machine_default());
  sim.set_tasks(threads);
  const Surface surface = extract_surface(sim.model().mesh());
  io::PvdSeries series((fs::path(o.out) / "surface.pvd").string());
  std::ofstream csv(fs::path(o.out) / "state.csv");
  csv << "time_s,excitation,activation,force_N,ce_strain_mean,ce_strain_min,ce_strain_max,"
         "ce_strain_rate_mean,volume_ratio,contractile_force_N,cg_iterations,relative_residual,"
         "mtu_length_m,mtu_velocity_m_s,step_ok\n";

  const double h = cfg.sim.step;
  const double duration = emg.size() / fs_emg;
  const long steps = driver.schedule().steps_covering(static_cast<long>(emg.size()));
  const long frame_every = std::max(1L, std::lround(1.0 / (cfg.surface_rate_hz * h)));
  const bool tty = isatty(STDERR_FILENO);
  driver.begin_timeline(std::llround(rec.start_time_s * 1e9));
  size_t next_sample = 0;
  long failures = 0, frame = 0;
  double first_failure_s = 0;
  char row[512];
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    next_sample = driver.feed_until_due(emg, next_sample);
    if (motion) motion->cover(driver.due_end_ns(), &driver.motion());
    const MuscleOutputs& out = driver.step();
    if (!out.report.ok && failures++ == 0) first_failure_s = rec.start_time_s + out.time;
    std::snprintf(
        row, sizeof row,
        "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.3g,%.17g,%.17g,%d\n",
        rec.start_time_s + out.time, out.excitation, out.activation, out.force,
        out.fibers.strain_mean, out.fibers.strain_min, out.fibers.strain_max,
        out.fibers.strain_rate_mean, out.volume_ratio, out.contractile_force,
        out.report.solve.iterations, out.report.solve.relative_residual, out.mtu_length,
        out.mtu_velocity, out.report.ok ? 1 : 0);
    csv << row;
    if ((k + 1) % frame_every == 0) {
      char name[40];
      std::snprintf(name, sizeof name, "surface_%05ld.vtu", frame++);
      io::write_vtu_surface((fs::path(o.out) / name).string(), surface, sim.state().x);
      series.add(out.time, name);
    }
    if (tty && (k % 100 == 0 || k + 1 == steps)) {
      const int width = 40, done = static_cast<int>(width * (k + 1) / steps);
      std::fprintf(stderr, "\r  [%.*s%*s] %5.1f / %.1f s  force %7.1f N", done,
                   "########################################", width - done, "", out.time, duration,
                   out.force);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (tty) std::fprintf(stderr, "\n");
  csv.close();
  if (!csv) throw std::runtime_error((fs::path(o.out) / "state.csv").string() + ": write failed");
  std::cout << "simulated " << duration << " s of '" << channel_name << "' (" << rec.source << ", "
            << fs_emg << " Hz) in " << steps << " steps of " << h * 1e3 << " ms: " << wall
            << " s wall (" << steps / wall << " steps/s, " << duration / wall << "x real time, "
            << threads.threads() << (threads.threads() == 1 ? " thread" : " threads") << ")\n"
            << "MVC " << cfg.emg.mvc << (cfg.calibrate_mvc ? " (calibrated)" : "")
            << ", NaN samples treated as zero: " << rec.nan_samples
            << ", failed steps reset to rest: " << failures << "\n"
            << "wrote " << (fs::path(o.out) / "state.csv").string() << " and "
            << (fs::path(o.out) / "surface.pvd").string() << " (" << frame << " frames)\n";
  if (failures > 0) {
    // Each failed step restarted from rest: the states after it are not the muscle's. Say so
    // where a user looks, and fail the command, not only a count in the last line.
    std::cerr << "myofemd simulate: error: " << failures << " of " << steps
              << " steps failed (solver, NaN or inverted elements) and were reset to rest, the "
                 "first at t = "
              << first_failure_s << " s; state.csv's step_ok column marks them (0)\n";
    throw CLI::RuntimeError(kFailedStepsExit);
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  auto* c = app.add_subcommand("simulate", "Drive the config's muscle with an EMG recording");
  c->add_option("--config", opt->config, "YAML run configuration")->capture_default_str();
  c->add_option("--emg", opt->emg, "EMG recording: .csv (time_s,<channels>), .edf, .bdf, .gdf")
      ->required();
  c->add_option("--out", opt->out, "Output folder")->capture_default_str();
  c->add_option("--channel", opt->channel, "EMG channel (default: the config's, else the first)");
  c->add_option("--step-s", opt->step_s,
                "Step (s), in place of the config's fem.step_s: a daemon's muscles[].step_s");
  c->add_option("--volts-per-unit", opt->volts_per_unit,
                "Volts per file unit, for a file in ADC counts or of unstated unit, as "
                "myofem-replay --volts-per-unit converts it (default: the file as it is)");
  c->add_option("--motion", opt->motion,
                "Motion of the driven attachments, on the EMG's clock: .csv (time_s,<column>: a "
                "muscle-tendon length in m, or an angle in rad, or *_deg) or OpenSim .sto/.mot");
  c->add_option("--motion-column", opt->motion_column,
                "The motion file's column (default: its only one after time)");
  c->callback([opt] { run_simulate(*opt); });
}

}  // namespace myofem::cli
