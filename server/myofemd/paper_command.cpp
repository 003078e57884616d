// `myofemd paper`: the paper's figures (Berranen et al. Fig. 3-6) as CSV files and gnuplot PNGs,
// and Fig. 7, force-velocity, which the paper's isometric muscle could not show.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/installed_paths.hpp"
#include "emg/emg_excitation.hpp"
#include "fiber/hill_curves.hpp"
#include "formats/emg_recording.hpp"
#include "formats/vtk_writer.hpp"
#include "myofemd/commands.hpp"
#include "setup/muscle_loader.hpp"
#include "setup/simulation_config.hpp"
#include "sim/force_velocity_ramps.hpp"
#include "sim/paper_experiments.hpp"

namespace myofem::cli {
namespace {

namespace fs = std::filesystem;

struct PaperOptions {
  std::string out = "out/paper";
  std::string config = default_path("config/paper.yaml");
  std::string emg = default_path("data/emg/sample_emg.csv");
  std::string material = "config";  // or a MaterialModel's config name, for the muscle regions
  double poisson_ratio = 0;         // 0: the config's (corotational) or kIncompressibleNu
};

// nu of `--material nearly_incompressible` when none is given: kappa = 1000 mu, so that the
// belly keeps its volume within 0.1 % under the fibers' full pull (docs/physics.md).
constexpr double kIncompressibleNu = 0.4995;

// The config's muscle regions (not its tendons) get the model and nu that --material and
// --poisson-ratio name.
void apply_material(const PaperOptions& opt, io::RunConfig* cfg) {
  if (opt.material == "config") return;
  const MaterialModel model = material_model_from_string(opt.material);
  for (io::RegionSpec& region : cfg->muscle.regions) {
    if (region.tissue != Region::kMuscle) continue;
    region.material.model = model;
    if (opt.poisson_ratio > 0)
      region.material.poisson_ratio = opt.poisson_ratio;
    else if (model == MaterialModel::kNearlyIncompressible)
      region.material.poisson_ratio = kIncompressibleNu;
  }
}

std::vector<double> range(double a, double b, double step) {
  std::vector<double> v;
  for (double x = a; x <= b + 1e-9; x += step) v.push_back(std::round(x * 1e6) / 1e6);
  return v;
}

void plot(const fs::path& dir, const std::string& script) {
  const fs::path gp = dir / "plot.gp";
  std::ofstream(gp) << "set terminal pngcairo size 900,560\nset datafile separator ','\n"
                       "set termoption noenhanced\nset key top left\nset grid\n"
                    << script;
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot plot.gp 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) std::cerr << "gnuplot not available: CSVs only\n";
  fs::remove(gp);
}

// The figures are of the paper's generated spindle (its axis is z, its belly the muscle
// region): the config's materials and refinement, through the loader like any muscle.
MuscleDefinition paper_muscle(const io::RunConfig& cfg) {
  if (!cfg.muscle.mesh_file.empty())
    throw std::runtime_error(cfg.path +
                             ": myofemd paper reproduces the paper's figures on the "
                             "generated fusiform muscle (mesh.generate), not on mesh.file");
  return io::load_muscle(cfg, "paper").definition;
}

void figure3(const MuscleDefinition& muscle, const SimulatorConfig& base, const fs::path& dir) {
  std::ofstream csv(dir / "fig3.csv");
  csv << "method,parameter,activation,strain_mean,strain_min,strain_max,force_norm,gaussian,"
         "settled\n";
  const double b = base.hill.fl_width;
  auto write = [&](const char* method, const std::vector<SettledPoint>& pts) {
    for (const SettledPoint& p : pts) {
      csv << method << ',' << p.parameter << ',' << p.activation << ',' << p.strain_mean << ','
          << p.strain_min << ',' << p.strain_max << ','
          << p.contractile_force / (p.activation * base.hill.max_isometric_force) << ','
          << std::exp(-std::pow(p.strain_mean / b, 2)) << ',' << p.settled << '\n';
    }
  };
  // Full activation where the uniform state is stable (ascending limb); on the descending limb
  // it is not, and the fibers run at a = 0.1 (Fce is proportional to a: force_norm divides it).
  write("ends", sweep_initial_length(muscle, base, range(0.90, 1.00, 0.02), 1.0));
  write("ends", sweep_initial_length(muscle, base, range(1.02, 1.10, 0.02), 0.1));
  write("optimal_length", sweep_optimal_length(muscle, base, range(1.0, 1.6, 0.1)));
  SimulatorConfig low = base;
  std::vector<SettledPoint> desc;
  for (double r : range(0.6, 0.95, 0.05)) {
    low.optimal_length_ratio = r;
    MuscleSimulator sim(muscle, low);
    SettledPoint p = settle(sim, 0.1);
    p.parameter = r;
    desc.push_back(p);
  }
  write("optimal_length", desc);
  csv.close();  // flush before gnuplot reads it
  plot(dir,
       "set output 'fig3.png'\nset xlabel 'contractile strain eps_c'\n"
       "set ylabel 'Fce / (a F0)'\nset title 'Fig. 3: force-length of the contractile elements'\n"
       "g(x) = exp(-(x/" +
           std::to_string(b) +
           ")**2)\nset xrange [-0.8:0.8]\n"
           "plot g(x) title 'exp(-(eps/b)^2)' lw 2, "
           "'fig3.csv' using (strcol(1) eq 'ends' ? $4 : 1/0):7 skip 1 with points pt 7 title "
           "'ends moved', "
           "'' using (strcol(1) eq 'optimal_length' ? $4 : 1/0):7 skip 1 with points pt 5 "
           "title 'optimal length set apart'\n");
}

void figure5(const MuscleDefinition& muscle, const SimulatorConfig& base, const fs::path& dir) {
  const auto lambdas = range(0.90, 1.10, 0.02);
  const auto passive = sweep_initial_length(muscle, base, lambdas, 0.0);
  const auto active = sweep_initial_length(muscle, base, lambdas, 1.0);
  std::ofstream csv(dir / "fig5.csv");
  csv << "length_ratio,passive_N,total_N,active_N,active_axial_N,passive_settled,total_settled\n";
  for (size_t i = 0; i < lambdas.size(); ++i)
    csv << lambdas[i] << ',' << passive[i].tendon_force << ',' << active[i].tendon_force << ','
        << active[i].contractile_force << ',' << active[i].axial_fiber_force << ','
        << passive[i].settled << ',' << active[i].settled << '\n';
  csv.close();
  plot(dir,
       "set output 'fig5.png'\nset xlabel 'initial length / natural length'\n"
       "set ylabel 'force (N)'\nset title 'Fig. 5: force-length with the passive solid'\n"
       "plot 'fig5.csv' using 1:3 skip 1 with linespoints lw 2 title 'total (tendon, a = 1)', "
       "'' using 1:4 skip 1 with linespoints title 'active (fibers)', "
       "'' using 1:5 skip 1 with linespoints title 'active along the axis', "
       "'' using 1:2 skip 1 with linespoints title 'passive (a = 0)'\n");
}

void figure4(const MuscleDefinition& muscle, const SimulatorConfig& base, const fs::path& dir) {
  std::ofstream csv(dir / "fig4.csv");
  csv << "activation,max_belly_radius_m,volume_ratio,tendon_force_N\n";
  for (double a : {0.0, 0.5, 1.0}) {
    MuscleSimulator sim(muscle, base);
    const SettledPoint p = settle(sim, a);
    csv << a << ',' << p.max_belly_radius << ',' << p.volume_ratio << ',' << p.tendon_force << '\n';
    std::printf("Fig. 4: a = %.1f: largest belly radius %.3f mm, V/V0 %.4f, tendon %.1f N%s\n", a,
                1e3 * p.max_belly_radius, p.volume_ratio, p.tendon_force,
                p.settled ? "" : " (not settled)");
    char name[32];
    std::snprintf(name, sizeof name, "fig4_a%.1f.vtu", a);
    io::write_vtu_volume((dir / name).string(), sim.model().mesh(), sim.state().x);
  }
  csv.close();
  plot(dir,
       "set output 'fig4.png'\nset xlabel 'activation'\nset ylabel 'max belly radius (mm)'\n"
       "set y2label 'V / V0'\nset y2tics\nset title 'Fig. 4: swelling in isometric contraction'\n"
       "plot 'fig4.csv' using 1:($2*1000) skip 1 with linespoints lw 2 title 'radius', "
       "'' using 1:3 skip 1 axes x1y2 with linespoints title 'volume ratio'\n");
}

// The paper's contractile length (m), ten 1 cm elements: the optimal length at ratio 1.
constexpr double kPaperContractileLength = 0.10;

void figure7(const MuscleDefinition& paper, const SimulatorConfig& config, const fs::path& dir) {
  // The insertion driven along the line of action; 1 ms steps (a 0.1 s ramp in 100 steps),
  // without gravity, as the validation test (tests/validation/moving_muscle_test.cpp).
  MuscleDefinition driven = paper;
  driven.attachments.back().kind = AttachmentKind::kTranslation;
  SimulatorConfig c = config;
  c.fem.gravity.setZero();
  c.step = 0.001;
  HillMuscleTendonParams unit;
  unit.hill = c.hill;
  const double optimal_length = kPaperContractileLength * c.optimal_length_ratio;
  std::ofstream csv(dir / "fig7.csv");
  csv << "speed_lopt_s,fiber_rate_3d,force_ratio_3d,fv_3d,fiber_rate_1d,force_ratio_1d,fv_1d,ok\n";
  for (double speed : {-2.0, -1.5, -1.0, -0.5, -0.25, 0.25, 0.5, 1.0, 1.5, 2.0}) {
    const ForceVelocityPoint p = force_velocity_ramp(driven, c, speed, optimal_length);
    csv << speed << ',' << p.fiber_rate << ',' << p.force_ratio << ',' << p.curve << ',';
    // The 1D unit has no steady state lengthening past its eccentric plateau's rate.
    if (speed <= 0.5) {
      const ForceVelocityPoint q = force_velocity_ramp_1d(unit, c.step, speed);
      csv << q.fiber_rate << ',' << q.force_ratio << ',' << q.curve;
    } else {
      csv << ",,";
    }
    csv << ',' << p.ok << '\n';
    std::printf("Fig. 7: %+.2f l_opt/s: fibers %+.3f l_opt/s, F / F_iso %.3f (curve %.3f)%s\n",
                speed, p.fiber_rate, p.force_ratio, p.curve, p.ok ? "" : " (a step failed)");
  }
  csv.close();
  std::ofstream curve(dir / "fig7_curve.csv");
  curve << "fiber_rate,fv\n";
  for (double v = -2.2; v <= 2.2 + 1e-9; v += 0.02)
    curve << v << ',' << force_velocity(c.hill, v) << '\n';
  curve.close();
  plot(dir,
       "set output 'fig7.png'\nset xlabel 'fibre velocity (optimal lengths / s)'\n"
       "set ylabel 'F / F_isometric'\nset key bottom right\n"
       "set title 'Fig. 7: force-velocity, constant-speed ramps at full activation'\n"
       "plot 'fig7_curve.csv' using 1:2 skip 1 with lines lw 2 title 'Hill curve (config)', "
       "'fig7.csv' using 2:3 skip 1 with points pt 7 ps 1.5 title '3D FEM muscle', "
       "'' using 5:6 skip 1 with points pt 5 ps 1.2 title '1D Hill unit'\n");
}

}  // namespace

