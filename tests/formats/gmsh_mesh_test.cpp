#include "formats/gmsh_mesh.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mesh/fusiform_muscle.hpp"
#include "mesh/surface_extraction.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d =
      test::test_temp_dir("myofem_gmsh");  // one per test: ctest runs them side by side
  return d;
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string error_of(const fs::path& p) {
  try {
    read_gmsh(p.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kHeader22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
constexpr const char* kNodes22 = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";

TEST(GmshMesh, WriteReadRoundTripKeepsEverything) {
  const FusiformMuscle m = make_fusiform_muscle();
  const fs::path file = temp_dir() / "paper.msh";
  write_gmsh(file.string(), m.mesh, m.mesh.rest);
  const TetMesh r = read_gmsh(file.string());
  ASSERT_EQ(r.node_count(), m.mesh.node_count());
  ASSERT_EQ(r.tets, m.mesh.tets);
  EXPECT_EQ(r.region, m.mesh.region);
  EXPECT_EQ((r.rest - m.mesh.rest).cwiseAbs().maxCoeff(), 0.0);  // 17 digits: exact
}

// Meshes made by the real gmsh program from Debian, in both formats.
class RealGmsh : public ::testing::TestWithParam<std::string> {};

TEST_P(RealGmsh, ImportsAGmshMeshedCylinderWithTwoRegions) {
  if (std::system("command -v gmsh > /dev/null 2>&1") != 0) GTEST_FAIL() << "gmsh not installed";
  const fs::path d = temp_dir();
  // A cylinder in two stacked volumes: muscle (group 1) below, tendon (group 2) above.
  write_file(d / "cyl.geo", R"(SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 0.05, 0.01};
Cylinder(2) = {0, 0, 0.05, 0, 0, 0.03, 0.005};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
Physical Volume("muscle", 1) = {1};
Physical Volume("tendon", 2) = {2};
Mesh.MeshSizeMax = 0.004;
)");
  const std::string fmt = GetParam();
  const fs::path msh = d / ("cyl" + fmt + ".msh");
  const std::string cmd = "gmsh -3 -format msh" + fmt + " -o " + msh.string() + " " +
                          (d / "cyl.geo").string() + " > " + (d / "gmsh.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const TetMesh m = read_gmsh(msh.string());
  EXPECT_GT(m.tet_count(), 500);
  int muscle = 0, tendon = 0;
  for (Region r : m.region) (r == Region::kMuscle ? muscle : tendon)++;
  EXPECT_GT(muscle, 0);
  EXPECT_GT(tendon, 0);
  // Conforming, closed, and the volume of the two cylinders (faceted: slightly less).
  EXPECT_EQ(count_shared_faces(m).second, 0);
  const double v = mesh_volume(m, m.rest);
  const double exact = M_PI * (0.01 * 0.01 * 0.05 + 0.005 * 0.005 * 0.03);
  EXPECT_LT(v, exact);
  EXPECT_GT(v, 0.95 * exact);
  EXPECT_NO_THROW(extract_surface(m));
}

INSTANTIATE_TEST_SUITE_P(Formats, RealGmsh, ::testing::Values("22", "41"));

TEST(GmshMesh, RejectsUnknownElementTypesNamingTheLine) {
  const fs::path f = temp_dir() / "hex.msh";
  write_file(f, std::string(kHeader22) + kNodes22 +
                    "$Elements\n1\n1 5 2 1 1 1 2 3 4 1 2 3 4\n$EndElements\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find(f.string() + ":13:"), std::string::npos) << e;
  EXPECT_NE(e.find("type 5"), std::string::npos) << e;
}

TEST(GmshMesh, RejectsAnInvertedTetNamingItsLine) {
  const fs::path f = temp_dir() / "inv.msh";
  write_file(f,
             std::string(kHeader22) + kNodes22 + "$Elements\n1\n7 4 2 1 1 1 3 2 4\n$EndElements\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find(":13:"), std::string::npos) << e;
  EXPECT_NE(e.find("inverted"), std::string::npos) << e;
}

TEST(GmshMesh, RejectsDegenerateTets) {
  const fs::path f = temp_dir() / "flat.msh";
  write_file(f, std::string(kHeader22) +
                    "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n$EndNodes\n"
                    "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n");
  EXPECT_NE(error_of(f).find("degenerate"), std::string::npos);
}

TEST(GmshMesh, RejectsNonFiniteCoordinates) {
  const fs::path f = temp_dir() / "nan.msh";
  write_file(f, std::string(kHeader22) +
                    "$Nodes\n4\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
                    "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find(":7:"), std::string::npos) << e;
  EXPECT_NE(e.find("node 2 has a non-finite coordinate"), std::string::npos) << e;
}

// Files that lie in ways Gmsh never writes: tags below 1, lines longer than their entry, a
// 4.1 header whose total its blocks do not make.
TEST(GmshMesh, RejectsTagsBelowOneOverlongLinesAndTotalsTheBlocksContradict) {
  const fs::path d = temp_dir();
  const std::string tet = "$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n";
  for (const char* tag : {"0", "-1"}) {
    write_file(d / "tag.msh", std::string(kHeader22) + "$Nodes\n4\n" + tag +
                                  " 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n" + tet);
    const std::string e = error_of(d / "tag.msh");
    EXPECT_NE(e.find(":6: node tag " + std::string(tag) + ": Gmsh's tags are 1 or more"),
              std::string::npos)
        << e;
  }
  std::string long_line = "2 1 0 0";
  for (int i = 0; i < 10000; ++i) long_line += " 0";
  write_file(d / "long.msh", std::string(kHeader22) + "$Nodes\n4\n1 0 0 0\n" + long_line +
                                 "\n3 0 1 0\n4 0 0 1\n$EndNodes\n" + tet);
  const std::string e = error_of(d / "long.msh");
  EXPECT_NE(e.find(":7: a node line holds more than its 4 numbers"), std::string::npos) << e;
  EXPECT_LT(e.size(), 300u) << "the message quotes the line whole";
  write_file(d / "tet.msh", std::string(kHeader22) + kNodes22 +
                                "$Elements\n1\n1 4 2 1 1 1 2 3 4 4\n$EndElements\n");
  EXPECT_NE(error_of(d / "tet.msh").find(":13: a tetrahedron line holds more than"),
            std::string::npos);

  const auto v41 = [](const char* nodes_header, const char* elements_header) {
    return std::string("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n") + nodes_header +
           "\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n$Elements\n" +
           elements_header + "\n3 1 4 1\n1 1 2 3 4\n$EndElements\n";
  };
  write_file(d / "ok41.msh", v41("1 4 1 4", "1 1 1 1"));
  EXPECT_EQ(error_of(d / "ok41.msh"), "");
  write_file(d / "elements41.msh", v41("1 4 1 4", "1 2 1 2"));
  const std::string elements = error_of(d / "elements41.msh");
  EXPECT_NE(elements.find("the element blocks hold 1 elements, the $Elements header (line 17) "
                          "says 2"),
            std::string::npos)
      << elements;
  write_file(d / "nodes41.msh", v41("1 3 1 4", "1 1 1 1"));
  const std::string nodes = error_of(d / "nodes41.msh");
  EXPECT_NE(nodes.find(":6: the node blocks hold more than the 3 nodes the $Nodes header (line 5)"),
            std::string::npos)
      << nodes;
}

TEST(GmshMesh, RejectsReferencesToUndefinedNodes) {
  const fs::path f = temp_dir() / "ref.msh";
  write_file(f,
             std::string(kHeader22) + kNodes22 + "$Elements\n1\n1 4 2 1 1 1 2 3 9\n$EndElements\n");
  const std::string e = error_of(f);
  EXPECT_NE(e.find("node 9, which is not defined"), std::string::npos) << e;
  EXPECT_NE(e.find(":13:"), std::string::npos) << e;
}

TEST(GmshMesh, RejectsAMeshWithoutTets) {
  const fs::path f = temp_dir() / "empty.msh";
  write_file(f,
             std::string(kHeader22) + kNodes22 + "$Elements\n1\n1 2 2 1 1 1 2 3\n$EndElements\n");
  EXPECT_NE(error_of(f).find("no tetrahedra"), std::string::npos);
}

TEST(GmshMesh, RejectsUnknownPhysicalGroupsAndVersions) {
  const fs::path f = temp_dir() / "phys.msh";
  write_file(f,
             std::string(kHeader22) + kNodes22 + "$Elements\n1\n1 4 2 7 1 1 2 3 4\n$EndElements\n");
  EXPECT_NE(error_of(f).find("physical group 7"), std::string::npos);
  const fs::path g = temp_dir() / "v3.msh";
  write_file(g, "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n");
  EXPECT_NE(error_of(g).find("accepted are 2.2 and 4.1"), std::string::npos);
  EXPECT_NE(error_of(temp_dir() / "missing.msh").find("cannot open"), std::string::npos);
  const fs::path t = temp_dir() / "trunc.msh";
  write_file(t, std::string(kHeader22) + "$Nodes\n4\n1 0 0 0\n");
  EXPECT_NE(error_of(t).find("unexpected end of file"), std::string::npos);
}

}  // namespace
}  // namespace myofem::io
