#include "myofemd/motion_feed.hpp"

#include <algorithm>

namespace myofem::daemon {

void MotionFeed::pull(int64_t t_ns) {
  while (!track_.covers(t_ns)) {
    if (cur_ == nullptr) {
      cur_ = queue_.front();
      if (cur_ == nullptr) return;
      pos_ = 0;
      fill_ = cur_->fill;
      last_arrival_ns_ = cur_->arrival_ns;
      if (cur_->restart || !track_.begun()) {
        track_.begin(cur_->t0_ns, cur_->sample_rate_hz);
        rate_hz_ = cur_->sample_rate_hz;
        fill_ = 0;
      }
    }
    if (fill_ > 0) {
      track_.push(last_value_);
      --fill_;
    } else if (pos_ < cur_->count) {
      last_value_ = cur_->samples[pos_++];
      track_.push(last_value_);
    } else {
      queue_.pop();
      cur_ = nullptr;
    }
  }
}

bool MotionFeed::ready(int64_t t_ns, int64_t now_ns) {
  pull(t_ns);
  if (track_.covers(t_ns)) return true;
  const bool silent = !track_.begun() || now_ns - last_arrival_ns_ > stale_timeout_ns_;
  const double behind_ns = static_cast<double>(track_.missing(t_ns)) * 1e9 / rate_hz_;
  if (silent || held_ || behind_ns > static_cast<double>(max_lag_ns_)) return true;
  if (wait_since_ns_ == 0) wait_since_ns_ = now_ns;
  return now_ns - wait_since_ns_ >= wait_ns_;
}

int64_t MotionFeed::wait_left_ns(int64_t now_ns) const {
  if (wait_since_ns_ == 0) return 0;
  // Whichever comes first: the wait's end, or the stream falling silent.
  const int64_t left =
      std::min(wait_since_ns_ + wait_ns_, last_arrival_ns_ + stale_timeout_ns_ + 1);
  return std::max<int64_t>(0, left - now_ns);
}

bool MotionFeed::take(int64_t t_ns) {
  wait_since_ns_ = 0;
  held_ = !track_.covers(t_ns);
  return held_;
}

}  // namespace myofem::daemon