Figure6 figure6(const io::RunConfig& cfg_in, const io::EmgRecording& rec, const fs::path* dir) {
  io::RunConfig cfg = cfg_in;
  const std::vector<double>& emg =
      rec.data[rec.channel(cfg.channel.empty() ? rec.channels.front() : cfg.channel)];
  try {
    validate_emg_params(cfg.emg, rec.sample_rate_hz, "emg");
  } catch (const std::invalid_argument& e) {
    cfg.fail(e);
  }
  if (cfg.calibrate_mvc)
    cfg.emg.mvc = calibrate_mvc(cfg.emg, rec.sample_rate_hz, emg, 0, emg.size());
  const HillComparison c =
      compare_with_hill_1d(paper_muscle(cfg), cfg.sim, cfg.emg, rec.sample_rate_hz, emg);
  Figure6 r{c.correlation, c.rms_difference,
            *std::max_element(c.force_3d.begin(), c.force_3d.end()),
            *std::max_element(c.force_1d.begin(), c.force_1d.end())};
  if (dir != nullptr) {
    std::ofstream csv(*dir / "fig6.csv");
    csv << "time_s,excitation,activation,force_3d_norm,force_1d_norm\n";
    char row[160];
    for (size_t k = 0; k < c.time.size(); ++k) {
      std::snprintf(row, sizeof row, "%.4f,%.6f,%.6f,%.6f,%.6f\n", c.time[k], c.excitation[k],
                    c.activation[k], c.force_3d[k] / r.peak_force_3d,
                    c.force_1d[k] / r.peak_force_1d);
      csv << row;
    }
    csv.close();
    plot(*dir,
         "set output 'fig6.png'\nset xlabel 'time (s)'\nset ylabel 'normalised force'\n"
         "set title 'Fig. 6: 3D FEM muscle vs 1D Hill model, correlation " +
             std::to_string(r.correlation).substr(0, 5) +
             "'\nplot 'fig6.csv' using 1:4 skip 1 with lines lw 2 title '3D model', "
             "'' using 1:5 skip 1 with lines title '1D Hill', '' using 1:2 skip 1 with lines lc "
             "rgb '#bbbbbb' title 'excitation'\n");
  }
  return r;
}

