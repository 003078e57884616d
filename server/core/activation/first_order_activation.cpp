#include "activation/first_order_activation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace myofem {

void validate_first_order_activation(const FirstOrderActivationParams& p, double fs,
                                     const std::string& what) {
  auto fail = [&](const char* field, double v, const char* range) {
    std::ostringstream s;
    s << what << "." << field << " = " << v << ": accepted range is " << range;
    throw std::invalid_argument(s.str());
  };
  if (!(std::isfinite(fs) && fs > 0)) fail("sample_rate_hz", fs, "> 0 Hz");
  if (!(p.tau_activation_ms > 0 && p.tau_activation_ms <= 1000))
    fail("tau_activation_ms", p.tau_activation_ms, "(0, 1000] ms");
  if (!(p.tau_deactivation_ms > 0 && p.tau_deactivation_ms <= 1000))
    fail("tau_deactivation_ms", p.tau_deactivation_ms, "(0, 1000] ms");
  if (!(p.min_activation >= 0 && p.min_activation < 1))
    fail("min_activation", p.min_activation, "[0, 1)");
}

FirstOrderActivation::FirstOrderActivation(const FirstOrderActivationParams& p, double fs)
    : dt_(1.0 / fs),
      tau_act_(p.tau_activation_ms * 1e-3),
      tau_deact_(p.tau_deactivation_ms * 1e-3),
      min_(p.min_activation),
      a_(p.min_activation) {
  validate_first_order_activation(p, fs);
}

double FirstOrderActivation::step(double u) {
  u = u < min_ ? min_ : (u > 1 ? 1 : u);
  const double tau = u > a_ ? tau_act_ * (0.5 + 1.5 * a_) : tau_deact_ / (0.5 + 1.5 * a_);
  a_ = u + (a_ - u) * std::exp(-dt_ / tau);
  return a_;
}

}  // namespace myofem
