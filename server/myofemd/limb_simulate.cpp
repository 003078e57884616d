#include "myofemd/limb_simulate.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <vector>

#include "formats/emg_recording.hpp"
#include "formats/motion_recording.hpp"
#include "limb/limb_driver.hpp"
#include "myofemd/emg_mvc.hpp"
#include "myofemd/motion_file.hpp"
#include "runtime/step_threads.hpp"
#include "setup/limb_config.hpp"

namespace myofem::cli {
namespace {

namespace fs = std::filesystem;

// The driven mode's angle file (rad): inside the joint's range and covering the EMG's time.
FileMotion load_angle(const LimbSimulateOptions& o, const Hinge& hinge, const io::EmgRecording& rec,
                      double step_s) {
  FileMotion a{io::read_motion(o.angle, o.angle_column, io::MotionKind::kAngle)};
  const io::MotionRecording& m = a.file;
  // The joint turns by the change from the first sample (the rest pose), in rad as the wire
  // carries it: that change must stay in the range, give or take the wire's float rounding (a
  // file's 50 deg is 0.87266463 rad as a float, above the range's 0.87266462599 in double: the
  // driver holds it at the end of the range).
  constexpr double kFloatRounding = 1e-6;  // rad: float32's resolution near 1 rad is 6e-8
  for (size_t i = 0; i < m.value.size(); ++i) {
    const double change = static_cast<double>(m.wire_value(i)) - m.wire_value(0);
    if (change < hinge.min_angle - kFloatRounding || change > hinge.max_angle + kFloatRounding) {
      char what[256];
      std::snprintf(what, sizeof what,
                    ": line %zu: column '%s' turns the joint %.4g deg from its first sample, "
                    "outside hinge '%s''s range [%.4g, %.4g] deg",
                    static_cast<size_t>(m.line[i]), m.column.c_str(), change * 180 / M_PI,
                    hinge.name.c_str(), hinge.min_angle * 180 / M_PI, hinge.max_angle * 180 / M_PI);
      throw std::runtime_error(o.angle + what);
    }
  }
  require_motion_covers_emg(m, rec, step_s);
  return a;
}

}  // namespace

void run_limb_simulate(const LimbSimulateOptions& o) {
  io::LimbConfig cfg = io::load_limb_config(o.config);
  if (o.step_s != 0) {
    if (!(o.step_s > 0 && o.step_s <= 0.05))
      throw std::invalid_argument("--step-s " + std::to_string(o.step_s) +
                                  ": accepted (0, 0.05] s");
    for (io::LimbMuscleConfig& m : cfg.muscles) m.run.sim.step = o.step_s;
  }
  if (cfg.mode == io::JointMode::kDriven && o.angle.empty())
    throw std::invalid_argument(o.config +
                                ": limb.mode driven needs the joint angle: --motion FILE");
  if (cfg.mode != io::JointMode::kDriven && !o.angle.empty())
    throw std::invalid_argument("--motion " + o.angle + ": the joint is not driven (" + o.config +
                                ": limb.mode)");
  io::EmgRecording rec = io::read_emg(o.emg);
  if (o.volts_per_unit != 0) io::to_volts(&rec, o.volts_per_unit);
  const double fs = rec.sample_rate_hz;
  LimbDefinition limb = io::load_limb(cfg, rec.channels);
  for (size_t k = 0; k < limb.muscles.size(); ++k) {
    io::RunConfig& run = cfg.muscles[k].run;
    try {
      validate_emg_params(run.emg, fs, "emg");
    } catch (const std::invalid_argument& e) {
      run.fail(e);
    }
    const int c = limb.muscles[k].emg_channel;
    run.emg.mvc = run_mvc(run, rec, rec.data[c], rec.channels[c]);
    limb.muscles[k].emg = run.emg;
  }
  const double h = limb.muscles.front().config.step;
  std::optional<FileMotion> angle;
  if (cfg.mode == io::JointMode::kDriven) angle = load_angle(o, limb.hinge, rec, h);

  LimbDriver driver(limb, fs, static_cast<int>(rec.channels.size()));
  // One muscle per core: each muscle's step is a task (the same bits on one thread or two).
  const int wanted = cfg.muscles.front().run.threads;
  StepThreads threads(wanted > 0 ? wanted : StepThreads::machine_default());
  driver.set_tasks(threads);
  if (cfg.mode == io::JointMode::kFree) {
    driver.set_free(cfg.child, cfg.gravity);
    driver.set_external_torque(cfg.external_torque);
  }
  fs::create_directories(o.out);
  std::ofstream csv(fs::path(o.out) / "joint.csv");
  csv << "time_s,angle_rad,angular_velocity_rad_s,net_torque_N_m,co_contraction";
  for (const LimbMuscle& m : limb.muscles) {
    const std::string& n = m.muscle.name;
    csv << "," << n << "_excitation," << n << "_activation," << n << "_force_N," << n
        << "_torque_N_m," << n << "_moment_arm_m," << n << "_step_ok";
  }
  csv << ",at_limit\n";
  std::vector<std::pair<double, double>> moments;  // time (s), net torque (N m), for the .sto

  const long samples = static_cast<long>(rec.sample_count());
  std::vector<float> sample(rec.channels.size());
  driver.begin_timeline(std::llround(rec.start_time_s * 1e9));
  long steps = 0, failures = 0;
  char cell[64];
  const auto t0 = std::chrono::steady_clock::now();
  for (long n = 0; n < samples; ++n) {
    for (size_t c = 0; c < sample.size(); ++c)
      sample[c] = static_cast<float>(rec.data[c][static_cast<size_t>(n)]);
    driver.feed(sample);
    while (driver.step_due()) {
      if (angle) angle->cover(driver.due_end_ns(), &driver.angle());
      const JointOutputs& j = driver.step();
      ++steps;
      failures += j.ok ? 0 : 1;
      const double t = rec.start_time_s + j.time;
      std::snprintf(cell, sizeof cell, "%.6f", t);
      csv << cell;
      for (double v : {j.angle, j.angular_velocity, j.net_torque, j.co_contraction}) {
        std::snprintf(cell, sizeof cell, ",%.17g", v);
        csv << cell;
      }
      for (size_t k = 0; k < driver.muscle_count(); ++k) {
        const MuscleOutputs& m = driver.muscle(k).simulator().outputs();
        const AttachmentLoad& l = driver.load(k);
        for (double v : {m.excitation, m.activation, l.force.norm(), l.torque, l.moment_arm}) {
          std::snprintf(cell, sizeof cell, ",%.17g", v);
          csv << cell;
        }
        csv << "," << (m.report.ok ? 1 : 0);
      }
      csv << "," << (j.at_limit ? 1 : 0) << "\n";
      moments.emplace_back(t, j.net_torque);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  csv.close();
  if (!csv) throw std::runtime_error((fs::path(o.out) / "joint.csv").string() + ": write failed");
  // OpenSim's inverse-dynamics output: the generalized force of each coordinate, <name>_moment.
  std::ofstream sto(fs::path(o.out) / "joint.sto");
  sto << "Inverse Dynamics Generalized Forces (myofem " << cfg.name
      << ")\nversion=1\nnRows=" << moments.size() << "\nnColumns=2\ninDegrees=no\nendheader\ntime\t"
      << limb.hinge.name << "_moment\n";
  for (const auto& [t, tau] : moments) {
    std::snprintf(cell, sizeof cell, "%.6f\t%.17g\n", t, tau);
    sto << cell;
  }
  sto.close();
  if (!sto) throw std::runtime_error((fs::path(o.out) / "joint.sto").string() + ": write failed");
  const char* mode = cfg.mode == io::JointMode::kFree     ? "free"
                     : cfg.mode == io::JointMode::kDriven ? "driven"
                                                          : "isometric";
  std::cout << "simulated limb '" << cfg.name << "' (" << limb.muscles.size() << " muscles, "
            << mode << ") over " << static_cast<double>(samples) / fs << " s of " << rec.source
            << " in " << steps << " steps of " << h * 1e3 << " ms: " << wall << " s wall ("
            << static_cast<double>(samples) / fs / wall
            << "x real time); failed steps: " << failures << "\nwrote "
            << (fs::path(o.out) / "joint.csv").string() << " and "
            << (fs::path(o.out) / "joint.sto").string() << "\n";
  if (failures > 0)
    throw std::runtime_error(std::to_string(failures) + " of " + std::to_string(steps) +
                             " steps failed and were reset to rest; joint.csv's *_step_ok "
                             "columns mark them (0)");
}

}  // namespace myofem::cli
