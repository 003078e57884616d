// myofemd as a process, and this test as its peer over loopback DDS: what a lab, a viewer and
// a dashboard see. Each test has its own DDS domain, so tests cannot hear each other.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "integration/daemon_peer.hpp"

namespace myofem::test {
namespace {

using namespace std::chrono_literals;

struct Daemon {
  Daemon(const std::string& test, int domain, const std::vector<HostedSpec>& muscles,
         const std::string& daemon_keys = "")
      : dir(make_temp_dir(test)),
        config(write_daemon_config(dir, domain, muscles, daemon_keys)),
        log(dir + "/myofemd.log"),
        process({program("MYOFEM_BIN"), "run", "--config", config}, log) {}
  std::string dir, config, log;
  Process process;
};

bool wait_status(MusclePeer& peer, myofem_msg_dds__RunState_ state, std::chrono::milliseconds t) {
  return eventually(
      [&] {
        peer.poll();
        return peer.have_status && peer.status.state == state;
      },
      t);
}

bool send_command(MusclePeer& peer, uint64_t id, myofem_msg_dds__CommandKind_ kind, double value,
                  const char* channel = "") {
  msgs::Command c{};
  c.id = id;
  c.client = const_cast<char*>("daemon_test");
  c.kind = kind;
  c.channel = const_cast<char*>(channel);
  c.value = value;
  return peer.command_writer.write(c);
}

// The reply to command `id`, waiting for it.
std::pair<bool, std::string> reply_to(MusclePeer& peer, uint64_t id) {
  std::pair<bool, std::string> out{false, "<no reply>"};
  eventually(
      [&] {
        peer.poll();
        for (const auto& [rid, r] : peer.replies)
          if (rid == id) {
            out = r;
            return true;
          }
        return false;
      },
      5s);
  return out;
}

TEST(Daemon, StateFollowsTheEmgThenGoesStaleAndComesBackAndStopsOnSigterm) {
  Daemon d("follow", 11, {{"arm", "s1", ""}});
  auto p = participant(11);
  MusclePeer peer(p, "arm");
  EmgSource emg(p, "s1");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 5s));

  emg.stream(0, 1.0, 20, 0.0008f, [&] { peer.poll(); });  // 1 s at 2 kHz: 1000 steps of 1 ms
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() >= 1000;
      },
      10s))
      << peer.states.size() << " states\n"
      << read_file(d.log);
  for (size_t k = 0; k < 1000; ++k) {
    ASSERT_EQ(peer.states[k].seq, k);
    // Source time follows the EMG clock: step k ends at (k + 1) ms of the stream.
    ASSERT_EQ(peer.states[k].source_time_ns, static_cast<int64_t>(k + 1) * 1'000'000);
    ASSERT_TRUE(peer.states[k].step_ok);
  }
  const msgs::MuscleState& last = peer.states[999];
  EXPECT_GT(last.excitation, 0.3);
  EXPECT_GT(last.activation, 0.3);
  EXPECT_GT(last.force_n, 100.0);       // N: a third of F0 or more
  EXPECT_LT(last.ce_strain_mean, 0.0);  // the contractile elements shorten
  EXPECT_GT(peer.states[0].latency_us, 0.0);

  // Silence: emg-stale after the 0.3 s timeout; the muscle steps on and relaxes.
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 3s));
  const size_t at_stale = peer.states.size();
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() > at_stale + 500;
      },
      5s));
  EXPECT_LT(peer.states.back().activation, 0.05);
  EXPECT_EQ(peer.states.back().excitation, 0.0);

  // EMG again: running, on a new timeline.
  emg.stream(0, 0.5, 20, 0.0008f, [&] { peer.poll(); });
  EXPECT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 3s));
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.status.stream_restarts == 2;
      },
      3s));
  EXPECT_EQ(peer.status.frames_accepted, 150u);
  EXPECT_EQ(peer.status.deadline_misses, 0u);

  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(d.process.signal_and_wait(SIGTERM, 3s), 0) << read_file(d.log);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
}

