#pragma once
// A hosted muscle's real-time step loop (the real-time rules, docs/design.md): it allocates
// nothing, logs nothing, takes no lock and makes no DDS call. EMG and commands arrive through the
// channels' queues; states, surface frames and replies leave through preallocated queues to the
// publisher, woken by a futex doorbell. When to step is StepTiming's to say.

#include <memory>
#include <optional>

#include "emg/emg_excitation.hpp"
#include "host_channels.hpp"
#include "mesh/tet_mesh.hpp"
#include "motion_feed.hpp"
#include "outputs/surface_strain.hpp"
#include "sim/muscle_simulator.hpp"
#include "step_timing.hpp"

namespace myofem::daemon {

struct StepLoopSettings {
  double sample_rate_hz = 2000;  ///< the stream's
  long mesh_every = 33;          ///< steps between surface frames
  int64_t stale_timeout_ns = 0;
  int64_t max_lag_ns = 0;
  bool driven = false;         ///< the muscle has driven attachments: it follows the motion queue
  int64_t motion_wait_ns = 0;  ///< MotionFeed's wait for a lagging motion sample
  /// No stream step is skipped to catch up with real time (daemon.deterministic).
  bool deterministic = false;
};

class StepLoop {
 public:
  /// @param refresh_bell rung when the simulator wants a preconditioner refreshed.
  StepLoop(MuscleSimulator& sim, const Surface& surface, const EmgFilterParams& emg,
           const StepLoopSettings& settings, HostChannels& channels, Doorbell* refresh_bell);

  /// The thread's body: until channels.stop, then returns.
  void run();

 private:
  void run_commands();
  /// Feeds samples until the due step has all of its own or the queue runs dry; returns
  /// whether a step is due.
  bool feed_samples();
  /// Sets the driven attachments' motion for the stream step ending at `source_ns`.
  void apply_motion(int64_t source_ns);
  void take_step(double u, int64_t arrival_ns, int64_t source_time_ns);
  void skip_steps(long steps);
  void emit_mesh();
  void reply(const CommandSlot& c, bool ok, const char* message);
  void set_mode(RunMode mode);
  void drop_current();

  MuscleSimulator& sim_;
  const Surface& surface_;
  EmgExcitation chain_;
  std::unique_ptr<SurfaceStrainMap> strain_map_;
  HostChannels& ch_;
  Doorbell* refresh_bell_;
  StepTiming timing_;
  std::optional<MotionFeed> motion_;  // a driven muscle's
  long mesh_every_;

  EmgSlot* cur_ = nullptr;  // the frame being fed, still in the queue
  size_t pos_ = 0;          // next sample of it
  long fill_ = 0;           // gap zeros still to feed before it
  double u_ = 0;            // the excitation after the last sample fed
  uint64_t state_seq_ = 0, mesh_seq_ = 0;
  long steps_since_mesh_ = 0;
};

}  // namespace myofem::daemon
