// A limb hosted by myofemd as a process, and this test as its peer over loopback DDS: the joint's
// states on rt/myofem/<limb>/joint and each muscle's on its own topics, against the same limb
// run offline by `myofemd simulate`. Each test has its own DDS domain.

#include <gtest/gtest.h>
#include <signal.h>

#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "integration/daemon_peer.hpp"

namespace myofem::test {
namespace {

using namespace std::chrono_literals;

// One JointState_ as it came, copied out of the reader's loan.
struct JointRow {
  uint64_t seq = 0;
  int64_t sim_time_ns = 0;
  double angle = 0, velocity = 0, net_torque = 0, co_contraction = 0;
  bool ok = false, at_limit = false;
  std::vector<std::string> names;
  std::vector<std::array<double, 3>> muscles;  // force (N), torque (N m), moment arm (m)
};

struct JointPeer {
  JointPeer(const msgs::Participant& p, const std::string& limb)
      : reader(p, msgs::joint_topic(limb), msgs::QosProfile::kStateKeepEvery) {}
  void poll() {
    while (reader.take([&](const msgs::JointState& j, const dds_sample_info_t&) {
      JointRow r{j.seq,
                 j.sim_time_ns,
                 j.angle_rad,
                 j.angular_velocity_rad_s,
                 j.net_torque_n_m,
                 j.co_contraction,
                 j.step_ok,
                 j.at_limit,
                 {},
                 {}};
      for (uint32_t k = 0; k < j.muscles._length; ++k) {
        const msgs::JointMuscle& m = j.muscles._buffer[k];
        r.names.emplace_back(m.name);
        r.muscles.push_back({m.force_n, m.torque_n_m, m.moment_arm_m});
      }
      rows.push_back(std::move(r));
    }) > 0) {
    }
  }
  std::vector<JointRow> rows;
  msgs::Reader<msgs::JointState> reader;
};

// `text` with every `from` replaced by `to`.
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// config/limb-paper.yaml in `dir`, its muscles' configs by absolute path, in `mode`.
std::string limb_config(const std::string& dir, const std::string& mode) {
  std::string cfg = read_file(std::string(MYOFEM_SOURCE_DIR) + "/config/limb-paper.yaml");
  cfg = replace_all(cfg, "simulation: paper.yaml",
                    "simulation: " + std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml");
  cfg = replace_all(cfg, "  mode: isometric", "  mode: " + mode);
  std::ofstream(dir + "/limb.yaml") << cfg;
  return dir + "/limb.yaml";
}

// Two channels (emg1 flexor, emg2 extensor) of myofem-synth's agonist-antagonist pattern.
std::string synth_pair(const std::string& dir, double seconds) {
  Process synth({program("MYOFEM_SYNTH"), "--profile", "agonist-antagonist", "--channels", "2",
                 "--duration", std::to_string(seconds), "--out", dir + "/pair.csv"},
                dir + "/synth.log");
  EXPECT_EQ(synth.wait(60s), 0) << read_file(dir + "/synth.log");
  return dir + "/pair.csv";
}

// A slow flexion, 0 to 0.4 rad and back over 3 s, at 100 Hz.
std::string angle_file(const std::string& dir) {
  std::ofstream f(dir + "/angle.csv");
  f << "time_s,elbow_rad\n";
  for (int i = 0; i <= 400; ++i) {
    const double t = i * 0.01;
    f << t << "," << 0.2 * (1 - std::cos(2 * M_PI * t / 3.0)) << "\n";
  }
  return dir + "/angle.csv";
}

// The limb live (a daemon fed by myofem-replay of the EMG and, driven, the angle) against the
// same limb offline: every joint value and each muscle's share, exactly.
// The rows of an OpenSim .sto after its header: time, then one value per column.
std::vector<std::vector<double>> sto_rows(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line) && line != "endheader") {
  }
  std::getline(f, line);  // the column names
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, '\t');) v.push_back(std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}

