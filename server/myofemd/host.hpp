#pragma once
// One host of the daemon, a lone muscle or a limb of several: its driver and its three threads,
// each a class of its own sharing one HostChannels (queues, doorbells, counters):
//
//   reception  Reception: DDS -> EmgFrameCheck -> EMG queue; commands -> command queue
//   step       StepLoop: the real-time loop, EMG queue -> StepTarget (the muscle's MuscleDriver
//              or the limb's LimbDriver: the EMG chains, the schedule and the simulators
//              `myofemd simulate` uses) -> state / mesh / reply queues; no allocation, logging,
//              locks or DDS calls; StepTiming decides when to step, skip or step on the wall
//              clock
//   publisher  StatePublisher: queues -> DDS writers; ServerStatus_ at the status rate
//
// The step thread may have a worker beside it (StepThreads, fem.threads): a muscle's step's
// halves, a limb's muscles one per core. By default only where the machine has a core left for
// the refresh thread as well.

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "limb/limb_driver.hpp"
#include "mesh/tet_mesh.hpp"
#include "myofemd/host_channels.hpp"
#include "myofemd/reception.hpp"
#include "myofemd/state_publisher.hpp"
#include "myofemd/step_loop.hpp"
#include "myofemd/step_target.hpp"
#include "runtime/step_threads.hpp"
#include "setup/daemon_config.hpp"
#include "sim/muscle_driver.hpp"

namespace myofem::daemon {

class Host {
 public:
  /// A lone muscle: builds the simulator and the DDS entities.
  /// @param definition the muscle `muscle.run` describes (io::load_muscle).
  /// @throws on a bad config or a DDS error.
  Host(const io::MuscleHostConfig& muscle, const MuscleDefinition& definition,
       const io::DaemonConfig& daemon, const msgs::Participant& participant,
       Doorbell* refresh_bell);
  /// A limb: its muscles' simulators, its joint as its config's mode says, the DDS entities.
  /// @param definition the limb `limb.limb` describes on `limb.channels` (io::load_limb), each
  ///   muscle's MVC set.
  Host(const io::LimbHostConfig& limb, const LimbDefinition& definition,
       const io::DaemonConfig& daemon, const msgs::Participant& participant,
       Doorbell* refresh_bell);
  ~Host();
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  /// Starts the threads; the step thread real-time when `realtime` (warnings returned).
  std::vector<std::string> start(bool realtime);
  /// Stops and joins the threads (idempotent).
  void stop();

  const std::string& name() const { return inputs_.name; }
  /// What MuscleInfo_ lists for it: each of its muscles (strings point into this host).
  std::vector<msgs::HostedMuscle> description() const;
  /// Its simulators' work off the step, for the daemon's RefreshWorker (real time: the step
  /// never waits for it, a late factor is counted in ServerStatus_.late_refreshes;
  /// deterministic: the swap waits, counted in refresh_waits).
  std::vector<BackgroundRefresh*> background_work();

 private:
  /// The channels, the three threads' objects, once the target and surfaces exist.
  void build(const io::DaemonConfig& d, const msgs::Participant& participant,
             Doorbell* refresh_bell, double step_s, HostOutputs outputs);

  HostInputs inputs_;
  StepThreads step_threads_;  // the step's second core (fem.threads); outlives the drivers
  std::unique_ptr<MuscleDriver> muscle_;  // a lone muscle's
  std::unique_ptr<LimbDriver> limb_;      // or a limb's
  std::unique_ptr<StepTarget> target_;
  std::vector<Surface> surfaces_;  // per muscle
  std::vector<double> step_s_;     // per muscle, for the description
  std::unique_ptr<HostChannels> channels_;
  std::unique_ptr<Reception> reception_;
  std::unique_ptr<StepLoop> step_loop_;
  std::unique_ptr<StatePublisher> publisher_;
  std::thread reception_thread_, step_thread_, publisher_thread_;
};

}  // namespace myofem::daemon
