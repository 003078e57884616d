// `myofemd fibers`: a muscle's fibers as the config defines them, written for ParaView before
// anything is simulated, with the numbers a user checks them by (count, lengths, pennation).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "common/installed_paths.hpp"
#include "formats/fiber_file.hpp"
#include "formats/fiber_vtk_writer.hpp"
#include "myofemd/commands.hpp"
#include "setup/muscle_loader.hpp"

namespace myofem::cli {
namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

struct FibersOptions {
  std::string config = default_path("config/paper.yaml");
  std::string out = "out/fibers";
};

// Smallest, mean and largest of `v`.
struct Spread {
  double min = 0, mean = 0, max = 0;
};
Spread spread(const std::vector<double>& v) {
  Spread s{v.front(), 0, v.front()};
  for (double x : v) {
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
    s.mean += x / static_cast<double>(v.size());
  }
  return s;
}

// Angle (degrees) between a fiber's end segment and the line of action.
double pennation_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& line) {
  const double c = std::abs((b - a).normalized().dot(line));
  return std::acos(std::min(1.0, c)) * kDegreesPerRadian;
}

void run_fibers(const FibersOptions& o) {
  namespace fs = std::filesystem;
  const io::RunConfig cfg = io::load_run_config(o.config);
  const io::LoadedMuscle m = io::load_muscle(cfg);
  for (const std::string& w : m.warnings) std::cerr << "warning: " << w << "\n";
  const MuscleDefinition& d = m.definition;
  fs::create_directories(o.out);
  const fs::path fibers_vtu = fs::path(o.out) / "fibers.vtu";
  const fs::path fibers_csv = fs::path(o.out) / "fibers.csv";
  io::write_vtu_fibers(fibers_vtu.string(), d.fibers);
  // In the mesh file's units, as fiber.file reads it back (mesh.scale).
  io::write_fiber_csv(fibers_csv.string(), d.fibers, cfg.muscle.scale);

  std::vector<double> length, at_origin, at_insertion;
  for (const auto& line : d.fibers.lines) {
    double l = 0;
    for (size_t i = 1; i < line.size(); ++i) l += (line[i] - line[i - 1]).norm();
    length.push_back(l * 1e3);
    at_origin.push_back(pennation_deg(line[0], line[1], d.line_of_action));
    at_insertion.push_back(pennation_deg(line[line.size() - 2], line.back(), d.line_of_action));
  }
  const Spread L = spread(length), po = spread(at_origin), pi = spread(at_insertion);
  std::printf(
      "muscle: %s, %d nodes, %d tets; worst aspect ratio %.3g, smallest dihedral %.3g deg\n",
      m.mesh_source.c_str(), d.mesh.node_count(), d.mesh.tet_count(), m.quality.worst_aspect_ratio,
      m.quality.min_dihedral_deg);
  for (const Attachment& a : d.attachments)
    std::printf("attachment %s: %zu nodes\n", a.name.c_str(), a.nodes.size());
  std::printf("line of action: (%.4f, %.4f, %.4f)\n", d.line_of_action[0], d.line_of_action[1],
              d.line_of_action[2]);
  std::printf("fibers: %zu, %zu Hill elements each\n", d.fibers.lines.size(),
              d.fibers.lines.front().size() - 1);
  std::printf("length (mm): min %.2f, mean %.2f, max %.2f\n", L.min, L.mean, L.max);
  std::printf("pennation at the origin (deg): min %.2f, mean %.2f, max %.2f\n", po.min, po.mean,
              po.max);
  std::printf("pennation at the insertion (deg): min %.2f, mean %.2f, max %.2f\n", pi.min, pi.mean,
              pi.max);
  if (!m.seed_area.empty()) {
    double total = 0;
    for (double a : m.seed_area) total += a;
    std::printf(
        "seeded on the widest cross-section (potential %.2f): %.1f mm^2; F0 split by "
        "area, shares %.4f..%.4f\n",
        m.seed_level, total * 1e6, spread(d.fibers.force_share).min,
        spread(d.fibers.force_share).max);
  }
  std::cout << "wrote " << fibers_vtu.string() << " and " << fibers_csv.string();
  if (m.field) {
    const fs::path field_vtu = fs::path(o.out) / "fiber_field.vtu";
    io::write_vtu_fiber_field(field_vtu.string(), d.mesh, d.region_of_tet, m.field->potential,
                              m.field->tet_direction);
    std::cout << " and " << field_vtu.string();
  }
  std::cout << " (open in ParaView)\n";
}

}  // namespace

void add_fibers_command(CLI::App& app) {
  auto opt = std::make_shared<FibersOptions>();
  auto* c = app.add_subcommand(
      "fibers", "Write the config's muscle fibers (polylines, CSV) and fiber field for ParaView");
  c->add_option("--config", opt->config, "YAML run configuration")->capture_default_str();
  c->add_option("--out", opt->out, "Output folder")->capture_default_str();
  c->callback([opt] { run_fibers(*opt); });
}

}  // namespace myofem::cli
