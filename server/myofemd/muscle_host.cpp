#include "myofemd/muscle_host.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "mesh/surface_extraction.hpp"
#include "myofemd/realtime.hpp"

namespace myofem::daemon {
namespace {

// The live host's simulator: a factor that is late for its swap is waited for (deterministic:
// live equals offline) or not (real time: counted late), PcgOptions::late_factor.
SimulatorConfig live_config(SimulatorConfig c, bool deterministic) {
  c.pcg.late_factor = deterministic ? LateFactor::kWait : LateFactor::kSkip;
  return c;
}

// Deterministic: a step waits for its motion sample while the motion stream is live (until it
// comes, or the stream falls silent for stale_timeout_s), never only for motion_wait_s.
constexpr double kUnboundedMotionWaitS = 3600;

// Priority of a real-time step thread (SCHED_FIFO, 1..99).
constexpr int kStepThreadPriority = 80;

}  // namespace

MuscleHost::MuscleHost(const io::MuscleHostConfig& muscle, const MuscleDefinition& definition,
                       const io::DaemonConfig& d, const msgs::Participant& participant,
                       Doorbell* refresh_bell)
    : cfg_(muscle),
      step_threads_(muscle.run.threads > 0 ? muscle.run.threads
                                           : StepThreads::machine_default_beside_one()),
      driver_(definition, live_config(muscle.run.sim, d.deterministic), muscle.run.emg,
              muscle.sample_rate_hz),
      surface_(extract_surface(driver_.simulator().model().mesh())),
      channels_(ChannelSizes{
          .emg_frames = static_cast<size_t>(d.queue_frames),
          .samples_per_frame = static_cast<size_t>(d.max_frame_samples / muscle.channel_count),
          .motion_frames = definition.moves() ? static_cast<size_t>(d.queue_frames) : 1,
          .motion_samples_per_frame =
              definition.moves() ? static_cast<size_t>(d.max_frame_samples) : 1,
          .surface_vertices = surface_.node_of_vertex.size()}),
      reception_(cfg_, d, participant, channels_, definition.moves()),
      step_loop_(
          driver_, surface_,
          StepLoopSettings{
              .mesh_every = std::max(1L, std::lround(1.0 / (d.mesh_rate_hz * muscle.run.sim.step))),
              .stale_timeout_ns = std::llround(d.stale_timeout_s * 1e9),
              .max_lag_ns = std::llround(d.max_lag_s * 1e9),
              .motion_wait_ns =
                  std::llround((d.deterministic ? kUnboundedMotionWaitS : d.motion_wait_s) * 1e9),
              .deterministic = d.deterministic},
          channels_, refresh_bell),
      publisher_(muscle.name, participant, d.status_rate_hz, d.deterministic, channels_) {
  channels_.counters.mvc.store(muscle.mvc);
  driver_.simulator().set_tasks(step_threads_);
  // The rest state's factor is made (and pinned) when the simulator is built, as offline: the
  // first step of a live stream does not factorise.
}

MuscleHost::~MuscleHost() { stop(); }

std::vector<std::string> MuscleHost::start(bool realtime) {
  std::vector<std::string> warnings;
  publisher_.publish_topology(surface_, driver_.simulator().model().mesh().rest);
  publisher_thread_ = std::thread([this] { publisher_.run(); });
  step_thread_ = std::thread([this] { step_loop_.run(); });
  reception_thread_ = std::thread([this] { reception_.run(); });
  if (realtime) {
    const std::string why = make_realtime(step_thread_, kStepThreadPriority);
    if (!why.empty()) warnings.push_back("muscle '" + cfg_.name + "' step thread: " + why);
  }
  return warnings;
}

void MuscleHost::stop() {
  if (channels_.stop.exchange(true)) return;
  channels_.step_bell.ring();
  channels_.publish_bell.ring();
  reception_.wake();
  for (std::thread* t : {&reception_thread_, &step_thread_, &publisher_thread_})
    if (t->joinable()) t->join();
  spdlog::info(
      "[{}] {} steps on {} thread(s); preconditioner: {} refreshes, {} of them late, {} waited "
      "for",
      cfg_.name, channels_.counters.steps.load(), step_threads_.threads(),
      channels_.counters.refreshes.load(), channels_.counters.late_refreshes.load(),
      channels_.counters.refresh_waits.load());
}

msgs::HostedMuscle MuscleHost::description() const {
  msgs::HostedMuscle h{};
  h.name = msgs::borrow(cfg_.name);
  h.emg_stream = msgs::borrow(cfg_.emg_stream);
  h.channel = static_cast<uint32_t>(cfg_.channel);
  h.nodes = static_cast<uint32_t>(driver_.simulator().model().node_count());
  h.tetrahedra = static_cast<uint32_t>(driver_.simulator().model().mesh().tets.size());
  h.surface_vertices = static_cast<uint32_t>(surface_.node_of_vertex.size());
  h.surface_triangles = static_cast<uint32_t>(surface_.triangles.size());
  h.step_s = cfg_.run.sim.step;
  return h;
}

}  // namespace myofem::daemon
