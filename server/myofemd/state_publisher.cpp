#include "myofemd/state_publisher.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "myofemd/realtime.hpp"

namespace myofem::daemon {
namespace {

// Longest sleep between passes when nothing rings.
constexpr int64_t kMaxSleepNs = 100'000'000;

// One input stream's frame counts into a ServerStatus_'s fields for it.
void fill_stream_counts(const StreamCounters& c, uint64_t* accepted, msgs::RejectCounts* rejected,
                        uint64_t* gaps_filled, uint64_t* lost) {
  *accepted = c.frames_accepted.load();
  const auto at = [&](RejectReason x) { return c.rejected[static_cast<int>(x)].load(); };
  rejected->non_finite = at(RejectReason::kNonFinite);
  rejected->channel_count = at(RejectReason::kChannelCount);
  rejected->sample_rate = at(RejectReason::kSampleRate);
  rejected->too_large = at(RejectReason::kTooLarge);
  rejected->empty = at(RejectReason::kEmpty);
  rejected->seq_not_increasing = at(RejectReason::kSeqNotIncreasing);
  rejected->time_not_increasing = at(RejectReason::kTimeNotIncreasing);
  rejected->queue_full = at(RejectReason::kQueueFull);
  rejected->out_of_range = at(RejectReason::kOutOfRange);
  *gaps_filled = c.gaps_filled.load();
  *lost = c.frames_lost.load();
}

}  // namespace

StatePublisher::StatePublisher(HostOutputs outputs, const msgs::Participant& participant,
                               double status_rate_hz, bool deterministic, HostChannels& channels)
    : out_(std::move(outputs)),
      name_(out_.name),
      ch_(channels),
      status_period_ns_(std::llround(1e9 / status_rate_hz)),
      deterministic_(deterministic),
      reply_writer_(participant, msgs::reply_topic(name_), msgs::QosProfile::kCommand) {
  for (const std::string& m : out_.muscles)
    muscles_.push_back(Writers{
        m,
        msgs::Writer<msgs::MuscleState>(participant, msgs::state_topic(m),
                                        msgs::QosProfile::kState),
        msgs::Writer<msgs::SurfaceFrame>(participant, msgs::mesh_topic(m), msgs::QosProfile::kMesh),
        msgs::Writer<msgs::SurfaceTopology>(participant, msgs::topology_topic(m),
                                            msgs::QosProfile::kLatched),
        msgs::Writer<msgs::ServerStatus>(participant, msgs::status_topic(m),
                                         msgs::QosProfile::kLatched)});
  if (!out_.joint.empty()) {
    host_status_ = msgs::Writer<msgs::ServerStatus>(participant, msgs::status_topic(name_),
                                                    msgs::QosProfile::kLatched);
    joint_writer_ = msgs::Writer<msgs::JointState>(participant, msgs::joint_topic(name_),
                                                   msgs::QosProfile::kState);
  }
}

void StatePublisher::publish_topology(size_t k, const Surface& surface,
                                      const Eigen::Matrix3Xd& rest) {
  std::vector<float> positions(3 * surface.node_of_vertex.size());
  for (size_t v = 0; v < surface.node_of_vertex.size(); ++v)
    for (int i = 0; i < 3; ++i)
      positions[3 * v + i] = static_cast<float>(rest(i, surface.node_of_vertex[v]));
  std::vector<uint32_t> triangles;
  std::vector<uint8_t> regions;
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    for (int i = 0; i < 3; ++i) triangles.push_back(static_cast<uint32_t>(surface.triangles[t][i]));
    regions.push_back(surface.region_of_triangle[t] == Region::kTendon ? 1 : 0);
  }
  static const char* kRegionNames[] = {"muscle", "tendon"};
  msgs::SurfaceTopology topo{};
  topo.mesh_version = 1;
  msgs::borrow(topo.rest_positions, positions.data(), positions.size());
  msgs::borrow(topo.triangles, triangles.data(), triangles.size());
  msgs::borrow(topo.triangle_region, regions.data(), regions.size());
  msgs::borrow(topo.region_names, const_cast<char**>(kRegionNames), 2);
  msgs::Writer<msgs::SurfaceTopology>& w = muscles_[k].topology;
  if (!w.write(topo)) throw msgs::DdsError("publishing " + w.topic(), DDS_RETCODE_ERROR);
}

