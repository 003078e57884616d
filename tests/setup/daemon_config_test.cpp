#include "setup/daemon_config.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml";

std::string write(const std::string& name, const std::string& text) {
  const fs::path d = test::test_temp_dir(
      "myofem_daemon_config_test");  // one per test: ctest runs them side by side
  std::ofstream(d / name) << text;
  return (d / name).string();
}

std::string error_of(const std::string& path) {
  try {
    load_daemon_config(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(DaemonConfig, TheShippedConfigHostsThePaperMuscleCalibratedFromTheBundledRecording) {
  const DaemonConfig c =
      load_daemon_config(std::string(MYOFEM_SOURCE_DIR) + "/config/myofemd.yaml");
  ASSERT_EQ(c.muscles.size(), 1u);
  EXPECT_EQ(c.muscles[0].name, "paper");
  EXPECT_EQ(c.muscles[0].emg_stream, "emg0");
  EXPECT_EQ(c.mesh_rate_hz, 60);
  EXPECT_EQ(c.status_rate_hz, 2);
  EXPECT_TRUE(fs::exists(c.dds_config));
  // The same MVC `myofemd simulate` calibrates from the same file (its log says 0.000984495).
  EXPECT_NEAR(c.muscles[0].mvc, 0.000984495, 1e-9);
  EXPECT_EQ(c.muscles[0].run.emg.mvc, c.muscles[0].mvc);
}

TEST(DaemonConfig, TwoMusclesWithTheirOwnStreams) {
  const std::string p = write("two.yaml", "muscles:\n  - name: left\n    simulation: " + kPaper +
                                              "\n    emg_stream: a\n    mvc: 0.002\n"
                                              "  - name: right\n    simulation: " +
                                              kPaper +
                                              "\n    emg_stream: b\n    channel: 1\n"
                                              "    channel_count: 2\n    mvc: 0.003\n");
  const DaemonConfig c = load_daemon_config(p);
  ASSERT_EQ(c.muscles.size(), 2u);
  EXPECT_EQ(c.muscles[1].channel, 1);
  EXPECT_EQ(c.muscles[1].mvc, 0.003);
  EXPECT_TRUE(c.dds_config.empty());
  EXPECT_EQ(c.muscles[0].run.threads, 0);  // paper.yaml leaves it to the machine
  // No daemon section: the defaults config/myofemd.yaml lists, real-time scheduling off.
  EXPECT_FALSE(c.realtime);
  EXPECT_EQ(c.stale_timeout_s, 0.5);
}

TEST(DaemonConfig, AMusclesThreadsOverrideItsSimulationsAndAreChecked) {
  const std::string m =
      "muscles:\n  - name: a\n    simulation: " + kPaper + "\n    emg_stream: s\n    mvc: 1\n";
  EXPECT_EQ(load_daemon_config(write("one.yaml", m + "    threads: 1\n")).muscles[0].run.threads,
            1);
  const std::string bad = write("three.yaml", m + "    threads: 3\n");
  EXPECT_NE(error_of(bad).find(":6: 'muscles[0].threads' = 3: accepted 1 or 2"), std::string::npos)
      << error_of(bad);
}

TEST(DaemonConfig, TheShippedLimbConfigHostsTwoMusclesEachCalibratedOnItsChannel) {
  const DaemonConfig c =
      load_daemon_config(std::string(MYOFEM_SOURCE_DIR) + "/config/myofemd-limb.yaml");
  EXPECT_TRUE(c.muscles.empty());
  ASSERT_EQ(c.limbs.size(), 1u);
  const LimbHostConfig& l = c.limbs[0];
  EXPECT_EQ(l.name, "paper_pair");  // the limb config's name
  EXPECT_EQ(l.channels, (std::vector<std::string>{"emg1", "emg2"}));
  ASSERT_EQ(l.mvc.size(), 2u);
  // Each muscle its own channel's MVC: the two channels' envelopes differ.
  EXPECT_GT(l.mvc[0], 0);
  EXPECT_GT(l.mvc[1], 0);
  EXPECT_NE(l.mvc[0], l.mvc[1]);
  for (const LimbMuscleConfig& m : l.limb.muscles) EXPECT_EQ(m.run.sim.step, 0.005);
  EXPECT_EQ(l.limb.muscles[1].run.emg.mvc, l.mvc[1]);
}

TEST(DaemonConfig, ALimbsMistakesNameFileLineAndKey) {
  const std::string limb = std::string(MYOFEM_SOURCE_DIR) + "/config/limb-paper.yaml";
  const std::string head = "limbs:\n  - limb: " + limb + "\n    emg_stream: s\n";
  const std::string calib = "    mvc_calibration: " + std::string(MYOFEM_SOURCE_DIR) +
                            "/data/emg/agonist_antagonist.csv\n";
  // A channel of one of its muscles missing from the stream's.
  const std::string missing = write("missing.yaml", head + "    channels: [emg1, emgX]\n" + calib);
  EXPECT_NE(error_of(missing).find(":4: 'limbs[0].channels' (emg1, emgX) lacks 'emg2', the "
                                   "channel of the limb's muscle 'extensor'"),
            std::string::npos)
      << error_of(missing);
  // Its muscles' names are topics too: a lone muscle of the same name clashes.
  const std::string clash =
      write("clash.yaml", "muscles:\n  - name: flexor\n    simulation: " + kPaper +
                              "\n    emg_stream: s\n    mvc: 1\n" + head +
                              "    channels: [emg1, emg2]\n" + calib);
  EXPECT_NE(error_of(clash).find("'limbs[0].limb's muscle' = 'flexor' is hosted twice"),
            std::string::npos)
      << error_of(clash);
  // A '-' is no topic name DDS takes.
  const std::string hyphen =
      write("hyphen.yaml", head + "    name: paper-pair\n    channels: [emg1, emg2]\n" + calib);
  EXPECT_NE(error_of(hyphen).find(":4: 'limbs[0].name' = 'paper-pair': accepted 1..64 of A-Z a-z "
                                  "0-9 _ (not 'emg' or 'muscles')"),
            std::string::npos)
      << error_of(hyphen);
  // paper.yaml calibrates its MVC: a live limb needs the trial.
  const std::string uncalibrated = write("nomvc.yaml", head + "    channels: [emg1, emg2]\n");
  EXPECT_NE(error_of(uncalibrated).find("give limbs[0].mvc_calibration"), std::string::npos)
      << error_of(uncalibrated);
}

TEST(DaemonConfig, BadValuesNameFileLineAndWhatIsAccepted) {
  const std::string m =
      "muscles:\n  - name: a\n    simulation: " + kPaper + "\n    emg_stream: s\n";
  EXPECT_NE(error_of(write("k.yaml", "daemon:\n  mesh_rate: 60\n" + m))
                .find(":2: unknown key 'daemon.mesh_rate' (accepted:"),
            std::string::npos);
  EXPECT_NE(error_of(write("r.yaml", "daemon:\n  max_lag_s: -1\n" + m + "    mvc: 1\n"))
                .find(":2: daemon.max_lag_s"),
            std::string::npos)
      << error_of(write("r.yaml", "daemon:\n  max_lag_s: -1\n" + m + "    mvc: 1\n"));
  const std::string key_twice = write("kt.yaml", m + "    emg_stream: t\n");
  EXPECT_NE(error_of(key_twice).find(":5: 'muscles[0].emg_stream' given twice (first at line 4)"),
            std::string::npos)
      << error_of(key_twice);
  const std::string noname = write("n.yaml", "muscles:\n  - name: a/b\n    emg_stream: s\n");
  EXPECT_NE(error_of(noname).find(":2: 'muscles[0].name' = 'a/b': accepted"), std::string::npos)
      << error_of(noname);
  const std::string twice =
      write("t.yaml", m + "    mvc: 1\n  - name: a\n    simulation: " + kPaper +
                          "\n    emg_stream: s\n    mvc: 1\n");
  EXPECT_NE(error_of(twice).find("'muscles[1].name' = 'a' is hosted twice"), std::string::npos)
      << error_of(twice);
  // paper.yaml says `mvc: calibrate`, which a live stream cannot do.
  EXPECT_NE(
      error_of(write("c.yaml", m)).find("give muscles[0].mvc (V) or muscles[0].mvc_calibration"),
      std::string::npos)
      << error_of(write("c.yaml", m));
  const std::string chan =
      write("ch.yaml", m + "    channel: 2\n    channel_count: 2\n    mvc: 1\n");
  EXPECT_NE(error_of(chan).find("muscles[0].channel = 2: accepted 0..1"), std::string::npos)
      << error_of(chan);
  const std::string dds = write("d.yaml", "dds:\n  config: nowhere.xml\n" + m + "    mvc: 1\n");
  EXPECT_NE(error_of(dds).find(":2: dds.config = "), std::string::npos) << error_of(dds);
  EXPECT_NE(error_of(write("none.yaml", "daemon: {}\n")).find("'muscles' must be a list"),
            std::string::npos);
}

TEST(DaemonConfig, ErrorsInTheFilesAMuscleNamesNameThisConfigsKeyToo) {
  const std::string missing =
      write("ms.yaml", "muscles:\n  - name: a\n    emg_stream: s\n    simulation: nope.yaml\n");
  EXPECT_NE(error_of(missing).find(missing + ":4: 'muscles[0].simulation' = 'nope.yaml': "),
            std::string::npos)
      << error_of(missing);
  EXPECT_NE(error_of(missing).find("nope.yaml: cannot open for reading"), std::string::npos);
  const std::string trial =
      write("mt.yaml", "muscles:\n  - name: a\n    emg_stream: s\n    simulation: " + kPaper +
                           "\n    mvc_calibration: none.csv\n");
  EXPECT_NE(error_of(trial).find(trial + ":5: 'muscles[0].mvc_calibration' = '"), std::string::npos)
      << error_of(trial);
}

}  // namespace
}  // namespace myofem::io