TEST(Daemon, LateViewerGetsTopologyAndTheNextMeshFrameWithin200ms) {
  Daemon d("late", 12, {{"paper", "emg0", ""}});
  Process replay({program("MYOFEM_REPLAY"), "--emg",
                  std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv", "--loop",
                  "--domain-id", "12", "--dds-config", loopback_config()},
                 d.dir + "/replay.log");
  std::this_thread::sleep_for(3s);  // the daemon runs, and has been publishing for a while
  auto p = participant(12);
  const auto joined = std::chrono::steady_clock::now();
  MusclePeer peer(p, "paper");
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.have_topology && !peer.mesh_seqs.empty();
      },
      5s))
      << read_file(d.log);
  const auto delay = std::chrono::steady_clock::now() - joined;
  EXPECT_LT(delay, 200ms) << std::chrono::duration<double>(delay).count() << " s";
  EXPECT_EQ(peer.topology_vertices, peer.mesh_positions.back().size() / 3);
  msgs::Reader<msgs::MuscleInfo> muscles(p, msgs::muscles_topic(), msgs::QosProfile::kLatchedMany);
  uint32_t triangles = 0;
  ASSERT_TRUE(eventually(
      [&] {
        muscles.take([&](const msgs::MuscleInfo& m, const dds_sample_info_t&) {
          triangles = m.muscles._buffer[0].surface_triangles;
        });
        return triangles > 0;
      },
      2s));
  EXPECT_EQ(peer.topology_triangles, triangles);
  // The surface moves: frames a while apart differ.
  const std::vector<float> first = peer.mesh_positions.back();
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.mesh_seqs.size() > 20;
      },
      5s));
  double moved = 0;
  for (size_t i = 0; i < first.size(); ++i)
    moved = std::max(moved, std::abs(double(peer.mesh_positions.back()[i]) - first[i]));
  EXPECT_GT(moved, 1e-6);  // m
}

// A status's rejections by reason, as one line (a failure shows them all).
std::string counts_of(const msgs::RejectCounts& r) {
  std::ostringstream s;
  s << "non_finite " << r.non_finite << ", channel_count " << r.channel_count << ", sample_rate "
    << r.sample_rate << ", too_large " << r.too_large << ", empty " << r.empty << ", seq "
    << r.seq_not_increasing << ", time " << r.time_not_increasing << ", queue_full " << r.queue_full
    << ", out_of_range " << r.out_of_range;
  return s.str();
}