// The recorder's recording, exported, against the offline joint.sto: every recorded moment of
// the stream's steps is the offline one of its time, exactly, and none is lost after the first
// (a reader that joined after the first states misses those alone).
void expect_recorded_joint_is_offline(const std::string& dir, Process* recorder, size_t steps) {
  ASSERT_EQ(recorder->signal_and_wait(SIGTERM, 20s), 0) << read_file(dir + "/record.log");
  const std::string log = read_file(dir + "/record.log");
  EXPECT_NE(log.find("rt/myofem/paper_pair/joint"), std::string::npos) << log;
  Process exporter({program("MYOFEM_EXPORT"), dir + "/rec.db", "--out", dir + "/export"},
                   dir + "/export.log");
  ASSERT_EQ(exporter.wait(60s), 0) << read_file(dir + "/export.log");
  const auto offline = sto_rows(dir + "/offline/joint.sto");
  // The stream's steps: after it, the daemon steps on the wall clock (emg-stale) until stopped.
  auto recorded = sto_rows(dir + "/export/paper_pair_joint.sto");
  ASSERT_EQ(offline.size(), steps);
  std::erase_if(recorded, [&](const std::vector<double>& r) {
    return std::llround(r[0] * 1e9) > std::llround(offline.back()[0] * 1e9);
  });
  ASSERT_GE(recorded.size(), steps * 9 / 10) << log;
  const size_t first = steps - recorded.size();  // the offline row of the first recorded
  for (size_t k = 0; k < recorded.size(); ++k) {
    ASSERT_EQ(std::llround(recorded[k][0] * 1e9), std::llround(offline[first + k][0] * 1e9))
        << "recorded row " << k;
    EXPECT_EQ(recorded[k][1], offline[first + k][1]) << "recorded row " << k;
  }
  EXPECT_TRUE(std::ifstream(dir + "/export/paper_pair_joint_muscles.csv").good());
}

