// rt_latency: the daemon's end-to-end latency, measured from outside as a lab sees it.
//
// Starts `myofemd run` on the paper muscle (its own DDS domain, loopback), publishes the
// bundled recording as 1 ms EmgFrame_s (2 samples at 2 kHz) at real-time pace for --seconds,
// and takes the MuscleState_s back. For each frame: the time from its write to the receipt of
// the state of the step it completed (end to end), next to the daemon's own arrival-to-publish
// figure carried in the state. Also the daemon's CPU time and peak memory, and its deadline
// misses. Prints percentiles; not a test (no pass/fail).
//
// --secure runs both ends with DDS Security (a PKI made by scripts/make-lab-pki: the daemon as
// 'daemon', this program as 'bench'), so that its cost is the difference of two runs.
//
//   build/bench/rt_latency [--seconds 60] [--frame-samples 2] [--realtime] [--threads 1|2]
//                          [--secure]

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "bench/daemon_process.hpp"
#include "clients/common/client_options.hpp"
#include "formats/emg_recording.hpp"
#include "msgs/topics.hpp"

namespace {

using myofem::clients::monotonic_ns;
using myofem::clients::sleep_until_ns;
namespace msgs = myofem::msgs;

double pct(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

// utime + stime (s) and peak RSS (MB) of `pid`.
std::pair<double, double> usage(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(stat)), {});
  std::istringstream rest(s.substr(s.rfind(')') + 2));
  std::string field;
  double ut = 0, st = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) ut = std::stod(field);
    if (i == 15) st = std::stod(field);
  }
  return {(ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK)),
          myofem::bench::proc_memory_mb(pid, "VmHWM")};
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60;
  int frame_samples = 2;
  bool realtime = false;
  double step_s = 0.001;
  std::string simulation = std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml";
  CLI::App app{"rt_latency: end-to-end latency of myofemd on the paper muscle (or another)"};
  app.add_option("--seconds", seconds, "Seconds of EMG to stream")->capture_default_str();
  app.add_option("--frame-samples", frame_samples, "Samples per frame (2 kHz)")
      ->capture_default_str();
  app.add_flag("--realtime", realtime, "Ask the daemon for SCHED_FIFO and mlockall");
  app.add_option("--step", step_s, "Simulation step h (s)")->capture_default_str();
  app.add_option("--simulation", simulation, "Simulation config of the muscle (e.g. biceps.yaml)")
      ->capture_default_str();
  int threads = 0;
  app.add_option("--threads", threads, "Step threads, 1 or 2 (0: the config's, else the machine's)")
      ->capture_default_str();
  bool secure = false;
  app.add_flag("--secure", secure,
               "DDS Security on both ends (authenticated, access-controlled, encrypted)");
  CLI11_PARSE(app, argc, argv);

  const std::string src = MYOFEM_SOURCE_DIR;
  const std::string dir = "/tmp/myofem_rt_latency_" + std::to_string(getpid());
  std::system(("mkdir -p " + dir).c_str());
  const int domain = 42;
  std::string daemon_dds = src + "/config/cyclonedds-loopback.xml", bench_dds = daemon_dds;
  if (secure) {
    const std::string pki = dir + "/pki";
    const std::string make = src + "/scripts/make-lab-pki " + pki + " daemon:daemon bench:bench";
    if (std::system((make + " >/dev/null").c_str()) != 0) {
      std::fprintf(stderr, "rt_latency: '%s' failed\n", make.c_str());
      return 1;
    }
    daemon_dds = pki + "/daemon/cyclonedds.xml";
    bench_dds = pki + "/bench/cyclonedds.xml";
  }
  {
    std::ofstream cfg(dir + "/myofemd.yaml");
    cfg << "daemon:\n  realtime: " << (realtime ? "true" : "false")
        << "\ndds:\n  domain_id: " << domain << "\n  config: " << daemon_dds
        << "\nmuscles:\n  - name: paper\n    simulation: " << simulation
        << "\n    emg_stream: emg0\n    mvc_calibration: " << src
        << "/data/emg/sample_emg.csv\n    step_s: " << step_s << "\n";
    if (threads > 0) cfg << "    threads: " << threads << "\n";
  }
  const pid_t daemon =
      myofem::bench::start_myofemd(MYOFEMD_PATH, dir + "/myofemd.yaml", dir + "/myofemd.log");

  const myofem::io::EmgRecording rec = myofem::io::read_emg(src + "/data/emg/sample_emg.csv");
  const std::vector<double>& x = rec.data[0];
  msgs::Participant p({static_cast<uint32_t>(domain), bench_dds});
  msgs::Writer<msgs::EmgFrame> writer(p, msgs::emg_topic("emg0"), msgs::QosProfile::kEmg);
  msgs::Reader<msgs::MuscleState> states(p, msgs::state_topic("paper"), msgs::QosProfile::kState);
  msgs::Reader<msgs::ServerStatus> status(p, msgs::status_topic("paper"),
                                          msgs::QosProfile::kLatched);
  msgs::WaitSet ws(p);
  ws.attach(states.get());
  // Ready: the daemon's status is here and it reads the EMG topic.
  bool ready = false;
  for (int i = 0; i < 3000 && !ready; ++i) {
    status.take([&](const msgs::ServerStatus&, const dds_sample_info_t&) { ready = true; });
    ready = ready && writer.matched_readers() > 0;
    if (!ready) sleep_until_ns(monotonic_ns() + 10'000'000);
  }
  if (!ready) {
    std::fprintf(stderr, "rt_latency: the daemon did not come up (see %s/myofemd.log)\n",
                 dir.c_str());
    kill(daemon, SIGKILL);
    return 1;
  }
  sleep_until_ns(monotonic_ns() + 500'000'000);  // discovery settles

  const double fs = rec.sample_rate_hz;
  const long frames = std::lround(seconds * fs / frame_samples);
  const int64_t step_ns = std::llround(step_s * 1e9);
  std::vector<int64_t> written(static_cast<size_t>(frames), 0);
  std::vector<int64_t> received(static_cast<size_t>(std::lround(seconds / step_s)) + 1, 0);
  std::vector<double> daemon_latency, compute;
  std::atomic<bool> done{false};
  uint64_t last_seq = 0, misses = 0, late = 0, state_count = 0, gaps = 0;
  std::thread reader([&] {
    while (!done) {
      ws.wait(50'000'000);
      const int64_t now = monotonic_ns();
      states.take([&](const msgs::MuscleState& s, const dds_sample_info_t&) {
        if (state_count++ > 0 && s.seq != last_seq + 1) ++gaps;
        last_seq = s.seq;
        const long k = s.source_time_ns / step_ns - 1;  // the step's index in the stream
        if (k >= 0 && k < static_cast<long>(received.size()) && s.latency_us > 0) {
          received[k] = now;
          daemon_latency.push_back(s.latency_us);
          compute.push_back(s.step_compute_us);
        }
      });
    }
  });
  const auto [cpu0, mem0] = usage(daemon);
  std::vector<float> buf(static_cast<size_t>(frame_samples));
  const int64_t start = monotonic_ns();
  for (long j = 0; j < frames; ++j) {
    const long first = j * frame_samples;
    for (int s = 0; s < frame_samples; ++s)
      buf[s] = static_cast<float>(x[static_cast<size_t>(first + s) % x.size()]);
    // Due when its last sample has been acquired.
    sleep_until_ns(start + std::llround(static_cast<double>(first + frame_samples) / fs * 1e9));
    msgs::EmgFrame f{};
    f.seq = static_cast<uint64_t>(j);
    f.t0_ns = std::llround(static_cast<double>(first) / fs * 1e9);
    f.sample_rate_hz = fs;
    f.channel_count = 1;
    msgs::borrow(f.samples, buf.data(), buf.size());
    written[j] = monotonic_ns();
    writer.write(f);
  }
  const double wall = static_cast<double>(monotonic_ns() - start) * 1e-9;
  sleep_until_ns(monotonic_ns() + 300'000'000);
  const auto [cpu1, mem1] = usage(daemon);
  status.take([&](const msgs::ServerStatus& s, const dds_sample_info_t&) {
    misses = s.deadline_misses;
    late = s.late_refreshes;
  });
  sleep_until_ns(monotonic_ns() + 600'000'000);  // one more status period
  status.take([&](const msgs::ServerStatus& s, const dds_sample_info_t&) {
    misses = s.deadline_misses;
    late = s.late_refreshes;
  });
  done = true;
  reader.join();
  kill(daemon, SIGTERM);
  waitpid(daemon, nullptr, 0);

  // End to end: frame j completes the steps up to its last sample's; the last of them is the
  // state its write caused.
  std::vector<double> e2e;
  long lost = 0;
  for (long j = 0; j < frames; ++j) {
    // Frame j ends at sample (j + 1) n; the step it completes is the one ending there, if a
    // step ends within it (with steps longer than frames, only some frames complete one).
    const double t_end = static_cast<double>((j + 1) * frame_samples) / fs;
    const long k = static_cast<long>(std::floor(t_end / step_s + 1e-9)) - 1;
    const double k_end = static_cast<double>(k + 1) * step_s;
    if (k < 0 || k >= static_cast<long>(received.size()) ||
        k_end <= t_end - static_cast<double>(frame_samples) / fs + 1e-12)
      continue;
    if (received[k] == 0) {
      ++lost;
      continue;
    }
    e2e.push_back(static_cast<double>(received[k] - written[j]) * 1e-3);
  }
  std::printf(
      "rt_latency: %.0f s of EMG in %d-sample frames (%.1f ms) at %.0f Hz, %.1f ms steps, %s, "
      "threads %s, DDS Security %s\n",
      seconds, frame_samples, frame_samples / fs * 1e3, fs, step_s * 1e3, simulation.c_str(),
      threads > 0 ? std::to_string(threads).c_str() : "default", secure ? "on" : "off");
  std::printf(
      "  end to end, EmgFrame written -> MuscleState received (us): p50 %.0f  p99 %.0f  max %.0f  "
      "(%zu frames, %ld without state)\n",
      pct(e2e, 0.5), pct(e2e, 0.99), pct(e2e, 1.0), e2e.size(), lost);
  std::printf(
      "  daemon, frame arrival -> state published (us):        p50 %.0f  p99 %.0f  max %.0f\n",
      pct(daemon_latency, 0.5), pct(daemon_latency, 0.99), pct(daemon_latency, 1.0));
  std::printf(
      "  step compute (us):                                     p50 %.0f  p99 %.0f  max %.0f\n",
      pct(compute, 0.5), pct(compute, 0.99), pct(compute, 1.0));
  std::printf(
      "  deadline misses %lu, late preconditioner refreshes %lu, state seq gaps %lu; daemon CPU "
      "%.2f s over %.1f s wall (%.0f%% of a "
      "core), peak RSS %.0f MB\n",
      static_cast<unsigned long>(misses), static_cast<unsigned long>(late),
      static_cast<unsigned long>(gaps), cpu1 - cpu0, wall, 100 * (cpu1 - cpu0) / wall,
      std::max(mem0, mem1));
  return 0;
}
