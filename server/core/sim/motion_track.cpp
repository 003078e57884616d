#include "sim/motion_track.hpp"

#include <algorithm>
#include <stdexcept>

namespace myofem {

MotionTrack::MotionTrack(std::vector<double> time_s, std::vector<double> value, double scale)
    : time_(std::move(time_s)), value_(std::move(value)) {
  if (time_.size() < 2 || time_.size() != value_.size())
    throw std::invalid_argument("motion: at least 2 samples, one value per time");
  for (double& v : value_) v *= scale;
  interval_ = (time_.back() - time_.front()) / static_cast<double>(time_.size() - 1);
}

double MotionTrack::change_at(double t) const {
  const double at = t - interval_;  // one sample late: every sample used is at or before t
  if (at <= time_.front()) return 0.0;
  if (at >= time_.back()) return value_.back() - value_.front();
  const size_t i =
      static_cast<size_t>(std::upper_bound(time_.begin(), time_.end(), at) - time_.begin()) - 1;
  const double w = (at - time_[i]) / (time_[i + 1] - time_[i]);
  return value_[i] + w * (value_[i + 1] - value_[i]) - value_.front();
}

}  // namespace myofem
