#include "fiber/hill_muscle_tendon.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace myofem {
namespace {

TEST(HillMuscleTendon, SettlesWhereTendonAndFiberForcesBalance) {
  HillMuscleTendonParams p;
  HillMuscleTendon mtu(p);
  for (int k = 0; k < 2000; ++k) mtu.step(1.0, 1e-3);
  // Isometric equilibrium: the fiber shortened by the tendon's stretch, fv = 1 again.
  const double eps = mtu.fiber_strain();
  EXPECT_LT(eps, 0.0);
  const double tendon_stretch = -eps * p.optimal_length;
  EXPECT_NEAR(mtu.force(), p.tendon_stiffness * tendon_stretch, 1e-9);
  EXPECT_NEAR(mtu.force(), p.hill.max_isometric_force * force_length(p.hill, eps),
              1e-3 * p.hill.max_isometric_force);
}

TEST(HillMuscleTendon, RelaxedUnitCarriesNoForceAndRisesMonotonically) {
  HillMuscleTendon mtu({});
  EXPECT_EQ(mtu.step(0.0, 1e-3), 0.0);
  double prev = 0;
  for (int k = 0; k < 300; ++k) {
    const double f = mtu.step(1.0, 1e-3);
    EXPECT_GE(f, prev - 1e-9);
    prev = f;
  }
  EXPECT_GT(prev, 900.0);
}

}  // namespace
}  // namespace myofem
