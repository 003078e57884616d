// The clients as a lab runs them, against real peers: a running myofemd, the recorder's SQLite
// file read by the real sqlite3, and each other (record -> export, record -> replay -> record).

#include <gtest/gtest.h>
#include <signal.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "integration/daemon_peer.hpp"

namespace myofem::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs a program to completion; returns its exit status and fills *out with stdout + stderr.
int run_program(const std::vector<std::string>& argv, const std::string& dir, std::string* out,
                std::chrono::seconds timeout = 30s) {
  static int n = 0;
  const std::string log = dir + "/run" + std::to_string(n++) + ".log";
  Process p(argv, log);
  const int rc = p.wait(timeout);
  *out = slurp(log);
  return rc;
}

std::string sqlite(const std::string& db, const std::string& sql, const std::string& dir) {
  std::string out;
  EXPECT_EQ(run_program({"/usr/bin/sqlite3", db, sql}, dir, &out), 0) << out;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// The daemon's first status within 20 s (it builds its muscles first); else its log.
::testing::AssertionResult daemon_answers(MusclePeer& peer, const std::string& log) {
  if (eventually(
          [&] {
            peer.poll();
            return peer.have_status;
          },
          20s))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no status from the daemon in 20 s\n" << slurp(log);
}

std::vector<std::string> domain_args(int domain) {
  return {"--domain-id", std::to_string(domain), "--dds-config", loopback_config()};
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Frame k of a known test stream: 2 channels, 20 samples, values that float32 holds exactly.
std::vector<float> test_frame(int k) {
  std::vector<float> v(40);
  for (int i = 0; i < 40; ++i) v[i] = static_cast<float>((k * 40 + i) % 997 - 498) / 1024.0f;
  return v;
}

TEST(Clients, MonitorOnceListsARunningDaemonsMuscleAndFailsWithoutOne) {
  const std::string dir = make_temp_dir("monitor");
  const std::string cfg = write_daemon_config(dir, 21, {{"biceps", "s1", ""}});
  Process daemon({program("MYOFEM_BIN"), "run", "--config", cfg}, dir + "/myofemd.log");
  std::string out;
  const int rc = run_program(
      with({program("MYOFEM_MONITOR"), "--once", "--ascii", "--wait", "20"}, domain_args(21)), dir,
      &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("biceps"), std::string::npos) << out;
  EXPECT_NE(out.find("emg-stale"), std::string::npos) << out;  // no EMG yet
  EXPECT_NE(out.find("7128 tets"), std::string::npos) << out;
  const int none = run_program(
      with({program("MYOFEM_MONITOR"), "--once", "--wait", "1"}, domain_args(22)), dir, &out);
  EXPECT_EQ(none, 1);
  EXPECT_NE(out.find("no muscle on DDS domain 22"), std::string::npos) << out;
}

TEST(Clients, RecordThenExportGivesBackExactlyWhatWasPublished) {
  const std::string dir = make_temp_dir("record_export");
  const std::string db = dir + "/rec.db";
  Process rec(with({program("MYOFEM_RECORD"), "--out", db, "--emg", "s1"}, domain_args(23)),
              dir + "/record.log");
  auto p = msgs::Participant({23, loopback_config()});
  EmgSource emg(p, "s1", 2000, 2);
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 10s))
      << slurp(dir + "/record.log");
  for (int k = 0; k < 50; ++k) emg.send(k, int64_t(k) * 10'000'000, test_frame(k));
  ASSERT_TRUE(emg.writer.wait_for_acks(5'000'000'000));
  std::this_thread::sleep_for(600ms);  // two commit periods
  ASSERT_EQ(rec.signal_and_wait(SIGTERM, 5s), 0) << slurp(dir + "/record.log");
  EXPECT_NE(slurp(dir + "/record.log").find("50 samples, 0 lost"), std::string::npos)
      << slurp(dir + "/record.log");

  // The real sqlite3 reads it without myofem.
  EXPECT_EQ(
      sqlite(db, "SELECT COUNT(*), MIN(seq), MAX(seq), SUM(sample_count) FROM emg_frame;", dir),
      "50|0|49|2000");
  EXPECT_EQ(sqlite(db, "PRAGMA journal_mode;", dir), "wal");

  std::string out;
  ASSERT_EQ(run_program({program("MYOFEM_EXPORT"), db, "--out", dir + "/export"}, dir, &out), 0)
      << out;
  std::ifstream csv(dir + "/export/emg_s1.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time_s,ch0,ch1");
  for (int k = 0; k < 50; ++k) {
    const std::vector<float> want = test_frame(k);
    for (int i = 0; i < 20; ++i) {
      ASSERT_TRUE(std::getline(csv, line)) << "frame " << k << " sample " << i;
      std::stringstream s(line);
      std::string t, a, b;
      std::getline(s, t, ',');
      std::getline(s, a, ',');
      std::getline(s, b, ',');
      EXPECT_NEAR(std::stod(t), k * 0.01 + i / 2000.0, 1e-12);
      ASSERT_EQ(std::stof(a), want[2 * i]) << line;
      ASSERT_EQ(std::stof(b), want[2 * i + 1]) << line;
    }
  }
  EXPECT_FALSE(std::getline(csv, line));
}

TEST(Clients, RecordingOfADaemonRunExportsStateAndOpenSimStorage) {
  const std::string dir = make_temp_dir("record_daemon");
  const std::string cfg = write_daemon_config(dir, 24, {{"paper", "emg0", ""}});
  Process daemon({program("MYOFEM_BIN"), "run", "--config", cfg}, dir + "/myofemd.log");
  const std::string db = dir + "/run.db";
  Process rec(with({program("MYOFEM_RECORD"), "--out", db, "--all"}, domain_args(24)),
              dir + "/record.log");
  std::this_thread::sleep_for(2s);  // the recorder discovers the muscle
  std::string out;
  ASSERT_EQ(run_program(with({program("MYOFEM_REPLAY"), "--emg",
                              std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv",
                              "--duration", "1"},
                             domain_args(24)),
                        dir, &out),
            0)
      << out;
  // paper.yaml's 1 ms steps run behind real time here (and further on a busy machine): the
  // recording is over once it holds every step of the second.
  // (Only once the recorder made the file: a sqlite3 that opened it first would create it.)
  const auto states = [&] {
    if (!fs::exists(db)) return std::string("0");
    return sqlite(db, "SELECT COUNT(*) FROM muscle_state WHERE source_time_ns <= 1000000000;", dir);
  };
  for (int i = 0; i < 600 && states() != "1000"; ++i) std::this_thread::sleep_for(100ms);
  std::this_thread::sleep_for(500ms);  // and the surface frames after its last step
  ASSERT_EQ(rec.signal_and_wait(SIGTERM, 5s), 0) << slurp(dir + "/record.log");
  const std::string log = slurp(dir + "/record.log");
  EXPECT_NE(log.find("rt/myofem/paper/state"), std::string::npos) << log;
  EXPECT_NE(log.find("rt/myofem/emg/emg0"), std::string::npos) << log;
  // 1 s of EMG is 1000 steps of 1 ms; the recorder kept every one.
  EXPECT_EQ(
      sqlite(db, "SELECT COUNT(*) FROM muscle_state WHERE source_time_ns <= 1000000000;", dir),
      "1000");
  EXPECT_EQ(sqlite(db, "SELECT COUNT(*) FROM surface_topology;", dir), "1");
  ASSERT_EQ(run_program({program("MYOFEM_EXPORT"), db, "--out", dir + "/export"}, dir, &out), 0)
      << out;
  const std::string sto = slurp(dir + "/export/paper.sto");
  EXPECT_EQ(sto.rfind("paper activation and tendon force (myofem)\nversion=1\nnRows=", 0), 0u)
      << sto.substr(0, 200);
  EXPECT_NE(sto.find("endheader\ntime\tpaper_activation\tpaper_force\n0.001\t"), std::string::npos)
      << sto.substr(0, 300);
  EXPECT_NE(slurp(dir + "/export/paper_state.csv").find("seq,sim_time_ns,source_time_ns"),
            std::string::npos);
  // The deforming surface comes back out as a ParaView series, which VTK's own reader opens:
  // every frame's points, triangles and strain those recorded.
  EXPECT_NE(out.find("paper_surface.pvd"), std::string::npos) << out;
  ASSERT_EQ(run_program({"/usr/bin/python3",
                         std::string(MYOFEM_SOURCE_DIR) + "/tests/support/vtk_surface_series.py",
                         dir + "/export/paper_surface.pvd", db, "paper"},
                        dir, &out),
            0)
      << out;
  EXPECT_NE(out.find("frames of paper's surface read by VTK"), std::string::npos) << out;
  // Every status field is kept (schema 4): the daemon's mode and its refreshes.
  EXPECT_EQ(sqlite(db,
                   "SELECT deterministic, preconditioner_refreshes > 0, late_refreshes FROM "
                   "server_status ORDER BY seq DESC LIMIT 1;",
                   dir),
            "1|1|0");
}

TEST(Clients, ADrivenRunRecordsAndExportsItsMotionAndTheMuscleTendonLength) {
  // The paper muscle's insertion driven (5 ms steps), 1 s of the bundled EMG and length cycle
  // replayed side by side: the recorder keeps the motion frames and the states' lengths, and
  // the export gives the motion back as the file's values.
  const std::string dir = make_temp_dir("record_driven");
  std::string driven = slurp(std::string(MYOFEM_SOURCE_DIR) + "/config/paper-driven.yaml");
  const std::string step = "  step_s: 0.001";
  ASSERT_NE(driven.find(step), std::string::npos);
  driven.replace(driven.find(step), step.size(), "  step_s: 0.005");
  std::ofstream(dir + "/driven.yaml") << driven;
  const std::string cfg =
      write_daemon_config(dir, 34, {HostedSpec("leg", "emg0", "", dir + "/driven.yaml")});
  Process daemon({program("MYOFEM_BIN"), "run", "--config", cfg}, dir + "/myofemd.log");
  const std::string db = dir + "/run.db";
  Process rec(with({program("MYOFEM_RECORD"), "--out", db, "--all"}, domain_args(34)),
              dir + "/record.log");
  std::this_thread::sleep_for(2s);  // the recorder discovers the muscle
  const std::string motion = std::string(MYOFEM_SOURCE_DIR) + "/data/motion/sample_mtu_length.csv";
  std::string out;
  ASSERT_EQ(run_program(with({program("MYOFEM_REPLAY"), "--emg",
                              std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv",
                              "--duration", "1", "--motion", motion, "--muscle", "leg", "--readers",
                              "2"},  // the daemon's and the recorder's
                             domain_args(34)),
                        dir, &out),
            0)
      << out;
  EXPECT_NE(out.find("101 motion samples"), std::string::npos) << out;  // 0 to 1 s at 100 Hz
  std::this_thread::sleep_for(1s);
  ASSERT_EQ(rec.signal_and_wait(SIGTERM, 5s), 0) << slurp(dir + "/record.log");
  EXPECT_EQ(sqlite(db, "SELECT COUNT(*), MIN(seq), MAX(seq) FROM motion_frame;", dir), "101|0|100");
  // The length moved with the motion: 1 s of the cycle's +-4 mm sine at 0.2 Hz rises 3.8 mm.
  const std::string range = sqlite(
      db, "SELECT ROUND(1000 * (MAX(mtu_length_m) - MIN(mtu_length_m))) FROM muscle_state;", dir);
  EXPECT_EQ(range, "4.0") << range;
  EXPECT_EQ(sqlite(db, "SELECT MAX(motion_holds), MAX(motion_rejected) FROM server_status;", dir),
            "0|0");
  ASSERT_EQ(run_program({program("MYOFEM_EXPORT"), db, "--out", dir + "/export"}, dir, &out), 0)
      << out;
  std::ifstream exported(dir + "/export/leg_motion.csv"), file(motion);
  std::string a, b;
  std::getline(exported, a);
  std::getline(file, b);
  EXPECT_EQ(a, "time_s,value");
  for (int i = 0; i <= 100; ++i) {
    ASSERT_TRUE(std::getline(exported, a) && std::getline(file, b)) << i;
    const auto cell = [](const std::string& line, int k) {
      std::stringstream s(line);
      std::string c;
      for (int j = 0; j <= k; ++j) std::getline(s, c, ',');
      return std::stod(c);
    };
    EXPECT_NEAR(cell(a, 0), cell(b, 0), 1e-9) << i;
    EXPECT_EQ(static_cast<float>(cell(a, 1)), static_cast<float>(cell(b, 1))) << i;  // float32
  }
  EXPECT_NE(slurp(dir + "/export/leg_state.csv").find("mtu_length_m,mtu_velocity_m_s"),
            std::string::npos);
}

TEST(Clients, ReplayOfARecordingReproducesItsFrames) {
  const std::string dir = make_temp_dir("replay_recording");
  const std::string first = dir + "/first.db", second = dir + "/second.db";
  {
    Process rec(with({program("MYOFEM_RECORD"), "--out", first, "--emg", "a", "--muscle", "leg"},
                     domain_args(25)),
                dir + "/record1.log");
    auto p = msgs::Participant({25, loopback_config()});
    EmgSource emg(p, "a", 2000, 2);
    msgs::Writer<msgs::MotionFrame> motion(p, msgs::motion_topic("leg"), msgs::QosProfile::kEmg);
    ASSERT_TRUE(eventually(
        [&] { return emg.writer.matched_readers() > 0 && motion.matched_readers() > 0; }, 10s));
    // With a gap in seq and time, as a lossy link would leave it; a motion sample (100 Hz)
    // before each frame.
    for (int k = 0; k < 30; ++k) {
      const int64_t t0 = 5'000'000'000 + int64_t(k) * 10'000'000;
      float length = 0.2f + 0.001f * static_cast<float>(k);
      msgs::MotionFrame f{};
      f.seq = static_cast<uint64_t>(k);
      f.t0_ns = t0;
      f.sample_rate_hz = 100;
      msgs::borrow(f.values, &length, 1);
      ASSERT_TRUE(motion.write(f));
      if (k != 12) emg.send(1000 + k, t0, test_frame(k));
    }
    ASSERT_TRUE(emg.writer.wait_for_acks(5'000'000'000));
    ASSERT_TRUE(motion.wait_for_acks(5'000'000'000));
    std::this_thread::sleep_for(600ms);
    ASSERT_EQ(rec.signal_and_wait(SIGTERM, 5s), 0);
  }
  Process rec2(with({program("MYOFEM_RECORD"), "--out", second, "--emg", "b", "--muscle", "leg"},
                    domain_args(25)),
               dir + "/record2.log");
  std::string out;
  ASSERT_EQ(
      run_program(with({program("MYOFEM_REPLAY"), "--emg", first, "--stream", "b", "--speed", "4"},
                       domain_args(25)),
                  dir, &out),
      0)
      << out;
  std::this_thread::sleep_for(600ms);
  ASSERT_EQ(rec2.signal_and_wait(SIGTERM, 5s), 0);
  const std::string q =
      "SELECT seq, t0_ns, sample_rate_hz, channel_count, hex(samples) FROM emg_frame ORDER BY seq;";
  const std::string a = sqlite(first, q, dir), b = sqlite(second, q, dir);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 28);  // 29 frames
  EXPECT_EQ(a, b);
  // The motion frames too, on their own topic.
  const std::string m =
      "SELECT seq, t0_ns, sample_rate_hz, hex(samples) FROM motion_frame ORDER BY seq;";
  const std::string ma = sqlite(first, m, dir), mb = sqlite(second, m, dir);
  EXPECT_EQ(std::count(ma.begin(), ma.end(), '\n'), 29);  // 30 frames
  EXPECT_EQ(ma, mb);
  EXPECT_NE(out.find("and 30 recorded motion frames"), std::string::npos) << out;
}

TEST(Clients, RecordingSurvivesKillNineWithAllButTheLastCommit) {
  const std::string dir = make_temp_dir("kill9");
  const std::string db = dir + "/rec.db";
  Process rec(with({program("MYOFEM_RECORD"), "--out", db, "--emg", "s1", "--commit", "0.25"},
                   domain_args(26)),
              dir + "/record.log");
  auto p = msgs::Participant({26, loopback_config()});
  EmgSource emg(p, "s1", 2000, 2);
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 10s));
  // 2 s of frames at real time; kill -9 after 1.5 s.
  int sent_before_kill = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 200; ++k) {
    std::this_thread::sleep_until(start + k * 10ms);
    if (k == 150) {
      rec.signal_and_wait(SIGKILL, 2s);
      sent_before_kill = k;
    }
    emg.send(k, int64_t(k) * 10'000'000, test_frame(k));
  }
  EXPECT_EQ(sqlite(db, "PRAGMA integrity_check;", dir), "ok");
  const int kept = std::stoi(sqlite(db, "SELECT COUNT(*) FROM emg_frame;", dir));
  // Everything up to the last commit (at most 0.25 s, 25 frames, before the kill) is there,
  // in order and without holes.
  EXPECT_GE(kept, sent_before_kill - 35);
  EXPECT_LE(kept, sent_before_kill + 1);
  EXPECT_EQ(sqlite(db, "SELECT MAX(seq) - MIN(seq) + 1 = COUNT(*) FROM emg_frame;", dir), "1");
}

// The recorder's disk fills up (a 1 MiB tmpfs): it stops with an error naming the file and the
// cause, and the file holds every frame committed before, intact, in order and exportable.
TEST(Clients, RecorderOnAFullDiskStopsWithAClearErrorAndKeepsWhatItCommitted) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  constexpr int kDomain = 31;
  const std::string dir = make_temp_dir("disk_full");
  const std::string disk = dir + "/disk";
  fs::create_directories(disk);
  ASSERT_EQ(std::system(("mount -t tmpfs -o size=1m tmpfs " + disk).c_str()), 0);
  struct Unmount {
    std::string at;
    ~Unmount() { std::system(("umount " + at).c_str()); }
  } unmount{disk};
  const std::string db = disk + "/rec.db";
  Process rec(with({program("MYOFEM_RECORD"), "--out", db, "--emg", "emg0", "--duration", "60"},
                   domain_args(kDomain)),
              dir + "/record.log");
  // 20 x real time: a few thousand frames fill 1 MiB in seconds.
  Process replay(with({program("MYOFEM_REPLAY"), "--emg",
                       std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv", "--loop",
                       "--speed", "20", "--duration", "600", "--wait", "10"},
                      domain_args(kDomain)),
                 dir + "/replay.log");
  EXPECT_EQ(rec.wait(40s), 1);
  const std::string log = slurp(dir + "/record.log");
  const std::string said = "myofem-record: error: " + db + ": database or disk is full";
  ASSERT_NE(log.find(said), std::string::npos) << log;
  const size_t at = log.find("holds the ");
  ASSERT_NE(at, std::string::npos) << log;
  const long rows = std::stol(log.substr(at + 10));
  EXPECT_GT(rows, 1000) << log;
  EXPECT_EQ(sqlite(db, "PRAGMA integrity_check;", dir), "ok");
  EXPECT_EQ(std::stol(sqlite(db,
                             "SELECT (SELECT COUNT(*) FROM emg_frame) + "
                             "(SELECT COUNT(*) FROM emg_stream_info) + (SELECT COUNT(*) FROM "
                             "topic);",
                             dir)),
            rows);
  EXPECT_EQ(sqlite(db, "SELECT MAX(seq) - MIN(seq) + 1 = COUNT(*) FROM emg_frame;", dir), "1");
  std::string out;
  EXPECT_EQ(run_program({program("MYOFEM_EXPORT"), db, "--out", dir + "/export"}, dir, &out), 0)
      << out;
}

TEST(Clients, BadRecordingsAreRefusedNamingFileAndLine) {
  const std::string dir = make_temp_dir("bad_files");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string cell = write("cell.csv", "time_s,emg\n0,0.1\n0.0005,abc\n0.001,0.2\n");
  const std::string header = write("header.csv", "0,0.1\n0.0005,0.2\n");
  const std::string empty = write("empty.csv", "");
  // A real EDF cut short inside its data records.
  const std::string edf_src = std::string(MYOFEM_SOURCE_DIR) + "/data/emg/real/biosppy_emg_1.edf";
  std::string edf_bytes = slurp(edf_src);
  ASSERT_GT(edf_bytes.size(), 4000u);
  const std::string truncated =
      write("truncated.edf", edf_bytes.substr(0, edf_bytes.size() / 2 + 7));
  struct Case {
    std::string file, expect;
  };
  // A file that says it is not in volts, without the factor the wire needs.
  const std::string counts = edf_src + ": channel 1 'EMG' is in 'adu', not a voltage";
  for (const Case& c : {Case{cell, cell + ":3:"}, Case{header, header + ":1:"}, Case{empty, empty},
                        Case{truncated, truncated}, Case{edf_src, counts}}) {
    std::string out;
    const int rc = run_program(
        with({program("MYOFEM_REPLAY"), "--emg", c.file, "--wait", "0"}, domain_args(27)), dir,
        &out);
    EXPECT_NE(rc, 0) << c.file << ": " << out;
    EXPECT_NE(out.find("myofem-replay: error: " + c.expect), std::string::npos) << out;
  }
}

}  // namespace
}  // namespace myofem::test

