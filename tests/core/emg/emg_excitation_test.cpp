#include "emg/emg_excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace myofem {
namespace {

constexpr double kFs = 2000;

TEST(EmgExcitation, EnvelopeOfASteadyBurstIsTheMeanRectifiedAmplitude) {
  // |A sin| averages 2A/pi; the offset is removed by the high-pass.
  EmgExcitation chain({.mvc = 1.0}, kFs);
  const double A = 0.8;
  for (int n = 0; n < 4 * kFs; ++n)
    chain.step(0.3 + A * std::sin(2 * std::numbers::pi * 100 * n / kFs));
  EXPECT_NEAR(chain.envelope(), 2 * A / std::numbers::pi, 0.01);
}

TEST(EmgExcitation, NormalisesByMvcAndClampsToUnit) {
  const double A = 0.8, env = 2 * A / std::numbers::pi;
  EmgExcitation half({.mvc = 2 * env}, kFs), over({.mvc = 0.5 * env}, kFs);
  double u_half = 0, u_over = 0;
  for (int n = 0; n < 4 * kFs; ++n) {
    const double x = A * std::sin(2 * std::numbers::pi * 120 * n / kFs);
    u_half = half.step(x);
    u_over = over.step(x);
  }
  EXPECT_NEAR(u_half, 0.5, 0.01);
  EXPECT_EQ(u_over, 1.0);
}

TEST(EmgExcitation, SilenceGivesZeroAndNotchRemovesPowerline) {
  EmgExcitation plain({}, kFs), notched({.notch_hz = 50}, kFs);
  double u_plain = 0, u_notch = 0;
  for (int n = 0; n < 4 * kFs; ++n) {
    const double hum = 0.5 * std::sin(2 * std::numbers::pi * 50 * n / kFs);
    u_plain = plain.step(hum);
    u_notch = notched.step(hum);
  }
  EXPECT_GT(u_plain, 0.1);  // 50 Hz passes the 30 Hz high-pass
  EXPECT_LT(u_notch, 1e-3);
}

TEST(EmgExcitation, CalibratedMvcIsThePeakEnvelopeOfTheWindow) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(6 * kFs);
  for (size_t n = 0; n < x.size(); ++n)
    x[n] = (n > 2 * kFs && n < 4 * kFs ? 1.0 : 0.1) * noise(rng);
  const double mvc = calibrate_mvc({}, kFs, x, 0, x.size());
  EXPECT_GT(mvc, 0.5);
  EXPECT_LT(mvc, 1.5);
  // Using it, the burst's excitation reaches exactly 1 at its envelope peak.
  EmgExcitation chain({.mvc = mvc}, kFs);
  double peak = 0;
  for (double s : x) peak = std::max(peak, chain.step(s));
  EXPECT_NEAR(peak, 1.0, 1e-12);
  EXPECT_THROW(calibrate_mvc({}, kFs, x, 10, 10), std::invalid_argument);
}

TEST(EmgExcitation, RejectsBadParametersByName) {
  try {
    EmgExcitation({.notch_hz = 55}, kFs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("emg.notch_hz = 55"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EmgExcitation({.mvc = 0}, kFs), std::invalid_argument);
  EXPECT_THROW(EmgExcitation({.highpass_hz = 1500}, kFs), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
