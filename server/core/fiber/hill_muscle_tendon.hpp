#pragma once
// The classical 1D Hill muscle-tendon unit (Zajac 1989) for the paper's comparison (Fig. 6): a
// contractile element (the same fl, fv and F0 as the 3D fibers) in series with a linear
// elastic tendon of slack length L_ts, the whole held at a length L_mt the caller sets
// (isometric unless it moves the unit: set_length).
//   F_t = k_t max(L_mt - L_ce - L_ts, 0) = a fl(eps) fv(eps_dot) F0,
// solved for eps_dot and integrated in L_ce.

#include "fiber/hill_curves.hpp"

namespace myofem {

struct HillMuscleTendonParams {
  HillParams hill{};
  double optimal_length = 0.10;       ///< L_opt (m): the paper's 10 cm contractile length
  double tendon_slack_length = 0.12;  ///< L_ts (m): the paper's two 6 cm tendons
  double tendon_stiffness = 2.6e5;    ///< k_t (N/m): E A / L_ts of the 3D tendons,
                                      ///< 400 MPa x pi (5 mm)^2 / 0.12 m
  double min_activation = 0.01;       ///< floor (unitless) keeping fv invertible at a = 0
};

class HillMuscleTendon {
 public:
  /// Starts at rest with the tendon at slack: L_mt = L_opt + L_ts.
  explicit HillMuscleTendon(const HillMuscleTendonParams& p);
  /// Advances by dt (s) at activation a; returns the tendon force (N).
  double step(double a, double dt);
  double force() const { return force_; }
  /// The unit's length L_mt (m) from the next step on; it starts at L_opt + L_ts.
  void set_length(double mtu_length) { total_length_ = mtu_length; }
  double length() const { return total_length_; }
  /// The contractile element's rate dL_ce/dt / L_opt (optimal lengths per second) at the last
  /// step's end, at activation `a`.
  double fiber_rate(double a) const { return rate(a) / p_.optimal_length; }
  double fiber_strain() const { return (length_ - p_.optimal_length) / p_.optimal_length; }

 private:
  double rate(double a) const;  // dL_ce/dt (m/s)
  HillMuscleTendonParams p_;
  double total_length_, length_, force_ = 0;
};

}  // namespace myofem
