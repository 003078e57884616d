#pragma once
// One hosted muscle of the daemon: its simulator and its three threads, each a class of its
// own sharing one HostChannels (queues, doorbells, counters):
//
//   reception  Reception: DDS -> EmgFrameCheck -> EMG queue; commands -> command queue
//   step       StepLoop: the real-time loop, EMG queue -> MuscleDriver (the EMG chain, the
//              schedule and the simulator `myofemd simulate` uses) -> state / mesh / reply
//              queues; no allocation, logging, locks or DDS calls; StepTiming decides when to
//              step, skip or step on the wall clock
//   publisher  StatePublisher: queues -> DDS writers; ServerStatus_ at the status rate
//
// The step thread may have a worker beside it (StepThreads, fem.threads) for the step's halves;
// by default only where the machine has a core left for the refresh thread as well.

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "myofemd/host_channels.hpp"
#include "myofemd/reception.hpp"
#include "myofemd/state_publisher.hpp"
#include "myofemd/step_loop.hpp"
#include "runtime/step_threads.hpp"
#include "setup/daemon_config.hpp"
#include "sim/muscle_driver.hpp"

namespace myofem::daemon {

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
  /// The simulator's work off the step, for the daemon's RefreshWorker (real time: the step
  /// never waits for it, a late factor is counted in ServerStatus_.late_refreshes;
  /// deterministic: the swap waits, counted in refresh_waits).
  BackgroundRefresh& background_work() { return driver_.simulator().background(); }

 private:
  io::MuscleHostConfig cfg_;
  StepThreads step_threads_;  // the step's second core (fem.threads); outlives driver_
  MuscleDriver driver_;
  Surface surface_;
  HostChannels channels_;
  Reception reception_;
  StepLoop step_loop_;
  StatePublisher publisher_;
  std::thread reception_thread_, step_thread_, publisher_thread_;
};

}  // namespace myofem::daemon
