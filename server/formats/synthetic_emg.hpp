#pragma once
// A synthetic surface-EMG recording: band-limited Gaussian noise (20-450 Hz, the surface-EMG
// band) whose amplitude follows an activation profile, plus powerline interference and a
// noise floor. Seeded: the same parameters give the same samples.

#include <cstdint>
#include <vector>

#include "formats/emg_recording.hpp"

namespace myofem::io {

/// One burst of contraction: raised-cosine edges of `edge_s` around a plateau at `level`.
struct EmgBurst {
  double start_s, end_s;  ///< s, outer edges
  double level;           ///< unitless fraction of MVC, [0, 1]
};

/// The shape of the activation profile.
enum class EmgProfile {
  kBursts,   ///< `bursts` (raised-cosine edges)
  kRamp,     ///< 0 -> `level` linearly over the first half, back to 0 over the second
  kSine,     ///< `level` * (0.5 - 0.5 cos(2 pi sine_hz t))
  kPlateau,  ///< `level` throughout, after a raised-cosine rise of `edge_s` (a held MVC at 1)
  /// A joint's agonist and antagonist (two channels or more): the odd channels (emg1, emg3, ...)
  /// follow `bursts`, the even ones `antagonist_bursts`, each also co-activated at
  /// `co_activation` of the other's level (what keeps a joint stiff).
  kAgonistAntagonist,
};

struct SyntheticEmgParams {
  EmgProfile profile = EmgProfile::kBursts;
  double level = 1.0;    ///< ramp, sine, plateau: peak, fraction of MVC
  double sine_hz = 0.5;  ///< sine: Hz
  int channels = 1;      ///< independent noise per channel, one profile
  /// Movement artefacts: per minute on average (Poisson), each a 3 Hz damped oscillation of
  /// `artifact_v` (V) decaying in 0.15 s, the same on every channel (a moving cable); 0: none.
  double artifacts_per_min = 0;
  double artifact_v = 2.0e-3;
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
  /// kAgonistAntagonist: the antagonist's contractions, between and overlapping the agonist's.
  std::vector<EmgBurst> antagonist_bursts = {
      {2.5, 4.5, 0.6}, {6.0, 8.0, 0.9}, {10.0, 12.0, 0.4}, {13.0, 14.5, 0.7}};
  double co_activation = 0.15;  ///< kAgonistAntagonist: unitless
};

/// The activation profile (unitless) at time t (s): of `bursts`, and of channel `channel`
/// (0-based; every channel the same but for kAgonistAntagonist).
double burst_profile(const SyntheticEmgParams& p, const std::vector<EmgBurst>& bursts, double t);
double activation_profile(const SyntheticEmgParams& p, double t, int channel = 0);

/// Generates `channels` channels ("emg", or "emg1".."emgN" when more than one). One channel with
/// the default parameters is the bundled sample recording, sample for sample.
/// @throws std::invalid_argument for a non-positive duration or rate, a rate below 1 kHz (the
/// band needs 450 Hz < Nyquist), a level outside [0, 1], channels outside 1..64, one channel
/// for kAgonistAntagonist.
EmgRecording synthesize_emg(const SyntheticEmgParams& p);

}  // namespace myofem::io
