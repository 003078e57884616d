#pragma once
// Surface EMG to muscle excitation, causally, one sample at a time (the usual procedure, as in
// CEINMS: Pizzolato et al. 2015): high-pass (remove motion artefact and offset), optional
// powerline notch, full-wave rectification, low-pass envelope, division by the maximal
// voluntary contraction (MVC) envelope, clamp to [0, 1].

#include <span>
#include <string>

#include "emg/sos_filter.hpp"

namespace myofem {

struct EmgFilterParams {
  int highpass_order = 4;     ///< Butterworth order (1..8)
  double highpass_hz = 30.0;  ///< Hz; CEINMS default
  double notch_hz = 0.0;      ///< Hz: 0 (off), 50 or 60 (powerline)
  double notch_q = 30.0;      ///< unitless: bandwidth notch_hz / notch_q
  int lowpass_order = 2;      ///< Butterworth order of the envelope
  double lowpass_hz = 6.0;    ///< Hz; 6 Hz delays the envelope by about 37 ms
  double mvc = 1.0;           ///< envelope at maximal voluntary contraction (signal units)
};

/// Checks the parameters for sample rate `fs` (Hz): cutoffs inside (0, fs/2), orders 1..8, notch
/// 0, 50 or 60 Hz, q > 0, mvc > 0. @throws std::invalid_argument naming `what`.field.
void validate_emg_params(const EmgFilterParams& p, double fs, const std::string& what = "emg");

class EmgExcitation {
 public:
  /// @throws std::invalid_argument as validate_emg_params.
  EmgExcitation(const EmgFilterParams& params, double sample_rate_hz);

  /// One raw sample (signal units) in, the excitation u in [0, 1] (unitless) out.
  /// @pre `raw` finite (the boundary repairs or rejects bad samples). Does not allocate.
  double step(double raw) {
    double x = highpass_.step(raw);
    if (use_notch_) x = notch_.step(x);
    envelope_ = lowpass_.step(x < 0 ? -x : x);
    const double u = envelope_ / mvc_;
    return u < 0 ? 0 : (u > 1 ? 1 : u);
  }
  /// Envelope (signal units) after the last step, before MVC normalisation.
  double envelope() const { return envelope_; }
  /// Zero filter memory.
  void reset();
  /// Replaces the MVC (signal units). @throws std::invalid_argument unless mvc > 0.
  void set_mvc(double mvc);

 private:
  SosFilter highpass_, notch_, lowpass_;
  bool use_notch_ = false;
  double mvc_ = 1.0;
  double envelope_ = 0.0;
};

/// MVC calibration: the peak envelope (signal units) of `samples` over [begin, end) with
/// `params`' filters (the envelope of the whole record is computed, so the filters are settled
/// at `begin`). @throws std::invalid_argument for an empty or out-of-range window.
double calibrate_mvc(const EmgFilterParams& params, double sample_rate_hz,
                     std::span<const double> samples, size_t begin, size_t end);

}  // namespace myofem
