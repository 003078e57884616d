#include "fiber/hill_curves.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace myofem {

void validate_hill(const HillParams& p, const std::string& what) {
  auto check = [&](double v, bool ok, const char* field, const char* range) {
    if (ok && std::isfinite(v)) return;
    std::ostringstream s;
    s << what << "." << field << " = " << v << ": accepted range is " << range;
    throw std::invalid_argument(s.str());
  };
  check(p.max_isometric_force, p.max_isometric_force > 0, "max_isometric_force", "> 0 N");
  check(p.fl_width, p.fl_width > 0, "fl_width", "> 0");
  check(p.shortening_shape, p.shortening_shape > 0, "shortening_shape", "> 0");
  check(p.max_velocity, p.max_velocity > 0, "max_velocity", "> 0 optimal lengths/s");
  check(p.eccentric_plateau, p.eccentric_plateau >= 1, "eccentric_plateau", ">= 1");
}

double force_length(const HillParams& p, double e) {
  const double q = e / p.fl_width;
  return std::exp(-q * q);
}

double force_length_slope(const HillParams& p, double e) {
  return -2.0 * e / (p.fl_width * p.fl_width) * force_length(p, e);
}

namespace {
// The eq. 3 branch reaches the plateau at w* = Vsh (P - 1) / (Vsh + P).
double plateau_speed(const HillParams& p) {
  return p.shortening_shape * (p.eccentric_plateau - 1) /
         (p.shortening_shape + p.eccentric_plateau);
}
}  // namespace

double force_velocity(const HillParams& p, double rate) {
  const double w = rate / p.max_velocity, vsh = p.shortening_shape;
  if (w <= -1.0) return 0.0;
  if (w >= plateau_speed(p)) return p.eccentric_plateau;
  return vsh * (1 + w) / (vsh - w);
}

double force_velocity_slope(const HillParams& p, double rate) {
  const double w = rate / p.max_velocity, vsh = p.shortening_shape;
  if (w <= -1.0 || w >= plateau_speed(p)) return 0.0;
  // d/dw [Vsh (1 + w) / (Vsh - w)] = Vsh (Vsh + 1) / (Vsh - w)^2
  return vsh * (vsh + 1) / ((vsh - w) * (vsh - w)) / p.max_velocity;
}

}  // namespace myofem
