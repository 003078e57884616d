// `myofemd contract`: the main job until the EMG-driven runner lands. Each of the paper's 61
// fiber lines (one per section point) pulls its two belly-junction points together with
// a(t) F0 / Nf, a(t) ramping to full activation; no force-length or force-velocity scaling yet.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "fem/integrate/implicit_euler.hpp"
#include "formats/vtk_writer.hpp"
#include "mesh/surface_extraction.hpp"
#include "myofemd/commands.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem::cli {
namespace {

struct ContractOptions {
  std::string out = "out/contract";
  double duration = 1.0;      // s
  double ramp = 0.3;          // s, activation 0 -> 1
  double step = 1e-3;         // s
  double frame_rate = 30.0;   // Hz, surface frames written
  double max_force = 1000.0;  // N, F0
  int refine = 1;
  std::string solver = "pcg-factor";
};

void run_contract(const ContractOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out);
  PaperMuscle p = make_paper_muscle(o.refine);
  const FemModel& model = *p.model;
  ImplicitEulerStepper stepper(model, make_linear_solver(solver_kind_from_string(o.solver)));
  FemState state = FemState::at_rest(model);
  const Surface surface = extract_surface(model.mesh());
  const double v0 = mesh_volume(model.mesh(), model.mesh().rest);

  io::PvdSeries series((fs::path(o.out) / "surface.pvd").string());
  std::ofstream csv(fs::path(o.out) / "state.csv");
  csv << "time_s,activation,force_N,volume_ratio,cg_iterations,relative_residual\n";
  Eigen::Matrix3Xd external = Eigen::Matrix3Xd::Zero(3, model.node_count());
  const int steps = static_cast<int>(std::lround(o.duration / o.step));
  const int frame_every = std::max(1, static_cast<int>(std::lround(1.0 / (o.frame_rate * o.step))));
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k <= steps; ++k) {
    const double t = k * o.step;
    if (k > 0) {
      const double a = std::clamp(t / o.ramp, 0.0, 1.0);
      set_junction_pulls(p, state.x, a * o.max_force, &external);
      const StepReport r = stepper.step(o.step, external, &state);
      if (!r.ok)
        throw std::runtime_error("step " + std::to_string(k) + " failed (solver or state)");
      const double force = stepper.reaction_sum(p.distal_end).z();
      csv << t << ',' << a << ',' << force << ',' << mesh_volume(model.mesh(), state.x) / v0 << ','
          << r.solve.iterations << ',' << r.solve.relative_residual << '\n';
    }
    if (k % frame_every == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "surface_%05d.vtu", k / frame_every);
      io::write_vtu_surface((fs::path(o.out) / name).string(), surface, state.x);
      series.add(t, name);
    }
    if (k % 50 == 0 || k == steps) {
      std::fprintf(stderr, "\r  t = %.3f s  [%3d%%]", t, 100 * k / std::max(1, steps));
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "\n");
  std::cout << "contracted the paper's muscle (" << model.element_count() << " tets) for "
            << o.duration << " s in " << wall << " s wall (" << steps / wall << " steps/s)\n"
            << "final tendon force " << stepper.reaction_sum(p.distal_end).z()
            << " N, volume ratio " << mesh_volume(model.mesh(), state.x) / v0 << "\n"
            << "open " << (fs::path(o.out) / "surface.pvd").string() << " in ParaView; "
            << (fs::path(o.out) / "state.csv").string() << " has the force over time\n";
}

}  // namespace

void add_contract_command(CLI::App& app) {
  auto opt = std::make_shared<ContractOptions>();
  auto* c = app.add_subcommand("contract",
                               "Contract the paper's muscle (both ends fixed) by a ramped "
                               "activation; writes a ParaView series and state.csv");
  c->add_option("--out", opt->out, "Output folder")->capture_default_str();
  c->add_option("--duration", opt->duration, "Simulated time (s)")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  c->add_option("--ramp", opt->ramp, "Activation ramp time (s)")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  c->add_option("--step", opt->step, "Time step h (s)")
      ->check(CLI::Range(1e-5, 0.05))
      ->capture_default_str();
  c->add_option("--refine", opt->refine, "Mesh refinement factor (1: the paper's 7128 tets)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  c->add_option("--solver", opt->solver, "cholmod, pcg-jacobi, pcg-factor or pcg-two-level")
      ->capture_default_str();
  c->callback([opt] { run_contract(*opt); });
}

}  // namespace myofem::cli
