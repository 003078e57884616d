#pragma once
// One hosted muscle of the daemon: its simulator, its DDS topics and its three threads.
//
//   reception  DDS -> EmgFrameCheck -> EMG queue; commands -> command queue (validated)
//   step       the real-time loop (muscle_step_loop.cpp): EMG queue -> EMG chain -> step ->
//              state / mesh / reply queues; no allocation, logging, locks or DDS calls
//   publisher  queues -> DDS writers; ServerStatus_ at the status rate and on changes
//
// The time model (DESIGN.md): steps follow the EMG source clock; after stale_timeout of
// silence the muscle steps on the wall clock with zero excitation; more than max_lag behind,
// the loop skips steps and counts them as deadline misses.

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "doorbell.hpp"
#include "emg/emg_excitation.hpp"
#include "emg_frame_check.hpp"
#include "io/daemon_config.hpp"
#include "msgs/topics.hpp"
#include "outputs/surface_strain.hpp"
#include "sim/muscle_simulator.hpp"
#include "spsc_queue.hpp"
#include "step_threads.hpp"

namespace myofem::daemon {

enum class RunMode : int { kWaiting, kStream, kStale, kPaused };

/// A frame's samples of the muscle's channel, as queued for the step loop.
struct EmgSlot {
  bool restart = false;
  long fill = 0;           // zeros before the samples
  int64_t t0_ns = 0;       // source time of the first sample
  int64_t arrival_ns = 0;  // monotonic
  size_t count = 0;
  std::vector<float> samples;  // sized at start-up
};

struct CommandSlot {
  uint64_t id = 0;
  myofem_msg_dds__CommandKind_ kind = myofem_msg_dds__RESET;
  double value = 0;
  char client[64] = {};
};

struct ReplySlot {
  uint64_t id = 0;
  bool ok = false;
  char client[64] = {};
  char message[192] = {};
};

struct StateSlot {
  msgs::MuscleState msg{};
  int64_t arrival_ns = 0;  // of the EMG that completed the step (0: none, a wall-clock step)
};

struct MeshSlot {
  uint64_t seq = 0;
  int64_t sim_time_ns = 0;
  std::vector<float> positions, strain;
};

/// Counters shared between the threads (relaxed atomics). Most have one writer; the two that
/// have two change only by read-modify-write, so no update is lost: publish_errors (reception
/// and publisher threads, fetch_add) and step_us_max (raised by the step thread by
/// compare-exchange, taken and cleared by the status publisher's exchange).
struct HostCounters {
  std::atomic<uint64_t> steps{0}, deadline_misses{0}, frames_accepted{0}, samples_accepted{0};
  std::array<std::atomic<uint64_t>, static_cast<int>(RejectReason::kCount)> rejected{};
  std::atomic<uint64_t> gaps_filled{0}, samples_filled{0}, stream_restarts{0};
  std::atomic<uint64_t> simulation_resets{0}, refreshes{0}, late_refreshes{0}, publish_errors{0};
  std::atomic<uint64_t> state_queue_full{0};
  std::atomic<double> step_us_max{0};
  std::atomic<int64_t> sim_time_ns{0};
  std::atomic<int> mode{static_cast<int>(RunMode::kWaiting)};
  std::atomic<double> mvc{0};
};

class MuscleHost {
 public:
  /// Builds the simulator and the DDS entities. @throws on a bad config or a DDS error.
  /// @param definition the muscle `muscle.run` describes (io::load_muscle).
  MuscleHost(const io::MuscleHostConfig& muscle, const MuscleDefinition& definition,
             const io::DaemonConfig& daemon, const msgs::Participant& participant,
             Doorbell* refresh_bell);
  ~MuscleHost();
  MuscleHost(const MuscleHost&) = delete;
  MuscleHost& operator=(const MuscleHost&) = delete;

  /// Starts the threads; the step thread real-time when `realtime` (warnings returned).
  std::vector<std::string> start(bool realtime);
  /// Stops and joins the threads (idempotent).
  void stop();

  const std::string& name() const { return cfg_.name; }
  /// What MuscleInfo_ lists for it (strings point into this host).
  msgs::HostedMuscle description() const;
  /// For the daemon's refresh worker: factorises a pending preconditioner snapshot (the step
  /// never waits for it; one that comes late is counted in ServerStatus_.late_refreshes).
  void run_pending_refresh();

 private:
  void reception_loop();
  void step_loop();
  void publish_loop();

  void receive_frames();
  void receive_commands();
  void reply_now(const msgs::Command& c, bool ok, const std::string& message);
  void publish_topology();
  void publish_status(int64_t period_ns);

  // Step-loop pieces (muscle_step_loop.cpp).
  void take_step(double u, int64_t arrival_ns, int64_t source_time_ns);
  void emit_mesh();
  void reply(const CommandSlot& c, bool ok, const char* message);

  io::MuscleHostConfig cfg_;
  double h_;
  long mesh_every_;
  int64_t stale_timeout_ns_, max_lag_ns_, status_period_ns_;
  Doorbell* refresh_bell_;

  StepThreads step_threads_;  // the step's second core (fem.threads); outlives sim_
  MuscleSimulator sim_;
  EmgExcitation chain_;
  Surface surface_;
  std::unique_ptr<SurfaceStrainMap> strain_map_;
  EmgFrameCheck check_;

  SpscQueue<EmgSlot> emg_q_;
  SpscQueue<CommandSlot> cmd_q_;
  SpscQueue<StateSlot> state_q_;
  SpscQueue<MeshSlot> mesh_q_;
  SpscQueue<ReplySlot> reply_q_;
  Doorbell step_bell_, publish_bell_;
  HostCounters counters_;
  std::atomic<bool> stop_{false};
  uint64_t state_seq_ = 0, mesh_seq_ = 0;  // step thread
  long steps_since_mesh_ = 0;

  // DDS (used by the reception and publisher threads only).
  msgs::Reader<msgs::EmgFrame> emg_reader_;
  msgs::Reader<msgs::EmgStreamInfo> info_reader_;
  msgs::Reader<msgs::Command> cmd_reader_;
  msgs::Writer<msgs::MuscleState> state_writer_;
  msgs::Writer<msgs::SurfaceFrame> mesh_writer_;
  msgs::Writer<msgs::SurfaceTopology> topology_writer_;
  msgs::Writer<msgs::ServerStatus> status_writer_;
  msgs::Writer<msgs::CommandReply> reply_writer_;
  std::unique_ptr<msgs::WaitSet> waitset_;
  std::mutex reply_mutex_;                   // reception and publisher both answer commands
  std::vector<std::string> channel_labels_;  // from the stream's info (reception thread)
  std::string last_error_;
  std::mutex error_mutex_;
  uint64_t status_seq_ = 0, last_steps_ = 0, last_resets_ = 0, last_late_refreshes_ = 0;
  int64_t last_sim_time_ns_ = 0;

  std::thread reception_, stepper_, publisher_;
};

}  // namespace myofem::daemon
