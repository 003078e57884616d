#include "emg/emg_excitation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "emg/filter_design.hpp"

namespace myofem {

void validate_emg_params(const EmgFilterParams& p, double fs, const std::string& what) {
  // The designs check cutoffs and orders with the field names.
  butterworth(FilterBand::kHighPass, p.highpass_order, p.highpass_hz, fs, what + ".highpass");
  butterworth(FilterBand::kLowPass, p.lowpass_order, p.lowpass_hz, fs, what + ".lowpass");
  if (p.notch_hz != 0.0 && p.notch_hz != 50.0 && p.notch_hz != 60.0)
    throw std::invalid_argument(what + ".notch_hz = " + std::to_string(p.notch_hz) +
                                ": accepted are 0 (off), 50 or 60");
  if (p.notch_hz != 0.0) notch(p.notch_hz, p.notch_q, fs, what + ".notch");
  if (!(std::isfinite(p.mvc) && p.mvc > 0))
    throw std::invalid_argument(what + ".mvc = " + std::to_string(p.mvc) + ": must be > 0");
}

EmgExcitation::EmgExcitation(const EmgFilterParams& p, double fs) {
  validate_emg_params(p, fs);
  highpass_ = butterworth(FilterBand::kHighPass, p.highpass_order, p.highpass_hz, fs);
  lowpass_ = butterworth(FilterBand::kLowPass, p.lowpass_order, p.lowpass_hz, fs);
  use_notch_ = p.notch_hz != 0.0;
  if (use_notch_) notch_ = notch(p.notch_hz, p.notch_q, fs);
  mvc_ = p.mvc;
}

void EmgExcitation::reset() {
  highpass_.reset();
  notch_.reset();
  lowpass_.reset();
  envelope_ = 0.0;
}

void EmgExcitation::set_mvc(double mvc) {
  if (!(std::isfinite(mvc) && mvc > 0))
    throw std::invalid_argument("mvc = " + std::to_string(mvc) + ": must be > 0");
  mvc_ = mvc;
}

double calibrate_mvc(const EmgFilterParams& params, double fs, std::span<const double> samples,
                     size_t begin, size_t end) {
  if (begin >= end || end > samples.size())
    throw std::invalid_argument("MVC window [" + std::to_string(begin) + ", " +
                                std::to_string(end) + ") is empty or beyond the " +
                                std::to_string(samples.size()) + " samples");
  EmgFilterParams p = params;
  p.mvc = 1.0;
  EmgExcitation chain(p, fs);
  double peak = 0;
  for (size_t i = 0; i < end; ++i) {
    chain.step(samples[i]);
    if (i >= begin) peak = std::max(peak, chain.envelope());
  }
  return peak;
}

}  // namespace myofem