TEST(Daemon, BadFramesAreCountedByReasonAndNeverStopTheMuscle) {
  Daemon d("bad", 13, {{"arm", "s1", ""}});
  auto p = participant(13);
  MusclePeer peer(p, "arm");
  EmgSource emg(p, "s1");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 5s));

  const int64_t frame_ns = 10'000'000;  // 20 samples at 2 kHz
  std::vector<float> good(20, 0.0005f);
  uint64_t seq = 0;
  int64_t t = 0;
  // Good frames are paced at real time and what arrived is taken after each: the state reader
  // keeps the last 64 states (64 ms), and on a loaded machine a burst of 310 outran it.
  const auto send_good = [&] {
    emg.send(seq++, t, good);
    t += frame_ns;
    std::this_thread::sleep_for(std::chrono::nanoseconds(frame_ns));
    peer.poll();
  };
  for (int i = 0; i < 10; ++i) send_good();
  std::vector<float> nan = good, inf = good;
  nan[3] = std::nanf("");
  inf[7] = -INFINITY;
  emg.send(seq, t, nan);  // non_finite
  emg.send(seq, t, inf);  // non_finite
  std::vector<float> huge = good;
  huge[2] = 1e30f;                                       // the 1e30 V
  emg.send(seq, t, huge);                                // out_of_range
  emg.send(seq, t, good, -1, 2);                         // channel_count (2 channels configured: 1)
  emg.send(seq, t, std::vector<float>(21, 0.f), -1, 2);  // channel_count (not a multiple)
  emg.send(seq, t, good, 1000.0);                        // sample_rate
  emg.send(seq, t, std::vector<float>(5000, 0.f));       // too_large (max 4096)
  emg.send(seq, t, {});                                  // empty
  emg.send(seq - 1, t, good);                            // seq_not_increasing (a repeat)
  emg.send(seq, t - 5 * frame_ns, good);                 // time_not_increasing
  for (int i = 0; i < 10; ++i) send_good();
  // A lost frame: seq and time jump by one frame; the 20 missing samples are filled with zeros.
  seq += 1;
  t += frame_ns;
  for (int i = 0; i < 10; ++i) send_good();

  // 30 good frames (600 samples) + 20 zeros = 620 samples = 310 steps.
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() >= 310;
      },
      10s))
      << peer.states.size() << "\n"
      << read_file(d.log);
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.status.frames_accepted == 30;
      },
      3s))
      << peer.status.frames_accepted << " accepted; rejected " << peer.status.rejected.non_finite
      << " non-finite " << peer.status.rejected.channel_count << " channel "
      << peer.status.rejected.sample_rate << " rate " << peer.status.rejected.too_large << " large "
      << peer.status.rejected.empty << " empty " << peer.status.rejected.seq_not_increasing
      << " seq " << peer.status.rejected.time_not_increasing << " time; " << peer.status.gaps_filled
      << " gaps, " << peer.status.stream_restarts << " restarts\n"
      << read_file(d.log);
  EXPECT_EQ(counts_of(peer.status.rejected),
            "non_finite 2, channel_count 2, sample_rate 1, too_large 1, empty 1, seq 1, time 1, "
            "queue_full 0, out_of_range 1");
  EXPECT_EQ(peer.status.gaps_filled, 1u);
  EXPECT_EQ(peer.status.samples_filled, 20u);
  EXPECT_EQ(peer.status.stream_restarts, 1u);
  EXPECT_EQ(peer.status.simulation_resets, 0u);
  // Exactly the steps the accepted and filled samples make, every one finite.
  std::this_thread::sleep_for(100ms);
  peer.poll();
  size_t stream_states = 0;
  for (const msgs::MuscleState& s : peer.states) {
    ASSERT_TRUE(std::isfinite(s.force_n) && std::isfinite(s.activation));
    stream_states += s.source_time_ns <= 310'000'000;  // the stream lasted 310 ms
  }
  EXPECT_EQ(stream_states, 310u);
  EXPECT_TRUE(d.process.running());
}

TEST(Daemon, CommandsAreAnsweredWithTheirIdAndTakeEffect) {
  Daemon d("commands", 14, {{"arm", "s1", ""}});
  auto p = participant(14);
  MusclePeer peer(p, "arm");
  EmgSource emg(p, "s1");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  ASSERT_TRUE(eventually([&] { return peer.command_writer.matched_readers() > 0; }, 5s));
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 5s));

  send_command(peer, 1, myofem_msg_dds__SET_MVC, 0.002);
  EXPECT_TRUE(reply_to(peer, 1).first);
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.status.mvc == 0.002;
      },
      3s));
  send_command(peer, 2, myofem_msg_dds__SET_MVC, -1.0);
  const auto bad = reply_to(peer, 2);
  EXPECT_FALSE(bad.first);
  EXPECT_NE(bad.second.find("> 0"), std::string::npos) << bad.second;
  send_command(peer, 3, myofem_msg_dds__SET_MVC, 0.001, "7");
  EXPECT_FALSE(reply_to(peer, 3).first);
  send_command(peer, 4, myofem_msg_dds__ACTIVATION_OVERRIDE, 2.0);
  EXPECT_FALSE(reply_to(peer, 4).first);

  send_command(peer, 5, myofem_msg_dds__ACTIVATION_OVERRIDE, 1.0);
  EXPECT_TRUE(reply_to(peer, 5).first);
  emg.stream(0, 0.2, 20, 0.0f,
             [&] { peer.poll(); });  // silence on the wire, but the activation is held at 1
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() >= 200;
      },
      5s));
  EXPECT_EQ(peer.states[199].activation, 1.0);
  EXPECT_EQ(peer.states[199].excitation, 0.0);
  EXPECT_GT(peer.states[199].force_n, 300.0);

  send_command(peer, 6, myofem_msg_dds__PAUSE, 0);
  EXPECT_TRUE(reply_to(peer, 6).first);
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__PAUSED, 3s));
  peer.poll();
  const size_t paused_at = peer.states.size();
  emg.stream(400, 0.2, 20, 0.0f, [&] { peer.poll(); });
  std::this_thread::sleep_for(100ms);
  peer.poll();
  EXPECT_EQ(peer.states.size(), paused_at);  // nothing steps while paused

  send_command(peer, 7, myofem_msg_dds__RESUME, 0);
  EXPECT_TRUE(reply_to(peer, 7).first);
  send_command(peer, 8, myofem_msg_dds__RESET, 0);
  EXPECT_TRUE(reply_to(peer, 8).first);
  send_command(peer, 9, myofem_msg_dds__ACTIVATION_OVERRIDE, -1.0);
  EXPECT_TRUE(reply_to(peer, 9).first);
  emg.stream(800, 0.2, 20, 0.0f, [&] { peer.poll(); });
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() >= paused_at + 200;
      },
      5s));
  // After the reset the muscle starts from rest, time from zero, activation from the EMG.
  const msgs::MuscleState& first = peer.states[paused_at];
  EXPECT_EQ(first.sim_time_ns, 1'000'000);
  EXPECT_LT(first.activation, 0.05);
  EXPECT_LT(std::abs(first.force_n), 5.0);
}

