#include "myofemd/step_loop.hpp"

#include <array>
#include <cstdio>
#include <cstring>

#include "myofemd/realtime.hpp"

namespace myofem::daemon {
namespace {

// Longest sleep while paused (commands and stop are looked at between).
constexpr int64_t kPausedSleepNs = 50'000'000;

// A gap's sample: zero on every channel (a stream has at most 256, daemon config's limit).
constexpr std::array<float, 256> kSilence{};

}  // namespace

StepLoop::StepLoop(StepTarget& target, const std::vector<Surface>& surfaces,
                   const StepLoopSettings& s, HostChannels& channels, Doorbell* refresh_bell)
    : target_(target),
      surfaces_(surfaces),
      ch_(channels),
      refresh_bell_(refresh_bell),
      timing_(target.muscle(0).simulator().config().step, s.stale_timeout_ns, s.max_lag_ns,
              /*skip_behind=*/!s.deterministic),
      mesh_every_(s.mesh_every) {
  for (size_t k = 0; k < target.muscle_count(); ++k) {
    MuscleSimulator& sim = target.muscle(k).simulator();
    strain_maps_.push_back(
        std::make_unique<SurfaceStrainMap>(sim.model().mesh(), surfaces[k], sim.fibers()));
  }
  // A driven attachment or joint: it follows the motion queue.
  if (MotionTrack* track = target.motion())
    motion_.emplace(ch_.motion, *track, s.stale_timeout_ns, s.motion_wait_ns, s.max_lag_ns);
}

void StepLoop::reply(const CommandSlot& c, bool ok, const char* message) {
  ReplySlot* r = ch_.replies.begin_push();
  if (r == nullptr) return;  // kReplySlots replies unpublished: the client times out, retries
  r->id = c.id;
  r->ok = ok;
  std::memcpy(r->client, c.client, sizeof r->client);
  std::snprintf(r->message, sizeof r->message, "%s", message);
  ch_.replies.end_push();
  ch_.publish_bell.ring();
}

void StepLoop::set_mode(RunMode mode) {
  timing_.set_mode(mode);
  ch_.counters.mode.store(static_cast<int>(mode), std::memory_order_relaxed);
  ch_.publish_bell.ring();
}

void StepLoop::drop_current() {
  if (cur_ != nullptr) ch_.emg.pop();
  cur_ = nullptr;
}

void StepLoop::emit_mesh(size_t k) {
  MeshSlot* m = ch_.mesh.begin_push();
  if (m == nullptr) return;  // the publisher has not sent the last frames: viewers get the latest
  MuscleSimulator& sim = target_.muscle(k).simulator();
  const Surface& surface = surfaces_[k];
  const Eigen::Matrix3Xd& x = sim.state().x;
  for (size_t v = 0; v < surface.node_of_vertex.size(); ++v) {
    const int node = surface.node_of_vertex[v];
    for (int i = 0; i < 3; ++i) m->positions[3 * v + i] = static_cast<float>(x(i, node));
  }
  strain_maps_[k]->fill(sim.fibers(), m->strain.data());
  m->muscle = k;
  m->vertices = surface.node_of_vertex.size();
  m->seq = mesh_seq_;
  m->sim_time_ns = std::llround(sim.outputs().time * 1e9);
  ch_.mesh.end_push();
}

void StepLoop::take_stream_step(int64_t arrival_ns) {
  const int64_t source_ns = target_.due_end_ns();
  const int64_t start = monotonic_ns();
  target_.step();
  publish_step(static_cast<double>(monotonic_ns() - start) * 1e-3, arrival_ns, source_ns);
}

void StepLoop::take_wall_clock_step() {
  const int64_t start = monotonic_ns();
  target_.step_without_stream();
  publish_step(static_cast<double>(monotonic_ns() - start) * 1e-3, 0, wall_ns());
}

void StepLoop::count_refreshes() {
  HostCounters& counters = ch_.counters;
  PreconditionerCounts sum;
  bool pending = false;
  for (size_t k = 0; k < target_.muscle_count(); ++k) {
    BackgroundRefresh& b = target_.muscle(k).simulator().background();
    pending = pending || b.pending();
    const PreconditionerCounts pc = b.counts();
    sum.refreshes += pc.refreshes;
    sum.late_swaps += pc.late_swaps;
    sum.waits += pc.waits;
  }
  if (pending) refresh_bell_->ring();
  counters.refreshes.store(static_cast<uint64_t>(sum.refreshes), std::memory_order_relaxed);
  counters.late_refreshes.store(static_cast<uint64_t>(sum.late_swaps), std::memory_order_relaxed);
  counters.refresh_waits.store(static_cast<uint64_t>(sum.waits), std::memory_order_relaxed);
}

void StepLoop::publish_step(double compute_us, int64_t arrival_ns, int64_t source_time_ns) {
  HostCounters& counters = ch_.counters;
  count_refreshes();
  const LimbDriver* limb = target_.limb();
  bool ok = true;
  for (size_t k = 0; k < target_.muscle_count(); ++k)
    ok = ok && target_.muscle(k).simulator().outputs().report.ok;

  counters.steps.fetch_add(1, std::memory_order_relaxed);
  if (!ok) counters.simulation_resets.fetch_add(1, std::memory_order_relaxed);
  // Raise the maximum by compare-exchange: a load then a store loses this step when the status
  // publisher clears the maximum in between (it compared with the old maximum). Lock-free.
  double max_us = counters.step_us_max.load(std::memory_order_relaxed);
  while (compute_us > max_us && !counters.step_us_max.compare_exchange_weak(
                                    max_us, compute_us, std::memory_order_relaxed)) {
  }
  const int64_t sim_ns = std::llround(target_.muscle(0).simulator().outputs().time * 1e9);
  counters.sim_time_ns.store(sim_ns, std::memory_order_relaxed);

  const uint64_t seq = state_seq_++;
  if (StateSlot* s = ch_.states.begin_push()) {
    for (size_t k = 0; k < target_.muscle_count(); ++k) {
      const MuscleOutputs& o = target_.muscle(k).simulator().outputs();
      msgs::MuscleState& m = s->muscles[k];
      m.seq = seq;
      m.sim_time_ns = sim_ns;
      m.source_time_ns = source_time_ns;
      m.excitation = o.excitation;
      m.activation = o.activation;
      m.force_n = o.force;
      for (int i = 0; i < 3; ++i) m.force_vector_n[i] = o.force_vector[i];
      m.contractile_force_n = o.contractile_force;
      m.ce_strain_mean = o.fibers.strain_mean;
      m.ce_strain_min = o.fibers.strain_min;
      m.ce_strain_max = o.fibers.strain_max;
      m.ce_strain_rate_mean = o.fibers.strain_rate_mean;
      m.volume_ratio = o.volume_ratio;
      m.cg_iterations = static_cast<uint32_t>(o.report.solve.iterations);
      m.step_ok = o.report.ok;
      m.step_compute_us = compute_us;
      m.latency_us = 0;  // set by the publisher
      m.mtu_length_m = o.mtu_length;
      m.mtu_velocity_m_s = o.mtu_velocity;
    }
    if (limb != nullptr) {
      const JointOutputs& j = limb->outputs();
      msgs::JointState& js = s->joint;
      js.seq = seq;
      js.sim_time_ns = sim_ns;
      js.source_time_ns = source_time_ns;
      const Hinge& hinge = limb->limb().hinge;
      for (int i = 0; i < 3; ++i) {
        js.axis[i] = hinge.axis[i];
        js.centre[i] = hinge.centre[i];
      }
      js.angle_rad = j.angle;
      js.angular_velocity_rad_s = j.angular_velocity;
      js.net_torque_n_m = j.net_torque;
      js.co_contraction = j.co_contraction;
      js.step_ok = j.ok;
      js.at_limit = j.at_limit;
      for (size_t k = 0; k < target_.muscle_count(); ++k) {
        const AttachmentLoad& l = limb->load(k);
        msgs::JointMuscle& jm = s->joint_muscles[k];
        jm.force_n = l.force.norm();
        for (int i = 0; i < 3; ++i) jm.force_vector_n[i] = l.force[i];
        jm.torque_n_m = l.torque;
        jm.moment_arm_m = l.moment_arm;
      }
    }
    s->arrival_ns = arrival_ns;
    ch_.states.end_push();
  } else {
    counters.state_queue_full.fetch_add(1, std::memory_order_relaxed);
  }
  if (++steps_since_mesh_ >= mesh_every_) {
    steps_since_mesh_ = 0;
    for (size_t k = 0; k < target_.muscle_count(); ++k) emit_mesh(k);
    ++mesh_seq_;
  }
  ch_.publish_bell.ring();
}

void StepLoop::note_motion_hold(bool held) {
  if (held) ch_.counters.motion_holds.fetch_add(1, std::memory_order_relaxed);
  if (held != ch_.counters.motion_stale.load(std::memory_order_relaxed)) {
    ch_.counters.motion_stale.store(held, std::memory_order_relaxed);
    ch_.publish_bell.ring();
  }
}

void StepLoop::count_skipped(long steps) {
  ch_.counters.deadline_misses.fetch_add(static_cast<uint64_t>(steps), std::memory_order_relaxed);
}

void StepLoop::run_commands() {
  while (CommandSlot* c = ch_.commands.front()) {
    switch (c->kind) {
      case myofem_msg_dds__RESET:
        target_.reset();
        drop_current();
        set_mode(RunMode::kWaiting);
        reply(*c, true, "reset to rest; the next EMG frame starts a new timeline");
        break;
      case myofem_msg_dds__SET_MVC:
        target_.set_mvc(c->muscle, c->value);  // > 0, a muscle of the host: checked on reception
        ch_.counters.mvc[c->muscle].store(c->value, std::memory_order_relaxed);
        reply(*c, true, "MVC set");
        break;
      case myofem_msg_dds__PAUSE:
        set_mode(RunMode::kPaused);
        reply(*c, true, "paused: EMG is discarded until resume");
        break;
      case myofem_msg_dds__RESUME:
        if (timing_.mode() == RunMode::kPaused) set_mode(RunMode::kWaiting);
        reply(*c, true, "resumed: the next EMG frame starts a new timeline");
        break;
      case myofem_msg_dds__ACTIVATION_OVERRIDE:
        target_.set_activation_override(c->value);
        reply(*c, true, c->value < 0 ? "activation follows the EMG" : "activation overridden");
        break;
    }
    ch_.commands.pop();
  }
}

bool StepLoop::feed_samples() {
  while (!(timing_.streaming() && target_.step_due())) {
    if (cur_ == nullptr) {
      cur_ = ch_.emg.front();
      if (cur_ == nullptr) return false;
      pos_ = 0;
      fill_ = cur_->fill;
      const RunMode before = timing_.mode();
      if (timing_.begin_frame(cur_->restart, cur_->arrival_ns)) {
        target_.begin_timeline(cur_->t0_ns);
        fill_ = 0;
        if (before != RunMode::kStream) set_mode(RunMode::kStream);
      }
    }
    if (fill_ > 0) {
      target_.feed(kSilence.data());
      --fill_;
    } else if (pos_ < cur_->count) {
      target_.feed(&cur_->samples[pos_++ * cur_->width]);
    } else {
      drop_current();
      continue;
    }
    timing_.sample_fed(cur_->arrival_ns);
  }
  return true;
}

void StepLoop::run() {
  while (!ch_.stop.load(std::memory_order_relaxed)) {
    const uint32_t ticket = ch_.step_bell.ticket();
    run_commands();
    if (timing_.mode() == RunMode::kPaused) {
      drop_current();
      while (ch_.emg.front() != nullptr) ch_.emg.pop();
      ch_.step_bell.wait(ticket, kPausedSleepNs);
      continue;
    }
    if (feed_samples()) {
      // A driven muscle's step waits (briefly) for the motion sample of its time.
      if (motion_ && !motion_->ready(target_.due_end_ns(), monotonic_ns())) {
        ch_.step_bell.wait(ticket, motion_->wait_left_ns(monotonic_ns()));
        continue;
      }
      if (motion_) note_motion_hold(motion_->take(target_.due_end_ns()));
      const StepTiming::StreamStep s = timing_.take_stream_step(monotonic_ns(), ch_.emg.size());
      if (s.skip) {
        target_.skip_step();  // its motion too: the next step moves on from it
        count_skipped(1);
      } else {
        take_stream_step(s.arrival_ns);
      }
      continue;
    }
    const int64_t now = monotonic_ns();
    const StepTiming::WallStep w = timing_.wall_clock(now);
    if (w.went_stale) set_mode(RunMode::kStale);
    if (w.due) {
      if (w.skipped > 0) {
        target_.skip_without_stream(w.skipped);
        count_skipped(w.skipped);
      }
      take_wall_clock_step();
      continue;
    }
    ch_.step_bell.wait(ticket, timing_.wait_timeout_ns(now));
  }
}

}  // namespace myofem::daemon
