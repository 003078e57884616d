#include "sim/motion_track.hpp"

#include <algorithm>
#include <cmath>

namespace myofem {

void MotionTrack::begin(int64_t anchor_ns, double rate_hz) {
  begun_ = true;
  anchor_ns_ = anchor_ns;
  rate_hz_ = rate_hz;
  count_ = 0;
}

void MotionTrack::push(double value) {
  if (!have_reference_) reference_ = value;
  have_reference_ = true;
  if (count_ == 0) first_ = value;
  previous_ = last_;
  last_ = value;
  ++count_;
}

double MotionTrack::place(int64_t t_ns) const {
  return static_cast<double>(t_ns - anchor_ns_) * 1e-9 * rate_hz_ - 1.0;
}

long MotionTrack::missing(int64_t t_ns) const {
  if (!begun_) return 1;
  const double p = place(t_ns);
  // Samples floor(p) and floor(p) + 1 are taken; before the first plus dt, the first alone.
  const double needed = p < 0 ? 1.0 : std::floor(p) + 2.0;
  return static_cast<long>(std::max(0.0, needed - static_cast<double>(count_)));
}

double MotionTrack::change_at(int64_t t_ns) const {
  if (count_ == 0) return have_reference_ ? last_ - reference_ : 0.0;
  const double p = place(t_ns);
  if (p < 0) return first_ - reference_;
  const double i = std::floor(p);
  // Covered: samples i and i + 1 are the last two pushed (the caller pushes no further ahead
  // than the step needs). Not covered: the stream lags, and the latest sample is held.
  if (i + 2 != static_cast<double>(count_)) return last_ - reference_;
  const double w = p - i;
  return previous_ + w * (last_ - previous_) - reference_;
}

}  // namespace myofem