// The first `seconds` of the bundled recording as dir/cut.csv.
std::string cut_recording(const std::string& dir, double seconds) {
  std::ifstream in(std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv");
  std::ofstream out(dir + "/cut.csv");
  std::string line;
  const int rows = static_cast<int>(seconds * 2000);  // 2 kHz
  for (int i = 0; i <= rows && std::getline(in, line); ++i) out << line << "\n";
  return dir + "/cut.csv";
}

// Runs `simulation` offline on dir/cut.csv and live through a daemon fed by myofem-replay of
// the same file, and checks that the live states are the offline rows, every value exactly.
// With `motion`, a file that drives the muscle's driven attachments, given to both runs.
void expect_live_equals_offline(const std::string& dir, int domain, const std::string& simulation,
                                size_t steps, const std::string& motion = "") {
  const std::string cut = dir + "/cut.csv";
  Daemon d(dir.substr(dir.rfind('/') + 1) + "_daemon", domain,
           {HostedSpec("m", "emg0", "mvc_calibration: " + cut, simulation)});
  auto p = participant(domain);
  MusclePeer peer(p, "m");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 30s)) << read_file(d.log);
  std::vector<std::string> replay_args = {
      program("MYOFEM_REPLAY"), "--emg",          cut, "--domain-id", std::to_string(domain),
      "--dds-config",           loopback_config()};
  std::vector<std::string> offline_args = {
      program("MYOFEM_BIN"), "simulate", "--config", simulation, "--emg", cut, "--out",
      dir + "/offline"};
  if (!motion.empty()) {
    for (const char* a : {"--motion", motion.c_str(), "--muscle", "m"}) replay_args.push_back(a);
    offline_args.push_back("--motion");
    offline_args.push_back(motion);
  }
  Process replay(replay_args, dir + "/replay.log");
  // Take states as they come (a reader keeps the last 64) until the replay is done.
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return !replay.running();
      },
      30s));
  ASSERT_EQ(replay.wait(1s), 0) << read_file(dir + "/replay.log");
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() >= steps;
      },
      10s))
      << peer.states.size() << "\n"
      << read_file(d.log);
  peer.poll();
  // The daemon is deterministic (its default): a factor late for its swap is waited for, not
  // swapped in late, and no step is skipped, however busy the machine. Equality below does not
  // depend on the refresh thread's timing; the waits it took are only reported.
  EXPECT_TRUE(peer.status.deterministic);
  EXPECT_EQ(peer.status.deadline_misses, 0u) << "a skipped step makes the runs differ";
  EXPECT_EQ(peer.status.late_refreshes, 0u) << read_file(d.log);
  std::cout << "live = offline: " << peer.status.preconditioner_refreshes
            << " preconditioner refreshes, " << peer.status.refresh_waits
            << " of them waited for\n";
  if (!motion.empty()) {
    EXPECT_EQ(peer.status.motion_holds, 0u) << "a held motion makes the runs differ";
    EXPECT_FALSE(peer.status.motion_stale);
    EXPECT_EQ(msgs::rejected_total(peer.status.motion_rejected), 0u);
  }
  Process offline(offline_args, dir + "/simulate.log");
  ASSERT_EQ(offline.wait(120s), 0) << read_file(dir + "/simulate.log");

  std::ifstream csv(dir + "/offline/state.csv");
  std::string line;
  std::getline(csv, line);
  size_t k = 0;
  double worst = 0;
  while (std::getline(csv, line) && k < steps) {
    std::vector<double> v;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::stod(cell));
    const msgs::MuscleState& m = peer.states[k++];
    const double pairs[][2] = {
        {v[1], m.excitation},          {v[2], m.activation},       {v[3], m.force_n},
        {v[4], m.ce_strain_mean},      {v[5], m.ce_strain_min},    {v[6], m.ce_strain_max},
        {v[7], m.ce_strain_rate_mean}, {v[8], m.volume_ratio},     {v[9], m.contractile_force_n},
        {v[12], m.mtu_length_m},       {v[13], m.mtu_velocity_m_s}};
    for (const auto& pr : pairs)
      worst = std::max(worst, std::abs(pr[0] - pr[1]) / std::max(1e-12, std::abs(pr[0])));
    ASSERT_EQ(m.sim_time_ns, std::llround(v[0] * 1e9)) << "step " << k;
  }
  EXPECT_EQ(k, steps);
  EXPECT_LE(worst, 1e-12) << "worst relative difference";
  EXPECT_GT(peer.states[steps - 1].force_n, 1.0);  // the recording drives the muscle
}

