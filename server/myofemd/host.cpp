#include "myofemd/host.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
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

int threads_wanted(int configured) {
  return configured > 0 ? configured : StepThreads::machine_default_beside_one();
}

// A limb's inputs: its stream whole (each muscle takes its channel of every sample), the angle
// stream when driven.
HostInputs limb_inputs(const io::LimbHostConfig& l, const LimbDefinition& def) {
  HostInputs in{.name = l.name,
                .emg_stream = l.emg_stream,
                .channel_count = static_cast<int>(l.channels.size()),
                .sample_rate_hz = l.sample_rate_hz,
                .channels = {},
                .muscles = {},
                .motion = l.limb.mode == io::JointMode::kDriven,
                .motion_rate_hz = l.motion_rate_hz};
  for (int c = 0; c < in.channel_count; ++c) in.channels.push_back(c);
  for (const LimbMuscle& m : def.muscles) in.muscles.emplace_back(m.muscle.name, m.emg_channel);
  return in;
}

// The limb's muscles at the live host's setting of late factors.
LimbDefinition live_limb(LimbDefinition def, bool deterministic) {
  for (LimbMuscle& m : def.muscles) m.config = live_config(m.config, deterministic);
  return def;
}

}  // namespace

Host::Host(const io::MuscleHostConfig& muscle, const MuscleDefinition& definition,
           const io::DaemonConfig& d, const msgs::Participant& participant, Doorbell* refresh_bell)
    : inputs_(muscle_inputs(muscle, definition.moves())),
      step_threads_(threads_wanted(muscle.run.threads)),
      muscle_(std::make_unique<MuscleDriver>(definition,
                                             live_config(muscle.run.sim, d.deterministic),
                                             muscle.run.emg, muscle.sample_rate_hz)),
      target_(muscle_target(*muscle_)) {
  muscle_->simulator().set_tasks(step_threads_);
  surfaces_.push_back(extract_surface(muscle_->simulator().model().mesh()));
  step_s_.push_back(muscle.run.sim.step);
  build(d, participant, refresh_bell, muscle.run.sim.step,
        HostOutputs{muscle.name, {muscle.name}, ""});
  channels_->counters.mvc[0].store(muscle.mvc);
  // The rest state's factor is made (and pinned) when the simulator is built, as offline: the
  // first step of a live stream does not factorise.
}

Host::Host(const io::LimbHostConfig& l, const LimbDefinition& definition, const io::DaemonConfig& d,
           const msgs::Participant& participant, Doorbell* refresh_bell)
    : inputs_(limb_inputs(l, definition)),
      step_threads_(threads_wanted(l.limb.muscles.front().run.threads)),
      limb_(std::make_unique<LimbDriver>(live_limb(definition, d.deterministic), l.sample_rate_hz,
                                         static_cast<int>(l.channels.size()))),
      target_(limb_target(*limb_, l.channels.size(), l.limb.mode == io::JointMode::kDriven)) {
  // One muscle per core (each muscle's step a task), as `myofemd simulate` runs a limb.
  limb_->set_tasks(step_threads_);
  if (l.limb.mode == io::JointMode::kFree) {
    limb_->set_free(l.limb.child, l.limb.gravity);
    limb_->set_external_torque(l.limb.external_torque);
  }
  HostOutputs out{l.name, {}, definition.hinge.name};
  for (size_t k = 0; k < limb_->muscle_count(); ++k) {
    surfaces_.push_back(extract_surface(limb_->muscle(k).simulator().model().mesh()));
    step_s_.push_back(definition.muscles[k].config.step);
    out.muscles.push_back(definition.muscles[k].muscle.name);
  }
  const double h = definition.muscles.front().config.step;
  build(d, participant, refresh_bell, h, std::move(out));
  for (size_t k = 0; k < l.mvc.size(); ++k) channels_->counters.mvc[k].store(l.mvc[k]);
}

