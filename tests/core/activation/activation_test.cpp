#include <gtest/gtest.h>

#include <cmath>

#include "activation/first_order_activation.hpp"
#include "activation/neural_activation.hpp"

namespace myofem {
namespace {

TEST(NeuralActivation, HasUnitDcGainAndTheShapeNonlinearity) {
  NeuralActivation linear({.shape = 0.0}, 1000), curved({.shape = -2.0}, 1000);
  double a0 = 0, a1 = 0;
  for (int n = 0; n < 2000; ++n) {
    a0 = linear.step(0.4);
    a1 = curved.step(0.4);
  }
  EXPECT_NEAR(a0, 0.4, 1e-9);
  EXPECT_NEAR(a1, (std::exp(-2.0 * 0.4) - 1) / (std::exp(-2.0) - 1), 1e-9);
  EXPECT_GT(a1, a0);  // A < 0 bends the curve upward
}

TEST(NeuralActivation, DelaysByTheElectromechanicalDelay) {
  NeuralActivation act({.delay_ms = 20, .shape = 0}, 1000);
  for (int n = 0; n < 20; ++n) EXPECT_EQ(act.step(1.0), 0.0) << n;
  EXPECT_GT(act.step(1.0), 0.0);
}

// The recursion takes e_n in the same sample, so its step response leads the continuous one by
// up to one sample period: rates agree to within that, and converge as the rate grows.
double max_step_difference(double fs_a, double fs_b) {
  NeuralActivation a({.delay_ms = 0, .shape = 0}, fs_a), b({.delay_ms = 0, .shape = 0}, fs_b);
  const int ratio = static_cast<int>(fs_b / fs_a);
  double worst = 0;
  for (int n = 0; n < fs_a * 0.05; ++n) {
    const double ya = a.step(1.0);
    double yb = 0;
    for (int k = 0; k < ratio; ++k) yb = b.step(1.0);
    worst = std::max(worst, std::abs(ya - yb));
  }
  return worst;
}

TEST(NeuralActivation, ResponseConvergesAcrossSampleRates) {
  const double coarse = max_step_difference(1000, 4000), fine = max_step_difference(4000, 16000);
  EXPECT_LT(coarse, 0.08);  // one 1 ms sample of a ~5 ms rise
  // First order in the sample period: the leading term predicts fine / coarse = 1/4
  // ((1/4000 - 1/16000) / (1/1000 - 1/4000)); 0.33 is measured with the higher-order terms.
  EXPECT_LT(fine, 0.4 * coarse);
}

TEST(NeuralActivation, RejectsParametersOutsideTheirRanges) {
  try {
    NeuralActivation({.gamma1 = -1.2}, 1000);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("activation.neural.gamma1 = -1.2"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(-1, 1)"), std::string::npos);
  }
  EXPECT_THROW(NeuralActivation({.delay_ms = 80}, 1000), std::invalid_argument);
  EXPECT_THROW(NeuralActivation({.shape = -3}, 1000), std::invalid_argument);
  EXPECT_THROW(NeuralActivation({.shape = 0.5}, 1000), std::invalid_argument);
  EXPECT_THROW(NeuralActivation({.gamma1 = 0.3}, 2000), std::invalid_argument);
  EXPECT_NO_THROW(NeuralActivation({.gamma1 = 0.3}, 1000));
}

TEST(FirstOrderActivation, RisesWithTauActAndFallsSlowerWithTauDeact) {
  const double fs = 10000;
  FirstOrderActivation act({.tau_activation_ms = 15, .tau_deactivation_ms = 50}, fs);
  double a = 0;
  int rise = 0;
  while ((a = act.step(1.0)) < 0.9) ++rise;
  double b = a;
  int fall = 0;
  while ((b = act.step(0.0)) > 0.1 * a) ++fall;
  EXPECT_GT(fall, rise);  // deactivation is slower
  // tau = tau_act (0.5 + 1.5 a) lies between 7.5 and 30 ms: 90% in between 2.3 and 4.6 taus.
  EXPECT_GT(rise / fs, 2.3 * 0.0075);
  EXPECT_LT(rise / fs, 2.31 * 0.030);
}

TEST(FirstOrderActivation, ResponseDoesNotDependOnTheSampleRate) {
  FirstOrderActivation slow({}, 1000), fast({}, 20000);
  for (int ms = 1; ms <= 100; ++ms) {
    const double u = ms < 50 ? 1.0 : 0.0;
    const double a = slow.step(u);
    double b = 0;
    for (int k = 0; k < 20; ++k) b = fast.step(u);
    EXPECT_NEAR(a, b, 0.02) << ms;
  }
}

TEST(FirstOrderActivation, RejectsParametersOutsideTheirRanges) {
  EXPECT_THROW(FirstOrderActivation({.tau_activation_ms = 0}, 1000), std::invalid_argument);
  EXPECT_THROW(FirstOrderActivation({.tau_deactivation_ms = -5}, 1000), std::invalid_argument);
  EXPECT_THROW(FirstOrderActivation({.min_activation = 1}, 1000), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
