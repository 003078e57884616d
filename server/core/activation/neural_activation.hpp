#pragma once
// Neural activation dynamics of Lloyd & Besier 2003 / Buchanan et al. 2004, with the
// non-linear activation of Manal & Buchanan 2003:
//   u_n = alpha e_{n-d} - beta1 u_{n-1} - beta2 u_{n-2},  beta1 = g1 + g2, beta2 = g1 g2,
//   alpha = 1 + beta1 + beta2 (unit DC gain),
//   a = (exp(A u) - 1) / (exp(A) - 1),  a = u at A = 0.
// The recursion's coefficients g1, g2 are given at a reference rate (1 kHz in the
// literature); at any other sample rate the filter keeps the same continuous-time poles,
// z_i = (-g_i)^(f_ref / fs), so the response does not depend on the rate.

#include <string>
#include <vector>

namespace myofem {

struct NeuralActivationParams {
  double gamma1 = -0.5;               ///< unitless, in (-1, 1) (Lloyd & Besier 2003 fit ~ -0.5)
  double gamma2 = -0.5;               ///< unitless, in (-1, 1)
  double reference_rate_hz = 1000.0;  ///< Hz at which gamma1, gamma2 are stated
  double delay_ms = 10.0;             ///< electromechanical delay d (ms), 0..70
  double shape = -1.0;                ///< A, unitless, in (-3, 0]; 0 is linear
};

/// @throws std::invalid_argument naming `what`.field and its accepted range; gamma_i >= 0 is
/// only accepted when fs equals the reference rate (no continuous-time equivalent).
void validate_neural_activation(const NeuralActivationParams& p, double sample_rate_hz,
                                const std::string& what = "activation.neural");

class NeuralActivation {
 public:
  NeuralActivation(const NeuralActivationParams& p, double sample_rate_hz);
  /// Excitation e in [0, 1] in, activation a in [0, 1] out, one sample. Does not allocate.
  double step(double e);
  void reset();
  /// The neural activation u (before the non-linearity) after the last step.
  double neural() const { return u1_; }

 private:
  double alpha_, beta1_, beta2_, shape_;
  std::vector<double> delay_line_;  // sized at construction: d fs + 1 samples
  size_t head_ = 0;
  double u1_ = 0, u2_ = 0;
};

}  // namespace myofem
