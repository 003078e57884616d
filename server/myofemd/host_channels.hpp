#pragma once
// What a hosted muscle's three threads share: the queues and doorbells between them and the
// counters the status reports. Each queue has one producer and one consumer thread:
//
//   emg, motion,    reception -> step loop
//   commands
//   refusals        reception -> publisher (commands refused on arrival)
//   states, mesh,   step loop -> publisher
//   replies

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "msgs/topics.hpp"
#include "myofemd/emg_frame_check.hpp"
#include "myofemd/spsc_queue.hpp"
#include "runtime/doorbell.hpp"

namespace myofem::daemon {

enum class RunMode : int { kWaiting, kStream, kStale, kPaused };

/// A frame's samples of the host's channels (a muscle's one, a limb's every channel; or of its
/// motion stream), as queued for the step loop: `count` stream samples of `width` values each.
struct SampleFrame {
  bool restart = false;
  long fill = 0;      // samples missing before these (EMG: zeros; motion: the last held)
  int64_t t0_ns = 0;  // source time of the first sample
  double sample_rate_hz = 0;
  int64_t arrival_ns = 0;  // monotonic
  size_t count = 0;
  size_t width = 1;            // values per stream sample
  std::vector<float> samples;  // count * width, sized at start-up
};

struct CommandSlot {
  uint64_t id = 0;
  myofem_msg_dds__CommandKind_ kind = myofem_msg_dds__RESET;
  double value = 0;
  size_t muscle = 0;  // SET_MVC: the host's muscle the command's channel names
  char client[64] = {};
};

struct ReplySlot {
  uint64_t id = 0;
  bool ok = false;
  char client[64] = {};
  char message[192] = {};
};

/// One step's states: each of the host's muscles' and, for a limb, the joint's.
struct StateSlot {
  std::vector<msgs::MuscleState> muscles;  // one per muscle, sized at start-up
  bool has_joint = false;
  msgs::JointState joint{};  // its `muscles` borrow joint_muscles
  std::vector<msgs::JointMuscle> joint_muscles;
  int64_t arrival_ns = 0;  // of the EMG that completed the step (0: none, a wall-clock step)
};

struct MeshSlot {
  size_t muscle = 0;    // the host's muscle whose surface this is
  size_t vertices = 0;  // its surface's
  uint64_t seq = 0;
  int64_t sim_time_ns = 0;
  std::vector<float> positions, strain;  // sized for the largest surface of the host
};

/// What the reception thread counts of one input stream (EMG or motion), its only writer.
struct StreamCounters {
  std::atomic<uint64_t> frames_accepted{0}, samples_accepted{0};
  std::array<std::atomic<uint64_t>, static_cast<int>(RejectReason::kCount)> rejected{};
  std::atomic<uint64_t> gaps_filled{0}, samples_filled{0}, stream_restarts{0}, frames_lost{0};
};

/// Counters shared between the threads (relaxed atomics), each with one writer thread:
/// reception (emg, motion), step loop (steps, misses, resets, refreshes, motion holds and
/// stale, sim time, mode, mvc, state_queue_full), publisher (publish_errors). step_us_max is
/// raised by the step loop by compare-exchange and taken by the publisher's exchange, so
/// neither loses the other's update.
struct HostCounters {
  StreamCounters emg, motion;
  std::atomic<uint64_t> steps{0}, deadline_misses{0};
  std::atomic<uint64_t> simulation_resets{0}, refreshes{0}, late_refreshes{0}, refresh_waits{0};
  std::atomic<uint64_t> motion_holds{0};
  std::atomic<bool> motion_stale{false};
  std::atomic<uint64_t> publish_errors{0}, state_queue_full{0};
  std::atomic<double> step_us_max{0};
  std::atomic<int64_t> sim_time_ns{0};
  std::atomic<int> mode{static_cast<int>(RunMode::kWaiting)};
  /// Each muscle's MVC in use (V), in the host's order: sized once, before the threads start.
  std::vector<std::atomic<double>> mvc;
};

/// The last error the status reports (reception and publisher write it; never the step loop).
class LastError {
 public:
  void set(std::string what) {
    std::lock_guard lock(mutex_);
    what_ = std::move(what);
  }
  std::string get() const {
    std::lock_guard lock(mutex_);
    return what_;
  }

 private:
  mutable std::mutex mutex_;
  std::string what_;
};

/// Sizes of the queues (slots, preallocated).
struct ChannelSizes {
  size_t emg_frames = 64;
  size_t samples_per_frame = 64;  // per channel the step loop takes
  size_t sample_width = 1;        // channels it takes (a limb: the stream's every one)
  size_t motion_frames = 1;       // 1 (unused) for a muscle with nothing driven
  size_t motion_samples_per_frame = 1;
  size_t surface_vertices = 0;  // the largest of the host's surfaces
  size_t muscles = 1;           // the host's (a limb's several)
  bool joint = false;           // a limb: each state carries the joint's
};

// The capacities (slots) of the queues no config sizes (the EMG and motion queues are
// daemon.queue_frames frames).
/// Commands from the reception thread to the step loop: a client waits for each reply, so this
/// many clients may command one muscle at once; one more is refused ("busy").
inline constexpr size_t kCommandSlots = 32;
/// Replies (the step loop's) and refusals (the reception thread's) to the publisher; a full
/// queue drops the reply, and the client times out and retries.
inline constexpr size_t kReplySlots = 32;
/// States to the publisher: 1024 steps, 1 s at 1 ms steps, what a publisher held up by its DDS
/// writer may owe before a state is dropped (counted: state_queue_full).
inline constexpr size_t kStateSlots = 1024;
/// Surface frames to the publisher, per muscle: a viewer wants the latest, not a backlog; a full
/// queue skips the frame.
inline constexpr size_t kMeshSlots = 3;

struct HostChannels {
  explicit HostChannels(const ChannelSizes& sizes)
      : emg(sizes.emg_frames,
            [&] {
              SampleFrame s;
              s.samples.resize(sizes.samples_per_frame * sizes.sample_width);
              s.width = sizes.sample_width;
              return s;
            }),
        motion(sizes.motion_frames,
               [&] {
                 SampleFrame s;
                 s.samples.resize(sizes.motion_samples_per_frame);
                 return s;
               }),
        states(kStateSlots,
               [&] {
                 StateSlot s;
                 s.muscles.resize(sizes.muscles);
                 s.has_joint = sizes.joint;
                 if (sizes.joint) s.joint_muscles.resize(sizes.muscles);
                 return s;
               }),
        mesh(kMeshSlots * sizes.muscles, [&] {
          MeshSlot m;
          m.positions.resize(3 * sizes.surface_vertices);
          m.strain.resize(sizes.surface_vertices);
          return m;
        }) {
    counters.mvc = std::vector<std::atomic<double>>(sizes.muscles);  // before any thread
  }

  SpscQueue<SampleFrame> emg;
  SpscQueue<SampleFrame> motion;
  SpscQueue<CommandSlot> commands{kCommandSlots};
  SpscQueue<ReplySlot> refusals{kReplySlots};
  SpscQueue<StateSlot> states;
  SpscQueue<MeshSlot> mesh;
  SpscQueue<ReplySlot> replies{kReplySlots};
  Doorbell step_bell, publish_bell;
  HostCounters counters;
  LastError last_error;
  std::atomic<bool> stop{false};
};

}  // namespace myofem::daemon