namespace myofem::test {
namespace {

// myofem-command against a running daemon: each answer is the daemon's own (the muscle pauses
// and resumes), a refusal exits 1 with the daemon's reason, and a muscle no daemon serves 2.
TEST(Clients, CommandClientPausesResumesAndReportsRefusals) {
  constexpr int kDomain = 30;
  const std::string dir = make_temp_dir("command");
  const std::string cfg = write_daemon_config(dir, kDomain, {{"arm", "s1", "channel_count: 2"}});
  Process daemon({program("MYOFEM_BIN"), "run", "--config", cfg}, dir + "/myofemd.log");
  auto p = msgs::Participant({kDomain, loopback_config()});
  MusclePeer peer(p, "arm");
  ASSERT_TRUE(daemon_answers(peer, dir + "/myofemd.log"));
  const auto command = [&](const std::vector<std::string>& args, std::string* out) {
    return run_program(with(with({program("MYOFEM_COMMAND")}, domain_args(kDomain)), args), dir,
                       out);
  };
  const auto state_becomes = [&](myofem_msg_dds__RunState_ want) {
    return eventually(
        [&] {
          peer.poll();
          return peer.status.state == want;
        },
        5s);
  };
  std::string out;
  EXPECT_EQ(command({"arm", "pause"}, &out), 0) << out;
  EXPECT_NE(out.find("arm pause: done: paused"), std::string::npos) << out;
  EXPECT_TRUE(state_becomes(myofem_msg_dds__PAUSED));
  EXPECT_EQ(command({"arm", "resume"}, &out), 0) << out;
  EXPECT_TRUE(state_becomes(myofem_msg_dds__EMG_STALE));

  EXPECT_EQ(command({"arm", "set-mvc", "0"}, &out), 1) << out;
  EXPECT_NE(out.find("refused: SET_MVC value (V) must be > 0"), std::string::npos) << out;
  EXPECT_EQ(command({"arm", "set-mvc", "0.2", "--channel", "7"}, &out), 1) << out;
  EXPECT_NE(out.find("refused"), std::string::npos) << out;
  EXPECT_EQ(command({"arm", "override"}, &out), 1) << out;
  EXPECT_NE(out.find("'override' needs a value"), std::string::npos) << out;

  EXPECT_EQ(command({"leg", "reset", "--wait", "1"}, &out), 2) << out;
  EXPECT_NE(out.find("no daemon serves muscle 'leg' on DDS domain 30"), std::string::npos) << out;
}

// The acquisition examples (docs/acquisition.md) drive a real daemon: two channels, the
// muscle on the second.
TEST(Clients, AcquisitionExamplesInCAndCppDriveTheDaemon) {
  setenv("CYCLONEDDS_URI", ("file://" + loopback_config()).c_str(), 1);
  for (const std::string& example :
       {std::string(MYOFEM_EXAMPLE_C), std::string(MYOFEM_EXAMPLE_CPP)}) {
    const std::string dir = make_temp_dir("acquisition");
    const std::string cfg = write_daemon_config(
        dir, 28, {{"arm", "lab", "channel: 1\n    channel_count: 2\n    mvc: 0.0005"}});
    Process daemon({program("MYOFEM_BIN"), "run", "--config", cfg}, dir + "/myofemd.log");
    auto p = msgs::Participant({28, loopback_config()});
    MusclePeer peer(p, "arm");
    ASSERT_TRUE(daemon_answers(peer, dir + "/myofemd.log"));
    std::this_thread::sleep_for(500ms);
    Process publisher({example, "lab", "2", "28"}, dir + "/publisher.log");
    ASSERT_TRUE(eventually(
        [&] {
          peer.poll();
          return !publisher.running();
        },
        15s));
    EXPECT_EQ(publisher.wait(1s), 0) << slurp(dir + "/publisher.log");
    ASSERT_TRUE(eventually(
        [&] {
          peer.poll();
          return peer.status.frames_accepted == 200;
        },
        10s))
        << example << ": " << peer.status.frames_accepted << " frames accepted\n"
        << slurp(dir + "/myofemd.log");
    const msgs::RejectCounts& r = peer.status.rejected;
    EXPECT_EQ(msgs::rejected_total(r), 0u);
    EXPECT_EQ(peer.status.gaps_filled, 0u);
    ASSERT_FALSE(peer.states.empty());
    double peak = 0;
    for (const auto& s : peer.states) peak = std::max(peak, s.activation);
    EXPECT_GT(peak, 0.2) << example;  // the example's slow contraction reaches the muscle
  }
}

}  // namespace
}  // namespace myofem::test

