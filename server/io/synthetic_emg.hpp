#pragma once
// A synthetic surface-EMG recording: band-limited Gaussian noise (20-450 Hz, the surface-EMG
// band) whose amplitude follows an activation profile, plus powerline interference and a
// noise floor. Seeded: the same parameters give the same samples.

#include <cstdint>
#include <vector>

#include "io/emg_recording.hpp"

namespace myofem::io {

/// One burst of contraction: raised-cosine edges of `edge_s` around a plateau at `level`.
struct EmgBurst {
  double start_s, end_s;  ///< s, outer edges
  double level;           ///< unitless fraction of MVC, [0, 1]
};

struct SyntheticEmgParams {
  double duration_s = 15.0;
  double sample_rate_hz = 2000.0;
  double mvc_rms_v = 1.0e-3;      ///< V: RMS of the signal at full activation
  double noise_floor_v = 5.0e-6;  ///< V RMS, always present
  double powerline_hz = 50.0;
  double powerline_v = 2.0e-5;  ///< V amplitude
  double edge_s = 0.25;
  std::uint64_t seed = 20261213;
  /// Bursts like the paper's Fig. 6 (gastrocnemius, 15 s): four contractions of rising, then
  /// falling strength, one a held plateau near MVC.
  std::vector<EmgBurst> bursts = {
      {1.0, 3.0, 0.5}, {4.0, 6.5, 0.8}, {7.5, 10.5, 1.0}, {11.5, 13.5, 0.35}};
};

/// The activation profile (unitless) at time t (s).
double burst_profile(const SyntheticEmgParams& p, double t);

/// Generates one channel named "emg". @throws std::invalid_argument for a non-positive
/// duration or rate, or a rate below 1 kHz (the band needs 450 Hz < Nyquist).
EmgRecording synthesize_emg(const SyntheticEmgParams& p);

}  // namespace myofem::io
