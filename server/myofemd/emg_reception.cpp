#include "emg_reception.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "realtime.hpp"

namespace myofem::daemon {
namespace {

// Longest wait on the readers before the stop flag is looked at again.
constexpr int64_t kWaitNs = 100'000'000;
// Frames taken per wake-up before the commands get their turn.
constexpr int kFrameBatches = 16;

// "<stream>/<channel>" or a label, as a client names a channel in SET_MVC.
bool names_channel(const std::string& want, int channel, const std::vector<std::string>& labels) {
  if (want.empty() || want == std::to_string(channel)) return true;
  return channel < static_cast<int>(labels.size()) && labels[channel] == want;
}

}  // namespace

EmgReception::EmgReception(const io::MuscleHostConfig& muscle, const io::DaemonConfig& d,
                           const msgs::Participant& participant, HostChannels& channels)
    : cfg_(muscle),
      ch_(channels),
      check_(FrameCheckLimits{muscle.channel_count, muscle.sample_rate_hz, d.max_frame_samples,
                              d.max_gap_s, std::llround(d.stale_timeout_s * 1e9)}),
      emg_reader_(participant, msgs::emg_topic(muscle.emg_stream), msgs::QosProfile::kEmg),
      info_reader_(participant, msgs::emg_info_topic(muscle.emg_stream),
                   msgs::QosProfile::kLatched),
      cmd_reader_(participant, msgs::command_topic(muscle.name), msgs::QosProfile::kCommand),
      waitset_(participant) {
  waitset_.attach(emg_reader_.get());
  waitset_.attach(info_reader_.get());
  waitset_.attach(cmd_reader_.get());
}

void EmgReception::run() {
  while (!ch_.stop.load()) {
    if (waitset_.wait(kWaitNs) < 0) ch_.last_error.set("DDS wait failed");
    receive_frames();
    receive_commands();
    receive_stream_info();
  }
}

void EmgReception::receive_stream_info() {
  info_reader_.take([&](const msgs::EmgStreamInfo& info, const dds_sample_info_t&) {
    channel_labels_.clear();
    for (uint32_t i = 0; i < info.channel_labels._length; ++i)
      channel_labels_.emplace_back(info.channel_labels._buffer[i]);
    spdlog::info("[{}] EMG stream '{}': {} channels at {} Hz from '{}'", cfg_.name, cfg_.emg_stream,
                 info.channel_count, info.sample_rate_hz, info.device ? info.device : "");
  });
}

void EmgReception::receive_frames() {
  HostCounters& counters = ch_.counters;
  bool any = false;
  for (int batch = 0; batch < kFrameBatches; ++batch) {
    const int got = emg_reader_.take([&](const msgs::EmgFrame& f, const dds_sample_info_t&) {
      const int64_t now = monotonic_ns();
      const FrameView v{f.seq,           f.t0_ns,           f.sample_rate_hz,
                        f.channel_count, f.samples._buffer, f.samples._length};
      const FrameVerdict verdict = check_.check(v, now);
      auto& rejected = counters.rejected;
      if (!verdict.accept) {
        rejected[static_cast<int>(verdict.reason)].fetch_add(1, std::memory_order_relaxed);
        return;
      }
      EmgSlot* s = ch_.emg.begin_push();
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
      ch_.emg.end_push();
      check_.commit(v, now);
      any = true;
      counters.frames_accepted.fetch_add(1, std::memory_order_relaxed);
      counters.samples_accepted.fetch_add(per_channel, std::memory_order_relaxed);
      if (verdict.restart) counters.stream_restarts.fetch_add(1, std::memory_order_relaxed);
      if (verdict.fill_samples > 0) {
        counters.gaps_filled.fetch_add(1, std::memory_order_relaxed);
        counters.samples_filled.fetch_add(static_cast<uint64_t>(verdict.fill_samples));
      }
    });
    if (got < 0) ch_.last_error.set("DDS take on " + emg_reader_.topic() + " failed");
    if (got <= 0) break;
  }
  if (any) ch_.step_bell.ring();
}

void EmgReception::refuse(const msgs::Command& c, const std::string& why) {
  ReplySlot* r = ch_.refusals.begin_push();
  if (r == nullptr) return;  // 32 refusals unpublished: the client times out and retries
  r->id = c.id;
  r->ok = false;
  std::snprintf(r->client, sizeof r->client, "%s", c.client ? c.client : "");
  std::snprintf(r->message, sizeof r->message, "%s", why.c_str());
  ch_.refusals.end_push();
  ch_.publish_bell.ring();
}

void EmgReception::receive_commands() {
  cmd_reader_.take([&](const msgs::Command& c, const dds_sample_info_t&) {
    const int kind = static_cast<int>(c.kind);
    if (kind < myofem_msg_dds__RESET || kind > myofem_msg_dds__ACTIVATION_OVERRIDE)
      return refuse(c, "kind " + std::to_string(kind) +
                           ": accepted RESET, SET_MVC, PAUSE, RESUME, ACTIVATION_OVERRIDE");
    if (!std::isfinite(c.value)) return refuse(c, "value must be finite");
    if (c.kind == myofem_msg_dds__SET_MVC) {
      if (!(c.value > 0)) return refuse(c, "SET_MVC value (V) must be > 0");
      const std::string channel = c.channel ? c.channel : "";
      if (!names_channel(channel, cfg_.channel, channel_labels_))
        return refuse(c, "muscle '" + cfg_.name + "' is driven by channel " +
                             std::to_string(cfg_.channel) + " of stream '" + cfg_.emg_stream +
                             "', not '" + channel + "'");
    }
    if (c.kind == myofem_msg_dds__ACTIVATION_OVERRIDE && c.value > 1)
      return refuse(c, "ACTIVATION_OVERRIDE value must be <= 1 (negative: off)");
    CommandSlot* s = ch_.commands.begin_push();
    if (s == nullptr) return refuse(c, "busy: 32 commands pending");
    s->id = c.id;
    s->kind = c.kind;
    s->value = c.value;
    std::snprintf(s->client, sizeof s->client, "%s", c.client ? c.client : "");
    ch_.commands.end_push();
    ch_.step_bell.ring();
  });
}

}  // namespace myofem::daemon
