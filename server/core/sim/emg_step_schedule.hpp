#pragma once
// Which EMG samples each simulation step consumes (DESIGN.md's time model), shared by the
// offline runner and the daemon so that both feed the same samples to the same steps.
//
// Step k covers (k h, (k + 1) h] of the stream's time; sample n of the stream (counted from its
// first, at n / fs) is fed before step k while n / fs < (k + 1) h. The excitation of step k is
// the EMG chain's output after its last sample.

namespace myofem {

/// True when sample n (at n / fs_hz s) is due before the end of step k of h s.
inline bool sample_due_before_step_end(long n, long k, double fs_hz, double h) {
  const double t_end = static_cast<double>(k + 1) * h;
  return static_cast<double>(n) / fs_hz < t_end - 1e-12;
}

}  // namespace myofem