TEST(Daemon, ReplayOfARecordingGivesTheOfflineRunsStatesExactly) {
  const std::string dir = make_temp_dir("replay_equivalence");
  cut_recording(dir, 3.0);
  expect_live_equals_offline(dir, 15, std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml", 3000);
}

// config/<name> with each `edits` pair's first text replaced by its second, written to
// dir/<name>; returns that path.
std::string edited_config(const std::string& dir, const std::string& name,
                          const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(std::string(MYOFEM_SOURCE_DIR) + "/config/" + name);
  std::stringstream text;
  text << in.rdbuf();
  std::string cfg = text.str();
  for (const auto& [from, to] : edits) {
    const auto at = cfg.find(from);
    EXPECT_NE(at, std::string::npos) << name << ": " << from;
    if (at != std::string::npos) cfg.replace(at, from.size(), to);
  }
  std::ofstream(dir + "/" + name) << cfg;
  return dir + "/" + name;
}

TEST(Daemon, AMeshFileMuscleLiveGivesItsOfflineStatesExactly) {
  // The bundled biceps (a gmsh mesh, box attachments, Laplace fibers) at its live step, 5 ms.
  const std::string dir = make_temp_dir("replay_equivalence_biceps");
  cut_recording(dir, 3.0);
  const std::string cfg = edited_config(dir, "biceps.yaml",
                                        {{"../data/", std::string(MYOFEM_SOURCE_DIR) + "/data/"},
                                         {"  step_s: 0.001", "  step_s: 0.005"}});
  expect_live_equals_offline(dir, 19, cfg, 600);
}

TEST(Daemon, ANearlyIncompressibleMuscleLiveGivesItsOfflineStatesExactly) {
  // The paper muscle with its volume kept per node (its patch-wide tangent, the two-thread
  // nodal passes) at 5 ms steps, well inside real time (1.9 ms a step).
  const std::string dir = make_temp_dir("replay_equivalence_incompressible");
  cut_recording(dir, 3.0);
  const std::string cfg =
      edited_config(dir, "paper-incompressible.yaml", {{"  step_s: 0.001", "  step_s: 0.005"}});
  expect_live_equals_offline(dir, 31, cfg, 600);
}

TEST(Daemon, ADrivenMuscleLiveWithItsMotionStreamGivesItsOfflineStatesExactly) {
  // The paper muscle's insertion driven by the bundled length cycle (+-4 mm at 0.2 Hz), the
  // motion replayed on rt/myofem/m/motion beside the EMG, at 5 ms steps, as
  // config/myofemd-driven.yaml runs it live.
  const std::string dir = make_temp_dir("replay_equivalence_driven");
  cut_recording(dir, 3.0);
  const std::string cfg =
      edited_config(dir, "paper-driven.yaml", {{"  step_s: 0.001", "  step_s: 0.005"}});
  expect_live_equals_offline(dir, 32, cfg, 600,
                             std::string(MYOFEM_SOURCE_DIR) + "/data/motion/sample_mtu_length.csv");
}

TEST(Daemon, BadMotionFramesAreCountedByReasonAndASilentMotionIsHeldAndSaidStale) {
  const std::string dir = make_temp_dir("motion_frames_config");
  const std::string cfg =
      edited_config(dir, "paper-driven.yaml", {{"  step_s: 0.001", "  step_s: 0.005"}});
  Daemon d("motion_frames", 33, {{"leg", "s1", "", cfg}});
  auto p = participant(33);
  MusclePeer peer(p, "leg");
  EmgSource emg(p, "s1");
  msgs::Writer<msgs::MotionFrame> motion(p, msgs::motion_topic("leg"), msgs::QosProfile::kEmg);
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  ASSERT_TRUE(eventually(
      [&] { return emg.writer.matched_readers() > 0 && motion.matched_readers() > 0; }, 5s));

  const int64_t frame_ns = 10'000'000;  // 20 EMG samples at 2 kHz, one motion sample at 100 Hz
  const std::vector<float> good(20, 0.0005f);
  uint64_t seq = 0, motion_seq = 0;
  int64_t t = 0;
  const auto send_motion = [&](uint64_t s, int64_t t0, std::vector<float> values,
                               double rate = 100.0) {
    msgs::MotionFrame f{};
    f.seq = s;
    f.t0_ns = t0;
    f.sample_rate_hz = rate;
    msgs::borrow(f.values, values.data(), values.size());
    return motion.write(f);
  };
  // The insertion 1 mm longer each 10 ms, from 0.22 m. The step ending at t takes the motion
  // samples up to t: the one at a frame's end goes out before the frame, as a source would.
  const auto length_at = [&](int64_t at) {
    return std::vector<float>{0.22f + 0.001f * static_cast<float>(at / frame_ns)};
  };
  send_motion(motion_seq++, 0, length_at(0));
  const auto send_both = [&](bool with_motion) {
    if (with_motion) send_motion(motion_seq++, t + frame_ns, length_at(t + frame_ns));
    emg.send(seq++, t, good);
    t += frame_ns;
    std::this_thread::sleep_for(std::chrono::nanoseconds(frame_ns));
    peer.poll();
  };
  for (int i = 0; i < 10; ++i) send_both(true);
  const int64_t next = t + frame_ns;                               // the next motion sample's time
  send_motion(motion_seq, next, {std::nanf("")});                  // non_finite
  send_motion(motion_seq, next, {11.0f});                          // out_of_range (10 m at most)
  send_motion(motion_seq, next, {0.23f}, 50.0);                    // sample_rate (100 Hz set)
  send_motion(motion_seq, next, std::vector<float>(5000, 0.23f));  // too_large
  send_motion(motion_seq, next, {});                               // empty
  send_motion(motion_seq - 1, next, {0.23f});                      // seq_not_increasing
  send_motion(motion_seq, next - 5 * frame_ns, {0.23f});           // time_not_increasing
  for (int i = 0; i < 10; ++i) send_both(true);
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.status.motion_frames_accepted == 21;
      },
      3s))
      << peer.status.motion_frames_accepted << "\n"
      << read_file(d.log);
  EXPECT_EQ(counts_of(peer.status.motion_rejected),
            "non_finite 1, channel_count 0, sample_rate 1, too_large 1, empty 1, seq 1, time 1, "
            "queue_full 0, out_of_range 1");
  EXPECT_EQ(msgs::rejected_total(peer.status.rejected), 0u) << "the EMG's own counts apart";
  EXPECT_FALSE(peer.status.motion_stale);
  EXPECT_EQ(peer.status.motion_holds, 0u);
  // The length followed the motion: 19 mm longer at 200 ms, one sample interval late.
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.size() >= 40;
      },
      3s));
  const double rest = peer.states.front().mtu_length_m;
  EXPECT_NEAR(peer.states[39].mtu_length_m - rest, 0.019, 1e-5);  // step at 200 ms: t - 10 ms

  // The motion stops, the EMG goes on: the steps hold the last pose and the status says so.
  for (int i = 0; i < 20; ++i) send_both(false);
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.status.motion_stale;
      },
      3s))
      << read_file(d.log);
  EXPECT_GT(peer.status.motion_holds, 0u);
  EXPECT_EQ(peer.status.deadline_misses, 0u) << "a held motion is waited for once, not each step";
  EXPECT_NEAR(peer.states.back().mtu_length_m - rest, 0.020, 1e-5);  // the last sample's
  // It comes back: the steps follow it again.
  for (int i = 0; i < 10; ++i) send_both(true);
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return !peer.status.motion_stale;
      },
      3s))
      << peer.status.motion_frames_accepted << " accepted, " << peer.status.motion_gaps_filled
      << " gaps, " << peer.status.motion_holds << " held, last length "
      << peer.states.back().mtu_length_m - rest << " at " << peer.states.back().source_time_ns
      << "\n"
      << read_file(d.log);
  EXPECT_TRUE(d.process.running());
  EXPECT_NE(read_file(d.log).find("motion-stale"), std::string::npos);
}

