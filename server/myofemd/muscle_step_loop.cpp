// The real-time step loop of a hosted muscle (DESIGN.md's rules): it allocates nothing, logs
// nothing, takes no lock and makes no DDS call. EMG arrives through emg_q_, commands through
// cmd_q_; states, surface frames and replies leave through preallocated queues to the
// publisher thread, woken by a futex doorbell.

#include <cmath>
#include <cstdio>
#include <cstring>

#include "muscle_host.hpp"
#include "realtime.hpp"
#include "sim/emg_step_schedule.hpp"

namespace myofem::daemon {

void MuscleHost::reply(const CommandSlot& c, bool ok, const char* message) {
  ReplySlot* r = reply_q_.begin_push();
  if (r == nullptr) return;  // 32 replies unpublished: the client times out and retries
  r->id = c.id;
  r->ok = ok;
  std::memcpy(r->client, c.client, sizeof r->client);
  std::snprintf(r->message, sizeof r->message, "%s", message);
  reply_q_.end_push();
  publish_bell_.ring();
}

void MuscleHost::emit_mesh() {
  MeshSlot* m = mesh_q_.begin_push();
  if (m == nullptr) return;  // the publisher has not sent the last frames: viewers get the latest
  const Eigen::Matrix3Xd& x = sim_.state().x;
  for (size_t v = 0; v < surface_.node_of_vertex.size(); ++v) {
    const int node = surface_.node_of_vertex[v];
    for (int i = 0; i < 3; ++i) m->positions[3 * v + i] = static_cast<float>(x(i, node));
  }
  strain_map_->fill(sim_.fibers(), m->strain.data());
  m->seq = mesh_seq_++;
  m->sim_time_ns = std::llround(sim_.outputs().time * 1e9);
  mesh_q_.end_push();
}

void MuscleHost::take_step(double u, int64_t arrival_ns, int64_t source_time_ns) {
  const int64_t start = monotonic_ns();
  const MuscleOutputs& o = sim_.step(u);
  const double compute_us = static_cast<double>(monotonic_ns() - start) * 1e-3;
  if (sim_.preconditioner_refresh_pending()) refresh_bell_->ring();

  counters_.steps.fetch_add(1, std::memory_order_relaxed);
  if (!o.report.ok) counters_.simulation_resets.fetch_add(1, std::memory_order_relaxed);
  // Raise the maximum by compare-exchange: a load then a store loses this step when the status
  // publisher clears the maximum in between (it compared with the old maximum). Lock-free.
  double max_us = counters_.step_us_max.load(std::memory_order_relaxed);
  while (compute_us > max_us && !counters_.step_us_max.compare_exchange_weak(
                                    max_us, compute_us, std::memory_order_relaxed)) {
  }
  const MuscleSimulator::PreconditionerCounts pc = sim_.preconditioner_counts();
  counters_.refreshes.store(static_cast<uint64_t>(pc.refreshes), std::memory_order_relaxed);
  counters_.late_refreshes.store(static_cast<uint64_t>(pc.late_swaps), std::memory_order_relaxed);
  const int64_t sim_ns = std::llround(o.time * 1e9);
  counters_.sim_time_ns.store(sim_ns, std::memory_order_relaxed);

  if (StateSlot* s = state_q_.begin_push()) {
    msgs::MuscleState& m = s->msg;
    m.seq = state_seq_++;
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
    s->arrival_ns = arrival_ns;
    state_q_.end_push();
  } else {
    counters_.state_queue_full.fetch_add(1, std::memory_order_relaxed);
  }
  if (++steps_since_mesh_ >= mesh_every_) {
    steps_since_mesh_ = 0;
    emit_mesh();
  }
  publish_bell_.ring();
}

void MuscleHost::step_loop() {
  const double fs = cfg_.sample_rate_hz;
  const int64_t h_ns = std::llround(h_ * 1e9);
  RunMode mode = RunMode::kWaiting;
  long k = 0;  // steps since the timeline's anchor
  long n = 0;  // samples fed since the anchor (zeros filled into gaps included)
  double u = 0;
  int64_t t0 = 0;            // source time of the timeline's sample 0 (ns)
  int64_t last_arrival = 0;  // of the latest frame taken from the queue
  int64_t step_arrival = 0;  // of the frame that gave the latest sample
  int64_t wall_next = 0;     // kStale: when the next wall-clock step is due
  EmgSlot* cur = nullptr;
  size_t pos = 0;
  long fill = 0;
  bool catching_up = false;

  const auto set_mode = [&](RunMode m) {
    mode = m;
    counters_.mode.store(static_cast<int>(m), std::memory_order_relaxed);
    publish_bell_.ring();
  };
  const auto drop_current = [&] {
    if (cur != nullptr) emg_q_.pop();
    cur = nullptr;
  };

  while (!stop_.load(std::memory_order_relaxed)) {
    const uint32_t ticket = step_bell_.ticket();

    while (CommandSlot* c = cmd_q_.front()) {
      switch (c->kind) {
        case myofem_msg_dds__RESET:
          sim_.reset();
          chain_.reset();
          drop_current();
          set_mode(RunMode::kWaiting);
          reply(*c, true, "reset to rest; the next EMG frame starts a new timeline");
          break;
        case myofem_msg_dds__SET_MVC:
          chain_.set_mvc(c->value);  // > 0: checked on reception
          counters_.mvc.store(c->value, std::memory_order_relaxed);
          reply(*c, true, "MVC set");
          break;
        case myofem_msg_dds__PAUSE:
          set_mode(RunMode::kPaused);
          reply(*c, true, "paused: EMG is discarded until resume");
          break;
        case myofem_msg_dds__RESUME:
          if (mode == RunMode::kPaused) set_mode(RunMode::kWaiting);
          reply(*c, true, "resumed: the next EMG frame starts a new timeline");
          break;
        case myofem_msg_dds__ACTIVATION_OVERRIDE:
          sim_.set_activation_override(c->value);
          reply(*c, true, c->value < 0 ? "activation follows the EMG" : "activation overridden");
          break;
      }
      cmd_q_.pop();
    }

    if (mode == RunMode::kPaused) {
      drop_current();
      while (emg_q_.front() != nullptr) emg_q_.pop();
      step_bell_.wait(ticket, 50'000'000);
      continue;
    }

    // Feed samples until step k has all of its own or the queue runs dry.
    bool ready = false;
    for (;;) {
      if (mode == RunMode::kStream && !sample_due_before_step_end(n, k, fs, h_)) {
        ready = true;
        break;
      }
      if (cur == nullptr) {
        cur = emg_q_.front();
        if (cur == nullptr) break;
        pos = 0;
        fill = cur->fill;
        if (cur->restart || mode != RunMode::kStream) {
          // A new timeline: its first sample belongs to the next step.
          set_mode(RunMode::kStream);
          k = 0;
          n = 0;
          u = 0;
          fill = 0;
          chain_.reset();
          t0 = cur->t0_ns;
        }
        last_arrival = cur->arrival_ns;
      }
      if (fill > 0) {
        u = chain_.step(0.0);
        --fill;
      } else if (pos < cur->count) {
        u = chain_.step(cur->samples[pos++]);
      } else {
        drop_current();
        continue;
      }
      ++n;
      step_arrival = cur->arrival_ns;
    }

    if (ready) {
      const int64_t source = t0 + std::llround(static_cast<double>(k + 1) * h_ * 1e9);
      // Behind real time by more than max_lag: skip steps (their samples still go through the
      // EMG chain, the clock advances) up to the newest frame, then step on from there.
      if (!catching_up && monotonic_ns() - step_arrival > max_lag_ns_) catching_up = true;
      if (catching_up && emg_q_.size() <= 1) catching_up = false;
      if (catching_up) {
        sim_.skip(1);
        counters_.deadline_misses.fetch_add(1, std::memory_order_relaxed);
      } else {
        take_step(u, step_arrival, source);
      }
      ++k;
      continue;
    }

    const int64_t now = monotonic_ns();
    if (mode == RunMode::kStream && now - last_arrival > stale_timeout_ns_) {
      set_mode(RunMode::kStale);
      wall_next = now;
    }
    if (mode == RunMode::kStale && now >= wall_next) {
      if (now - wall_next > max_lag_ns_) {
        const long behind = static_cast<long>((now - wall_next) / h_ns);
        sim_.skip(behind);
        counters_.deadline_misses.fetch_add(static_cast<uint64_t>(behind),
                                            std::memory_order_relaxed);
        wall_next += behind * h_ns;
      }
      take_step(0.0, 0, wall_ns());
      wall_next += h_ns;
      continue;
    }
    int64_t timeout = 50'000'000;
    if (mode == RunMode::kStream)
      timeout = std::min(timeout, last_arrival + stale_timeout_ns_ - now + 1);
    if (mode == RunMode::kStale) timeout = std::min(timeout, wall_next - now);
    step_bell_.wait(ticket, timeout);
  }
}

}  // namespace myofem::daemon