void add_paper_command(CLI::App& app) {
  auto opt = std::make_shared<PaperOptions>();
  auto* c = app.add_subcommand(
      "paper", "Reproduce the paper's Fig. 3-6 and Fig. 7, force-velocity (CSV + PNG)");
  c->add_option("--out", opt->out, "Output folder")->capture_default_str();
  c->add_option("--config", opt->config, "YAML run configuration")->capture_default_str();
  c->add_option("--emg", opt->emg, "Recording for Fig. 6")->capture_default_str();
  CLI::Option* material =
      c->add_option("--material", opt->material,
                    "The muscle regions' material model (tendons keep the config's): config (as "
                    "the config says), corotational (the paper's) or nearly_incompressible "
                    "(volume kept per node)")
          ->check(CLI::IsMember({std::string("config"), to_string(MaterialModel::kCorotational),
                                 to_string(MaterialModel::kNearlyIncompressible)}))
          ->capture_default_str();
  c->add_option("--poisson-ratio", opt->poisson_ratio,
                "nu of the muscle regions with --material (unitless, in (0, 0.5); default: "
                "the config's, or 0.4995 for nearly_incompressible)")
      ->check(CLI::Range(0.0, 0.4999999))
      ->needs(material);  // without --material it would be ignored
  c->callback([opt] {
    const fs::path dir = opt->out;
    fs::create_directories(dir);
    io::RunConfig cfg = io::load_run_config(opt->config);
    apply_material(*opt, &cfg);
    // Figures 3-5: settled isometric states, without gravity (the paper's force-length curves
    // are of the muscle alone), 5 ms steps to reach equilibrium sooner.
    SimulatorConfig statics = cfg.sim;
    statics.fem.gravity.setZero();
    statics.step = 0.005;
    const MuscleDefinition muscle = paper_muscle(cfg);
    figure3(muscle, statics, dir);
    std::cout << "Fig. 3: " << (dir / "fig3.csv").string() << "\n";
    figure4(muscle, statics, dir);
    std::cout << "Fig. 4: " << (dir / "fig4.csv").string() << "\n";
    figure5(muscle, statics, dir);
    std::cout << "Fig. 5: " << (dir / "fig5.csv").string() << "\n";
    const Figure6 f6 = figure6(cfg, io::read_emg(opt->emg), &dir);
    std::cout << "Fig. 6: " << (dir / "fig6.csv").string() << ": correlation 3D vs 1D "
              << f6.correlation << ", RMS difference " << f6.rms_difference
              << " (normalised), peaks " << f6.peak_force_3d << " N and " << f6.peak_force_1d
              << " N\n";
    figure7(muscle, cfg.sim, dir);
    std::cout << "Fig. 7: " << (dir / "fig7.csv").string() << "\n";
  });
}

}  // namespace myofem::cli
