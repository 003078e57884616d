#pragma once
// First-order activation dynamics (Thelen 2003; OpenSim's FirstOrderMuscleActivationDynamics):
//   da/dt = (u - a) / tau,  tau = tau_act (0.5 + 1.5 a) if u > a, tau_deact / (0.5 + 1.5 a) else.
// Integrated exactly over each sample with tau held: a <- u + (a - u) exp(-dt / tau), stable and
// rate-independent.

#include <string>

namespace myofem {

struct FirstOrderActivationParams {
  double tau_activation_ms = 15.0;    ///< ms; Thelen 2003 (Millard 2013: 10)
  double tau_deactivation_ms = 50.0;  ///< ms; Thelen 2003 (Millard 2013: 40)
  double min_activation = 0.0;        ///< unitless floor, [0, 1)
};

/// @throws std::invalid_argument naming `what`.field: taus in (0, 1000] ms, floor in [0, 1).
void validate_first_order_activation(const FirstOrderActivationParams& p, double sample_rate_hz,
                                     const std::string& what = "activation.first_order");

class FirstOrderActivation {
 public:
  FirstOrderActivation(const FirstOrderActivationParams& p, double sample_rate_hz);
  /// Excitation u in [0, 1] in, activation a out. Does not allocate.
  double step(double u);
  void reset() { a_ = min_; }
  double activation() const { return a_; }

 private:
  double dt_, tau_act_, tau_deact_, min_;
  double a_;
};

}  // namespace myofem
