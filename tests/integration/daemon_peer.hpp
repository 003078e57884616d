#pragma once
// Integration-test helpers: a myofemd process started from a generated config, and the
// other side of the wire (a participant with the contract's readers and writers), on a test's
// own DDS domain over loopback.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "msgs/topics.hpp"

namespace myofem::test {

/// The loopback Cyclone config of the project.
std::string loopback_config();
/// A fresh folder under the test temp dir.
std::string make_temp_dir(const std::string& name);
/// The whole of a file ("" when it cannot be read).
std::string read_file(const std::string& path);
/// A participant on `domain` over loopback.
msgs::Participant participant(int domain);

struct HostedSpec {
  HostedSpec(std::string name = "m", std::string stream = "s", std::string extra = "",
             std::string simulation = "")
      : name(std::move(name)),
        stream(std::move(stream)),
        extra(std::move(extra)),
        simulation(std::move(simulation)) {}
  std::string name;
  std::string stream;
  std::string extra;       ///< more YAML keys for the muscle entry, e.g. "mvc: 0.001"
  std::string simulation;  ///< the simulation config; empty: config/paper.yaml
};

/// Writes `dir`/myofemd.yaml hosting `muscles` on `domain` (realtime off, the paper muscle
/// unless a spec names its simulation,
/// MVC 0.001 V unless `extra` says otherwise) with `daemon_keys` added to the daemon section
/// and `sections` (YAML: a `limbs` list) after the muscles.
std::string write_daemon_config(const std::string& dir, int domain,
                                const std::vector<HostedSpec>& muscles,
                                const std::string& daemon_keys = "",
                                const std::string& sections = "");

/// A child process; killed with SIGKILL on destruction if still running.
class Process {
 public:
  /// Starts `argv` with stdout and stderr appended to `log`.
  Process(const std::vector<std::string>& argv, const std::string& log);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  pid_t pid() const { return pid_; }
  bool running();
  /// Sends `sig` and waits up to `timeout`; returns the exit status (-1: still running).
  int signal_and_wait(int sig, std::chrono::milliseconds timeout);
  /// Waits for exit up to `timeout`; returns the exit status or -1.
  int wait(std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

/// Path of a built program: MYOFEM_BIN (myofemd), MYOFEM_REPLAY, MYOFEM_RECORD, MYOFEM_EXPORT,
/// MYOFEM_MONITOR (the clients).
std::string program(const char* env_name);

/// Polls `done` every millisecond until true or `timeout`; returns whether it became true.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout);

/// Everything a client sees of one muscle.
class MusclePeer {
 public:
  MusclePeer(const msgs::Participant& p, const std::string& muscle);
  /// Takes what has arrived into the vectors below.
  void poll();

  std::vector<msgs::MuscleState> states;
  std::vector<uint64_t> mesh_seqs;
  std::vector<std::vector<float>> mesh_positions;  ///< of the last few frames
  size_t topology_vertices = 0, topology_triangles = 0;
  bool have_topology = false;
  msgs::ServerStatus status{};  ///< latest (strings not kept)
  std::string last_error;       ///< the latest status's last_error
  bool have_status = false;
  std::vector<std::pair<uint64_t, std::pair<bool, std::string>>> replies;  ///< id -> ok, text

  msgs::Reader<msgs::MuscleState> state_reader;
  msgs::Reader<msgs::SurfaceFrame> mesh_reader;
  msgs::Reader<msgs::SurfaceTopology> topology_reader;
  msgs::Reader<msgs::ServerStatus> status_reader;
  msgs::Reader<msgs::CommandReply> reply_reader;
  msgs::Writer<msgs::Command> command_writer;
};

/// Writes EMG frames to rt/myofem/emg/<stream>.
class EmgSource {
 public:
  EmgSource(const msgs::Participant& p, const std::string& stream, double fs = 2000,
            uint32_t channels = 1);
  /// One frame of `samples` (channel-interleaved) at t0_ns with sequence number `seq`.
  bool send(uint64_t seq, int64_t t0_ns, const std::vector<float>& samples, double fs = -1,
            int channels = -1);
  /// `seconds` of frames of `n` samples per channel starting at sample `first`, value
  /// `amplitude * sin`, paced at real time, calling `between` after each frame (to take what
  /// arrived: readers keep the last 64 states); returns the next sample index.
  long stream(long first, double seconds, int n, float amplitude,
              const std::function<void()>& between = {});
  uint64_t next_seq = 0;
  double fs;
  uint32_t channels;
  msgs::Writer<msgs::EmgFrame> writer;
};

}  // namespace myofem::test
