// The myofemd program as a user runs it.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "formats/gmsh_mesh.hpp"
#include "support/temp_dir.hpp"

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

TEST(MyofemdCli, VersionNamesTheRevisionAndTheLibrariesItWasBuiltWith) {
  std::string text;
  ASSERT_EQ(run("--version", &text), 0) << text;
  // "myofemd X.Y.Z (git REV)\nbuilt with Cyclone DDS A.B.C, Eigen A.B.C, SuiteSparse A.B.C
  // (CHOLMOD A.B.C)\n", each version three numbers.
  int v[15] = {};
  char revision[64] = {};
  const int fields = std::sscanf(
      text.c_str(),
      "myofemd %d.%d.%d (git %63[0-9a-z-])\nbuilt with Cyclone DDS %d.%d.%d, Eigen %d.%d.%d, "
      "SuiteSparse %d.%d.%d (CHOLMOD %d.%d.%d)",
      &v[0], &v[1], &v[2], revision, &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10],
      &v[11], &v[12], &v[13], &v[14]);
  EXPECT_EQ(fields, 16) << text;
  EXPECT_EQ(text.back(), '\n') << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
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

TEST(MyofemdCli, PaperRefusesAPoissonRatioWithoutAMaterial) {
  // --poisson-ratio applies to the regions --material sets; alone it would be ignored.
  std::string text;
  EXPECT_NE(run("paper --poisson-ratio 0.3 --out /tmp/myofem_paper_refused", &text), 0);
  EXPECT_NE(text.find("--material"), std::string::npos) << text;
  EXPECT_NE(run("paper --material rubber --out /tmp/myofem_paper_refused", &text), 0);
  EXPECT_NE(text.find("corotational"), std::string::npos) << text;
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

// The first `seconds` of the bundled recording, as its own file.
fs::path bundled_emg_cut(const fs::path& dir, double seconds) {
  std::ifstream in(std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv");
  const fs::path out = dir / "emg_cut.csv";
  std::ofstream o(out);
  std::string line;
  const int rows = static_cast<int>(seconds * 2000);  // 2 kHz
  for (int i = 0; i <= rows && std::getline(in, line); ++i) o << line << '\n';
  return out;
}

// config/paper.yaml with each `from` replaced by its `to` (a variant of the shipped muscle).
fs::path paper_variant(const fs::path& dir,
                       const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = slurp(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos)
      ADD_FAILURE() << "paper.yaml has no '" << from << "'";
    else
      text.replace(at, from.size(), to);
  }
  const fs::path p = dir / "variant.yaml";
  std::ofstream(p) << text;
  return p;
}

std::vector<double> column(const std::string& csv, int index) {
  std::vector<double> v;
  std::stringstream s(csv);
  std::string line;
  std::getline(s, line);
  while (std::getline(s, line)) {
    std::stringstream cells(line);
    std::string cell;
    for (int i = 0; i <= index; ++i) std::getline(cells, cell, ',');
    v.push_back(std::stod(cell));
  }
  return v;
}

// The golden states are the Release build's (-march=x86-64-v3, no sanitizer, see
// tests/CMakeLists.txt): another build rounds differently (FMA contraction), so only that one
// has this test.
#ifdef MYOFEM_GOLDEN_BUILD
TEST(MyofemdCli, ThePaperConfigInItsNewWordsGivesTheEarlierReleasesStatesByteForByte) {
  // tests/data/paper_golden: `myofemd simulate` of config/paper.yaml on the first 4 s of the
  // bundled recording: the SHA-256 of its state.csv, and every 50th row to show where a
  // difference starts. Made by the release before muscles became definitions (commit 45e8685),
  // and made again when the step went on two threads (its element order and factor ordering
  // sum in another order: the tendon force moved by 1.2e-5 N at most, of 852 N). The states
  // are the same with fem.threads 1 or 2 (ThreadCountDoesNotChangeTheStates).
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_golden";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text;
  ASSERT_EQ(
      run("simulate --config " + std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml" + " --emg " +
              bundled_emg_cut(dir, 4.0).string() + " --out " + (dir / "out").string(),
          &text),
      0)
      << text;
  // Its first 12 columns: those the earlier releases wrote (the muscle-tendon length and
  // velocity came after, with driven attachments).
  ASSERT_EQ(std::system(("cut -d, -f1-12 " + (dir / "out" / "state.csv").string() +
                         " | sha256sum | cut -d' ' -f1 > " + (dir / "sha").string())
                            .c_str()),
            0);
  const std::string golden = std::string(MYOFEM_SOURCE_DIR) + "/tests/data/paper_golden/";
  EXPECT_EQ(slurp(dir / "sha"), slurp(golden + "state_4s.sha256"));
  std::stringstream want(slurp(golden + "state_4s_every50.csv")),
      got(slurp(dir / "out" / "state.csv"));
  std::string w, g;
  for (int row = 0; std::getline(got, g); ++row) {
    if (row % 50 != 0) continue;
    ASSERT_TRUE(std::getline(want, w));
    size_t end = 0;
    for (int c = 0; c < 12 && end != std::string::npos; ++c) end = g.find(',', end + (c > 0));
    ASSERT_EQ(g.substr(0, end), w) << "state.csv row " << row;
  }
}
#endif  // MYOFEM_GOLDEN_BUILD

// A driven insertion follows the --motion file (one sample late: causal), and pulls.
TEST(MyofemdCli, SimulateDrivesTheInsertionFromAMotionFile) {
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_motion";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path emg = bundled_emg_cut(dir, 0.5);
  // The muscle-tendon unit from 0.22 m, lengthened 4 mm/s, at 100 Hz (and a file that starts
  // too late for the EMG: another clock).
  std::ofstream motion(dir / "motion.csv"), late(dir / "late.csv");
  motion << "time_s,mtu_length_m\n";
  late << "time_s,mtu_length_m\n";
  for (int i = 0; i <= 60; ++i) {
    motion << 0.01 * i << "," << 0.22 + 0.004 * 0.01 * i << "\n";
    late << 10 + 0.01 * i << ",0.22\n";
  }
  motion.close();
  late.close();
  const fs::path driven = paper_variant(
      dir, {{"insertion: {surface: insertion}", "insertion: {surface: insertion, kind: driven}"}});
  std::string text;
  ASSERT_EQ(run("simulate --config " + driven.string() + " --emg " + emg.string() + " --motion " +
                    (dir / "motion.csv").string() + " --out " + (dir / "moved").string(),
                &text),
            0)
      << text;
  ASSERT_EQ(run("simulate --config " + std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml" +
                    " --emg " + emg.string() + " --out " + (dir / "held").string(),
                &text),
            0)
      << text;
  const std::string moved = slurp(dir / "moved" / "state.csv");
  const std::vector<double> t = column(moved, 0), length = column(moved, 12),
                            speed = column(moved, 13), force = column(moved, 3),
                            held = column(slurp(dir / "held" / "state.csv"), 3);
  ASSERT_EQ(t.size(), 500u);
  // The lengths travel as float32, as on the wire: 0.22 m to half of 2^-26 m, so a change
  // (a difference of two) to 1.5e-8 m, and a rate over one 10 ms interval to 1.5e-6 m/s.
  constexpr double kWireLength = 1.5e-8, kWireRate = 1.5e-6;
  const double rest = length.front() - 0.004 * std::max(0.0, t.front() - 0.01);
  for (size_t k = 0; k < t.size(); k += 50)
    EXPECT_NEAR(length[k] - rest, 0.004 * std::max(0.0, t[k] - 0.01), kWireLength) << "t " << t[k];
  EXPECT_NEAR(speed.back(), 0.004, kWireRate);
  // Stretched 2 mm by the end, the passive solid adds its pull to the held muscle's force.
  EXPECT_GT(force.back() - held.back(), 5.0);
  // Refused: a motion for a muscle with nothing driven, and one on another clock.
  EXPECT_NE(run("simulate --config " + std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml" +
                    " --emg " + emg.string() + " --motion " + (dir / "motion.csv").string() +
                    " --out " + (dir / "no").string(),
                &text),
            0);
  EXPECT_NE(text.find("is driven (attachments.<name>.kind: driven)"), std::string::npos) << text;
  EXPECT_NE(run("simulate --config " + driven.string() + " --emg " + emg.string() + " --motion " +
                    (dir / "late.csv").string() + " --out " + (dir / "no").string(),
                &text),
            0);
  EXPECT_NE(text.find("the motion must cover the EMG's time"), std::string::npos) << text;

  // What the live topic refuses, the file may not bring: a length of 1e30 m or of -5 m.
  for (const char* bad : {"1e30", "-5"}) {
    std::ofstream(dir / "bad.csv")
        << "time_s,mtu_length_m\n0,0.22\n0.25,0.22\n0.5," << bad << "\n0.75,0.22\n";
    EXPECT_NE(run("simulate --config " + driven.string() + " --emg " + emg.string() + " --motion " +
                      (dir / "bad.csv").string() + " --out " + (dir / "no").string(),
                  &text),
              0);
    EXPECT_NE(text.find("bad.csv:4: column 'mtu_length_m': a muscle-tendon length of"),
              std::string::npos)
        << text;
  }
  // A length the bounds let through but the muscle cannot follow (18 cm in one step): the
  // steps that fail are reset to rest, marked in state.csv, and the command fails (exit 3).
  {
    std::ofstream jump(dir / "jump.csv");
    jump << "time_s,mtu_length_m\n";
    for (int i = 0; i <= 60; ++i) jump << 0.01 * i << "," << (i < 25 ? 0.22 : 0.40) << "\n";
  }
  const int rc =
      run("simulate --config " + driven.string() + " --emg " + emg.string() + " --motion " +
              (dir / "jump.csv").string() + " --out " + (dir / "jump").string(),
          &text);
  ASSERT_TRUE(WIFEXITED(rc)) << text;
  EXPECT_EQ(WEXITSTATUS(rc), 3) << text;
  EXPECT_NE(text.find("steps failed (solver, NaN or inverted elements) and were reset to rest"),
            std::string::npos)
      << text;
  const std::string jumped = slurp(dir / "jump" / "state.csv");
  EXPECT_NE(jumped.substr(0, jumped.find('\n')).find(",step_ok"), std::string::npos);
  const std::vector<double> ok = column(jumped, 14);
  ASSERT_EQ(ok.size(), 500u);
  EXPECT_EQ(ok.front(), 1.0);
  EXPECT_NE(std::count(ok.begin(), ok.end(), 0.0), 0) << "no step marked failed";
}

// fem.threads changes how fast, never what: the states are the same bytes with 1 and 2.
TEST(MyofemdCli, ThreadCountDoesNotChangeTheStates) {
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_threads";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path emg = bundled_emg_cut(dir, 1.5);
  std::string text;
  for (const char* threads : {"1", "2"}) {
    const fs::path cfg = paper_variant(
        dir, {{"  cg_tolerance:", std::string("  threads: ") + threads + "\n  cg_tolerance:"}});
    ASSERT_EQ(run("simulate --config " + cfg.string() + " --emg " + emg.string() + " --out " +
                      (dir / threads).string(),
                  &text),
              0)
        << text;
    EXPECT_NE(text.find(std::string(threads) + (threads[0] == '1' ? " thread)" : " threads)")),
              std::string::npos)
        << text;
  }
  EXPECT_EQ(slurp(dir / "1" / "state.csv"), slurp(dir / "2" / "state.csv"));
}

TEST(MyofemdCli, FibersWritesTheFibersAndTheirFileReproducesTheRunExactly) {
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_fibers";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cfg = std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml";
  std::string text;
  ASSERT_EQ(run("fibers --config " + cfg + " --out " + (dir / "fibers").string(), &text), 0)
      << text;
  EXPECT_NE(text.find("fibers: 61, 10 Hill elements each"), std::string::npos) << text;
  EXPECT_NE(text.find("pennation at the insertion (deg)"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir / "fibers" / "fibers.vtu"));
  const fs::path from_file =
      paper_variant(dir, {{"  source: generator",
                           "  source: file\n  file: " + (dir / "fibers" / "fibers.csv").string()}});
  const fs::path emg = bundled_emg_cut(dir, 1.0);
  for (const auto& [config, out] : {std::pair{fs::path(cfg), "built_in"}, {from_file, "file"}})
    ASSERT_EQ(run("simulate --config " + config.string() + " --emg " + emg.string() + " --out " +
                      (dir / out).string(),
                  &text),
              0)
        << text;
  EXPECT_EQ(slurp(dir / "built_in" / "state.csv"), slurp(dir / "file" / "state.csv"));
}

// The fibers' points of a fibers.csv, row by row (the header skipped).
std::vector<std::vector<double>> fiber_rows(const fs::path& csv) {
  std::vector<std::vector<double>> rows;
  std::stringstream s(slurp(csv));
  std::string line;
  std::getline(s, line);
  while (std::getline(s, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(MyofemdCli, FibersOfAMillimetreMeshReadBackAsTheyWereTraced) {
  // The bundled biceps is in mm (mesh.scale 0.001): fibers.csv is in the mesh's units, as
  // fiber.file reads it (it wrote metres, which read back a thousand times too small).
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_fibers_mm";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = slurp(std::string(MYOFEM_SOURCE_DIR) + "/config/biceps.yaml");
  text.replace(text.find("../data/"), 8, std::string(MYOFEM_SOURCE_DIR) + "/data/");
  std::ofstream(dir / "traced.yaml") << text;
  text.replace(text.find("  source: laplace"), 17,
               "  source: file\n  file: " + (dir / "traced" / "fibers.csv").string());
  std::ofstream(dir / "from_file.yaml") << text;
  std::string traced, read_back;
  ASSERT_EQ(run("fibers --config " + (dir / "traced.yaml").string() + " --out " +
                    (dir / "traced").string(),
                &traced),
            0)
      << traced;
  ASSERT_EQ(run("fibers --config " + (dir / "from_file.yaml").string() + " --out " +
                    (dir / "read_back").string(),
                &read_back),
            0)
      << read_back;
  const auto a = fiber_rows(dir / "traced" / "fibers.csv");
  const auto b = fiber_rows(dir / "read_back" / "fibers.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 100u);
  double worst = 0, largest = 0;
  for (size_t r = 0; r < a.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size()) << "row " << r;
    EXPECT_EQ(a[r][0], b[r][0]) << "row " << r;  // the fiber number
    for (size_t c = 1; c < 4; ++c) {
      worst = std::max(worst, std::abs(a[r][c] - b[r][c]));
      largest = std::max(largest, std::abs(a[r][c]));
    }
  }
  EXPECT_GT(largest, 100.0) << "the file is in the mesh's mm (the biceps is 30 cm long)";
  EXPECT_LE(worst, 1e-12 * largest) << "a rounding at most";
  // The same fibers: the same lengths and angles, to the printed digits.
  const auto from = [](const std::string& t) { return t.substr(t.find("fibers: ")); };
  EXPECT_EQ(from(traced).substr(0, from(traced).find("seeded")),
            from(read_back).substr(0, from(read_back).find("wrote")))
      << traced << "\n"
      << read_back;
}

TEST(MyofemdCli, ThePaperMuscleFromItsMeshFileWithLaplaceFibersPullsLikeItsBuiltInFibers) {
  const fs::path dir = fs::temp_directory_path() / "myofemd_cli_laplace";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text;
  ASSERT_EQ(run("mesh fusiform --out " + (dir / "paper.msh").string(), &text), 0) << text;
  // The same muscle read from the file `myofemd mesh fusiform` wrote (its physical groups name
  // the attachments as paper.yaml does), with fibers traced through the Laplace field.
  const fs::path laplace = paper_variant(
      dir, {{"  generate: fusiform", "  file: " + (dir / "paper.msh").string() + "\n #"},
            {"  refine: 1", " #"},
            {"  source: generator", "  source: laplace\n  count: 61\n  elements: 10"}});
  const std::string emg = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv";
  const std::string cfg = std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml";
  for (const auto& [config, out] : {std::pair{fs::path(cfg), "built_in"}, {laplace, "laplace"}})
    ASSERT_EQ(run("simulate --config " + config.string() + " --emg " + emg + " --out " +
                      (dir / out).string(),
                  &text),
              0)
        << text;
  const std::vector<double> a = column(slurp(dir / "built_in" / "state.csv"), 3),
                            b = column(slurp(dir / "laplace" / "state.csv"), 3);
  ASSERT_EQ(a.size(), b.size());
  const double peak = *std::max_element(a.begin(), a.end());
  double worst = 0;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  EXPECT_GT(peak, 500);  // the recording's bursts
  EXPECT_LT(worst, 0.02 * peak) << "largest difference " << worst << " N of a " << peak
                                << " N peak";
  std::cout << "Laplace vs built-in fibers over the bundled recording: largest tendon-force "
               "difference "
            << worst << " N (" << 100 * worst / peak << " % of the " << peak << " N peak)\n";
}

}  // namespace

// A two-channel recording, as config/limb-paper.yaml's muscles take them: emg1 (the flexor's)
// active for its first `flexor_s`, emg2 (the extensor's) quiet (V).
fs::path pair_emg(const fs::path& dir, double seconds, double flexor_s) {
  const fs::path p = dir / "pair.csv";
  std::ofstream f(p);
  f << "time_s,emg1,emg2\n";
  f.precision(9);
  for (int n = 0; n < static_cast<int>(seconds * 1000); ++n) {
    const double t = n / 1000.0;
    // A deterministic stand-in for surface EMG: two incommensurate tones.
    const double wave = std::sin(2 * M_PI * 87 * t) + 0.5 * std::sin(2 * M_PI * 143 * t);
    f << t << "," << (t < flexor_s ? 1e-3 : 5e-5) * wave << "," << 5e-5 * wave << "\n";
  }
  return p;
}

std::vector<std::string> csv_header(const std::string& csv) {
  std::vector<std::string> names;
  std::stringstream line(csv.substr(0, csv.find('\n')));
  std::string cell;
  while (std::getline(line, cell, ',')) names.push_back(cell);
  return names;
}

int column_of(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << "no column " << name;
  return static_cast<int>(it - header.begin());
}

TEST(MyofemdCli, SimulateRunsALimbAndWritesItsJointTorqueAndAnOpenSimMoment) {
  const fs::path dir = myofem::test::test_temp_dir("myofemd_cli");
  const std::string cfg = std::string(MYOFEM_SOURCE_DIR) + "/config/limb-paper.yaml";
  // The MVC is calibrated over each channel's whole recording: 0.3 s, the flexor's burst in it.
  const fs::path emg = pair_emg(dir, 0.3, 0.2);
  std::string text;
  ASSERT_EQ(run("simulate --config " + cfg + " --emg " + emg.string() + " --out " +
                    (dir / "out").string(),
                &text),
            0)
      << text;
  const std::string csv = slurp(dir / "out" / "joint.csv");
  const std::vector<std::string> header = csv_header(csv);
  const std::vector<double> net = column(csv, column_of(header, "net_torque_N_m"));
  const std::vector<double> flexor = column(csv, column_of(header, "flexor_torque_N_m"));
  const std::vector<double> extensor = column(csv, column_of(header, "extensor_torque_N_m"));
  const std::vector<double> arm = column(csv, column_of(header, "flexor_moment_arm_m"));
  const std::vector<double> angle = column(csv, column_of(header, "angle_rad"));
  ASSERT_EQ(net.size(), 300u);  // one row per 1 ms step
  double peak = 0;
  size_t at = 0;
  for (size_t i = 0; i < net.size(); ++i) {
    EXPECT_EQ(net[i], flexor[i] + extensor[i]) << "row " << i;  // 17 digits: exact
    EXPECT_EQ(angle[i], 0.0);                                   // isometric
    if (flexor[i] > peak) peak = flexor[i], at = i;
  }
  EXPECT_GT(peak, 10.0);               // N m: the flexor's burst, about 30 mm times hundreds of N
  EXPECT_NEAR(arm[at], 0.030, 0.003);  // m: its insertion 30 mm from the axis, at rest
  // OpenSim's inverse-dynamics layout, the same moments.
  const std::string sto = slurp(dir / "out" / "joint.sto");
  EXPECT_NE(sto.find("nRows=300\nnColumns=2\ninDegrees=no\nendheader\ntime\thinge_moment\n"),
            std::string::npos)
      << sto.substr(0, 200);
  std::stringstream rows(sto.substr(sto.find("hinge_moment\n") + 13));
  double t = 0, moment = 0;
  size_t i = 0;
  while (rows >> t >> moment) EXPECT_EQ(moment, net[i++]);
  EXPECT_EQ(i, net.size());
}

TEST(MyofemdCli, TheRealElbowFlexesTo50DegreesWithItsMomentArmsOnThePublishedTrend) {
  // config/limb-elbow.yaml, driven: the real arm's biceps (emg1, its free distal tendon to the
  // radial tuberosity) and triceps (emg2) both at MVC while the elbow turns from the meshes'
  // pose to 50 degrees of flexion over 0.6 s (smooth), held at each end.
  const fs::path dir = myofem::test::test_temp_dir("myofemd_cli");
  const fs::path emg = dir / "elbow.csv", motion = dir / "flexion.csv", cfg = dir / "elbow.yaml";
  constexpr double kHold = 0.2, kRamp = 0.6, kEnd = 0.85, kTop = 50;  // s, s, s, degrees
  {
    std::ofstream f(emg);
    f << "time_s,emg1,emg2\n";
    f.precision(9);
    for (int n = 0; n <= 1000 * kEnd; ++n) {
      const double t = n / 1000.0;
      const double wave = 1e-3 * (std::sin(2 * M_PI * 87 * t) + 0.5 * std::sin(2 * M_PI * 143 * t));
      f << t << "," << wave << "," << wave << "\n";
    }
    std::ofstream m(motion);
    m << "time_s,elbow_deg\n";
    for (int n = 0; n <= 100 * kEnd; ++n) {
      const double t = n / 100.0, s = std::clamp((t - kHold) / kRamp, 0.0, 1.0);
      m << t << "," << std::min(kTop, kTop * (s - std::sin(2 * M_PI * s) / (2 * M_PI))) << "\n";
    }
    std::string text = slurp(std::string(MYOFEM_SOURCE_DIR) + "/config/limb-elbow.yaml");
    const auto swap = [&](const std::string& from, const std::string& to) {
      for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + 1))
        text.replace(at, from.size(), to);
    };
    swap("mode: isometric", "mode: driven");
    swap("simulation: arm-", "simulation: " + std::string(MYOFEM_SOURCE_DIR) + "/config/arm-");
    std::ofstream(cfg) << text;
  }
  std::string text;
  ASSERT_EQ(run("simulate --config " + cfg.string() + " --emg " + emg.string() + " --motion " +
                    motion.string() + " --step-s 0.005 --out " + (dir / "elbow").string(),
                &text),
            0)
      << text;  // 0: no step failed
  const std::string csv = slurp(dir / "elbow" / "joint.csv");
  const std::vector<std::string> header = csv_header(csv);
  const std::vector<double> angle = column(csv, column_of(header, "angle_rad"));
  const std::vector<double> biceps = column(csv, column_of(header, "biceps_torque_N_m"));
  const std::vector<double> triceps = column(csv, column_of(header, "triceps_torque_N_m"));
  const std::vector<double> biceps_arm = column(csv, column_of(header, "biceps_moment_arm_m"));
  const std::vector<double> triceps_arm = column(csv, column_of(header, "triceps_moment_arm_m"));
  ASSERT_EQ(angle.size(), 170u);
  // The axis's orientation (L x n): the biceps flexes, the triceps extends, throughout.
  for (size_t i = 20; i < angle.size(); ++i) {
    ASSERT_GT(biceps[i], 5.0) << "N m, row " << i;
    ASSERT_LT(triceps[i], -5.0) << "N m, row " << i;
  }
  // Elbow moment arms, the polynomial fit of measured ones (biomed.bas.bg's MuscleArms, angle a
  // in rad, cm): dBIC = 1.963 - 1.44 a + 3.031 a^2 + 0.887 a^3 - 1.418 a^4 + 0.285 a^5,
  // dTRI = -2.365 - 1.015 a + 1.92 a^2 - 1.035 a^3 + 0.257 a^4 - 0.0262 a^5: 1.96, 2.0 and
  // 2.9 cm, and -2.37, -2.5 and -2.3 cm, at 0, 23 and 50 degrees.
  const auto fit = [](const std::array<double, 6>& c, double a) {
    double v = 0;
    for (int k = 5; k >= 0; --k) v = v * a + c[k];
    return v / 100;  // m
  };
  const std::array<double, 6> bic{1.963, -1.44, 3.031, 0.887, -1.418, 0.285};
  const std::array<double, 6> tri{-2.365, -1.015, 1.92, -1.035, 0.257, -0.0262};
  // Rows at the ramp's start, middle and end (5 ms steps, the angle a motion sample behind):
  // 0, 23 and 50 degrees.
  const std::array<size_t, 3> rows{39, 99, 167};
  for (size_t r : rows) {
    const double a = angle[r];
    std::printf("elbow %.1f deg: biceps %.2f cm (fit %.2f), triceps %.2f cm (fit %.2f)\n",
                a * 180 / M_PI, 100 * biceps_arm[r], 100 * fit(bic, a), 100 * triceps_arm[r],
                100 * fit(tri, a));
  }
  EXPECT_NEAR(angle[rows[2]], kTop * M_PI / 180, 1e-5);  // the wire's float
  // The published trend: the biceps' arm grows with flexion, the triceps' shrinks past 23. The
  // sizes are not the fit's (docs/limb.md, "The real elbow": the biceps' 1.37, 2.66 and 3.74 cm
  // against 1.96, 1.90 and 2.93; the triceps' 1.90, 2.01 and 1.61 against 2.37, 2.52, 2.34):
  // with no humerus or brachialis behind it, the contracting biceps sinks toward the axis at
  // extension, and its straight tendon swings out fast as the forearm turns.
  EXPECT_GT(biceps_arm[rows[1]], biceps_arm[rows[0]] + 0.005);
  EXPECT_GT(biceps_arm[rows[2]], biceps_arm[rows[1]] + 0.005);
  EXPECT_GT(triceps_arm[rows[2]], triceps_arm[rows[1]] + 0.002);  // negative: smaller in size
  // The figures docs/limb.md quotes.
  EXPECT_NEAR(biceps_arm[rows[0]], 0.0137, 0.001);
  EXPECT_NEAR(biceps_arm[rows[1]], 0.0266, 0.001);
  EXPECT_NEAR(biceps_arm[rows[2]], 0.0374, 0.001);
  EXPECT_NEAR(triceps_arm[rows[0]], -0.0190, 0.001);
  EXPECT_NEAR(triceps_arm[rows[2]], -0.0161, 0.001);
}

TEST(MyofemdCli, ALimbsMistakesAreRefusedNamingTheFileLineAndKey) {
  const fs::path dir = myofem::test::test_temp_dir("myofemd_cli");
  const fs::path emg = pair_emg(dir, 0.05, 0.05);
  const std::string good = slurp(std::string(MYOFEM_SOURCE_DIR) + "/config/limb-paper.yaml");
  const auto refused = [&](const std::string& from, const std::string& to,
                           const std::string& expected, const std::string& extra = "") {
    std::string text = good;
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    const fs::path cfg = dir / "limb.yaml";
    std::ofstream(cfg) << text;
    fs::copy_file(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml", dir / "paper.yaml",
                  fs::copy_options::overwrite_existing);
    std::string out;
    EXPECT_NE(run("simulate --config " + cfg.string() + " --emg " + emg.string() + " --out " +
                      (dir / "out").string() + extra,
                  &out),
              0);
    EXPECT_NE(out.find(expected), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "out" / "joint.csv"));
  };
  refused("attachments: {origin: upper, insertion: lower}\n  - name: extensor",
          "attachments: {origin: scapula, insertion: lower}\n  - name: extensor",
          "limb.yaml:28: 'muscles[0].attachments.origin' = 'scapula': not a body of the limb "
          "(upper, lower)");
  refused("axis: [1, 0, 0]", "axis: [0, 0, 0]", "limb.yaml:13: 'limb.hinge.axis' must not be zero");
  refused("channel: emg2", "channel: triceps",
          "limb.yaml:31: 'muscles[1].channel' = 'triceps': the EMG recording has no such channel "
          "(it has emg1, emg2)");
  refused("mode: isometric",
          "mode: free\n  free: {mass_kg: 2, centre_of_mass: [0, 0, 0.5], "
          "gravity: [0, 0, 9.81]}",
          "'limb.free.inertia_kg_m2' must be > 0 (about the hinge axis): a body with no inertia "
          "cannot turn freely");
  // Two clocks: the extensor's own config at 2 ms steps.
  std::string slow = slurp(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml");
  slow.replace(slow.find("step_s: 0.001"), 13, "step_s: 0.002");
  std::ofstream(dir / "slow.yaml") << slow;
  refused("simulation: paper.yaml\n    channel: emg2", "simulation: slow.yaml\n    channel: emg2",
          "limb.yaml:30: 'muscles[1].simulation' = 'slow.yaml' steps every 0.002 s, muscle "
          "'flexor' (muscles[0]) every 0.001 s: a limb's muscles step on one clock");
  // An angle outside the range: 70 degrees on line 3 of the motion file.
  {
    std::ofstream angle(dir / "angle.csv");
    angle << "time_s,hinge_deg\n";
    for (int n = 0; n <= 100; ++n) angle << n / 1000.0 << "," << (n == 1 ? 70 : 0) << "\n";
  }
  refused("mode: isometric", "mode: driven",
          "angle.csv: line 3: column 'hinge_deg' turns the joint 70 deg from its first sample, "
          "outside hinge 'hinge''s range [-30, 60] deg",
          " --motion " + (dir / "angle.csv").string());
}
