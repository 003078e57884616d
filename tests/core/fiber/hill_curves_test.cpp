#include "fiber/hill_curves.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace myofem {
namespace {

const HillParams kHill;

TEST(HillCurves, ForceLengthIsTheGaussianOfEq2) {
  EXPECT_DOUBLE_EQ(force_length(kHill, 0.0), 1.0);
  EXPECT_NEAR(force_length(kHill, kHill.fl_width), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(force_length(kHill, -kHill.fl_width), std::exp(-1.0), 1e-15);
  for (double e : {-0.4, -0.1, 0.05, 0.3}) {
    const double d = 1e-6;
    EXPECT_NEAR(force_length_slope(kHill, e),
                (force_length(kHill, e + d) - force_length(kHill, e - d)) / (2 * d), 1e-8);
  }
}

TEST(HillCurves, ForceVelocityFollowsEq3AndIsBounded) {
  const double vmax = kHill.max_velocity, vsh = kHill.shortening_shape;
  EXPECT_DOUBLE_EQ(force_velocity(kHill, 0.0), 1.0);
  EXPECT_NEAR(force_velocity(kHill, -vmax), 0.0, 1e-15);
  EXPECT_EQ(force_velocity(kHill, -2 * vmax), 0.0);  // clamped below -vmax
  // Eq. 3 at half the maximal shortening speed.
  EXPECT_NEAR(force_velocity(kHill, -0.5 * vmax), vsh * 0.5 / (vsh + 0.5), 1e-15);
  // Lengthening: rises to the plateau and stays there, continuously, never past the pole.
  double prev = 1.0;
  for (double w = 0.0; w < 3.0; w += 0.001) {
    const double f = force_velocity(kHill, w * vmax);
    EXPECT_GE(f, prev - 1e-12);
    EXPECT_LE(f, kHill.eccentric_plateau);
    EXPECT_LT(std::abs(f - prev), 0.02);
    prev = f;
  }
  EXPECT_EQ(prev, kHill.eccentric_plateau);
  for (double r : {-5.0, -1.0, 0.2}) {
    const double d = 1e-6;
    EXPECT_NEAR(force_velocity_slope(kHill, r),
                (force_velocity(kHill, r + d) - force_velocity(kHill, r - d)) / (2 * d), 1e-6);
  }
}

TEST(HillCurves, RejectsInvalidParameters) {
  try {
    validate_hill({.fl_width = 0}, "fiber");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fiber.fl_width"), std::string::npos);
  }
  EXPECT_THROW(validate_hill({.eccentric_plateau = 0.9}), std::invalid_argument);
  EXPECT_THROW(validate_hill({.max_isometric_force = -1}), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
