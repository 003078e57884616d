#include "setup/simulation_config.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

std::string write(const std::string& name, const std::string& text) {
  const fs::path d =
      test::test_temp_dir("myofem_config_test");  // one per test: ctest runs them side by side
  std::ofstream(d / name) << text;
  return (d / name).string();
}

std::string error_of(const std::string& path) {
  try {
    load_run_config(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SimulationConfig, PaperConfigLoadsWithThePapersValues) {
  const RunConfig c = load_run_config(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml");
  EXPECT_EQ(c.muscle.refine, 1);
  EXPECT_TRUE(c.muscle.mesh_file.empty());
  ASSERT_EQ(c.muscle.regions.size(), 2u);
  EXPECT_EQ(c.muscle.regions[1].name, "tendon");
  EXPECT_EQ(c.muscle.regions[1].material.youngs_modulus, 400e6);
  EXPECT_EQ(c.sim.hill.max_isometric_force, 1000);
  EXPECT_EQ(c.sim.step, 0.001);
  EXPECT_EQ(c.emg.notch_hz, 50);
  EXPECT_TRUE(c.calibrate_mvc);
  EXPECT_EQ(c.sim.activation, ActivationModel::kFirstOrder);
}

TEST(SimulationConfig, UnknownKeysAreErrorsWithTheirLine) {
  const std::string p = write("unknown.yaml", "fem:\n  step_s: 0.001\n  stpe: 2\n");
  EXPECT_NE(error_of(p).find(p + ":3: unknown key 'fem.stpe' (accepted:"), std::string::npos)
      << error_of(p);
  const std::string s = write("section.yaml", "mesh:\n  refine: 1\nfibre:\n  x: 1\n");
  EXPECT_NE(error_of(s).find(":3: unknown section 'fibre'"), std::string::npos) << error_of(s);
}

TEST(SimulationConfig, AKeyGivenTwiceIsRefusedWithBothLines) {
  const std::string p = write("twice.yaml", "fem:\n  step_s: 0.001\n  step_s: 0.002\n");
  EXPECT_NE(error_of(p).find(p + ":3: 'fem.step_s' given twice (first at line 2)"),
            std::string::npos)
      << error_of(p);
  const std::string s = write("twice_section.yaml", "fem:\n  step_s: 0.001\nfem:\n  x: 1\n");
  EXPECT_NE(error_of(s).find(":3: 'fem' given twice (first at line 1)"), std::string::npos)
      << error_of(s);
  // In a list of maps too (the regions).
  const std::string r = write("twice_region.yaml", "materials:\n  - name: a\n    name: b\n");
  EXPECT_NE(error_of(r).find(":3: 'materials[0].name' given twice (first at line 2)"),
            std::string::npos)
      << error_of(r);
}

TEST(SimulationConfig, AKeyThatIsAMapOrAListIsRefusedNamingItsLine) {
  // Found by fuzzing: yaml-cpp's "bad conversion" escaped without the file or the line.
  const std::string m = write("mapkey.yaml", "fem:\n  ? {a: 1}\n  : 2\n");
  EXPECT_NE(error_of(m).find(m + ":2: a key under 'fem' is a map or a list: keys are plain words"),
            std::string::npos)
      << error_of(m);
  const std::string l =
      write("listkey.yaml", "attachments:\n  origin: {box: {min: ,[0], max: 1}}\n");
  EXPECT_NE(error_of(l).find(l + ":2: a key under 'attachments.origin.box' is a map or a list"),
            std::string::npos)
      << error_of(l);
}

TEST(SimulationConfig, AFileFarBeyondAnyConfigIsRefusedUnread) {
  // 2 MB of comments: a valid YAML map, refused by its size alone, naming it and the cap.
  std::string text = "fem:\n  step_s: 0.001\n";
  while (text.size() < (2u << 20)) text += "# " + std::string(78, 'x') + "\n";
  const std::string p = write("huge.yaml", text);
  EXPECT_NE(error_of(p).find(p + ": " + std::to_string(text.size()) +
                             " bytes: larger than any config (at most 1048576)"),
            std::string::npos)
      << error_of(p).substr(0, 200);
  // A small file whose aliases expand past any config's values.
  std::string laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'g'; ++c) {
    laughs += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) laughs += std::string(i ? ", *" : "*") + char(c - 1);
    laughs += "]\n";
  }
  const std::string l = write("laughs.yaml", laughs);
  EXPECT_NE(error_of(l).find("more than 100000 values"), std::string::npos) << error_of(l);
}

TEST(SimulationConfig, WrongTypesAreErrorsWithTheirLine) {
  const std::string p = write("type.yaml", "fiber:\n  max_isometric_force: strong\n");
  EXPECT_NE(error_of(p).find(":2: 'fiber.max_isometric_force' must be a number"), std::string::npos)
      << error_of(p);
  // Found by fuzzing: a section given as a scalar escaped as yaml-cpp's "operator[] call on a
  // scalar", naming neither file nor line.
  const std::string f = write("fiber.yaml", "mesh:\n  refine: 1\nfiber: 2.5\n");
  EXPECT_NE(error_of(f).find(f + ":3: 'fiber' must be a map of keys"), std::string::npos)
      << error_of(f);
  const std::string g = write("gravity.yaml", "fem:\n  gravity: [0, 1]\n");
  EXPECT_NE(error_of(g).find("'fem.gravity' must be [x, y, z]"), std::string::npos);
  const std::string c = write("choice.yaml", "fem:\n  rotation: euler\n");
  EXPECT_NE(error_of(c).find(":2: 'fem.rotation' = 'euler': accepted are none, polar, qr"),
            std::string::npos)
      << error_of(c);
}

TEST(SimulationConfig, OutOfRangeValuesNameKeyAndLine) {
  const std::string p = write(
      "range.yaml", "materials:\n  muscle:\n    youngs_modulus: 1.0e6\n    poisson_ratio: 0.5\n");
  EXPECT_NE(error_of(p).find(":4: materials.muscle.poisson_ratio = 0.5"), std::string::npos)
      << error_of(p);
  const std::string a = write("act.yaml", "activation:\n  model: neural\n  delay_ms: 90\n");
  EXPECT_NE(error_of(a).find(":3: activation.neural.delay_ms = 90"), std::string::npos)
      << error_of(a);
  const std::string t = write("threads.yaml", "fem:\n  step_s: 0.001\n  threads: 3\n");
  EXPECT_NE(error_of(t).find(":3: 'fem.threads' = 3: accepted 1 or 2"), std::string::npos)
      << error_of(t);
  const std::string syntax = write("syntax.yaml", "fem: [\n");
  EXPECT_NE(error_of(syntax).find("YAML syntax"), std::string::npos);
}

TEST(SimulationConfig, ThreadsDefaultToTheMachineAndAreReadWhenGiven) {
  EXPECT_EQ(io::load_run_config(write("none.yaml", "fem:\n  step_s: 0.001\n")).threads, 0);
  EXPECT_EQ(io::load_run_config(write("one.yaml", "fem:\n  threads: 1\n")).threads, 1);
}

TEST(SimulationConfig, EmgRangesAreCheckedAgainstTheRecordingsRate) {
  const std::string p = write("emg.yaml", "emg:\n  lowpass_hz: 6\n  highpass_hz: 800\n");
  const RunConfig c = load_run_config(p);
  try {
    validate_emg_params(c.emg, 1000, "emg");
    FAIL();
  } catch (const std::invalid_argument& e) {
    try {
      c.fail(e);
    } catch (const std::runtime_error& r) {
      EXPECT_NE(std::string(r.what()).find(p + ":3: emg.highpass.cutoff_hz = 800"),
                std::string::npos)
          << r.what();
    }
  }
}

}  // namespace
}  // namespace myofem::io
