#include "myofemd/motion_file.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace myofem::cli {

void FileMotion::cover(int64_t t_ns, MotionTrack* track) {
  if (!track->begun()) track->begin(std::llround(file.time_s.front() * 1e9), file.sample_rate_hz());
  while (!track->covers(t_ns) && next < file.value.size()) track->push(file.wire_value(next++));
}

void require_motion_covers_emg(const io::MotionRecording& m, const io::EmgRecording& rec,
                               double step_s) {
  const double first_end = rec.start_time_s + step_s;
  const double last_end =
      rec.start_time_s + static_cast<double>(rec.sample_count()) / rec.sample_rate_hz;
  constexpr double kClockSlack = 1e-9;  // s: rounding of the times, far below any step
  if (m.time_s.front() > first_end + kClockSlack ||
      m.time_s.back() + m.sample_interval_s() < last_end - kClockSlack) {
    char what[256];
    std::snprintf(what, sizeof what,
                  ": the motion runs from %.6g to %.6g s and the EMG from %.6g to %.6g s: the "
                  "motion must cover the EMG's time, on its clock",
                  m.time_s.front(), m.time_s.back(), rec.start_time_s, last_end);
    throw std::runtime_error(m.source + what);
  }
}

}  // namespace myofem::cli