TEST(Daemon, TwoMusclesInOneDaemonAndTwoDaemonsOnOneDomainKeepApart) {
  Daemon a("two_a", 16, {{"left", "sl", ""}, {"right", "sr", ""}});
  Daemon b("two_b", 16, {{"third", "sl", ""}});
  auto p = participant(16);
  MusclePeer left(p, "left"), right(p, "right"), third(p, "third");
  msgs::Reader<msgs::MuscleInfo> muscles(p, msgs::muscles_topic(), msgs::QosProfile::kLatchedMany);
  EmgSource emg(p, "sl");
  for (MusclePeer* m : {&left, &right, &third})
    ASSERT_TRUE(wait_status(*m, myofem_msg_dds__EMG_STALE, 30s))
        << read_file(a.log) << read_file(b.log);
  std::set<std::string> daemons, hosted;
  ASSERT_TRUE(eventually(
      [&] {
        muscles.take([&](const msgs::MuscleInfo& info, const dds_sample_info_t&) {
          daemons.insert(info.daemon);
          for (uint32_t i = 0; i < info.muscles._length; ++i) {
            hosted.insert(info.muscles._buffer[i].name);
            EXPECT_EQ(info.muscles._buffer[i].tetrahedra, 7128u);
          }
        });
        return daemons.size() == 2;
      },
      5s));
  EXPECT_EQ(hosted, (std::set<std::string>{"left", "right", "third"}));

  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() == 2; }, 5s));
  send_command(left, 1, myofem_msg_dds__ACTIVATION_OVERRIDE, 1.0);
  ASSERT_TRUE(reply_to(left, 1).first);
  emg.stream(0, 0.2, 20, 0.0f, [&] {
    left.poll();
    third.poll();
    right.poll();
  });
  ASSERT_TRUE(eventually(
      [&] {
        left.poll();
        third.poll();
        return left.states.size() >= 200 && third.states.size() >= 200;
      },
      20s));
  right.poll();
  EXPECT_TRUE(right.states.empty());              // its stream sr is silent
  EXPECT_EQ(left.states[199].activation, 1.0);    // overridden
  EXPECT_LT(third.states[199].activation, 0.05);  // same EMG, its own daemon, not overridden
  EXPECT_TRUE(left.replies.size() == 1 && third.replies.empty() && right.replies.empty());
}

