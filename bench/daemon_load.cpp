// daemon_load: how much one myofemd takes, measured from outside.
//
// Starts `myofemd run` with --muscles copies of the paper muscle (each on its own channel of
// one EMG stream of --channels channels at --rate Hz, stepping every --step s), publishes that
// stream at real-time pace in --frame-ms frames for --seconds, and reads every muscle's status
// back. Prints, per muscle and in total: frames sent, accepted, rejected (by reason), lost,
// deadline misses, steps against the steps real time asks for; and the daemon's RSS sampled
// every second, first --window seconds against the last (a soak: memory flat or not).
// Not a test (no pass/fail): docs/performance.md's "Load" figures come from it.
//
//   build/bench/daemon_load [--muscles 1] [--channels 64] [--rate 4000] [--seconds 60]
//                           [--frame-ms 5] [--step 0.002] [--window 300]

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "bench/daemon_process.hpp"
#include "clients/common/client_options.hpp"
#include "msgs/topics.hpp"

namespace {

using myofem::clients::monotonic_ns;
using myofem::clients::sleep_until_ns;
namespace msgs = myofem::msgs;

constexpr int kDomain = 43;
constexpr double kAmplitudeV = 5e-4;  // EMG-like: about half the MVC the muscles are given
constexpr double kMvcV = 1e-3;

struct LoadOptions {
  int muscles = 1;
  int channels = 64;
  double rate_hz = 4000;
  double seconds = 60;
  double frame_ms = 5;
  double step_s = 0.002;
  double window_s = 300;
};

std::string write_config(const std::string& dir, const LoadOptions& o) {
  const std::string src = MYOFEM_SOURCE_DIR;
  const std::string path = dir + "/myofemd.yaml";
  std::ofstream cfg(path);
  // Frames of all channels: size the daemon's per-frame cap and queue for them.
  const long frame_samples = std::lround(o.frame_ms * 1e-3 * o.rate_hz) * o.channels;
  cfg << "daemon:\n  max_frame_samples: " << std::max(4096L, frame_samples)
      << "\n  log_level: warn\ndds:\n  domain_id: " << kDomain << "\n  config: " << src
      << "/config/cyclonedds-loopback.xml\nmuscles:\n";
  for (int m = 0; m < o.muscles; ++m)
    cfg << "  - name: m" << m << "\n    simulation: " << src
        << "/config/paper.yaml\n    emg_stream: load\n    channel: " << m % o.channels
        << "\n    channel_count: " << o.channels << "\n    sample_rate_hz: " << o.rate_hz
        << "\n    mvc: " << kMvcV << "\n    step_s: " << o.step_s << "\n";
  return path;
}

double mean(const std::vector<double>& v, size_t from, size_t to) {
  if (to <= from) return NAN;
  return std::accumulate(v.begin() + from, v.begin() + to, 0.0) / static_cast<double>(to - from);
}

int run(const LoadOptions& o) {
  const std::string dir = "/tmp/myofem_daemon_load_" + std::to_string(getpid());
  std::system(("mkdir -p " + dir).c_str());
  const pid_t daemon =
      myofem::bench::start_myofemd(MYOFEMD_PATH, write_config(dir, o), dir + "/myofemd.log");

  msgs::Participant p(
      {kDomain, std::string(MYOFEM_SOURCE_DIR) + "/config/cyclonedds-loopback.xml"});
  msgs::Writer<msgs::EmgFrame> writer(p, msgs::emg_topic("load"), msgs::QosProfile::kEmg);
  std::vector<std::unique_ptr<msgs::Reader<msgs::ServerStatus>>> status;
  for (int m = 0; m < o.muscles; ++m)
    status.push_back(std::make_unique<msgs::Reader<msgs::ServerStatus>>(
        p, msgs::status_topic("m" + std::to_string(m)), msgs::QosProfile::kLatched));
  std::vector<msgs::ServerStatus> last(static_cast<size_t>(o.muscles));
  std::vector<bool> seen(static_cast<size_t>(o.muscles), false);
  const auto poll = [&] {
    for (int m = 0; m < o.muscles; ++m)
      status[m]->take([&](const msgs::ServerStatus& s, const dds_sample_info_t&) {
        last[m] = s;
        last[m].muscle = nullptr;
        last[m].last_error = nullptr;
        seen[m] = true;
      });
  };
  constexpr int64_t kPollNs = 10'000'000;
  const int64_t give_up = monotonic_ns() + 120'000'000'000;  // building N muscles takes a while
  while (!(writer.matched_readers() > 0 &&
           std::all_of(seen.begin(), seen.end(), [](bool b) { return b; }))) {
    poll();
    if (monotonic_ns() > give_up) {
      std::fprintf(stderr, "daemon_load: the daemon did not come up (see %s/myofemd.log)\n",
                   dir.c_str());
      kill(daemon, SIGKILL);
      return 1;
    }
    sleep_until_ns(monotonic_ns() + kPollNs);
  }
  sleep_until_ns(monotonic_ns() + 500'000'000);  // discovery settles

  const long per_frame = std::lround(o.frame_ms * 1e-3 * o.rate_hz);
  const long frames = std::lround(o.seconds * o.rate_hz / static_cast<double>(per_frame));
  std::vector<float> buf(static_cast<size_t>(per_frame * o.channels));
  std::vector<double> rss;
  const int64_t start = monotonic_ns();
  int64_t next_rss = start;
  uint64_t write_failures = 0;
  for (long j = 0; j < frames; ++j) {
    const long first = j * per_frame;
    for (long i = 0; i < per_frame; ++i) {
      const double t = static_cast<double>(first + i) / o.rate_hz;
      const double envelope = 0.5 + 0.5 * std::sin(2 * M_PI * 0.5 * t);  // 2 s contractions
      for (int c = 0; c < o.channels; ++c)
        buf[static_cast<size_t>(i * o.channels + c)] =
            static_cast<float>(kAmplitudeV * envelope * std::sin(2 * M_PI * 83.0 * t + c));
    }
    sleep_until_ns(start + std::llround(static_cast<double>(first + per_frame) / o.rate_hz * 1e9));
    msgs::EmgFrame f{};
    f.seq = static_cast<uint64_t>(j);
    f.t0_ns = std::llround(static_cast<double>(first) / o.rate_hz * 1e9);
    f.sample_rate_hz = o.rate_hz;
    f.channel_count = static_cast<uint32_t>(o.channels);
    msgs::borrow(f.samples, buf.data(), buf.size());
    if (!writer.write(f)) ++write_failures;
    if (monotonic_ns() >= next_rss) {
      rss.push_back(myofem::bench::proc_memory_mb(daemon, "VmRSS"));
      next_rss += 1'000'000'000;
      poll();
    }
  }
  const double wall = static_cast<double>(monotonic_ns() - start) * 1e-9;
  sleep_until_ns(monotonic_ns() + 1'500'000'000);  // the last status periods
  poll();
  kill(daemon, SIGTERM);
  int wstatus = 0;
  waitpid(daemon, &wstatus, 0);

  std::printf(
      "daemon_load: %d muscle(s), %d channels x %.0f Hz (%.0f samples/s) in %.1f ms frames, "
      "%.1f ms steps, %.0f s (%.1f s wall)\n",
      o.muscles, o.channels, o.rate_hz, o.channels * o.rate_hz, o.frame_ms, o.step_s * 1e3,
      o.seconds, wall);
  const double steps_due = std::floor(o.seconds / o.step_s);
  uint64_t total_rejected = 0, total_misses = 0;
  for (int m = 0; m < o.muscles; ++m) {
    const msgs::ServerStatus& s = last[m];
    total_rejected += msgs::rejected_total(s.rejected);
    total_misses += s.deadline_misses;
    std::printf(
        "  m%d: frames sent %ld, accepted %llu, rejected %llu (queue_full %llu, too_large %llu), "
        "lost %llu; steps %llu, deadline misses %llu (%.0f steps in the stream); state %s\n",
        m, frames, static_cast<unsigned long long>(s.frames_accepted),
        static_cast<unsigned long long>(msgs::rejected_total(s.rejected)),
        static_cast<unsigned long long>(s.rejected.queue_full),
        static_cast<unsigned long long>(s.rejected.too_large),
        static_cast<unsigned long long>(s.frames_lost), static_cast<unsigned long long>(s.steps),
        static_cast<unsigned long long>(s.deadline_misses), steps_due,
        msgs::run_state_name(s.state));
  }
  const size_t w = std::min(rss.size() / 2, static_cast<size_t>(o.window_s));
  std::printf(
      "  total: rejected %llu, deadline misses %llu, write failures %llu; daemon RSS mean "
      "first %zu s %.1f MB, last %zu s %.1f MB, max %.1f MB; exit %s\n",
      static_cast<unsigned long long>(total_rejected),
      static_cast<unsigned long long>(total_misses),
      static_cast<unsigned long long>(write_failures), w, mean(rss, 0, w), w,
      mean(rss, rss.size() - w, rss.size()),
      rss.empty() ? NAN : *std::max_element(rss.begin(), rss.end()),
      WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0 ? "0" : "abnormal");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  LoadOptions o;
  CLI::App app{"daemon_load: EMG and muscle load on one myofemd, memory over time"};
  app.add_option("--muscles", o.muscles, "Paper muscles in the daemon, each on its own channel")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--channels", o.channels, "EMG channels in the stream")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--rate", o.rate_hz, "EMG sample rate (Hz)")->capture_default_str();
  app.add_option("--seconds", o.seconds, "Seconds of EMG to stream")->capture_default_str();
  app.add_option("--frame-ms", o.frame_ms, "Frame length (ms)")->capture_default_str();
  app.add_option("--step", o.step_s, "Each muscle's step h (s)")->capture_default_str();
  app.add_option("--window", o.window_s, "Seconds of RSS compared, first against last")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return run(o);
}