void StatePublisher::publish_reply(const ReplySlot& r) {
  msgs::CommandReply out{};
  out.id = r.id;
  out.client = const_cast<char*>(r.client);
  out.ok = r.ok;
  out.message = const_cast<char*>(r.message);
  if (!reply_writer_.write(out)) ch_.counters.publish_errors.fetch_add(1);
  if (r.ok)
    spdlog::info("[{}] command {} from '{}': {}", name_, r.id, r.client, r.message);
  else
    spdlog::warn("[{}] command {} from '{}' refused: {}", name_, r.id, r.client, r.message);
}

void StatePublisher::publish_queues() {
  HostCounters& counters = ch_.counters;
  while (StateSlot* s = ch_.states.front()) {
    const double latency_us =
        s->arrival_ns != 0 ? static_cast<double>(monotonic_ns() - s->arrival_ns) * 1e-3 : 0;
    for (size_t k = 0; k < muscles_.size(); ++k) {
      s->muscles[k].latency_us = latency_us;
      if (!muscles_[k].state.write(s->muscles[k])) counters.publish_errors.fetch_add(1);
    }
    if (s->has_joint) {
      for (size_t k = 0; k < muscles_.size(); ++k)
        s->joint_muscles[k].name = const_cast<char*>(out_.muscles[k].c_str());
      s->joint.joint = const_cast<char*>(out_.joint.c_str());
      msgs::borrow(s->joint.muscles, s->joint_muscles.data(), s->joint_muscles.size());
      if (!joint_writer_.write(s->joint)) counters.publish_errors.fetch_add(1);
    }
    ch_.states.pop();
  }
  while (MeshSlot* m = ch_.mesh.front()) {
    msgs::SurfaceFrame f{};
    f.mesh_version = 1;
    f.seq = m->seq;
    f.sim_time_ns = m->sim_time_ns;
    msgs::borrow(f.positions, m->positions.data(), 3 * m->vertices);
    msgs::borrow(f.strain, m->strain.data(), m->vertices);
    if (!muscles_[m->muscle].mesh.write(f)) counters.publish_errors.fetch_add(1);
    ch_.mesh.pop();
  }
  for (SpscQueue<ReplySlot>* q : {&ch_.replies, &ch_.refusals})
    while (ReplySlot* r = q->front()) {
      publish_reply(*r);
      q->pop();
    }
}