TEST(Daemon, KilledPublisherMakesTheDaemonStaleAndANewOneBringsItBack) {
  Daemon d("kill", 17, {{"paper", "emg0", ""}});
  auto p = participant(17);
  MusclePeer peer(p, "paper");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  const std::vector<std::string> replay_cmd = {
      program("MYOFEM_REPLAY"),
      "--emg",
      std::string(MYOFEM_SOURCE_DIR) + "/data/emg/sample_emg.csv",
      "--loop",
      "--domain-id",
      "17",
      "--dds-config",
      loopback_config()};
  auto replay = std::make_unique<Process>(replay_cmd, d.dir + "/replay1.log");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__RUNNING, 10s)) << read_file(d.log);
  replay->signal_and_wait(SIGKILL, 2s);
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 3s));
  replay = std::make_unique<Process>(replay_cmd, d.dir + "/replay2.log");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__RUNNING, 10s)) << read_file(d.log);
  EXPECT_EQ(peer.status.stream_restarts, 2u);
  EXPECT_EQ(peer.status.simulation_resets, 0u);
}

// A muscle driven to divergence (fibers a million times the paper's, explicit, so that the
// whole force loads one step): every step that fails is caught, reset to rest and counted, the
// status reports a fault naming it, and the daemon stays up and answers.
TEST(Daemon, ADivergingMuscleIsResetToRestAndReportedAsAFault) {
  const std::string dir = make_temp_dir("diverge_config");  // the Daemon makes its own
  std::string paper = read_file(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml");
  const auto set = [&](const std::string& from, const std::string& to) {
    const size_t at = paper.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    paper.replace(at, from.size(), to);
  };
  set("max_isometric_force: 1000", "max_isometric_force: 1.0e9");
  set("jacobian: true", "jacobian: false");
  const std::string absurd = dir + "/absurd.yaml";
  std::ofstream(absurd) << paper;
  Daemon d("diverge", 19, {{"arm", "s1", "", absurd}});
  auto p = participant(19);
  MusclePeer peer(p, "arm");
  EmgSource emg(p, "s1");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 5s));
  emg.stream(0, 1.0, 20, 0.002f, [&] { peer.poll(); });  // 2 x MVC: full activation
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__FAULT, 3s)) << read_file(d.log);
  EXPECT_GT(peer.status.simulation_resets, 1u);
  EXPECT_NE(peer.last_error.find("simulation step failed"), std::string::npos) << peer.last_error;
  bool at_rest_after_failure = false;
  for (const msgs::MuscleState& s : peer.states)
    if (!s.step_ok) at_rest_after_failure = std::abs(s.volume_ratio - 1.0) < 1e-12;
  EXPECT_TRUE(at_rest_after_failure);
  EXPECT_TRUE(d.process.running());
  ASSERT_TRUE(send_command(peer, 7, myofem_msg_dds__RESET, 0));
  EXPECT_TRUE(reply_to(peer, 7).first);
}

