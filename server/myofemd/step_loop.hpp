#pragma once
// A host's real-time step loop (the real-time rules, docs/design.md): it allocates nothing,
// logs nothing, takes no lock and makes no DDS call. EMG and commands arrive through the
// channels' queues and go into the host's StepTarget (a muscle's MuscleDriver or a limb's
// LimbDriver), as `myofemd simulate`'s file does; each muscle's state and surface frames, a
// limb's joint state, and replies leave through preallocated queues to the publisher, woken by a
// futex doorbell. Whether a due step is taken now, skipped or replaced by wall-clock steps is
// StepTiming's to say.

#include <memory>
#include <optional>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "myofemd/host_channels.hpp"
#include "myofemd/motion_feed.hpp"
#include "myofemd/step_target.hpp"
#include "myofemd/step_timing.hpp"
#include "outputs/surface_strain.hpp"

namespace myofem::daemon {

struct StepLoopSettings {
  long mesh_every = 33;  ///< steps between surface frames
  int64_t stale_timeout_ns = 0;
  int64_t max_lag_ns = 0;
  int64_t motion_wait_ns = 0;  ///< MotionFeed's wait for a lagging motion sample
  /// No stream step is skipped to catch up with real time (daemon.deterministic).
  bool deterministic = false;
};

class StepLoop {
 public:
  /// @param target the muscle or limb, its EMG chains at the stream's rate; the loop's alone
  /// while it runs (a refresh thread may factorise its preconditioners beside it).
  /// @param surfaces each muscle's of the target, in its order.
  /// @param refresh_bell rung when a simulator wants a preconditioner refreshed.
  StepLoop(StepTarget& target, const std::vector<Surface>& surfaces,
           const StepLoopSettings& settings, HostChannels& channels, Doorbell* refresh_bell);

  /// The thread's body: until channels.stop, then returns.
  void run();

 private:
  void run_commands();
  /// Feeds samples until the due step has all of its own or the queue runs dry; returns
  /// whether a step is due.
  bool feed_samples();
  /// Whether the driver's due step held the last pose (a driven muscle's motion had not come).
  void note_motion_hold(bool held);
  /// Publishes the step just taken (each muscle's outputs, the joint's) and its counters.
  void publish_step(double compute_us, int64_t arrival_ns, int64_t source_time_ns);
  /// The preconditioner counters of every muscle, summed, into the counters; rings the refresh
  /// thread when one wants a refresh.
  void count_refreshes();
  void take_stream_step(int64_t arrival_ns);
  void take_wall_clock_step();
  void count_skipped(long steps);
  void emit_mesh(size_t k);
  void reply(const CommandSlot& c, bool ok, const char* message);
  void set_mode(RunMode mode);
  void drop_current();

  StepTarget& target_;
  const std::vector<Surface>& surfaces_;
  std::vector<std::unique_ptr<SurfaceStrainMap>> strain_maps_;
  HostChannels& ch_;
  Doorbell* refresh_bell_;
  StepTiming timing_;
  std::optional<MotionFeed> motion_;  // a driven muscle's or limb's
  long mesh_every_;

  SampleFrame* cur_ = nullptr;  // the frame being fed, still in the queue
  size_t pos_ = 0;              // next sample of it
  long fill_ = 0;               // gap zeros still to feed before it
  uint64_t state_seq_ = 0, mesh_seq_ = 0;
  long steps_since_mesh_ = 0;
};

}  // namespace myofem::daemon