void StatePublisher::publish_status(int64_t period_ns) {
  const HostCounters& c = ch_.counters;
  msgs::ServerStatus s{};
  s.seq = status_seq_++;
  s.wall_time_ns = wall_ns();
  switch (static_cast<RunMode>(c.mode.load())) {
    case RunMode::kStream:
      s.state = myofem_msg_dds__RUNNING;
      break;
    case RunMode::kWaiting:
    case RunMode::kStale:
      s.state = myofem_msg_dds__EMG_STALE;
      break;
    case RunMode::kPaused:
      s.state = myofem_msg_dds__PAUSED;
      break;
  }
  const uint64_t resets = c.simulation_resets.load();
  if (resets != last_resets_) {
    // A diverged step was reset to rest; repeated failures within the period are a fault.
    if (resets - last_resets_ > 1) s.state = myofem_msg_dds__FAULT;
    ch_.last_error.set("simulation step failed (solver, NaN or inverted element): reset to rest");
    last_resets_ = resets;
  }
  const int64_t sim_ns = c.sim_time_ns.load();
  s.real_time_factor = period_ns > 0 ? static_cast<double>(sim_ns - last_sim_time_ns_) /
                                           static_cast<double>(period_ns)
                                     : 0;
  if (s.real_time_factor < 0) s.real_time_factor = 0;  // a reset rewound the clock
  last_sim_time_ns_ = sim_ns;
  s.steps = c.steps.load();
  s.deadline_misses = c.deadline_misses.load();
  fill_stream_counts(c.emg, &s.frames_accepted, &s.rejected, &s.gaps_filled, &s.frames_lost);
  s.samples_accepted = c.emg.samples_accepted.load();
  s.samples_filled = c.emg.samples_filled.load();
  s.stream_restarts = c.emg.stream_restarts.load();
  fill_stream_counts(c.motion, &s.motion_frames_accepted, &s.motion_rejected, &s.motion_gaps_filled,
                     &s.motion_frames_lost);
  s.motion_holds = c.motion_holds.load();
  s.motion_stale = c.motion_stale.load();
  if (s.motion_stale != last_motion_stale_) {
    if (s.motion_stale)
      spdlog::warn(
          "[{}] motion-stale: no motion sample came for the step's time; the driven "
          "attachments hold their last pose ({} steps held so far)",
          name_, s.motion_holds);
    else
      spdlog::info("[{}] the motion stream covers the steps again", name_);
    last_motion_stale_ = s.motion_stale;
  }
  s.simulation_resets = resets;
  s.preconditioner_refreshes = c.refreshes.load();
  s.late_refreshes = c.late_refreshes.load();
  s.deterministic = deterministic_;
  s.refresh_waits = c.refresh_waits.load();
  if (s.late_refreshes > last_late_refreshes_) {
    spdlog::warn(
        "[{}] a refreshed preconditioner came after its step ({} so far): the refresh thread "
        "was late, and from t = {:.3f} s this run's states differ from an offline run's",
        name_, s.late_refreshes, sim_ns * 1e-9);
    last_late_refreshes_ = s.late_refreshes;
  }
  s.publish_errors = c.publish_errors.load() + c.state_queue_full.load();
  s.step_compute_us_max = ch_.counters.step_us_max.exchange(0);
  const std::string error = ch_.last_error.get();
  s.last_error = msgs::borrow(error);
  // The same status on each muscle's name (what a muscle's viewer reads), with its own MVC,
  // and on a limb's own name, whose MVC is none (0: each muscle has its own).
  for (size_t k = 0; k < muscles_.size(); ++k) {
    Writers& w = muscles_[k];
    s.muscle = msgs::borrow(w.name);
    s.mvc = c.mvc[k].load();
    if (!w.status.write(s)) ch_.counters.publish_errors.fetch_add(1);
  }
  if (host_status_) {
    s.muscle = msgs::borrow(name_);
    s.mvc = 0;
    if (!host_status_.write(s)) ch_.counters.publish_errors.fetch_add(1);
  }
}

void StatePublisher::log_mode_change(int mode) {
  if (mode == last_mode_) return;
  if (last_mode_ >= 0) {
    static const char* kNames[] = {"waiting for EMG", "running", "emg-stale", "paused"};
    spdlog::info("[{}] {} -> {}", name_, kNames[last_mode_], kNames[mode]);
  }
  last_mode_ = mode;
}

void StatePublisher::run() {
  int64_t last_status = monotonic_ns();
  int64_t next_status = last_status;
  bool draining = true;
  while (draining) {
    // After stop, one more pass sends what the step loop left.
    draining = !ch_.stop.load();
    const uint32_t ticket = ch_.publish_bell.ticket();
    publish_queues();
    const int mode = ch_.counters.mode.load();
    const int64_t now = monotonic_ns();
    if (mode != last_mode_ || now >= next_status) {
      log_mode_change(mode);
      publish_status(now - last_status);
      last_status = now;
      next_status = now + status_period_ns_;
    }
    if (draining) ch_.publish_bell.wait(ticket, std::min<int64_t>(next_status - now, kMaxSleepNs));
  }
}

}  // namespace myofem::daemon
