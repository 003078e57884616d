#include "emg/filter_design.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace myofem {
namespace {

void check_frequency(double f, double fs, const std::string& what, const char* field) {
  if (!(std::isfinite(fs) && fs > 0)) {
    std::ostringstream s;
    s << what << ": sample rate " << fs << " Hz must be positive";
    throw std::invalid_argument(s.str());
  }
  if (!(std::isfinite(f) && f > 0 && f < fs / 2)) {
    std::ostringstream s;
    s << what << "." << field << " = " << f << " Hz: must be in (0, " << fs / 2
      << ") (below Nyquist at " << fs << " Hz sampling)";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

SosFilter butterworth(FilterBand band, int order, double fc, double fs, const std::string& what) {
  check_frequency(fc, fs, what, "cutoff_hz");
  if (order < 1 || order > 8) {
    throw std::invalid_argument(what + ".order = " + std::to_string(order) +
                                ": accepted range is 1..8");
  }
  // Pre-warped analog cutoff in units of 2 fs: K = tan(pi fc / fs); s' = (1/K)(1-z^-1)/(1+z^-1).
  const double K = std::tan(std::numbers::pi * fc / fs);
  const bool low = band == FilterBand::kLowPass;
  std::vector<Biquad> sections;
  for (int k = 0; k < order / 2; ++k) {
    const double inv_q = 2.0 * std::sin((2 * k + 1) * std::numbers::pi / (2.0 * order));
    const double a0 = 1 + K * inv_q + K * K;
    Biquad s;
    s.a1 = (2 * K * K - 2) / a0;
    s.a2 = (1 - K * inv_q + K * K) / a0;
    if (low) {
      s.b0 = K * K / a0;
      s.b1 = 2 * K * K / a0;
      s.b2 = K * K / a0;
    } else {
      s.b0 = 1 / a0;
      s.b1 = -2 / a0;
      s.b2 = 1 / a0;
    }
    sections.push_back(s);
  }
  if (order % 2 == 1) {
    Biquad s;
    s.a1 = (K - 1) / (K + 1);
    if (low) {
      s.b0 = s.b1 = K / (K + 1);
    } else {
      s.b0 = 1 / (K + 1);
      s.b1 = -1 / (K + 1);
    }
    sections.push_back(s);
  }
  return SosFilter(std::move(sections));
}

SosFilter notch(double f0, double q, double fs, const std::string& what) {
  check_frequency(f0, fs, what, "center_hz");
  if (!(std::isfinite(q) && q > 0)) {
    throw std::invalid_argument(what + ".q = " + std::to_string(q) + ": must be positive");
  }
  const double w0 = 2 * std::numbers::pi * f0 / fs;
  const double alpha = std::sin(w0) / (2 * q);
  const double a0 = 1 + alpha;
  Biquad s;
  s.b0 = 1 / a0;
  s.b1 = -2 * std::cos(w0) / a0;
  s.b2 = 1 / a0;
  s.a1 = -2 * std::cos(w0) / a0;
  s.a2 = (1 - alpha) / a0;
  return SosFilter({s});
}

}  // namespace myofem
