#pragma once
// Hill-type contractile element curves (Berranen et al. 2014, eq. 2-4; docs/physics.md):
//   Fce = a fl(eps) fv(eps_dot) F0 / Nf
//   fl(eps) = exp(-(eps / b)^2)
//   fv(w) = Vsh (1 + w) / (Vsh - w),  w = eps_dot / vmax  (eq. 3 with Lc0 eps_dot / (Lc0 vmax)),
// fv = 1 at rest, 0 at the maximal shortening speed w = -1 (and clamped at 0 below), and on the
// lengthening side bounded by an eccentric plateau (eq. 3 has a pole at w = Vsh).

#include <string>

namespace myofem {

struct HillParams {
  double max_isometric_force = 1000.0;  ///< F0 (N) of the whole muscle (paper: 1000 N)
  double fl_width = 0.67;               ///< b (unitless): sqrt(0.45), Thelen 2003's width
  double shortening_shape = 0.25;       ///< Vsh (unitless): Hill's a / F0
  double max_velocity = 10.0;           ///< vmax, optimal lengths per second (1/s)
  double eccentric_plateau = 1.4;       ///< fv ceiling when lengthening (Thelen, Millard: 1.4)
};

/// @throws std::invalid_argument naming `what`.field: F0 > 0, b > 0, Vsh > 0, vmax > 0,
/// plateau >= 1.
void validate_hill(const HillParams& p, const std::string& what = "fiber");

/// fl and dfl/deps.
double force_length(const HillParams& p, double strain);
double force_length_slope(const HillParams& p, double strain);
/// fv and dfv/d(eps_dot) (s), for strain rate `strain_rate` (1/s).
double force_velocity(const HillParams& p, double strain_rate);
double force_velocity_slope(const HillParams& p, double strain_rate);

}  // namespace myofem