// With `record`, myofem-record takes the limb beside and myofem-export's joint.sto of it must
// hold the offline joint.sto's moments.
void expect_limb_live_equals_offline(const std::string& name, int domain, const std::string& mode,
                                     size_t steps, bool record = false) {
  const std::string dir = make_temp_dir(name);
  const std::string emg = synth_pair(dir, 3.0);
  const std::string limb = limb_config(dir, mode);
  const bool driven = mode == "driven";
  const std::string angle = driven ? angle_file(dir) : "";
  const std::string config = write_daemon_config(
      dir, domain, {}, "",
      "limbs:\n  - limb: " + limb +
          "\n    emg_stream: emg0\n    channels: [emg1, emg2]\n    step_s: 0.005\n"
          "    mvc_calibration: " +
          emg + "\n");
  Process daemon({program("MYOFEM_BIN"), "run", "--config", config}, dir + "/myofemd.log");
  auto p = participant(domain);
  JointPeer joint(p, "paper_pair");
  MusclePeer flexor(p, "flexor"), extensor(p, "extensor"), whole(p, "paper_pair");
  ASSERT_TRUE(eventually(
      [&] {
        whole.poll();
        return whole.have_status && whole.status.state == myofem_msg_dds__EMG_STALE;
      },
      60s))
      << read_file(dir + "/myofemd.log");
  std::vector<std::string> replay_args = {
      program("MYOFEM_REPLAY"), "--emg",          emg, "--domain-id", std::to_string(domain),
      "--dds-config",           loopback_config()};
  std::vector<std::string> offline_args = {program("MYOFEM_BIN"),
                                           "simulate",
                                           "--config",
                                           limb,
                                           "--emg",
                                           emg,
                                           "--step-s",
                                           "0.005",
                                           "--out",
                                           dir + "/offline"};
  if (driven) {
    for (const char* a : {"--motion", angle.c_str(), "--muscle", "paper_pair"})
      replay_args.push_back(a);
    offline_args.push_back("--motion");
    offline_args.push_back(angle);
  }
  const auto poll_all = [&] {
    joint.poll();
    flexor.poll();
    extensor.poll();
    whole.poll();
  };
  std::unique_ptr<Process> recorder;
  if (record) {
    recorder = std::make_unique<Process>(
        std::vector<std::string>{program("MYOFEM_RECORD"), "--out", dir + "/rec.db", "--limb",
                                 "paper_pair", "--muscle", "flexor", "--muscle", "extensor",
                                 "--emg", "emg0", "--domain-id", std::to_string(domain),
                                 "--dds-config", loopback_config()},
        dir + "/record.log");
    // The replay starts once the daemon and the recorder read the EMG stream.
    for (const char* a : {"--readers", "2", "--wait", "30"}) replay_args.push_back(a);
  }
  Process replay(replay_args, dir + "/replay.log");
  ASSERT_TRUE(eventually(
      [&] {
        poll_all();
        return !replay.running();
      },
      60s));
  ASSERT_EQ(replay.wait(1s), 0) << read_file(dir + "/replay.log");
  ASSERT_TRUE(eventually(
      [&] {
        poll_all();
        return joint.rows.size() >= steps && flexor.states.size() >= steps &&
               extensor.states.size() >= steps;
      },
      30s))
      << joint.rows.size() << "\n"
      << read_file(dir + "/myofemd.log");
  poll_all();
  EXPECT_TRUE(whole.status.deterministic);
  // Each muscle's status carries its own MVC (its channel's, calibrated apart); the limb's none.
  ASSERT_TRUE(flexor.have_status && extensor.have_status);
  EXPECT_GT(flexor.status.mvc, 0);
  EXPECT_GT(extensor.status.mvc, 0);
  EXPECT_NE(flexor.status.mvc, extensor.status.mvc);
  EXPECT_EQ(whole.status.mvc, 0);
  EXPECT_EQ(whole.status.deadline_misses, 0u) << "a skipped step makes the runs differ";
  EXPECT_EQ(whole.status.late_refreshes, 0u);
  if (driven) {
    EXPECT_EQ(whole.status.motion_holds, 0u) << "a held angle makes the runs differ";
    EXPECT_EQ(msgs::rejected_total(whole.status.motion_rejected), 0u);
  }
  // The terminal view sees the limb too: its joint's line, each muscle's share in it.
  Process monitor({program("MYOFEM_MONITOR"), "--once", "--ascii", "--wait", "20", "--domain-id",
                   std::to_string(domain), "--dds-config", loopback_config()},
                  dir + "/monitor.log");
  ASSERT_EQ(monitor.wait(60s), 0) << read_file(dir + "/monitor.log");
  const std::string view = read_file(dir + "/monitor.log");
  EXPECT_NE(view.find("limb paper_pair, joint 'hinge': angle "), std::string::npos) << view;
  EXPECT_NE(view.find("(flexor "), std::string::npos) << view;
  EXPECT_NE(view.find(", extensor "), std::string::npos) << view;
  Process offline(offline_args, dir + "/simulate.log");
  ASSERT_EQ(offline.wait(180s), 0) << read_file(dir + "/simulate.log");

  std::ifstream csv(dir + "/offline/joint.csv");
  std::string line;
  std::getline(csv, line);
  size_t k = 0;
  double worst = 0, max_torque = 0, max_angle = 0;
  size_t worst_column = 0;
  std::string first_bad;  // of `pairs`: angle, velocity, torque, co-contraction, then 5 a muscle
  while (std::getline(csv, line) && k < steps) {
    std::vector<double> v;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::stod(cell));
    const JointRow& j = joint.rows[k];
    const msgs::MuscleState* m[2] = {&flexor.states[k], &extensor.states[k]};
    ASSERT_EQ(j.sim_time_ns, std::llround(v[0] * 1e9)) << "step " << k;
    ASSERT_EQ(j.muscles.size(), 2u);
    EXPECT_EQ(j.at_limit, v.back() != 0) << "step " << k;  // joint.csv's last column
    EXPECT_EQ(j.names[0], "flexor");
    EXPECT_EQ(m[0]->seq, j.seq);
    std::vector<std::pair<double, double>> pairs = {
        {v[1], j.angle}, {v[2], j.velocity}, {v[3], j.net_torque}, {v[4], j.co_contraction}};
    for (int i = 0; i < 2; ++i) {
      const double* c = &v[5 + 6 * i];  // excitation, activation, force, torque, arm, ok
      pairs.insert(pairs.end(), {{c[0], m[i]->excitation},
                                 {c[1], m[i]->activation},
                                 {c[2], j.muscles[i][0]},
                                 {c[3], j.muscles[i][1]},
                                 {c[4], j.muscles[i][2]}});
    }
    for (size_t i = 0; i < pairs.size(); ++i) {
      const auto& [offline_value, live] = pairs[i];
      const double d = std::abs(offline_value - live) / std::max(1e-12, std::abs(offline_value));
      if (d > worst) worst_column = i;
      if (d > 0 && first_bad.empty()) {
        std::ostringstream o;
        o << "step " << k << " value " << i << ": offline " << offline_value << ", live " << live;
        first_bad = o.str();
      }
      worst = std::max(worst, d);
    }
    max_torque = std::max(max_torque, std::abs(j.net_torque));
    max_angle = std::max(max_angle, std::abs(j.angle));
    ++k;
  }
  EXPECT_EQ(k, steps);
  EXPECT_EQ(worst, 0.0) << "worst relative difference, in value " << worst_column
                        << "; first: " << first_bad;
  EXPECT_GT(max_torque, 0.1);  // the recording drives the muscles
  if (driven) {
    EXPECT_GT(max_angle, 0.3);  // the angle stream turns the joint
  }
  EXPECT_EQ(daemon.signal_and_wait(SIGTERM, 20s), 0) << read_file(dir + "/myofemd.log");
  if (record) expect_recorded_joint_is_offline(dir, recorder.get(), steps);
}

// Driven, the limb takes the host's every input (its stream whole, the angle stream) and every
// output (each muscle's states, the joint's), and the recorder and export take the joint. An
// isometric limb is the driven one without the angle stream (limb_tests: a driven joint held
// at its first angle gives the isometric run bit for bit); one live run of it cost 7.5 s of
// the README's test command, so the isometric host is left to the lone muscles' live tests
// (a muscle without a motion stream, the same reception and loop).
TEST(LimbDaemon, ADrivenLimbLiveGivesItsOfflineJointExactlyAndItsRecordingExportsTheMoments) {
  expect_limb_live_equals_offline("limb_live_driven", 42, "driven", 600, /*record=*/true);
}

}  // namespace
}  // namespace myofem::test
