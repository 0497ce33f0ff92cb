// shaped_side_force() (control/side_force_shaping.hpp) against its complex factor and its
// limits; its effect in the loop is in test_aftc_wrong_way.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "coxswain/control/side_force_shaping.hpp"

using namespace coxswain;

namespace {

// the full CyberShip II at 0.15 m/s
const SideForceShaping kCs2 = side_force_shaping(0.0221, 4.1, 40.7);

/// Re(c) y1 + Im(c) / w y1' with c formed in complex arithmetic.
double by_complex(double y1, double y1_rate, double w, const SideForceShaping& s) {
  using C = std::complex<double>;
  const double x = w * s.inv_zero;
  const double g = 1.0 / (1.0 + x * x), q = x * x / (1.0 + x * x);
  const C c = g * C(1.0, x * q) * C(1.0, w * s.sideslip_filter_time) * C(1.0, w * s.filter_time) *
              C(1.0, w * s.filter_time);
  return c.real() * y1 + c.imag() / w * y1_rate;
}

}  // namespace

TEST(SideForceShaping, IsItsComplexFactorAtTheFrequency) {
  for (const double w : {0.003, 0.01, 0.0221, 0.05, 0.2})
    for (const auto& [y1, rate] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{0.3, -0.02}})
      EXPECT_NEAR(shaped_side_force(y1, rate, w * w, kCs2), by_complex(y1, rate, w, kCs2),
                  1e-12 * (1.0 + std::abs(by_complex(y1, rate, w, kCs2))))
          << w;
}

TEST(SideForceShaping, AtZeroFrequencyBothFiltersLeadsAndNoZerosOwn) {
  // A slow signal: y1 + (T_beta + 2 tau) y1' (the two filters' lags taken back to first order),
  // without the zero's lead 1 / z, which the weight x^2 / (1 + x^2) removes there.
  EXPECT_DOUBLE_EQ(shaped_side_force(0.7, 0.01, 0.0, kCs2), 0.7 + (40.7 + 2.0 * 4.1) * 0.01);
}

TEST(SideForceShaping, FastSignalsAreClampedToTheFiltersCorner) {
  EXPECT_EQ(shaped_side_force(0.7, 0.01, 10.0, kCs2),
            shaped_side_force(0.7, 0.01, 1.0 / (4.1 * 4.1), kCs2));
  EXPECT_EQ(shaped_side_force(0.7, 0.01, -1.0, kCs2), shaped_side_force(0.7, 0.01, 0.0, kCs2));
}

TEST(SideForceShaping, AboveTheZeroTheGainFalls) {
  // The heading that cancels a sinusoid is the static one times 1 / (1 - j w / z): of magnitude
  // 1 / sqrt(1 + x^2). With the filters' lags taken back exactly, the shaping's part for the
  // zero, g (1 + j x q), has magnitude g sqrt(1 + x^2 q^2): 1 at w = 0, then falling below 1
  // (0.35 with a lead of 62 degrees at x = 2.26, against 0.40 and 66 of the exact inverse).
  const SideForceShaping no_filters = side_force_shaping(0.0221, 1e-12, 0.0);
  const double x = 0.05 / 0.0221, g = 1.0 / (1.0 + x * x), q = x * x / (1.0 + x * x);
  const double re = shaped_side_force(1.0, 0.0, 0.05 * 0.05, no_filters);
  const double im = shaped_side_force(0.0, 1.0, 0.05 * 0.05, no_filters) * 0.05;
  EXPECT_NEAR(std::hypot(re, im), g * std::sqrt(1.0 + x * x * q * q), 1e-9);
  EXPECT_NEAR(std::hypot(re, im), 0.35, 0.01);
  EXPECT_NEAR(std::atan2(im, re), 62.0 * M_PI / 180.0, 0.01);
}
