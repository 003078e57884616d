#pragma once
// Which EMG samples each simulation step consumes: the time model (docs/wire-contract.md), held
// by MuscleDriver, through which the offline runner, the paper's experiments, the benchmarks and
// the daemon all step a muscle, so that each feeds the same samples to the same steps.
//
// A timeline starts at its sample 0, at source time `anchor`. Step k covers (k h, (k + 1) h] of
// it; sample n (at n / fs) is fed before step k while n / fs < (k + 1) h. The excitation of step
// k is the EMG chain's output after its last sample. A value type: copied with a saved run.

#include <cmath>
#include <cstdint>

namespace myofem {

class SampleSchedule {
 public:
  /// @param step_s h (s); @param sample_rate_hz fs, the stream's (Hz).
  SampleSchedule(double step_s, double sample_rate_hz) : h_(step_s), fs_(sample_rate_hz) {}

  /// A new timeline whose sample 0 is at `anchor_ns` (source clock): no sample fed, step 0 due
  /// next.
  void begin(int64_t anchor_ns) {
    anchor_ns_ = anchor_ns;
    k_ = 0;
    n_ = 0;
  }
  /// One more sample (or gap zero) went into the chain.
  void sample_fed() { ++n_; }
  /// The due step has every sample it takes: the next sample belongs to a later step.
  bool step_due() const { return !sample_due_before_step_end(n_, k_); }
  /// The due step was taken (or skipped): the next one is due.
  void step_taken() { ++k_; }

  /// Source time (ns) of the due step's end: what its state is stamped with and where a driven
  /// muscle's motion is read (MotionTrack), the same integer offline and live.
  int64_t due_end_ns() const {
    return anchor_ns_ + std::llround(static_cast<double>(k_ + 1) * h_ * 1e9);
  }
  /// The due step's index on the timeline, and the samples fed since its anchor.
  long step_index() const { return k_; }
  long samples_fed() const { return n_; }
  double step_s() const { return h_; }
  double sample_rate_hz() const { return fs_; }

  /// Whole steps of h that `samples` samples at fs cover (an offline run's length).
  long steps_covering(long samples) const {
    return static_cast<long>(static_cast<double>(samples) / fs_ / h_ + 1e-9);
  }

 private:
  /// Whether sample n (at n / fs) is due before the end of step k. The 1e-12 s guards rates
  /// whose sample times round just under a step's end.
  bool sample_due_before_step_end(long n, long k) const {
    return static_cast<double>(n) / fs_ < static_cast<double>(k + 1) * h_ - 1e-12;
  }

  double h_, fs_;
  int64_t anchor_ns_ = 0;
  long k_ = 0;  // the due step
  long n_ = 0;  // samples fed since the anchor (gap zeros included)
};

}  // namespace myofem