TEST(Daemon, FallingBehindRealTimeSkipsStepsAndCountsThem) {
  // 2 s of EMG sent at once is 2 s behind real time at once: past 20 ms of lag the daemon
  // skips ahead rather than run late.
  // The real-time mode: the deterministic one (the default) never skips a stream step.
  Daemon d("lag", 18, {{"arm", "s1", ""}}, "  max_lag_s: 0.02\n  deterministic: false\n");
  auto p = participant(18);
  MusclePeer peer(p, "arm");
  EmgSource emg(p, "s1");
  ASSERT_TRUE(wait_status(peer, myofem_msg_dds__EMG_STALE, 20s)) << read_file(d.log);
  ASSERT_TRUE(eventually([&] { return emg.writer.matched_readers() > 0; }, 5s));
  std::vector<float> frame(40, 0.0005f);
  for (int i = 0; i < 100; ++i) emg.send(i, int64_t(i) * 20'000'000, frame);
  for (int i = 0; i < 50; ++i) {
    peer.poll();
    std::this_thread::sleep_for(1ms);
  }
  // Steps taken on the stream's clock (source times within its 2 s; wall-clock steps after it
  // went stale carry wall times) plus steps skipped: every step of the 2 s, once.
  const auto stream_steps = [&] {
    uint64_t n = 0;
    for (const msgs::MuscleState& s : peer.states) n += s.source_time_ns <= 2'000'000'000;
    return n;
  };
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.have_status && peer.status.deadline_misses + stream_steps() >= 2000 &&
               peer.status.state == myofem_msg_dds__EMG_STALE;
      },
      10s))
      << read_file(d.log);
  EXPECT_GT(peer.status.deadline_misses, 0u);
  EXPECT_EQ(peer.status.deadline_misses + stream_steps(), 2000u);
  // The clock skipped ahead with the stream, not slipped behind it: the wall-clock steps after
  // it start past 2 s of simulation.
  ASSERT_TRUE(eventually(
      [&] {
        peer.poll();
        return peer.states.back().sim_time_ns > 2'000'000'000;
      },
      3s));
}

}  // namespace
}  // namespace myofem::test