namespace myofem::test {
namespace {

// The round trip: myofem-synth publishes, myofem-record keeps, myofem-export gives back
// the samples myofem-synth writes to a file with the same options (as float32, the wire's).
TEST(Clients, SynthPublishedThenRecordedThenExportedEqualsSynthWritten) {
  const std::string dir = make_temp_dir("synth_roundtrip");
  const std::string db = dir + "/synth.db";
  Process rec(with({program("MYOFEM_RECORD"), "--out", db, "--emg", "syn"}, domain_args(29)),
              dir + "/record.log");
  const std::vector<std::string> opts = {"--profile",  "sine", "--channels",          "3",
                                         "--duration", "1",    "--artifacts-per-min", "30",
                                         "--seed",     "5"};
  std::string out;
  ASSERT_EQ(
      run_program(with(with({program("MYOFEM_SYNTH"), "--publish", "syn"}, opts), domain_args(29)),
                  dir, &out),
      0)
      << out;
  std::this_thread::sleep_for(600ms);
  ASSERT_EQ(rec.signal_and_wait(SIGTERM, 5s), 0) << slurp(dir + "/record.log");
  ASSERT_EQ(
      run_program(with({program("MYOFEM_SYNTH"), "--out", dir + "/ref.csv"}, opts), dir, &out), 0)
      << out;
  ASSERT_EQ(run_program({program("MYOFEM_EXPORT"), db, "--out", dir + "/export"}, dir, &out), 0)
      << out;

  std::ifstream ref(dir + "/ref.csv"), got(dir + "/export/emg_syn.csv");
  std::string a, b;
  std::getline(ref, a);
  std::getline(got, b);
  EXPECT_EQ(a, b);  // time_s,emg1,emg2,emg3: the labels came through the stream info
  size_t rows = 0;
  while (std::getline(ref, a)) {
    ASSERT_TRUE(std::getline(got, b)) << "row " << rows;
    std::stringstream sa(a), sb(b);
    std::string ca, cb;
    std::getline(sa, ca, ',');
    std::getline(sb, cb, ',');
    ASSERT_NEAR(std::stod(ca), std::stod(cb), 1e-9) << "row " << rows;
    while (std::getline(sa, ca, ',')) {
      ASSERT_TRUE(std::getline(sb, cb, ','));
      // The file holds 6 significant digits (the bundled recording's format), the wire float32
      // of the same double: they agree to the file's precision.
      const double want = std::stod(ca), have = std::stod(cb);
      ASSERT_LE(std::abs(want - have), 5.1e-6 * std::abs(want) + 1e-12)
          << "row " << rows << ": " << ca << " vs " << cb;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 2000u);
  EXPECT_FALSE(std::getline(got, b));
}

}  // namespace
}  // namespace myofem::test
