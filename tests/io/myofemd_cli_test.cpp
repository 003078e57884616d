// The myofemd program as a user runs it.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/gmsh_mesh.hpp"

namespace {

namespace fs = std::filesystem;

std::string myofemd() {
  const char* bin = std::getenv("MYOFEM_BIN");
  return bin ? bin : "myofemd";
}

int run(const std::string& args, std::string* output = nullptr) {
  const fs::path log = fs::temp_directory_path() / "myofemd_cli_test.log";
  const int rc = std::system((myofemd() + " " + args + " > " + log.string() + " 2>&1").c_str());
  if (output) {
    std::stringstream s;
    s << std::ifstream(log).rdbuf();
    *output = s.str();
  }
  return rc;
}

TEST(MyofemdCli, MeshFusiformWritesThePaperMesh) {
  const fs::path out = fs::temp_directory_path() / "myofemd_cli_paper.msh";
  std::string text;
  ASSERT_EQ(run("mesh fusiform --out " + out.string(), &text), 0) << text;
  const myofem::TetMesh m = myofem::io::read_gmsh(out.string());
  EXPECT_EQ(m.node_count(), 1403);
  EXPECT_EQ(m.tet_count(), 7128);
}

TEST(MyofemdCli, MeshFusiformRefinesAndWritesVtu) {
  const fs::path out = fs::temp_directory_path() / "myofemd_cli_r2.vtu";
  std::string text;
  ASSERT_EQ(run("mesh fusiform --refine 2 --out " + out.string(), &text), 0) << text;
  EXPECT_NE(text.find("60192 tetrahedra"), std::string::npos) << text;
  EXPECT_GT(fs::file_size(out), 100000u);
}

TEST(MyofemdCli, RejectsAnUnknownOutputExtension) {
  std::string text;
  EXPECT_NE(run("mesh fusiform --out /tmp/x.stl", &text), 0);
  EXPECT_NE(text.find("accepted are .msh and .vtu"), std::string::npos) << text;
}

TEST(MyofemdCli, ContractWritesAParaViewSeries) {
  const fs::path out = fs::temp_directory_path() / "myofemd_cli_contract";
  fs::remove_all(out);
  std::string text;
  ASSERT_EQ(run("contract --duration 0.05 --out " + out.string(), &text), 0) << text;
  EXPECT_TRUE(fs::exists(out / "surface.pvd"));
  EXPECT_TRUE(fs::exists(out / "surface_00001.vtu"));
  std::ifstream csv(out / "state.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time_s,activation,force_N,volume_ratio", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 50);
}

}  // namespace
