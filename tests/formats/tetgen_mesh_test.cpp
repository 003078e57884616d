#include "formats/tetgen_mesh.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mesh/surface_extraction.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d =
      test::test_temp_dir("myofem_tetgen");  // one per test: ctest runs them side by side
  return d;
}

TEST(TetgenMesh, ImportsABoxMeshedByTheRealTetgen) {
  if (std::system("command -v tetgen > /dev/null 2>&1") != 0)
    GTEST_FAIL() << "tetgen not installed";
  const fs::path d = temp_dir();
  // A 2 x 1 x 1 cm box as a TetGen .poly: 8 points, 6 quad facets.
  std::ofstream(d / "box.poly") << R"(8 3 0 0
1 0 0 0
2 0.02 0 0
3 0.02 0.01 0
4 0 0.01 0
5 0 0 0.01
6 0.02 0 0.01
7 0.02 0.01 0.01
8 0 0.01 0.01
6 0
1
4 1 2 3 4
1
4 5 6 7 8
1
4 1 2 6 5
1
4 2 3 7 6
1
4 3 4 8 7
1
4 4 1 5 8
0
0
)";
  const std::string cmd = "cd " + d.string() + " && tetgen -pq1.4a1e-8 -Q box.poly";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const TetMesh m = read_tetgen((d / "box.1").string());
  EXPECT_GT(m.tet_count(), 100);
  EXPECT_EQ(count_shared_faces(m).second, 0);
  EXPECT_NEAR(mesh_volume(m, m.rest), 0.02 * 0.01 * 0.01, 1e-12);
  EXPECT_NO_THROW(extract_surface(m));
}

TEST(TetgenMesh, RejectsBadNodeReferencesNamingTheLine) {
  const fs::path d = temp_dir();
  std::ofstream(d / "bad.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  std::ofstream(d / "bad.ele") << "1 4 0\n# comment\n0 0 1 2 8\n";
  try {
    read_tetgen((d / "bad").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.ele:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("node 8"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace myofem::io
