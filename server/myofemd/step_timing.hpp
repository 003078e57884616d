#pragma once
// The step loop's timing decisions, with no thread, clock or queue of its own (the loop passes
// the monotonic time and the queue's length in), so that each rule is unit-tested:
//
//   stream    while streaming, a step is due when the driver says so (MuscleDriver: its
//             samples are in, as offline); a frame that restarts, or the first after waiting
//             or stale, starts a new timeline at its first sample
//   catch-up  a due step whose data waited more than max_lag is skipped, and so are the next,
//             until the queue holds at most the newest frame (unless skip_behind is off: the
//             deterministic daemon takes every stream step, however late)
//   stale     stale_timeout without a frame: the muscle steps on the wall clock every h with
//             zero excitation; more than max_lag behind, the steps in between are skipped
//
// All times are monotonic nanoseconds except source times (the stream's clock).

#include <cstddef>
#include <cstdint>

#include "myofemd/host_channels.hpp"

namespace myofem::daemon {

class StepTiming {
 public:
  /// @param step_s h, the wall-clock steps' interval; @param skip_behind whether stream steps
  /// more than max_lag behind are skipped (catch-up).
  StepTiming(double step_s, int64_t stale_timeout_ns, int64_t max_lag_ns, bool skip_behind = true);

  RunMode mode() const { return mode_; }
  /// Waiting (after RESET or RESUME) or paused; the next frame starts a new timeline.
  void set_mode(RunMode mode) { mode_ = mode; }

  /// A frame taken from the queue. Returns true when it starts a new timeline (the caller
  /// begins one on its driver at the frame's t0 and drops any gap fill): a restart, or any
  /// frame while not streaming.
  bool begin_frame(bool restart, int64_t arrival_ns);
  /// One sample (or gap zero) of the frame that arrived at `arrival_ns` went into the chain.
  void sample_fed(int64_t arrival_ns) { step_arrival_ = arrival_ns; }
  /// On a timeline: the driver's due steps are the stream's.
  bool streaming() const { return mode_ == RunMode::kStream; }

  struct StreamStep {
    bool skip = false;       ///< catching up: advance the clock without simulating
    int64_t arrival_ns = 0;  ///< arrival of the frame that gave its last sample
  };
  /// The driver's due stream step, given the time and the frames still queued: taken or
  /// skipped. @pre streaming().
  StreamStep take_stream_step(int64_t now_ns, size_t frames_queued);

  struct WallStep {
    bool went_stale = false;  ///< the stream fell silent now (the mode changed to kStale)
    bool due = false;         ///< a wall-clock step is due
    long skipped = 0;         ///< steps skipped before it (more than max_lag behind)
  };
  /// With no stream step due: goes stale after stale_timeout without a frame, and says
  /// whether a wall-clock step is due (advancing its schedule when it is).
  WallStep wall_clock(int64_t now_ns);
  /// How long the loop may sleep before something is due (ns, at most 50 ms).
  int64_t wait_timeout_ns(int64_t now_ns) const;

 private:
  int64_t h_ns_, stale_timeout_ns_, max_lag_ns_;
  RunMode mode_ = RunMode::kWaiting;
  int64_t last_arrival_ = 0;  // of the latest frame taken
  int64_t step_arrival_ = 0;  // of the frame that gave the latest sample
  int64_t wall_next_ = 0;     // kStale: when the next wall-clock step is due
  bool skip_behind_ = true;
  bool catching_up_ = false;
};

}  // namespace myofem::daemon
