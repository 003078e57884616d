// The myofemd program as a user runs it.

#include <gtest/gtest.h>

#include <algorithm>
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
  // One log per test: ctest runs tests in parallel.
  const fs::path log =
      fs::temp_directory_path() /
      ("myofemd_cli_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".log");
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

std::string slurp(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

TEST(MyofemdCli, SimulateIsRepeatableAndWritesTheStateColumns) {
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_simulate";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text;
  ASSERT_EQ(run("synth-emg --duration 1.2 --out " + (dir / "emg.csv").string(), &text), 0) << text;
  const std::string cfg = std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml";
  for (const char* out : {"a", "b"}) {
    ASSERT_EQ(run("simulate --config " + cfg + " --emg " + (dir / "emg.csv").string() + " --out " +
                      (dir / out).string(),
                  &text),
              0)
        << text;
  }
  const std::string a = slurp(dir / "a" / "state.csv"), b = slurp(dir / "b" / "state.csv");
  EXPECT_EQ(a, b);  // the same run twice gives identical files
  EXPECT_EQ(slurp(dir / "a" / "surface_00010.vtu"), slurp(dir / "b" / "surface_00010.vtu"));
  EXPECT_EQ(a.rfind("time_s,excitation,activation,force_N,ce_strain_mean,ce_strain_min,"
                    "ce_strain_max,",
                    0),
            0u);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 1 + 1200);  // header + one row per 1 ms step
}

TEST(MyofemdCli, SimulateRefusesABadConfigNamingTheLine) {
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_badcfg";
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "fem:\n  step_s: 0.001\n  solver: lu\n";
  std::ofstream(dir / "emg.csv") << "time_s,emg\n0,0\n0.001,1\n";
  std::string text;
  EXPECT_NE(run("simulate --config " + (dir / "bad.yaml").string() + " --emg " +
                    (dir / "emg.csv").string() + " --out " + (dir / "out").string(),
                &text),
            0);
  EXPECT_NE(text.find("bad.yaml:3: 'fem.solver' = 'lu'"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "out" / "state.csv"));  // nothing runs on a bad config
}

}  // namespace
