#include "activation/neural_activation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace myofem {
namespace {

[[noreturn]] void fail(const std::string& what, const char* field, double v, const char* range) {
  std::ostringstream s;
  s << what << "." << field << " = " << v << ": accepted range is " << range;
  throw std::invalid_argument(s.str());
}

}  // namespace

void validate_neural_activation(const NeuralActivationParams& p, double fs,
                                const std::string& what) {
  if (!(std::isfinite(fs) && fs > 0)) fail(what, "sample_rate_hz", fs, "> 0 Hz");
  if (!(p.reference_rate_hz > 0)) fail(what, "reference_rate_hz", p.reference_rate_hz, "> 0 Hz");
  for (auto [g, name] : {std::pair{p.gamma1, "gamma1"}, std::pair{p.gamma2, "gamma2"}}) {
    if (!(g > -1 && g < 1)) fail(what, name, g, "(-1, 1)");
    if (g >= 0 && std::abs(fs - p.reference_rate_hz) > 1e-9)
      fail(what, name, g,
           "(-1, 0) when the sample rate differs from reference_rate_hz (a pole at -g >= 0 has "
           "no continuous-time equivalent to resample)");
  }
  if (!(p.delay_ms >= 0 && p.delay_ms <= 70)) fail(what, "delay_ms", p.delay_ms, "0..70 ms");
  if (!(p.shape > -3 && p.shape <= 0)) fail(what, "shape", p.shape, "(-3, 0]");
}

NeuralActivation::NeuralActivation(const NeuralActivationParams& p, double fs) {
  validate_neural_activation(p, fs);
  // Poles z_i = -gamma_i at the reference rate, moved to fs with the same continuous poles.
  auto pole = [&](double g) {
    return std::abs(fs - p.reference_rate_hz) < 1e-9 ? -g : std::pow(-g, p.reference_rate_hz / fs);
  };
  const double z1 = pole(p.gamma1), z2 = pole(p.gamma2);
  // (1 - z1 q)(1 - z2 q): beta1 = -(z1 + z2), beta2 = z1 z2 in u_n = alpha e - b1 u1 - b2 u2.
  beta1_ = -(z1 + z2);
  beta2_ = z1 * z2;
  alpha_ = 1 + beta1_ + beta2_;
  shape_ = p.shape;
  delay_line_.assign(static_cast<size_t>(std::lround(p.delay_ms * 1e-3 * fs)) + 1, 0.0);
}

double NeuralActivation::step(double e) {
  // Delay line: write e, read the sample d steps old.
  delay_line_[head_] = e;
  head_ = (head_ + 1) % delay_line_.size();
  const double delayed = delay_line_[head_];
  double u = alpha_ * delayed - beta1_ * u1_ - beta2_ * u2_;
  u2_ = u1_;
  u1_ = u;
  u = u < 0 ? 0 : (u > 1 ? 1 : u);
  if (shape_ == 0.0) return u;
  return (std::exp(shape_ * u) - 1) / (std::exp(shape_) - 1);
}

void NeuralActivation::reset() {
  std::fill(delay_line_.begin(), delay_line_.end(), 0.0);
  head_ = 0;
  u1_ = u2_ = 0;
}

}  // namespace myofem
