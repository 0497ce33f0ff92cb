// FrequencyEstimator (filter/frequency_estimator.hpp): the frequency of a sinusoid without
// ripple, a constant part removed by the level (and its bias without it), a constant's zero, and
// refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coxswain/filter/frequency_estimator.hpp"

using namespace coxswain;

namespace {

constexpr double kH = 0.1;

/// Feeds B + A sin(w t + phase) for T seconds; the largest |estimate / w - 1| over its last
/// `tail` seconds and the last estimate.
struct Fed {
  double worst = 0.0, last = 0.0;
};
Fed feed(FrequencyEstimator& e, double B, double A, double w, double phase, double T, double tail,
         double expected) {
  Fed f;
  const long n = std::lround(T / kH);
  for (long k = 0; k < n; ++k) {
    const double t = k * kH;
    e.advance(B + A * std::sin(w * t + phase));
    if (t >= T - tail) f.worst = std::max(f.worst, std::abs(e.frequency() / expected - 1.0));
  }
  f.last = e.frequency();
  return f;
}

}  // namespace

TEST(FrequencyEstimator, SinusoidsFrequencyWithoutRipple) {
  // -p p'' = w^2 p^2 at every instant: over the last 500 s of 2000 the estimate stays within
  // 1.5 % of w at any amplitude and phase (measured 1.05 % at 0.01 rad/s, 0.34 % above: the
  // input held over each 0.1 s step is half a step ahead of the low pass's smooth equivalent),
  // with windows far shorter than the period (45 s against 31-628 s). The level takes part of
  // the tone, a sinusoid of the same frequency, and changes nothing. The same windows on
  // E[p'^2] / E[p^2] ripple over three times as much at 0.01 and 0.05 rad/s (4.8 % at 0.05).
  for (const double w : {0.01, 0.05, 0.2})
    for (const double phase : {0.0, 1.0}) {
      FrequencyEstimator e(15.0, 45.0, 135.0, kH);
      const Fed f = feed(e, 0.0, 2.0, w, phase, 2000.0, 500.0, w);
      EXPECT_LT(f.worst, 0.015) << w << " " << phase;
      // the rate-based ratio on the same low pass and windows
      SecondOrderLowPass p(15.0, kH);
      const double a = 1.0 - std::exp(-kH / 45.0);
      double e0[2] = {}, e1[2] = {}, worst = 0.0;
      for (long k = 0; k < 20000; ++k) {
        p.advance(2.0 * std::sin(w * k * kH + phase));
        e0[0] += a * (p.value() * p.value() - e0[0]);
        e1[0] += a * (p.rate() * p.rate() - e1[0]);
        e0[1] += a * (e0[0] - e0[1]);
        e1[1] += a * (e1[0] - e1[1]);
        if (k >= 15000) worst = std::max(worst, std::abs(std::sqrt(e1[1] / e0[1]) / w - 1.0));
      }
      if (w < 0.1) {
        EXPECT_GT(worst, 3.0 * f.worst) << w;
      }
    }
}

TEST(FrequencyEstimator, TheLevelTakesAConstantPartOut) {
  // B + A sin: the level (1 / (135 s + 1)^2) settles on B, the tone leaking into it by
  // 1 / (1 + (w T_m)^2) = 2.1 % of A at 0.05 rad/s, and the estimate is w within 1.5 % once it
  // has (measured over the last 1000 s of 3000).
  const double w = 0.05, A = 2.0, B = 1.0;
  FrequencyEstimator e(15.0, 45.0, 135.0, kH);
  const Fed f = feed(e, B, A, w, 0.3, 3000.0, 1000.0, w);
  EXPECT_LT(f.worst, 0.015);
  EXPECT_NEAR(e.level(), B, 1.1 * A / (1.0 + w * w * 135.0 * 135.0));
}

TEST(FrequencyEstimator, WithoutTheLevelAConstantPartLowersItAsTheMeanSquareSays) {
  // With a level far slower than the run (1e9 s: it stays on the first input, B + A sin(0.3)),
  // B + A sin is estimated as w sqrt(a^2 / 2 / (B'^2 + a^2 / 2)), B' = B - that first input, a
  // the tone's amplitude after the 15 s low pass: why the level is there (the B a sin cross term,
  // which the windows do not fully average out, within 5 %: measured 2.8 % for B' = B).
  const double w = 0.05, tau = 15.0, A = 2.0, B = 1.0, B0 = B - (B + A * std::sin(0.3));
  const double a = A / (1.0 + w * w * tau * tau);
  const double expected = w * std::sqrt(a * a / 2.0 / (B0 * B0 + a * a / 2.0));
  FrequencyEstimator e(tau, 45.0, 1e9, kH);
  const Fed f = feed(e, B, A, w, 0.3, 3000.0, 1000.0, expected);
  EXPECT_LT(f.worst, 0.05);
  EXPECT_LT(f.last, 0.9 * w);
}

TEST(FrequencyEstimator, AConstantHasNone) {
  FrequencyEstimator e(15.0, 45.0, 135.0, kH);
  EXPECT_EQ(e.frequency(), 0.0);  // nothing averaged yet
  for (int k = 0; k < 1000; ++k) e.advance(3.0);
  EXPECT_EQ(e.frequency(), 0.0);  // the level on it from the first call, nothing left over
  EXPECT_EQ(e.level(), 3.0);
  EXPECT_EQ(e.level_rate(), 0.0);
}

TEST(FrequencyEstimator, RefusesTimesThatAreNotPositive) {
  EXPECT_THROW(FrequencyEstimator(0.0, 45.0, 135.0, kH), std::invalid_argument);
  EXPECT_THROW(FrequencyEstimator(15.0, 0.0, 135.0, kH), std::invalid_argument);
  EXPECT_THROW(FrequencyEstimator(15.0, NAN, 135.0, kH), std::invalid_argument);
  EXPECT_THROW(FrequencyEstimator(INFINITY, 45.0, 135.0, kH), std::invalid_argument);
  EXPECT_THROW(FrequencyEstimator(15.0, 45.0, -1.0, kH), std::invalid_argument);
  EXPECT_THROW(FrequencyEstimator(15.0, 45.0, 135.0, 0.0), std::invalid_argument);
}
