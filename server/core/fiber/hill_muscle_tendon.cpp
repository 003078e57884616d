#include "fiber/hill_muscle_tendon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace myofem {

HillMuscleTendon::HillMuscleTendon(const HillMuscleTendonParams& p)
    : p_(p), total_length_(p.optimal_length + p.tendon_slack_length), length_(p.optimal_length) {
  validate_hill(p.hill, "hill1d");
  if (!(p.optimal_length > 0 && p.tendon_slack_length > 0 && p.tendon_stiffness > 0))
    throw std::invalid_argument("hill1d: lengths and tendon stiffness must be > 0");
}

double HillMuscleTendon::rate(double a) const {
  const HillParams& h = p_.hill;
  const double eps = (length_ - p_.optimal_length) / p_.optimal_length;
  const double ft =
      p_.tendon_stiffness * std::max(0.0, total_length_ - length_ - p_.tendon_slack_length);
  const double fiso = std::max(a, p_.min_activation) * force_length(h, eps) * h.max_isometric_force;
  // Invert fv = Vsh (1 + w) / (Vsh - w) for the force ratio r, within [0, plateau).
  const double vsh = h.shortening_shape;
  const double w_plateau = vsh * (h.eccentric_plateau - 1) / (vsh + h.eccentric_plateau);
  const double r = std::clamp(ft / fiso, 0.0, h.eccentric_plateau);
  const double w = std::min(vsh * (r - 1) / (vsh + r), w_plateau);
  return w * h.max_velocity * p_.optimal_length;
}

double HillMuscleTendon::step(double a, double dt) {
  // Four RK2 substeps: the tendon makes the ODE mildly stiff (time constant ~10 ms).
  const double sub = dt / 4;
  for (int i = 0; i < 4; ++i) {
    const double l0 = length_;
    const double k1 = rate(a);
    length_ = l0 + 0.5 * sub * k1;
    const double k2 = rate(a);
    length_ = l0 + sub * k2;
  }
  force_ = p_.tendon_stiffness * std::max(0.0, total_length_ - length_ - p_.tendon_slack_length);
  return force_;
}

}  // namespace myofem