void Host::build(const io::DaemonConfig& d, const msgs::Participant& participant,
                 Doorbell* refresh_bell, double step_s, HostOutputs outputs) {
  size_t vertices = 0;
  for (const Surface& s : surfaces_) vertices = std::max(vertices, s.node_of_vertex.size());
  const size_t width = inputs_.channels.size();
  channels_ = std::make_unique<HostChannels>(ChannelSizes{
      .emg_frames = static_cast<size_t>(d.queue_frames),
      .samples_per_frame = static_cast<size_t>(d.max_frame_samples / inputs_.channel_count),
      .sample_width = width,
      .motion_frames = inputs_.motion ? static_cast<size_t>(d.queue_frames) : 1,
      .motion_samples_per_frame = inputs_.motion ? static_cast<size_t>(d.max_frame_samples) : 1,
      .surface_vertices = vertices,
      .muscles = surfaces_.size(),
      .joint = limb_ != nullptr});
  reception_ = std::make_unique<Reception>(inputs_, d, participant, *channels_);
  step_loop_ = std::make_unique<StepLoop>(
      *target_, surfaces_,
      StepLoopSettings{.mesh_every = std::max(1L, std::lround(1.0 / (d.mesh_rate_hz * step_s))),
                       .stale_timeout_ns = std::llround(d.stale_timeout_s * 1e9),
                       .max_lag_ns = std::llround(d.max_lag_s * 1e9),
                       .motion_wait_ns = std::llround(
                           (d.deterministic ? kUnboundedMotionWaitS : d.motion_wait_s) * 1e9),
                       .deterministic = d.deterministic},
      *channels_, refresh_bell);
  publisher_ = std::make_unique<StatePublisher>(std::move(outputs), participant, d.status_rate_hz,
                                                d.deterministic, *channels_);
}

Host::~Host() { stop(); }

std::vector<std::string> Host::start(bool realtime) {
  std::vector<std::string> warnings;
  for (size_t k = 0; k < surfaces_.size(); ++k)
    publisher_->publish_topology(k, surfaces_[k],
                                 target_->muscle(k).simulator().model().mesh().rest);
  publisher_thread_ = std::thread([this] { publisher_->run(); });
  step_thread_ = std::thread([this] { step_loop_->run(); });
  reception_thread_ = std::thread([this] { reception_->run(); });
  if (realtime) {
    const std::string why = make_realtime(step_thread_, kStepThreadPriority);
    if (!why.empty()) warnings.push_back("'" + name() + "' step thread: " + why);
  }
  return warnings;
}

void Host::stop() {
  if (channels_->stop.exchange(true)) return;
  channels_->step_bell.ring();
  channels_->publish_bell.ring();
  reception_->wake();
  for (std::thread* t : {&reception_thread_, &step_thread_, &publisher_thread_})
    if (t->joinable()) t->join();
  const HostCounters& c = channels_->counters;
  spdlog::info(
      "[{}] {} steps on {} thread(s); preconditioner: {} refreshes, {} of them late, {} waited "
      "for",
      name(), c.steps.load(), step_threads_.threads(), c.refreshes.load(), c.late_refreshes.load(),
      c.refresh_waits.load());
}

std::vector<msgs::HostedMuscle> Host::description() const {
  static const std::string kNoLimb;
  std::vector<msgs::HostedMuscle> out;
  for (size_t k = 0; k < surfaces_.size(); ++k) {
    const MuscleSimulator& sim = target_->muscle(k).simulator();
    msgs::HostedMuscle h{};
    h.name = msgs::borrow(inputs_.muscles[k].first);
    h.emg_stream = msgs::borrow(inputs_.emg_stream);
    h.channel = static_cast<uint32_t>(inputs_.muscles[k].second);
    h.nodes = static_cast<uint32_t>(sim.model().node_count());
    h.tetrahedra = static_cast<uint32_t>(sim.model().mesh().tets.size());
    h.surface_vertices = static_cast<uint32_t>(surfaces_[k].node_of_vertex.size());
    h.surface_triangles = static_cast<uint32_t>(surfaces_[k].triangles.size());
    h.step_s = step_s_[k];
    h.limb = msgs::borrow(limb_ ? inputs_.name : kNoLimb);
    out.push_back(h);
  }
  return out;
}

std::vector<BackgroundRefresh*> Host::background_work() {
  std::vector<BackgroundRefresh*> out;
  for (size_t k = 0; k < target_->muscle_count(); ++k)
    out.push_back(&target_->muscle(k).simulator().background());
  return out;
}

}  // namespace myofem::daemon
