// A hosted muscle's set-up, its DDS reception thread and its publisher thread (the step loop
// is in muscle_step_loop.cpp).

#include "muscle_host.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>

#include "mesh/surface_extraction.hpp"
#include "realtime.hpp"

namespace myofem::daemon {
namespace {

// "<stream>/<channel>" or a label, as a client names a channel in SET_MVC.
bool names_channel(const std::string& want, int channel, const std::vector<std::string>& labels) {
  if (want.empty() || want == std::to_string(channel)) return true;
  return channel < static_cast<int>(labels.size()) && labels[channel] == want;
}

// The live host's simulator: a factor that is late is not waited for (PcgOptions).
SimulatorConfig live_config(SimulatorConfig c) {
  c.pcg.refresh_never_waits = true;
  return c;
}

}  // namespace

MuscleHost::MuscleHost(const io::MuscleHostConfig& muscle, const MuscleDefinition& definition,
                       const io::DaemonConfig& d, const msgs::Participant& participant,
                       Doorbell* refresh_bell)
    : cfg_(muscle),
      h_(muscle.run.sim.step),
      mesh_every_(std::max(1L, std::lround(1.0 / (d.mesh_rate_hz * muscle.run.sim.step)))),
      stale_timeout_ns_(std::llround(d.stale_timeout_s * 1e9)),
      max_lag_ns_(std::llround(d.max_lag_s * 1e9)),
      status_period_ns_(std::llround(1e9 / d.status_rate_hz)),
      refresh_bell_(refresh_bell),
      step_threads_(muscle.run.threads > 0 ? muscle.run.threads : StepThreads::machine_default()),
      sim_(definition, live_config(muscle.run.sim)),
      chain_(muscle.run.emg, muscle.sample_rate_hz),
      surface_(extract_surface(sim_.model().mesh())),
      strain_map_(std::make_unique<SurfaceStrainMap>(sim_.model().mesh(), surface_, sim_.fibers())),
      check_(FrameCheckLimits{muscle.channel_count, muscle.sample_rate_hz, d.max_frame_samples,
                              d.max_gap_s, std::llround(d.stale_timeout_s * 1e9)}),
      emg_q_(static_cast<size_t>(d.queue_frames),
             [&] {
               EmgSlot s;
               s.samples.resize(static_cast<size_t>(d.max_frame_samples / muscle.channel_count));
               return s;
             }),
      cmd_q_(32),
      state_q_(1024),
      mesh_q_(3,
              [&] {
                MeshSlot m;
                m.positions.resize(3 * surface_.node_of_vertex.size());
                m.strain.resize(surface_.node_of_vertex.size());
                return m;
              }),
      reply_q_(32),
      emg_reader_(participant, msgs::emg_topic(muscle.emg_stream), msgs::QosProfile::kEmg),
      info_reader_(participant, msgs::emg_info_topic(muscle.emg_stream),
                   msgs::QosProfile::kLatched),
      cmd_reader_(participant, msgs::command_topic(muscle.name), msgs::QosProfile::kCommand),
      state_writer_(participant, msgs::state_topic(muscle.name), msgs::QosProfile::kState),
      mesh_writer_(participant, msgs::mesh_topic(muscle.name), msgs::QosProfile::kMesh),
      topology_writer_(participant, msgs::topology_topic(muscle.name), msgs::QosProfile::kLatched),
      status_writer_(participant, msgs::status_topic(muscle.name), msgs::QosProfile::kLatched),
      reply_writer_(participant, msgs::reply_topic(muscle.name), msgs::QosProfile::kCommand),
      waitset_(std::make_unique<msgs::WaitSet>(participant)) {
  waitset_->attach(emg_reader_.get());
  waitset_->attach(info_reader_.get());
  waitset_->attach(cmd_reader_.get());
  counters_.mvc.store(muscle.mvc);
  sim_.set_tasks(step_threads_);
  // The first factorisation happens on the first step, as offline (a warm-up step here would
  // change the trajectory); its 20 ms are the one stall of a run.
}

MuscleHost::~MuscleHost() { stop(); }

std::vector<std::string> MuscleHost::start(bool realtime) {
  std::vector<std::string> warnings;
  publish_topology();
  publisher_ = std::thread([this] { publish_loop(); });
  stepper_ = std::thread([this] { step_loop(); });
  reception_ = std::thread([this] { reception_loop(); });
  if (realtime) {
    const std::string why = make_realtime(stepper_, 80);
    if (!why.empty()) warnings.push_back("muscle '" + cfg_.name + "' step thread: " + why);
  }
  return warnings;
}

void MuscleHost::stop() {
  if (stop_.exchange(true)) return;
  step_bell_.ring();
  publish_bell_.ring();
  waitset_->wake();
  for (std::thread* t : {&reception_, &stepper_, &publisher_})
    if (t->joinable()) t->join();
  spdlog::info("[{}] {} steps on {} thread(s); preconditioner: {} refreshes, {} of them late",
               cfg_.name, counters_.steps.load(), step_threads_.threads(),
               counters_.refreshes.load(), counters_.late_refreshes.load());
}

msgs::HostedMuscle MuscleHost::description() const {
  msgs::HostedMuscle h{};
  h.name = msgs::borrow(cfg_.name);
  h.emg_stream = msgs::borrow(cfg_.emg_stream);
  h.channel = static_cast<uint32_t>(cfg_.channel);
  h.nodes = static_cast<uint32_t>(sim_.model().node_count());
  h.tetrahedra = static_cast<uint32_t>(sim_.model().mesh().tets.size());
  h.surface_vertices = static_cast<uint32_t>(surface_.node_of_vertex.size());
  h.surface_triangles = static_cast<uint32_t>(surface_.triangles.size());
  h.step_s = h_;
  return h;
}

void MuscleHost::run_pending_refresh() { sim_.refresh_preconditioner(); }

// ---- reception ---------------------------------------------------------------------------

void MuscleHost::reception_loop() {
  while (!stop_.load()) {
    if (waitset_->wait(100'000'000) < 0) {
      std::lock_guard lock(error_mutex_);
      last_error_ = "DDS wait failed";
    }
    receive_frames();
    receive_commands();
    info_reader_.take([&](const msgs::EmgStreamInfo& info, const dds_sample_info_t&) {
      channel_labels_.clear();
      for (uint32_t i = 0; i < info.channel_labels._length; ++i)
        channel_labels_.emplace_back(info.channel_labels._buffer[i]);
      spdlog::info("[{}] EMG stream '{}': {} channels at {} Hz from '{}'", cfg_.name,
                   cfg_.emg_stream, info.channel_count, info.sample_rate_hz,
                   info.device ? info.device : "");
    });
  }
}

void MuscleHost::receive_frames() {
  bool any = false;
  for (int batch = 0; batch < 16; ++batch) {
    const int got = emg_reader_.take([&](const msgs::EmgFrame& f, const dds_sample_info_t&) {
      const int64_t now = monotonic_ns();
      const FrameView v{f.seq,           f.t0_ns,           f.sample_rate_hz,
                        f.channel_count, f.samples._buffer, f.samples._length};
      const FrameVerdict verdict = check_.check(v, now);
      auto& rejected = counters_.rejected;
      if (!verdict.accept) {
        rejected[static_cast<int>(verdict.reason)].fetch_add(1, std::memory_order_relaxed);
        return;
      }
      EmgSlot* s = emg_q_.begin_push();
      if (s == nullptr) {
        rejected[static_cast<int>(RejectReason::kQueueFull)].fetch_add(1);
        return;  // not committed: the next frame is repaired as a gap
      }
      const size_t per_channel = f.samples._length / f.channel_count;
      s->restart = verdict.restart;
      s->fill = verdict.fill_samples;
      s->t0_ns = f.t0_ns;
      s->arrival_ns = now;
      s->count = per_channel;
      for (size_t i = 0; i < per_channel; ++i)
        s->samples[i] = f.samples._buffer[i * f.channel_count + cfg_.channel];
      emg_q_.end_push();
      check_.commit(v, now);
      any = true;
      counters_.frames_accepted.fetch_add(1, std::memory_order_relaxed);
      counters_.samples_accepted.fetch_add(per_channel, std::memory_order_relaxed);
      if (verdict.restart) counters_.stream_restarts.fetch_add(1, std::memory_order_relaxed);
      if (verdict.fill_samples > 0) {
        counters_.gaps_filled.fetch_add(1, std::memory_order_relaxed);
        counters_.samples_filled.fetch_add(static_cast<uint64_t>(verdict.fill_samples));
      }
    });
    if (got < 0) {
      std::lock_guard lock(error_mutex_);
      last_error_ = "DDS take on " + emg_reader_.topic() + " failed";
    }
    if (got <= 0) break;
  }
  if (any) step_bell_.ring();
}

void MuscleHost::reply_now(const msgs::Command& c, bool ok, const std::string& message) {
  msgs::CommandReply r{};
  r.id = c.id;
  r.client = c.client;
  r.ok = ok;
  r.message = msgs::borrow(message);
  std::lock_guard lock(reply_mutex_);
  if (!reply_writer_.write(r)) counters_.publish_errors.fetch_add(1);
  spdlog::warn("[{}] command {} from '{}' refused: {}", cfg_.name, c.id, c.client ? c.client : "",
               message);
}

void MuscleHost::receive_commands() {
  cmd_reader_.take([&](const msgs::Command& c, const dds_sample_info_t&) {
    const int kind = static_cast<int>(c.kind);
    if (kind < myofem_msg_dds__RESET || kind > myofem_msg_dds__ACTIVATION_OVERRIDE)
      return reply_now(c, false,
                       "kind " + std::to_string(kind) +
                           ": accepted RESET, SET_MVC, PAUSE, RESUME, "
                           "ACTIVATION_OVERRIDE");
    if (!std::isfinite(c.value)) return reply_now(c, false, "value must be finite");
    if (c.kind == myofem_msg_dds__SET_MVC) {
      if (!(c.value > 0)) return reply_now(c, false, "SET_MVC value (V) must be > 0");
      const std::string ch = c.channel ? c.channel : "";
      if (!names_channel(ch, cfg_.channel, channel_labels_))
        return reply_now(c, false,
                         "muscle '" + cfg_.name + "' is driven by channel " +
                             std::to_string(cfg_.channel) + " of stream '" + cfg_.emg_stream +
                             "', not '" + ch + "'");
    }
    if (c.kind == myofem_msg_dds__ACTIVATION_OVERRIDE && c.value > 1)
      return reply_now(c, false, "ACTIVATION_OVERRIDE value must be <= 1 (negative: off)");
    CommandSlot* s = cmd_q_.begin_push();
    if (s == nullptr) return reply_now(c, false, "busy: 32 commands pending");
    s->id = c.id;
    s->kind = c.kind;
    s->value = c.value;
    std::snprintf(s->client, sizeof s->client, "%s", c.client ? c.client : "");
    cmd_q_.end_push();
    step_bell_.ring();
  });
}

// ---- publisher ---------------------------------------------------------------------------

void MuscleHost::publish_topology() {
  const Eigen::Matrix3Xd& rest = sim_.model().mesh().rest;
  std::vector<float> positions(3 * surface_.node_of_vertex.size());
  for (size_t v = 0; v < surface_.node_of_vertex.size(); ++v)
    for (int i = 0; i < 3; ++i)
      positions[3 * v + i] = static_cast<float>(rest(i, surface_.node_of_vertex[v]));
  std::vector<uint32_t> triangles;
  std::vector<uint8_t> regions;
  for (size_t t = 0; t < surface_.triangles.size(); ++t) {
    for (int i = 0; i < 3; ++i)
      triangles.push_back(static_cast<uint32_t>(surface_.triangles[t][i]));
    regions.push_back(surface_.region_of_triangle[t] == Region::kTendon ? 1 : 0);
  }
  static const char* kRegionNames[] = {"muscle", "tendon"};
  msgs::SurfaceTopology topo{};
  topo.mesh_version = 1;
  msgs::borrow(topo.rest_positions, positions.data(), positions.size());
  msgs::borrow(topo.triangles, triangles.data(), triangles.size());
  msgs::borrow(topo.triangle_region, regions.data(), regions.size());
  msgs::borrow(topo.region_names, const_cast<char**>(kRegionNames), 2);
  if (!topology_writer_.write(topo))
    throw msgs::DdsError("publishing " + topology_writer_.topic(), DDS_RETCODE_ERROR);
}

void MuscleHost::publish_status(int64_t period_ns) {
  msgs::ServerStatus s{};
  s.seq = status_seq_++;
  s.wall_time_ns = wall_ns();
  s.muscle = msgs::borrow(cfg_.name);
  switch (static_cast<RunMode>(counters_.mode.load())) {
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
  const uint64_t resets = counters_.simulation_resets.load();
  if (resets != last_resets_) {
    // A diverged step was reset to rest; repeated failures within the period are a fault.
    if (resets - last_resets_ > 1) s.state = myofem_msg_dds__FAULT;
    std::lock_guard lock(error_mutex_);
    last_error_ = "simulation step failed (solver, NaN or inverted element): reset to rest";
    last_resets_ = resets;
  }
  const int64_t sim_ns = counters_.sim_time_ns.load();
  s.real_time_factor = period_ns > 0 ? static_cast<double>(sim_ns - last_sim_time_ns_) /
                                           static_cast<double>(period_ns)
                                     : 0;
  if (s.real_time_factor < 0) s.real_time_factor = 0;  // a reset rewound the clock
  last_sim_time_ns_ = sim_ns;
  s.steps = counters_.steps.load();
  s.deadline_misses = counters_.deadline_misses.load();
  s.frames_accepted = counters_.frames_accepted.load();
  s.samples_accepted = counters_.samples_accepted.load();
  const auto& r = counters_.rejected;
  const auto at = [&](RejectReason x) { return r[static_cast<int>(x)].load(); };
  s.rejected.non_finite = at(RejectReason::kNonFinite);
  s.rejected.channel_count = at(RejectReason::kChannelCount);
  s.rejected.sample_rate = at(RejectReason::kSampleRate);
  s.rejected.too_large = at(RejectReason::kTooLarge);
  s.rejected.empty = at(RejectReason::kEmpty);
  s.rejected.seq_not_increasing = at(RejectReason::kSeqNotIncreasing);
  s.rejected.time_not_increasing = at(RejectReason::kTimeNotIncreasing);
  s.rejected.queue_full = at(RejectReason::kQueueFull);
  s.gaps_filled = counters_.gaps_filled.load();
  s.samples_filled = counters_.samples_filled.load();
  s.stream_restarts = counters_.stream_restarts.load();
  s.simulation_resets = resets;
  s.preconditioner_refreshes = counters_.refreshes.load();
  s.late_refreshes = counters_.late_refreshes.load();
  if (s.late_refreshes > last_late_refreshes_) {
    spdlog::warn(
        "[{}] a refreshed preconditioner came after its step ({} so far): the refresh thread "
        "was late, and from t = {:.3f} s this run's states differ from an offline run's",
        cfg_.name, s.late_refreshes, counters_.sim_time_ns.load() * 1e-9);
    last_late_refreshes_ = s.late_refreshes;
  }
  s.publish_errors = counters_.publish_errors.load() + counters_.state_queue_full.load();
  s.step_compute_us_max = counters_.step_us_max.exchange(0);
  s.mvc = counters_.mvc.load();
  std::string error;
  {
    std::lock_guard lock(error_mutex_);
    error = last_error_;
  }
  s.last_error = msgs::borrow(error);
  if (!status_writer_.write(s)) counters_.publish_errors.fetch_add(1);
}

void MuscleHost::publish_loop() {
  int64_t last_status = monotonic_ns();
  int64_t next_status = last_status;
  int last_mode = -1;
  bool draining = true;
  while (draining) {
    // After stop, one more pass sends what the step loop left.
    draining = !stop_.load();
    const uint32_t ticket = publish_bell_.ticket();
    while (StateSlot* s = state_q_.front()) {
      if (s->arrival_ns != 0)
        s->msg.latency_us = static_cast<double>(monotonic_ns() - s->arrival_ns) * 1e-3;
      if (!state_writer_.write(s->msg)) counters_.publish_errors.fetch_add(1);
      state_q_.pop();
    }
    while (MeshSlot* m = mesh_q_.front()) {
      msgs::SurfaceFrame f{};
      f.mesh_version = 1;
      f.seq = m->seq;
      f.sim_time_ns = m->sim_time_ns;
      msgs::borrow(f.positions, m->positions.data(), m->positions.size());
      msgs::borrow(f.strain, m->strain.data(), m->strain.size());
      if (!mesh_writer_.write(f)) counters_.publish_errors.fetch_add(1);
      mesh_q_.pop();
    }
    while (ReplySlot* r = reply_q_.front()) {
      msgs::CommandReply out{};
      out.id = r->id;
      out.client = r->client;
      out.ok = r->ok;
      out.message = r->message;
      {
        std::lock_guard lock(reply_mutex_);
        if (!reply_writer_.write(out)) counters_.publish_errors.fetch_add(1);
      }
      spdlog::info("[{}] command {} from '{}': {}", cfg_.name, r->id, r->client, r->message);
      reply_q_.pop();
    }
    const int mode = counters_.mode.load();
    const int64_t now = monotonic_ns();
    if (mode != last_mode || now >= next_status) {
      if (mode != last_mode && last_mode >= 0) {
        static const char* kNames[] = {"waiting for EMG", "running", "emg-stale", "paused"};
        spdlog::info("[{}] {} -> {}", cfg_.name, kNames[last_mode], kNames[mode]);
      }
      last_mode = mode;
      publish_status(now - last_status);
      last_status = now;
      next_status = now + status_period_ns_;
    }
    if (draining) publish_bell_.wait(ticket, std::min<int64_t>(next_status - now, 100'000'000));
  }
}

}  // namespace myofem::daemon
