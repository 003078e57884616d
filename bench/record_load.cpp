// record_load: does myofem-record keep everything under a lab's load? Publishes 16 channels of
// 4 kHz EMG (20-sample frames, 200 frames/s), MuscleState at 1 kHz and SurfaceFrame_s of 1000
// vertices at 60 Hz for --seconds, into a myofem-record process, then counts what the
// recording holds against what was sent (sequence numbers prove it).
//
//   build/bench/record_load [--seconds 600]

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "clients/common/client_options.hpp"
#include "clients/common/sqlite_db.hpp"
#include "msgs/topics.hpp"

using namespace myofem;
using clients::monotonic_ns;
using clients::sleep_until_ns;

int main(int argc, char** argv) {
  double seconds = 600;
  CLI::App app{"record_load: myofem-record under 16 x 4 kHz EMG, 1 kHz state, 60 Hz mesh"};
  app.add_option("--seconds", seconds, "Seconds of load")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string src = MYOFEM_SOURCE_DIR, dir = "/tmp/myofem_record_load";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  const std::string db = dir + "/load.db", cfg = src + "/config/cyclonedds-loopback.xml";
  const int domain = 43;
  const pid_t rec = fork();
  if (rec == 0) {
    freopen((dir + "/record.log").c_str(), "w", stdout);
    execl(MYOFEM_RECORD_PATH, MYOFEM_RECORD_PATH, "--out", db.c_str(), "--emg", "load", "--muscle",
          "load", "--domain-id", "43", "--dds-config", cfg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  msgs::Participant p({static_cast<uint32_t>(domain), cfg});
  msgs::Writer<msgs::EmgFrame> emg(p, msgs::emg_topic("load"), msgs::QosProfile::kEmg);
  msgs::Writer<msgs::MuscleState> state(p, msgs::state_topic("load"), msgs::QosProfile::kState);
  msgs::Writer<msgs::SurfaceFrame> mesh(p, msgs::mesh_topic("load"), msgs::QosProfile::kMesh);
  while (emg.matched_readers() == 0 || state.matched_readers() == 0 || mesh.matched_readers() == 0)
    sleep_until_ns(monotonic_ns() + 10'000'000);
  sleep_until_ns(monotonic_ns() + 500'000'000);

  constexpr int kChannels = 16, kBlock = 20, kVertices = 1000;
  std::vector<float> samples(kChannels * kBlock), positions(3 * kVertices), strain(kVertices);
  uint64_t emg_seq = 0, state_seq = 0, mesh_seq = 0;
  long failed = 0;
  const int64_t start = monotonic_ns();
  const long ticks = static_cast<long>(seconds * 1000);  // 1 ms ticks
  for (long t = 0; t < ticks; ++t) {
    sleep_until_ns(start + (t + 1) * 1'000'000);
    // EMG: 4 samples per channel per ms; a 20-sample frame every 5 ms.
    if (t % 5 == 4) {
      for (size_t i = 0; i < samples.size(); ++i)
        samples[i] =
            static_cast<float>(std::sin(0.001 * static_cast<double>(emg_seq * samples.size() + i)));
      msgs::EmgFrame f{};
      f.seq = emg_seq;
      f.t0_ns = static_cast<int64_t>(emg_seq) * 5'000'000;
      f.sample_rate_hz = 4000;
      f.channel_count = kChannels;
      msgs::borrow(f.samples, samples.data(), samples.size());
      failed += !emg.write(f);
      ++emg_seq;
    }
    msgs::MuscleState s{};
    s.seq = state_seq++;
    s.sim_time_ns = (t + 1) * 1'000'000;
    s.source_time_ns = s.sim_time_ns;
    s.activation = 0.5 + 0.5 * std::sin(1e-3 * static_cast<double>(t));
    s.force_n = 1000 * s.activation;
    failed += !state.write(s);
    if (t % 17 == 0) {  // ~60 Hz
      msgs::SurfaceFrame m{};
      m.mesh_version = 1;
      m.seq = mesh_seq++;
      m.sim_time_ns = s.sim_time_ns;
      msgs::borrow(m.positions, positions.data(), positions.size());
      msgs::borrow(m.strain, strain.data(), strain.size());
      failed += !mesh.write(m);
    }
  }
  const double wall = static_cast<double>(monotonic_ns() - start) * 1e-9;
  emg.wait_for_acks(5'000'000'000);
  state.wait_for_acks(5'000'000'000);
  sleep_until_ns(monotonic_ns() + 1'000'000'000);
  // Recorder CPU and memory before it stops.
  std::ifstream st("/proc/" + std::to_string(rec) + "/status");
  std::string line, hwm;
  while (std::getline(st, line))
    if (line.rfind("VmHWM:", 0) == 0) hwm = line.substr(6);
  kill(rec, SIGTERM);
  int status = 0;
  waitpid(rec, &status, 0);

  clients::Database d(db, false);
  const auto count = [&](const std::string& sql) {
    clients::Statement q(d, sql);
    q.next();
    return q.integer(0);
  };
  const long e = count("SELECT COUNT(*) FROM emg_frame"),
             s = count("SELECT COUNT(*) FROM muscle_state"),
             m = count("SELECT COUNT(*) FROM surface_frame");
  const long e_span = count("SELECT MAX(seq) - MIN(seq) + 1 FROM emg_frame");
  const long s_span = count("SELECT MAX(seq) - MIN(seq) + 1 FROM muscle_state");
  std::printf(
      "record_load: %.0f s (%.1f s wall): 16 ch x 4 kHz EMG in %llu frames, %llu states, %llu mesh "
      "frames; %ld writes failed\n",
      seconds, wall, static_cast<unsigned long long>(emg_seq),
      static_cast<unsigned long long>(state_seq), static_cast<unsigned long long>(mesh_seq),
      failed);
  std::printf(
      "  recorded: %ld EMG frames (%ld missing by seq), %ld states (%ld missing), %ld mesh frames "
      "(best-effort: %ld not kept)\n",
      e, static_cast<long>(emg_seq) - e, s, static_cast<long>(state_seq) - s, m,
      static_cast<long>(mesh_seq) - m);
  std::printf(
      "  seq spans: EMG %ld, state %ld; recorder exit %d, peak RSS%s; file %.1f MB\n", e_span,
      s_span, WIFEXITED(status) ? WEXITSTATUS(status) : -1, hwm.c_str(),
      static_cast<double>(std::ifstream(db, std::ios::ate | std::ios::binary).tellg()) / 1e6);
  std::printf(
      "%s", std::string(std::istreambuf_iterator<char>(*new std::ifstream(dir + "/record.log")), {})
                .c_str());
  return 0;
}
