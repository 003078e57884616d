#include "emg/filter_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace myofem {
namespace {

TEST(FilterDesign, ButterworthIsMinus3dBAtTheCutoffForEveryOrder) {
  for (double fs : {1000.0, 2000.0, 4096.0})
    for (int order = 1; order <= 8; ++order)
      for (FilterBand band : {FilterBand::kLowPass, FilterBand::kHighPass}) {
        const double fc = band == FilterBand::kLowPass ? 6.0 : 30.0;
        const SosFilter f = butterworth(band, order, fc, fs);
        EXPECT_NEAR(std::abs(f.response(fc, fs)), 1 / std::sqrt(2.0), 1e-9)
            << "order " << order << " fs " << fs;
        EXPECT_EQ(f.sections().size(), static_cast<size_t>((order + 1) / 2));
      }
}

TEST(FilterDesign, DcAndNyquistGains) {
  const double fs = 2000;
  for (int order = 1; order <= 8; ++order) {
    const SosFilter lp = butterworth(FilterBand::kLowPass, order, 6, fs);
    const SosFilter hp = butterworth(FilterBand::kHighPass, order, 30, fs);
    EXPECT_NEAR(std::abs(lp.response(0, fs)), 1.0, 1e-9);  // round-off: K^2 ~ 1e-4 at 6 Hz
    EXPECT_NEAR(std::abs(lp.response(fs / 2, fs)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(hp.response(0, fs)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(hp.response(fs / 2, fs)), 1.0, 1e-12);
  }
}

TEST(FilterDesign, MagnitudeIsMaximallyFlatAndMonotonic) {
  // Butterworth: |H|^2 = 1 / (1 + (w/wc)^(2N)) in the pre-warped frequency.
  const double fs = 1000, fc = 50;
  const int order = 4;
  const SosFilter lp = butterworth(FilterBand::kLowPass, order, fc, fs);
  double prev = 2;
  for (double f = 1; f < fs / 2; f += 7) {
    const double w = std::tan(std::numbers::pi * f / fs) / std::tan(std::numbers::pi * fc / fs);
    const double mag = std::abs(lp.response(f, fs));
    EXPECT_NEAR(mag, 1 / std::sqrt(1 + std::pow(w, 2 * order)), 1e-9);
    EXPECT_LT(mag, prev);
    prev = mag;
  }
}

TEST(FilterDesign, PolesAreInsideTheUnitCircle) {
  for (int order = 1; order <= 8; ++order)
    for (double fc : {0.5, 6.0, 30.0, 400.0}) {
      for (FilterBand band : {FilterBand::kLowPass, FilterBand::kHighPass})
        for (const auto& p : butterworth(band, order, fc, 1000).poles())
          EXPECT_LT(std::abs(p), 1.0);
    }
  for (const auto& p : notch(50, 30, 1000).poles()) EXPECT_LT(std::abs(p), 1.0);
}

TEST(FilterDesign, StepResponsesSettle) {
  const double fs = 1000;
  SosFilter lp = butterworth(FilterBand::kLowPass, 2, 6, fs);
  SosFilter hp = butterworth(FilterBand::kHighPass, 4, 30, fs);
  double ylp = 0, yhp = 0, overshoot = 0;
  for (int n = 0; n < 2000; ++n) {
    ylp = lp.step(1.0);
    yhp = hp.step(1.0);
    overshoot = std::max(overshoot, ylp);
  }
  EXPECT_NEAR(ylp, 1.0, 1e-9);
  EXPECT_NEAR(yhp, 0.0, 1e-9);
  // Second-order Butterworth step overshoot is 4.3%.
  EXPECT_NEAR(overshoot, 1.0432, 2e-3);
}

TEST(FilterDesign, TimeDomainMatchesTheFrequencyResponse) {
  const double fs = 2000, f = 40;
  SosFilter hp = butterworth(FilterBand::kHighPass, 4, 30, fs);
  double peak = 0;
  for (int n = 0; n < 8000; ++n) {
    const double y = hp.step(std::sin(2 * std::numbers::pi * f * n / fs));
    if (n > 4000) peak = std::max(peak, std::abs(y));
  }
  EXPECT_NEAR(peak, std::abs(hp.response(f, fs)), 2e-3);
}

TEST(FilterDesign, EnvelopeGroupDelayIsAbout37ms) {
  // A 2nd-order Butterworth at fc delays low frequencies by sqrt(2) / (2 pi fc).
  const double fs = 2000, df = 1e-3;
  const SosFilter lp = butterworth(FilterBand::kLowPass, 2, 6, fs);
  const double phase = std::arg(lp.response(df, fs));
  EXPECT_NEAR(-phase / (2 * std::numbers::pi * df), std::sqrt(2.0) / (2 * std::numbers::pi * 6),
              5e-4);
}

TEST(FilterDesign, NotchRemovesPowerlineAndPassesTheRest) {
  const double fs = 2000;
  const SosFilter n = notch(50, 30, fs);
  EXPECT_LT(std::abs(n.response(50, fs)), 1e-9);
  EXPECT_NEAR(std::abs(n.response(0, fs)), 1.0, 1e-12);
  EXPECT_GT(std::abs(n.response(40, fs)), 0.95);
  EXPECT_GT(std::abs(n.response(60, fs)), 0.95);
  // -3 dB bandwidth f0 / q around the centre.
  EXPECT_NEAR(std::abs(n.response(50 + 50.0 / 60, fs)), 1 / std::sqrt(2.0), 0.02);
}

TEST(FilterDesign, RejectsCutoffsOutsideZeroToNyquist) {
  try {
    butterworth(FilterBand::kLowPass, 2, 600, 1000, "emg.lowpass");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("emg.lowpass.cutoff_hz = 600"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 500)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(butterworth(FilterBand::kLowPass, 0, 6, 1000), std::invalid_argument);
  EXPECT_THROW(butterworth(FilterBand::kLowPass, 9, 6, 1000), std::invalid_argument);
  EXPECT_THROW(butterworth(FilterBand::kHighPass, 2, -1, 1000), std::invalid_argument);
  EXPECT_THROW(notch(50, 0, 1000), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
