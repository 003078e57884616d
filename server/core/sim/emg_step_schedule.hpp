#pragma once
// Which EMG samples each simulation step consumes (the time model, docs/wire-contract.md), shared
// by the offline runner and the daemon so that both feed the same samples to the same steps.
//
// Step k covers (k h, (k + 1) h] of the stream's time; sample n of the stream (counted from its
// first, at n / fs) is fed before step k while n / fs < (k + 1) h. The excitation of step k is
// the EMG chain's output after its last sample.

#include <cmath>
#include <cstdint>

namespace myofem {

/// True when sample n (at n / fs_hz s) is due before the end of step k of h s.
inline bool sample_due_before_step_end(long n, long k, double fs_hz, double h) {
  const double t_end = static_cast<double>(k + 1) * h;
  return static_cast<double>(n) / fs_hz < t_end - 1e-12;
}

/// Source time (ns) of the end of step k of a timeline whose sample 0 is at `anchor_ns`: what a
/// state is stamped with and where a driven muscle's motion is read (MotionTrack), the same
/// integer offline and live.
inline int64_t step_end_ns(int64_t anchor_ns, long k, double h) {
  return anchor_ns + std::llround(static_cast<double>(k + 1) * h * 1e9);
}

}  // namespace myofem
