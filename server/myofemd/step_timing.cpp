#include "myofemd/step_timing.hpp"

#include <algorithm>
#include <cmath>

namespace myofem::daemon {
namespace {

// The longest the loop sleeps without a reason to wake (it still rings on every frame).
constexpr int64_t kMaxSleepNs = 50'000'000;

}  // namespace

StepTiming::StepTiming(double step_s, int64_t stale_timeout_ns, int64_t max_lag_ns,
                       bool skip_behind)
    : h_ns_(std::llround(step_s * 1e9)),
      stale_timeout_ns_(stale_timeout_ns),
      max_lag_ns_(max_lag_ns),
      skip_behind_(skip_behind) {}

bool StepTiming::begin_frame(bool restart, int64_t arrival_ns) {
  last_arrival_ = arrival_ns;
  if (!restart && mode_ == RunMode::kStream) return false;
  mode_ = RunMode::kStream;  // a new timeline: its first sample belongs to the next step
  return true;
}

StepTiming::StreamStep StepTiming::take_stream_step(int64_t now_ns, size_t frames_queued) {
  StreamStep s;
  s.arrival_ns = step_arrival_;
  // Behind real time by more than max_lag: skip up to the newest frame, then step on from it.
  if (skip_behind_ && !catching_up_ && now_ns - step_arrival_ > max_lag_ns_) catching_up_ = true;
  if (catching_up_ && frames_queued <= 1) catching_up_ = false;
  s.skip = catching_up_;
  return s;
}

StepTiming::WallStep StepTiming::wall_clock(int64_t now_ns) {
  WallStep w;
  if (mode_ == RunMode::kStream && now_ns - last_arrival_ > stale_timeout_ns_) {
    mode_ = RunMode::kStale;
    wall_next_ = now_ns;
    w.went_stale = true;
  }
  if (mode_ != RunMode::kStale || now_ns < wall_next_) return w;
  if (now_ns - wall_next_ > max_lag_ns_) {
    w.skipped = static_cast<long>((now_ns - wall_next_) / h_ns_);
    wall_next_ += w.skipped * h_ns_;
  }
  w.due = true;
  wall_next_ += h_ns_;
  return w;
}

int64_t StepTiming::wait_timeout_ns(int64_t now_ns) const {
  int64_t timeout = kMaxSleepNs;
  if (mode_ == RunMode::kStream)
    timeout = std::min(timeout, last_arrival_ + stale_timeout_ns_ - now_ns + 1);
  if (mode_ == RunMode::kStale) timeout = std::min(timeout, wall_next_ - now_ns);
  return timeout;
}

}  // namespace myofem::daemon
