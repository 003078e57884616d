#include "integration/daemon_peer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace myofem::test {

namespace fs = std::filesystem;

std::string loopback_config() {
  return std::string(MYOFEM_SOURCE_DIR) + "/config/cyclonedds-loopback.xml";
}

std::string make_temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("myofem_it_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string write_daemon_config(const std::string& dir, int domain,
                                const std::vector<HostedSpec>& muscles,
                                const std::string& daemon_keys, const std::string& sections) {
  const std::string path = dir + "/myofemd.yaml";
  std::ofstream f(path);
  // Test defaults, unless the test sets the key itself.
  std::string keys = daemon_keys;
  for (const char* d :
       {"realtime: false", "stale_timeout_s: 0.3", "max_lag_s: 5", "log_level: debug"}) {
    const std::string key = std::string(d).substr(0, std::string(d).find(':') + 1);
    if (keys.find(key) == std::string::npos) keys += std::string("  ") + d + "\n";
  }
  f << "daemon:\n"
    << keys << "dds:\n  domain_id: " << domain << "\n  config: " << loopback_config() << "\n"
    << (muscles.empty() ? "" : "muscles:\n");
  for (const HostedSpec& m : muscles) {
    f << "  - name: " << m.name << "\n    simulation: "
      << (m.simulation.empty() ? std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml"
                               : m.simulation)
      << "\n    emg_stream: " << m.stream << "\n";
    if (m.extra.find("mvc") == std::string::npos) f << "    mvc: 0.001\n";
    if (!m.extra.empty()) f << "    " << m.extra << "\n";
  }
  f << sections;
  return path;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

msgs::Participant participant(int domain) {
  return msgs::Participant({static_cast<uint32_t>(domain), loopback_config()});
}

std::string program(const char* name) {
  if (std::string(name) == "MYOFEM_BIN") return MYOFEM_BIN_PATH;
  if (std::string(name) == "MYOFEM_REPLAY") return MYOFEM_REPLAY_PATH;
  if (std::string(name) == "MYOFEM_RECORD") return MYOFEM_RECORD_PATH;
  if (std::string(name) == "MYOFEM_EXPORT") return MYOFEM_EXPORT_PATH;
  if (std::string(name) == "MYOFEM_MONITOR") return MYOFEM_MONITOR_PATH;
  if (std::string(name) == "MYOFEM_COMMAND") return MYOFEM_COMMAND_PATH;
  if (std::string(name) == "MYOFEM_SYNTH") return MYOFEM_SYNTH_PATH;
  throw std::runtime_error(std::string("no program ") + name);
}

Process::Process(const std::vector<std::string>& argv, const std::string& log) {
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
}

Process::~Process() {
  if (running()) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
  }
}

bool Process::running() {
  if (pid_ <= 0 || status_ != -1) return false;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) {
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return false;
  }
  return true;
}

int Process::wait(std::chrono::milliseconds timeout) {
  eventually([&] { return !running(); }, timeout);
  return running() ? -1 : status_;
}

int Process::signal_and_wait(int sig, std::chrono::milliseconds timeout) {
  if (running()) kill(pid_, sig);
  return wait(timeout);
}

bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

MusclePeer::MusclePeer(const msgs::Participant& p, const std::string& m)
    : state_reader(p, msgs::state_topic(m), msgs::QosProfile::kStateKeepEvery),
      mesh_reader(p, msgs::mesh_topic(m), msgs::QosProfile::kMesh),
      topology_reader(p, msgs::topology_topic(m), msgs::QosProfile::kLatched),
      status_reader(p, msgs::status_topic(m), msgs::QosProfile::kLatched),
      reply_reader(p, msgs::reply_topic(m), msgs::QosProfile::kCommand),
      command_writer(p, msgs::command_topic(m), msgs::QosProfile::kCommand) {}

void MusclePeer::poll() {
  while (state_reader.take([&](const msgs::MuscleState& s, const dds_sample_info_t&) {
    states.push_back(s);
  }) > 0) {
  }
  mesh_reader.take([&](const msgs::SurfaceFrame& f, const dds_sample_info_t&) {
    mesh_seqs.push_back(f.seq);
    mesh_positions.emplace_back(f.positions._buffer, f.positions._buffer + f.positions._length);
    if (mesh_positions.size() > 4) mesh_positions.erase(mesh_positions.begin());
  });
  topology_reader.take([&](const msgs::SurfaceTopology& t, const dds_sample_info_t&) {
    have_topology = true;
    topology_vertices = t.rest_positions._length / 3;
    topology_triangles = t.triangles._length / 3;
  });
  status_reader.take([&](const msgs::ServerStatus& s, const dds_sample_info_t&) {
    status = s;
    last_error = s.last_error ? s.last_error : "";
    status.muscle = nullptr;
    status.last_error = nullptr;
    have_status = true;
  });
  reply_reader.take([&](const msgs::CommandReply& r, const dds_sample_info_t&) {
    replies.push_back({r.id, {r.ok, r.message ? r.message : ""}});
  });
}

EmgSource::EmgSource(const msgs::Participant& p, const std::string& stream, double fs_hz,
                     uint32_t ch)
    : fs(fs_hz), channels(ch), writer(p, msgs::emg_topic(stream), msgs::QosProfile::kEmg) {}

bool EmgSource::send(uint64_t seq, int64_t t0_ns, const std::vector<float>& samples, double f,
                     int ch) {
  msgs::EmgFrame m{};
  m.seq = seq;
  m.t0_ns = t0_ns;
  m.sample_rate_hz = f < 0 ? fs : f;
  m.channel_count = ch < 0 ? channels : static_cast<uint32_t>(ch);
  msgs::borrow(m.samples, const_cast<float*>(samples.data()), samples.size());
  return writer.write(m);
}

long EmgSource::stream(long first, double seconds, int n, float amplitude,
                       const std::function<void()>& between) {
  const long count = std::lround(seconds * fs);
  const auto start = std::chrono::steady_clock::now();
  std::vector<float> buf(static_cast<size_t>(n) * channels);
  for (long i = first; i < first + count; i += n) {
    for (int s = 0; s < n; ++s)
      for (uint32_t c = 0; c < channels; ++c)
        buf[static_cast<size_t>(s) * channels + c] =
            amplitude * static_cast<float>(std::sin(0.9 * static_cast<double>(i + s)));
    std::this_thread::sleep_until(start + std::chrono::nanoseconds(std::llround(
                                              static_cast<double>(i - first + n) / fs * 1e9)));
    send(next_seq++, std::llround(static_cast<double>(i) / fs * 1e9), buf);
    if (between) between();
  }
  return first + count;
}

}  // namespace myofem::test
