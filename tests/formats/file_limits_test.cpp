// Files that lie about their size: counts no file of that size could hold, and files beyond any
// real one, are refused by every mesh reader (with the file, the line and the cap) before
// anything is allocated from them.
#include "formats/file_limits.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "formats/emg_recording.hpp"
#include "formats/gmsh_mesh.hpp"
#include "formats/tetgen_mesh.hpp"
#include "formats/vtu_mesh.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = test::test_temp_dir("myofem_limits") / name;
  std::ofstream(p) << text;
  return p;
}

template <typename Read>
std::string error_of(Read read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(FileLimits, CountsAreCheckedAgainstTheBytesPresent) {
  EXPECT_NO_THROW(check_count_fits(50, "the node count", 400, 8, "f.msh:5"));
  EXPECT_EQ(error_of([] { check_count_fits(51, "the node count", 400, 8, "f.msh:5"); }),
            "f.msh:5: the node count 51 cannot be: the file's 400 bytes hold at most 50 (each "
            "takes 8 bytes or more)");
  EXPECT_EQ(error_of([] { check_count_fits(-1, "the node count", 400, 8, "f.msh:5"); }),
            "f.msh:5: the node count -1 is negative");
}

TEST(FileLimits, GmshCountsBeyondTheFileAreRefusedNamingTheLine) {
  const std::string head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  const fs::path v2 = write("v2.msh", head + "$Nodes\n2000000000\n1 0 0 0\n$EndNodes\n");
  const std::string e2 = error_of([&] { read_gmsh(v2.string()); });
  EXPECT_NE(e2.find(v2.string() + ":5: the node count 2000000000 cannot be: the file's"),
            std::string::npos)
      << e2;
  const fs::path neg = write("neg.msh", head + "$Elements\n-3\n$EndElements\n");
  EXPECT_NE(error_of([&] { read_gmsh(neg.string()); }).find(":5: the element count -3 is negative"),
            std::string::npos);
  // Gmsh 4.1: a node block claiming a billion nodes once allocated their tags before reading.
  const fs::path v4 =
      write("v4.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 1000000000\n");
  const std::string e4 = error_of([&] { read_gmsh(v4.string()); });
  EXPECT_NE(e4.find(v4.string() + ":6: the block's node count 1000000000 cannot be"),
            std::string::npos)
      << e4;
}

TEST(FileLimits, TetgenAndVtuCountsBeyondTheFileAreRefused) {
  const fs::path d = test::test_temp_dir("myofem_limits");
  std::ofstream(d / "m.node") << "900000000 3 0 0\n0 0 0 0\n";
  const std::string e = error_of([&] { read_tetgen((d / "m").string()); });
  EXPECT_NE(e.find((d / "m.node").string() + ":1: the node count 900000000 cannot be"),
            std::string::npos)
      << e;
  std::ofstream(d / "t.node") << "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  std::ofstream(d / "t.ele") << "2000000000 4 0\n0 0 1 2 3\n";
  const std::string et = error_of([&] { read_tetgen((d / "t").string()); });
  EXPECT_NE(et.find((d / "t.ele").string() + ":1: the tetrahedron count 2000000000 cannot be"),
            std::string::npos)
      << et;
  const fs::path v = write("big.vtu",
                           "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n"
                           "<Piece NumberOfPoints=\"4000000000000\" NumberOfCells=\"1\">\n");
  const std::string ev = error_of([&] { read_vtu(v.string()); });
  EXPECT_NE(ev.find(v.string() + ":3: <Piece> NumberOfPoints = 4000000000000 cannot be"),
            std::string::npos)
      << ev;
}

TEST(FileLimits, FilesBeyondAnyRealOneAreRefusedUnread) {
  // Sparse: 600 MiB of nothing, made in no time and refused by its size alone.
  const fs::path big = test::test_temp_dir("myofem_limits") / "huge.msh";
  { std::ofstream(big) << "$MeshFormat\n"; }
  fs::resize_file(big, std::uintmax_t{600} << 20);
  const std::string e = error_of([&] { read_gmsh(big.string()); });
  EXPECT_EQ(e, big.string() + ": 629145600 bytes: larger than any mesh (at most 536870912)");
  fs::resize_file(big, std::uintmax_t{9} << 30);
  const std::string r = error_of([&] { read_emg_csv(big.string()); });
  EXPECT_EQ(
      r, big.string() + ": 9663676416 bytes: larger than any EMG recording (at most 8589934592)");
  fs::remove(big);
}

}  // namespace
}  // namespace myofem::io
