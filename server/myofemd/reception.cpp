#include "myofemd/reception.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "formats/emg_recording.hpp"
#include "formats/motion_recording.hpp"
#include "myofemd/realtime.hpp"

namespace myofem::daemon {
namespace {

// Longest wait on the readers before the stop flag is looked at again.
constexpr int64_t kWaitNs = 100'000'000;
// Frames taken per wake-up before the commands get their turn.
constexpr int kFrameBatches = 16;

FrameCheckLimits motion_limits(const HostInputs& in, const io::DaemonConfig& d) {
  return FrameCheckLimits{.channel_count = 1,
                          .sample_rate_hz = in.motion_rate_hz,
                          .max_frame_samples = d.max_frame_samples,
                          .max_gap_s = d.max_gap_s,
                          .stale_timeout_ns = std::llround(d.stale_timeout_s * 1e9),
                          .max_abs_sample = io::kMaxMotionValue};  // as a motion file's
}

}  // namespace

HostInputs muscle_inputs(const io::MuscleHostConfig& m, bool driven) {
  return HostInputs{.name = m.name,
                    .emg_stream = m.emg_stream,
                    .channel_count = m.channel_count,
                    .sample_rate_hz = m.sample_rate_hz,
                    .channels = {m.channel},
                    .muscles = {{m.name, m.channel}},
                    .motion = driven,
                    .motion_rate_hz = m.motion_rate_hz};
}

Reception::Reception(HostInputs in, const io::DaemonConfig& d, const msgs::Participant& participant,
                     HostChannels& channels)
    : in_(std::move(in)),
      ch_(channels),
      intake_(FrameCheckLimits{.channel_count = in_.channel_count,
                               .sample_rate_hz = in_.sample_rate_hz,
                               .max_frame_samples = d.max_frame_samples,
                               .max_gap_s = d.max_gap_s,
                               .stale_timeout_ns = std::llround(d.stale_timeout_s * 1e9),
                               .max_abs_sample = io::kMaxSampleVolts},
              in_.channels),
      motion_intake_(motion_limits(in_, d), 0),
      emg_reader_(participant, msgs::emg_topic(in_.emg_stream), msgs::QosProfile::kEmg),
      info_reader_(participant, msgs::emg_info_topic(in_.emg_stream), msgs::QosProfile::kLatched),
      cmd_reader_(participant, msgs::command_topic(in_.name), msgs::QosProfile::kCommand),
      waitset_(participant) {
  for (const auto& [muscle, channel] : in_.muscles)
    scopes_.push_back(CommandScope{muscle, in_.emg_stream, channel, {}});
  waitset_.attach(emg_reader_.get());
  waitset_.attach(info_reader_.get());
  waitset_.attach(cmd_reader_.get());
  if (in_.motion) {
    motion_reader_ = msgs::Reader<msgs::MotionFrame>(participant, msgs::motion_topic(in_.name),
                                                     msgs::QosProfile::kEmg);
    waitset_.attach(motion_reader_.get());
  }
}

void Reception::run() {
  while (!ch_.stop.load()) {
    if (waitset_.wait(kWaitNs) < 0) ch_.last_error.set("DDS wait failed");
    receive_motion();  // first: a step due on the EMG takes the motion sample of its time
    receive_frames();
    receive_commands();
    receive_stream_info();
  }
}

void Reception::receive_stream_info() {
  info_reader_.take([&](const msgs::EmgStreamInfo& info, const dds_sample_info_t&) {
    for (CommandScope& scope : scopes_) {
      scope.labels.clear();
      for (uint32_t i = 0; i < info.channel_labels._length; ++i)
        scope.labels.emplace_back(info.channel_labels._buffer[i]);
    }
    spdlog::info("[{}] EMG stream '{}': {} channels at {} Hz from '{}'", in_.name, in_.emg_stream,
                 info.channel_count, info.sample_rate_hz, info.device ? info.device : "");
  });
}

void Reception::receive_frames() {
  bool any = false;
  for (int batch = 0; batch < kFrameBatches; ++batch) {
    const int got = emg_reader_.take([&](const msgs::EmgFrame& f, const dds_sample_info_t&) {
      const FrameView v{f.seq,           f.t0_ns,           f.sample_rate_hz,
                        f.channel_count, f.samples._buffer, f.samples._length};
      any |= intake_.offer(v, monotonic_ns(), ch_.emg, ch_.counters.emg);
    });
    if (got < 0) ch_.last_error.set("DDS take on " + emg_reader_.topic() + " failed");
    if (got <= 0) break;
  }
  if (any) ch_.step_bell.ring();
}

void Reception::receive_motion() {
  if (!in_.motion) return;
  bool any = false;
  for (int batch = 0; batch < kFrameBatches; ++batch) {
    const int got = motion_reader_.take([&](const msgs::MotionFrame& f, const dds_sample_info_t&) {
      const FrameView v{f.seq, f.t0_ns, f.sample_rate_hz, 1, f.values._buffer, f.values._length};
      any |= motion_intake_.offer(v, monotonic_ns(), ch_.motion, ch_.counters.motion);
    });
    if (got < 0) ch_.last_error.set("DDS take on " + motion_reader_.topic() + " failed");
    if (got <= 0) break;
  }
  if (any) ch_.step_bell.ring();
}

void Reception::refuse(const msgs::Command& c, const std::string& why) {
  ReplySlot* r = ch_.refusals.begin_push();
  if (r == nullptr) return;  // kReplySlots refusals unpublished: the client times out, retries
  r->id = c.id;
  r->ok = false;
  std::snprintf(r->client, sizeof r->client, "%s", c.client ? c.client : "");
  std::snprintf(r->message, sizeof r->message, "%s", why.c_str());
  ch_.refusals.end_push();
  ch_.publish_bell.ring();
}

void Reception::receive_commands() {
  cmd_reader_.take([&](const msgs::Command& c, const dds_sample_info_t&) {
    size_t muscle = 0;
    const std::string why =
        command_route({static_cast<int>(c.kind), c.value, c.channel}, scopes_, in_.name, &muscle);
    if (!why.empty()) return refuse(c, why);
    CommandSlot* s = ch_.commands.begin_push();
    if (s == nullptr)
      return refuse(c, "busy: " + std::to_string(kCommandSlots) + " commands pending");
    s->id = c.id;
    s->kind = c.kind;
    s->value = c.value;
    s->muscle = muscle;
    std::snprintf(s->client, sizeof s->client, "%s", c.client ? c.client : "");
    ch_.commands.end_push();
    ch_.step_bell.ring();
  });
}

}  // namespace myofem::daemon
