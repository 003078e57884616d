// A muscle from a config: the paper's muscle in the new words, a real gmsh mesh with named
// attachments and Laplace fibers, fibers from a file, and every refusal with what and where.

#include "setup/muscle_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/fiber_file.hpp"
#include "formats/gmsh_mesh.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "mesh/labelled_mesh.hpp"
#include "sim/paper_experiments.hpp"
#include "sim/paper_muscle.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

fs::path temp_dir() { return test::test_temp_dir("myofem_muscle"); }

fs::path write_config(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "muscle.yaml";
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const fs::path& config) {
  try {
    load_muscle(load_run_config(config.string()));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The paper's mesh as `myofemd mesh fusiform` writes it, with its physical groups.
fs::path paper_msh(const fs::path& dir) {
  const fs::path p = dir / "paper.msh";
  const FusiformMuscle m = make_fusiform_muscle();
  write_gmsh_labelled(p.string(), labelled_fusiform(m), m.mesh.rest);
  return p;
}

TEST(MuscleLoader, ThePaperConfigIsThePaperMuscle) {
  const RunConfig cfg = load_run_config(MYOFEM_SOURCE_DIR "/config/paper.yaml");
  const MuscleDefinition d = load_muscle(cfg).definition;
  const MuscleDefinition p = make_paper_definition();
  EXPECT_EQ(d.mesh.tets, p.mesh.tets);
  EXPECT_EQ(d.mesh.region, p.mesh.region);
  EXPECT_EQ(d.fixed_nodes(), p.fixed_nodes());
  ASSERT_EQ(d.fibers.lines.size(), 61u);
  EXPECT_EQ(d.fibers.lines, p.fibers.lines);
  EXPECT_TRUE(d.fibers.force_share.empty());
  EXPECT_EQ(d.line_of_action, Eigen::Vector3d::UnitZ());
}

TEST(MuscleLoader, AMeshFileWithNamedGroupsIsTheSameMuscle) {
  const fs::path d = temp_dir();
  paper_msh(d);
  const fs::path cfg = write_config(d, R"(mesh:
  file: paper.msh
attachments:
  origin: {surface: origin}
  insertion: {surface: insertion}
materials:
  muscle: {youngs_modulus: 1.0e6}
  tendon: {youngs_modulus: 400.0e6}
)");
  const LoadedMuscle m = load_muscle(load_run_config(cfg.string()));
  const MuscleDefinition p = make_paper_definition();
  EXPECT_EQ(m.definition.mesh.tets, p.mesh.tets);
  EXPECT_EQ(m.definition.mesh.region, p.mesh.region);
  EXPECT_EQ(m.definition.fixed_nodes(), p.fixed_nodes());
  EXPECT_NEAR((m.definition.line_of_action - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  // Laplace fibers by default on a file: 61, 10 elements each, shares summing to 1.
  ASSERT_EQ(m.definition.fibers.lines.size(), 61u);
  EXPECT_EQ(m.definition.fibers.lines[0].size(), 11u);
  double sum = 0;
  for (double s : m.definition.fibers.force_share) sum += s;
  EXPECT_NEAR(sum, 1, 1e-12);
}

TEST(MuscleLoader, FibersFromAFileAreTheGeneratorsExactly) {
  const fs::path d = temp_dir();
  write_fiber_csv((d / "fibers.csv").string(), make_paper_definition().fibers);
  const fs::path cfg = write_config(d, "fiber:\n  source: file\n  file: fibers.csv\n");
  const MuscleDefinition m = load_muscle(load_run_config(cfg.string())).definition;
  EXPECT_EQ(m.fibers.lines, make_paper_definition().fibers.lines);  // 17 digits: exact
  EXPECT_TRUE(m.fibers.force_share.empty());
}

TEST(MuscleLoader, AFiberFileWithAPointOutsideTheMeshIsRefusedNamingItAndTheKey) {
  const fs::path d = temp_dir();
  FiberLayout fibers = make_paper_definition().fibers;
  fibers.lines[3][2].x() += 1.0;  // a metre off
  write_fiber_csv((d / "fibers.csv").string(), fibers);
  const std::string e = error_of(write_config(d, "fiber:\n  source: file\n  file: fibers.csv\n"));
  EXPECT_NE(e.find("muscle.yaml:3: fiber.file: "), std::string::npos) << e;
  EXPECT_NE(e.find("fibers.csv: fiber 3 point 2 ("), std::string::npos) << e;
  EXPECT_NE(e.find("lies outside the mesh"), std::string::npos) << e;
}

// Meshes dir/NAME.geo with the real gmsh into dir/NAME.msh (Gmsh 2.2); false if gmsh fails.
bool mesh_with_gmsh(const fs::path& d, const std::string& name) {
  const std::string cmd = "gmsh -3 -format msh22 -o " + (d / (name + ".msh")).string() + " " +
                          (d / (name + ".geo")).string() + " > " + (d / "gmsh.log").string() +
                          " 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// The config of a pennate test muscle: dir/NAME.msh, its surfaces "origin" and "insertion" the
// attachments, the tendon along `line`, 20 Laplace fibres, no gravity, 5 ms steps.
fs::path pennate_config(const fs::path& d, const std::string& name, const Eigen::Vector3d& line) {
  std::ostringstream s;
  s.precision(17);
  s << "mesh:\n  file: " << name << ".msh\nattachments:\n  origin: {surface: origin}\n"
    << "  insertion: {surface: insertion, line_of_action: [" << line.x() << ", " << line.y() << ", "
    << line.z() << "]}\nfiber:\n  source: laplace\n  count: 20\n"
    << "fem:\n  gravity: [0, 0, 0]\n  step_s: 0.005\n";
  return write_config(d, s.str());
}

// The muscle of `rc` at a = 1, settled: its tendon force is F0 cos(angle) within 2 %.
void expect_pulls_f0_cos(const RunConfig& rc, const LoadedMuscle& m, double angle) {
  MuscleSimulator sim(m.definition, rc.sim);
  const SettledPoint p = settle(sim, 1.0);
  ASSERT_TRUE(p.settled);
  const double f0 = rc.sim.hill.max_isometric_force;
  EXPECT_NEAR(p.tendon_force, f0 * std::cos(angle), 0.02 * f0 * std::cos(angle));
}

// A real unipennate geometry, made by the real gmsh: two parallel aponeuroses, 60 mm long and
// 20 mm wide, at 25 degrees to the fibres that join them (35 mm, along x), 14.8 mm apart, as in
// the gastrocnemius or the deltoid's middle part; the tendon's line of action runs along the
// aponeuroses. Each aponeurosis spans a range of potentials along its length, so a fibre must
// end where it reaches the aponeurosis, not where its potential enters that range.
TEST(MuscleLoader, AUnipennateSlabsFibresRunFromAponeurosisToAponeurosisAtTheBuiltAngle) {
  if (std::system("command -v gmsh > /dev/null 2>&1") != 0) GTEST_FAIL() << "gmsh not installed";
  const fs::path d = temp_dir();
  const double angle_deg = 25, fibre = 0.035, aponeurosis = 0.06, width = 0.02;
  const double angle = angle_deg / kDegreesPerRadian;
  // The origin aponeurosis, spanned by y and (cos a, 0, sin a); the muscle is it swept 35 mm
  // along x, so the four other faces hold the fibres' direction and the swept face is the
  // insertion aponeurosis.
  std::ofstream(d / "slab.geo") << "a = " << angle << "; La = " << aponeurosis << "; W = " << width
                                << "; Lf = " << fibre << R"(;
Point(1) = {0, 0, 0}; Point(2) = {La * Cos(a), 0, La * Sin(a)};
Point(3) = {La * Cos(a), W, La * Sin(a)}; Point(4) = {0, W, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {Lf, 0, 0} { Surface{1}; };
Physical Volume("muscle") = {out[1]};
Physical Surface("origin") = {1};
Physical Surface("insertion") = {out[0]};
Mesh.MeshSizeMax = 0.004;
)";
  ASSERT_TRUE(mesh_with_gmsh(d, "slab"));
  const fs::path cfg =
      pennate_config(d, "slab", Eigen::Vector3d(std::cos(angle), 0, std::sin(angle)));
  const RunConfig rc = load_run_config(cfg.string());
  const LoadedMuscle m = load_muscle(rc);
  ASSERT_EQ(m.definition.fibers.lines.size(), 20u);
  // The aponeuroses' planes: through the origin and through (Lf, 0, 0), normal n.
  const Eigen::Vector3d along(std::cos(angle), 0, std::sin(angle)),
      n(std::sin(angle), 0, -std::cos(angle));
  const auto from_origin_plane = [&](const Eigen::Vector3d& x) { return std::abs(x.dot(n)); };
  const auto from_insertion_plane = [&](const Eigen::Vector3d& x) {
    return std::abs((x - Eigen::Vector3d(fibre, 0, 0)).dot(n));
  };
  for (size_t f = 0; f < m.definition.fibers.lines.size(); ++f) {
    const auto& line = m.definition.fibers.lines[f];
    double length = 0;
    for (size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
    EXPECT_NEAR(length, fibre, 0.02 * fibre) << "fiber " << f;
    // From one aponeurosis to the other: its ends on their planes (within a tenth of a mm).
    EXPECT_LT(from_origin_plane(line.front()), 1e-4) << "fiber " << f;
    EXPECT_LT(from_insertion_plane(line.back()), 1e-4) << "fiber " << f;
    // At the built angle to the line of action, along x.
    const Eigen::Vector3d dir = (line.back() - line.front()).normalized();
    EXPECT_NEAR(std::acos(std::min(1.0, dir.dot(along))) * kDegreesPerRadian, angle_deg, 1.0)
        << "fiber " << f;
    EXPECT_LT(std::acos(std::min(1.0, dir.x())) * kDegreesPerRadian, 1.0) << "fiber " << f;
  }
  expect_pulls_f0_cos(rc, m, angle);
}

// A unipennate block made by the real gmsh: a box of fibers along n, rotated by the pennation
// angle about y, its two end faces (the aponeuroses) slanted to the tendon's axis z.
TEST(MuscleLoader, AGmshPennateBlocksFibersRunAtItsPennationAngleAndPullF0CosAngle) {
  if (std::system("command -v gmsh > /dev/null 2>&1") != 0) GTEST_FAIL() << "gmsh not installed";
  const fs::path d = temp_dir();
  const double angle_deg = 20;
  std::ofstream(d / "block.geo") << R"(SetFactory("OpenCASCADE");
Box(1) = {-0.01, -0.01, 0, 0.02, 0.02, 0.04};
Rotate {{0, 1, 0}, {0, 0, 0}, )" << angle_deg
                                 << R"( * Pi / 180} { Volume{1}; }
Physical Volume("muscle") = {1};
Physical Surface("origin") = {5};
Physical Surface("insertion") = {6};
Mesh.MeshSizeMax = 0.004;
)";
  ASSERT_TRUE(mesh_with_gmsh(d, "block"));
  const fs::path cfg = pennate_config(d, "block", Eigen::Vector3d(0, 0, 1));
  const RunConfig rc = load_run_config(cfg.string());
  const LoadedMuscle m = load_muscle(rc);
  const double angle = angle_deg / kDegreesPerRadian;
  const Eigen::Vector3d n(std::sin(angle), 0, std::cos(angle));
  for (size_t f = 0; f < m.definition.fibers.lines.size(); ++f) {
    const auto& line = m.definition.fibers.lines[f];
    const Eigen::Vector3d dir = (line.back() - line.front()).normalized();
    const double to_z = std::acos(dir.z()) * kDegreesPerRadian;
    EXPECT_NEAR(to_z, angle_deg, 1.0) << "fiber " << f;
    EXPECT_LT(std::acos(std::min(1.0, dir.dot(n))) * kDegreesPerRadian, 1.0) << "fiber " << f;
  }
  expect_pulls_f0_cos(rc, m, angle);
}

TEST(MuscleLoader, BadMusclesAreRefusedNamingWhatAndWhere) {
  const fs::path d = temp_dir();
  paper_msh(d);
  const std::string head = "mesh:\n  file: paper.msh\n";
  const auto expect = [&](const std::string& body, const std::string& want) {
    const bool materials = body.find("materials:") != std::string::npos;
    const std::string tail = materials ? "" : "materials:\n  tendon: {youngs_modulus: 4.0e8}\n";
    const std::string e = error_of(write_config(d, head + body + tail));
    EXPECT_NE(e.find(want), std::string::npos) << "got: " << e;
  };
  expect("", "muscle.yaml:2: a mesh file needs 'attachments'");
  expect("attachments:\n  origin: {surface: origin}\n",
         "muscle.yaml:4: 'attachments.insertion' is required");
  expect("attachments:\n  origin: {surface: origin}\n  insertion: {surface: elbow}\n",
         "attachments.insertion: the mesh has no surface group 'elbow' (its groups: insertion, "
         "origin)");
  expect(
      "attachments:\n  origin: {surface: origin}\n"
      "  insertion: {plane: {point: [0, 0, 5], normal: [0, 0, 1], distance: 0.001}}\n",
      "attachments.insertion: selects no surface node");
  expect(
      "attachments:\n  origin: {surface: origin}\n"
      "  insertion: {box: {min: [-1, -1, -1], max: [1, 1, 0.001]}}\n",
      "attachments.insertion and attachments.origin touch");
  expect(
      "attachments:\n  origin: {surface: origin}\n  insertion: {surface: insertion}\n"
      "materials:\n  tendon: {youngs_modulus: 4.0e8}\n  belly: {youngs_modulus: 1.0e6}\n",
      "materials.belly: the mesh has no volume group 'belly'");
  expect(
      "  scale: 10000\nattachments:\n  origin: {surface: origin}\n"
      "  insertion: {surface: insertion}\n",
      "muscle.yaml:3: mesh.scale = 10000: the muscle would measure");
  expect(
      "attachments:\n  origin: {surface: origin, plane: {point: [0, 0, 0], normal: [0, 0, 1], "
      "distance: 0}}\n  insertion: {surface: insertion}\n",
      "'attachments.origin' must select its nodes one way");
  // A free tendon on the insertion alone, with a point and a stiffness.
  expect(
      "attachments:\n  origin: {surface: origin, tendon: {to: [0, 0, -1], stiffness_n_per_m: 1}}\n"
      "  insertion: {surface: insertion}\n",
      "muscle.yaml:4: 'attachments.origin.tendon': only the insertion takes a tendon");
  expect(
      "attachments:\n  origin: {surface: origin}\n"
      "  insertion: {surface: insertion, tendon: {to: [0, 0, 1], stiffness_n_per_m: 0}}\n",
      "muscle.yaml:5: 'attachments.insertion.tendon.stiffness_n_per_m' must be > 0");
  expect(
      "attachments:\n  origin: {surface: origin}\n"
      "  insertion: {surface: insertion, tendon: {stiffness_n_per_m: 1.0e5}}\n",
      "muscle.yaml:5: 'attachments.insertion.tendon' needs to (the point it inserts on");
  // A region by box that holds no tet.
  expect(
      "attachments:\n  origin: {surface: origin}\n  insertion: {surface: insertion}\n"
      "materials:\n  tendon: {youngs_modulus: 4.0e8}\n"
      "  tip: {youngs_modulus: 5.0e7, box: {min: [5, 5, 5], max: [6, 6, 6]}}\n",
      "muscle.yaml:8: materials.tip.box: holds no tetrahedron's centroid");
  // A fiber direction across the muscle: the lines leave through the side, far from either end.
  expect(
      "attachments:\n  origin: {surface: origin}\n  insertion: {surface: insertion}\n"
      "fiber:\n  source: constant\n  direction: [1, 0, 0]\n  count: 5\n",
      "fiber.source: fiber ");
}

TEST(MuscleLoader, AMeshInTwoPiecesIsRefused) {
  const fs::path d = temp_dir();
  // Two paper muscles side by side in one file.
  const FusiformMuscle m = make_fusiform_muscle();
  LabelledMesh two = labelled_fusiform(m);
  const int n = m.mesh.node_count();
  two.mesh.rest.conservativeResize(3, 2 * n);
  two.mesh.rest.rightCols(n) = m.mesh.rest;
  two.mesh.rest.rightCols(n).row(0).array() += 0.1;
  for (const Tet& t : m.mesh.tets)
    two.mesh.tets.push_back({t[0] + n, t[1] + n, t[2] + n, t[3] + n});
  two.mesh.region.insert(two.mesh.region.end(), m.mesh.region.begin(), m.mesh.region.end());
  two.group_of_tet.insert(two.group_of_tet.end(), two.group_of_tet.begin(), two.group_of_tet.end());
  write_gmsh_labelled((d / "two.msh").string(), two, two.mesh.rest);
  const std::string e = error_of(write_config(
      d,
      "mesh:\n  file: two.msh\nattachments:\n  origin: {surface: origin}\n"
      "  insertion: {surface: insertion}\nmaterials:\n  tendon: {youngs_modulus: 4.0e8}\n"
      "fiber:\n  source: constant\n"));
  EXPECT_NE(e.find("the mesh is in 2 pieces (tetrahedron 7128 is not connected"), std::string::npos)
      << "got: " << e;
}

// The bundled real biceps (Visible Human Male, meshed by scripts/mesh-biceps): its fibers run
// from the origin's end to the insertion's, and its potential rises steadily along it.
TEST(MuscleLoader, TheBundledBicepsTracesFibersEndToEndAndItsPotentialRisesAlongIt) {
  const LoadedMuscle m = load_muscle(load_run_config(MYOFEM_SOURCE_DIR "/config/biceps.yaml"));
  const MuscleDefinition& d = m.definition;
  EXPECT_EQ(d.mesh.tet_count(), 5687);
  ASSERT_EQ(d.fibers.lines.size(), 100u);
  // The origin is the surface above z = 270 mm, the insertion below 40 mm (config/biceps.yaml).
  for (size_t f = 0; f < d.fibers.lines.size(); ++f) {
    EXPECT_GT(d.fibers.lines[f].front().z(), 0.255) << "fiber " << f;
    EXPECT_LT(d.fibers.lines[f].back().z(), 0.05) << "fiber " << f;
    EXPECT_GT(d.fibers.force_share[f], 0.25 / 100) << "fiber " << f;  // no starved seed
  }
  // Mean potential over 20 mm slabs, from the insertion's tip (z = 9 mm) to the origin's
  // (338 mm): falls at every slab, no plateau (it rises from the origin to the insertion).
  ASSERT_TRUE(m.field);
  std::vector<double> sum(17, 0.0), count(17, 0.0);
  for (int i = 0; i < d.mesh.node_count(); ++i) {
    const int slab = static_cast<int>(d.mesh.rest(2, i) / 0.02);
    if (slab < 0 || slab >= 17) continue;
    sum[slab] += m.field->potential[i];
    count[slab] += 1;
  }
  for (int s = 1; s < 17; ++s) {
    ASSERT_GT(count[s], 0) << "slab " << s;
    EXPECT_LT(sum[s] / count[s], sum[s - 1] / count[s - 1]) << "slab " << s;
  }
}

}  // namespace
}  // namespace myofem::io
