#include "formats/vtu_mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "formats/vtk_writer.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "setup/muscle_loader.hpp"
#include "sim/paper_muscle.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() { return test::test_temp_dir("myofem_vtu"); }

std::string error_of(const fs::path& p) {
  try {
    read_vtu(p.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// One tetrahedron and a triangle, with `tail` replacing the cell arrays' end.
std::string one_tet(const std::string& format = "ascii", const std::string& types = "10 5",
                    const std::string& offsets = "4 7") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
         "<UnstructuredGrid>\n<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">\n"
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"" +
         format +
         "\">\n0 0 0 1 0 0 0 1 0 0 0 1\n</DataArray></Points>\n<Cells>\n"
         "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n0 1 2 3 0 1 2\n"
         "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n" +
         offsets + "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n" +
         types + "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

TEST(VtuMesh, ReadsWhatTheProjectWritesWithItsRegions) {
  const FusiformMuscle m = make_fusiform_muscle();
  const fs::path p = temp_dir() / "paper.vtu";
  write_vtu_volume(p.string(), m.mesh, m.mesh.rest);
  const LabelledMesh l = read_vtu(p.string());
  EXPECT_EQ(l.mesh.tets, m.mesh.tets);
  EXPECT_EQ(l.mesh.region, m.mesh.region);
  EXPECT_EQ(l.volume_groups, (std::vector<std::string>{"muscle", "tendon"}));
  // 9 significant digits: positions within a nanometre.
  EXPECT_LT((l.mesh.rest - m.mesh.rest).cwiseAbs().maxCoeff(), 1e-9);
}

// Not a file of ours: what VTK's own writer saves (Debian's python3-vtk9), Float32 points with
// an InformationKey inside their array, Int64 connectivity, read as the six tets of the cube it
// wrote; its default binary (appended, zlib) refused by name.
TEST(VtuMesh, ReadsTheAsciiVtuVtksOwnWriterSavesAndRefusesItsBinaryByName) {
  const fs::path d = temp_dir();
  const std::string script = std::string(MYOFEM_SOURCE_DIR) + "/tests/support/vtk_write_cube.py";
  for (const char* mode : {"ascii", "binary"})
    ASSERT_EQ(std::system(("/usr/bin/python3 " + script + " " + (d / mode).string() + ".vtu " +
                           mode + " > " + (d / "vtk.log").string() + " 2>&1")
                              .c_str()),
              0)
        << "VTK's python module (Debian's python3-vtk9)";
  const LabelledMesh l = read_vtu((d / "ascii.vtu").string());
  ASSERT_EQ(l.mesh.node_count(), 8);
  ASSERT_EQ(l.mesh.tet_count(), 6);
  double volume = 0;
  for (const Tet& t : l.mesh.tets) {
    Eigen::Matrix3d e;
    for (int k = 0; k < 3; ++k) e.col(k) = l.mesh.rest.col(t[k + 1]) - l.mesh.rest.col(t[0]);
    volume += e.determinant() / 6;
  }
  EXPECT_NEAR(volume, 1.0, 1e-12);  // the unit cube, every tet positive
  EXPECT_EQ(l.mesh.rest.col(7), Eigen::Vector3d(1, 1, 1));
  ASSERT_EQ(l.group_of_tet.size(), 6u);
  EXPECT_EQ(l.group_of_tet[0], l.group_of_tet[2]);
  EXPECT_NE(l.group_of_tet[2], l.group_of_tet[3]);
  EXPECT_EQ(l.mesh.region[5], Region::kTendon);  // "region" 2, the project's tendon
  const std::string e = error_of(d / "binary.vtu");
  EXPECT_NE(e.find((d / "binary.vtu").string()), std::string::npos) << e;
  EXPECT_NE(e.find("ASCII"), std::string::npos) << e;
}

TEST(VtuMesh, AVtuMuscleWithPlaneAttachmentsIsThePaperMuscle) {
  const fs::path d = temp_dir();
  const FusiformMuscle m = make_fusiform_muscle();
  write_vtu_volume((d / "paper.vtu").string(), m.mesh, m.mesh.rest);
  std::ofstream(d / "muscle.yaml") << R"(mesh:
  file: paper.vtu
attachments:
  origin: {plane: {point: [0, 0, 0], normal: [0, 0, 1], distance: 1.0e-6}}
  insertion: {plane: {point: [0, 0, 0.22], normal: [0, 0, 1], distance: 1.0e-6}}
materials:
  muscle: {youngs_modulus: 1.0e6}
  tendon: {youngs_modulus: 400.0e6}
fiber:
  source: constant
  count: 12
)";
  const LoadedMuscle l = load_muscle(load_run_config((d / "muscle.yaml").string()));
  EXPECT_EQ(l.definition.fixed_nodes(), make_paper_definition().fixed_nodes());
  EXPECT_EQ(l.definition.fibers.lines.size(), 12u);
}

TEST(VtuMesh, BadFilesAreRefusedNamingFileAndLine) {
  const fs::path d = temp_dir();
  const auto expect = [&](const std::string& text, const std::string& want) {
    std::ofstream(d / "bad.vtu") << text;
    const std::string e = error_of(d / "bad.vtu");
    EXPECT_NE(e.find(want), std::string::npos) << "got: " << e;
  };
  expect(one_tet(), "");  // the good one
  EXPECT_EQ(error_of(d / "bad.vtu"), "");
  expect(one_tet("binary"), "bad.vtu:5: DataArray '' has format 'binary': only ASCII");
  expect(one_tet("ascii", "12 5"), "bad.vtu:15: cell 0 has VTK type 12: only tetrahedra (10)");
  expect(one_tet("ascii", "10 5", "4 9"), "bad.vtu:12: offset 9 of cell 1 is outside");
  expect(one_tet("ascii", "10"), "bad.vtu:12: 2 offsets and 1 types for NumberOfCells = 2");
  expect("<VTKFile type=\"PolyData\">", "bad.vtu:1: not a VTK unstructured grid");
}

}  // namespace
}  // namespace myofem::io
