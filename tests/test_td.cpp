// Tracking differentiators, eqs. (47)-(48), and the first-order derivative filters.
//
// The bounds. A forward-Euler linear filter x(k+1) = x(k) + h (A x(k) + B u(k)) has, in steady
// state, the frequency response G(s_e) of its continuous transfer function at
// s_e = (exp(j w h) - 1) / h, and its derivative outputs are s_e times the output before them
// (v1(k+1) = v1(k) + h v2(k) exactly). For input A sin(w t) the error of the n-th derivative
// output is therefore a sinusoid of amplitude A |s_e^n G(s_e) - (j w)^n|, which we bound by
//   continuous part   A w^n |G(j w) - 1|                   (the TD's own lag)
//   Euler allowance   A |s_e - j w| w^(n-1) (n + N w / iota) (1 + 1e-2)
// (first-order Taylor bound of s^n G(s) around j w, with |G| <= 1, |G'| <= N |G| / iota for
// G = iota^N / (s + iota)^N, |s_e - j w| <= w^2 h / 2; the 1 % covers the second-order remainder,
// which is O((w h)^2) relative). The transient of the reset decays like k^2 (1 - iota h)^k: after
// 2 s at iota h = 0.2 it is below 1e-14 and is not budgeted.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "coxswain/filter/tracking_differentiator.hpp"

using namespace coxswain;
using cd = std::complex<double>;

namespace {

constexpr double kA = 1.0;      // input amplitude (rad)
constexpr double kW = 0.5;      // input frequency, like the guidance dynamics (rad/s)
constexpr double kH = 0.01;     // control period (s)
constexpr double kT0 = 2.0;     // start of the steady-state check (s)
constexpr double kTEnd = 40.0;  // > 3 input periods (s)

cd s_euler(double w, double h) {
  return (std::exp(cd(0.0, w * h)) - 1.0) / h;
}

/// G(s) = iota^N / (s + iota)^N, the repeated-pole TD.
cd repeated_pole(cd s, double iota, int N) {
  return std::pow(iota / (s + iota), N);
}

struct Bound {
  double continuous;  // A w^n |G(j w) - 1|
  double euler;       // Euler allowance
  double exact;       // A |s_e^n G(s_e) - (j w)^n|
  double total() const { return continuous + euler; }
};

Bound td_bound(int n, int N, double iota) {
  const cd jw(0.0, kW), se = s_euler(kW, kH);
  Bound b;
  b.continuous = kA * std::pow(kW, n) * std::abs(repeated_pole(jw, iota, N) - 1.0);
  b.euler = kA * std::abs(se - jw) * std::pow(kW, n - 1) * (n + N * kW / iota) * 1.01;
  b.exact = kA * std::abs(std::pow(se, n) * repeated_pole(se, iota, N) - std::pow(jw, n));
  return b;
}

}  // namespace

TEST(TdBound, EulerAllowanceIsSmallAndBoundsTheExactResponse) {
  for (int N : {2, 3})
    for (int n : {1, 2}) {
      const Bound b = td_bound(n, N, 20.0);
      EXPECT_LE(b.exact, b.total()) << "N " << N << " n " << n;
      EXPECT_GE(b.exact, b.continuous - b.euler);
      // |G(jw) - 1| ~ N w / iota: the lag dominates; the Euler allowance is about
      // n iota h / (2 N) of it (3-10 % at iota h = 0.2).
      EXPECT_NEAR(b.continuous / (kA * std::pow(kW, n)), N * kW / 20.0, 0.01);
      EXPECT_LT(b.euler, 1.2 * n * 20.0 * kH / (2.0 * N) * b.continuous);
    }
}

TEST(TdTrackingDifferentiator3, SinusoidDerivativesWithinDerivedBound) {
  TrackingDifferentiator3 td;  // iota1 = 20, a = (1, 3, 3): iota^3 / (s + iota)^3
  const Bound b1 = td_bound(1, 3, td.params().iota), b2 = td_bound(2, 3, td.params().iota);
  td.reset(0.0);  // at rest on the input at t = 0
  double max_e0 = 0.0, max_e1 = 0.0, max_e2 = 0.0;
  const long n = std::lround(kTEnd / kH);
  for (long k = 0; k <= n; ++k) {
    const double t = k * kH;
    const double in = kA * std::sin(kW * t);
    const Derivative2 o = td.step(in, kH);
    if (t < kT0) continue;
    max_e0 = std::max(max_e0, std::abs(o.value - in));
    max_e1 = std::max(max_e1, std::abs(o.d1 - kA * kW * std::cos(kW * t)));
    max_e2 = std::max(max_e2, std::abs(o.d2 + kA * kW * kW * std::sin(kW * t)));
  }
  EXPECT_LE(max_e1, b1.total());
  EXPECT_LE(max_e2, b2.total());
  // The bound is the error's actual size, not a loose number: sampled peaks reach it to
  // cos(w h / 2) ~ 1 - 3e-6.
  EXPECT_GE(max_e1, 0.999 * b1.exact);
  EXPECT_GE(max_e2, 0.999 * b2.exact);
  EXPECT_LE(max_e1, 1.000001 * b1.exact);
  // Value: |G - 1| A (no derivative).
  EXPECT_LT(max_e0, kA * std::abs(repeated_pole(s_euler(kW, kH), 20.0, 3) - 1.0) * 1.000001);
  RecordProperty("td3_d1_bound", std::to_string(b1.total()));
  RecordProperty("td3_d2_bound", std::to_string(b2.total()));
}

TEST(TdTrackingDifferentiator2, SinusoidDerivativeWithinDerivedBound) {
  TrackingDifferentiator2 td;  // iota2 = 20, a = (1, 2): iota^2 / (s + iota)^2
  const Bound b1 = td_bound(1, 2, td.params().iota);
  td.reset(0.0);
  double max_e1 = 0.0;
  const long n = std::lround(kTEnd / kH);
  for (long k = 0; k <= n; ++k) {
    const double t = k * kH;
    const Derivative1 o = td.step(kA * std::sin(kW * t), kH);
    if (t >= kT0) max_e1 = std::max(max_e1, std::abs(o.d1 - kA * kW * std::cos(kW * t)));
  }
  EXPECT_LE(max_e1, b1.total());
  EXPECT_GE(max_e1, 0.999 * b1.exact);
}

TEST(TdTrackingDifferentiator3, ResetIsRestAndHoldsAConstant) {
  TrackingDifferentiator3 td;
  td.reset(2.5);
  for (int k = 0; k < 1000; ++k) td.advance(2.5, kH);
  EXPECT_EQ(td.state().v1, 2.5);
  EXPECT_EQ(td.state().v2, 0.0);
  EXPECT_EQ(td.state().v3, 0.0);
  TrackingDifferentiator2 td2;
  td2.reset(-1.0);
  for (int k = 0; k < 1000; ++k) td2.advance(-1.0, kH);
  EXPECT_EQ(td2.output().value, -1.0);
  EXPECT_EQ(td2.output().d1, 0.0);
}

TEST(TdTrackingDifferentiator3, RampIsDifferentiatedExactlyInSteadyState) {
  // Type-3 loop: a ramp is followed without lag in the rate; v2 -> slope, v3 -> 0.
  TrackingDifferentiator3 td;
  td.reset(0.0);
  Derivative2 o;
  for (int k = 0; k < 2000; ++k) o = td.step(0.3 * k * kH, kH);
  EXPECT_NEAR(o.d1, 0.3, 1e-9);
  EXPECT_NEAR(o.d2, 0.0, 1e-9);
}

TEST(TdEulerStability, MatchesRepeatedPoleCondition) {
  // Repeated pole at -iota: Euler maps it to 1 - iota h, stable iff 0 < iota h < 2.
  for (double ih : {0.05, 0.2, 1.0, 1.9}) {
    EXPECT_TRUE(TrackingDifferentiator3::euler_stable(Td3Params{ih / kH}, kH)) << ih;
    EXPECT_TRUE(TrackingDifferentiator2::euler_stable(Td2Params{ih / kH}, kH)) << ih;
  }
  for (double ih : {2.05, 3.0, 10.0}) {
    EXPECT_FALSE(TrackingDifferentiator3::euler_stable(Td3Params{ih / kH}, kH)) << ih;
    EXPECT_FALSE(TrackingDifferentiator2::euler_stable(Td2Params{ih / kH}, kH)) << ih;
  }
  // And the simulation agrees: at iota h = 2.05 a unit step grows without bound.
  TrackingDifferentiator3 td(Td3Params{2.05 / kH});
  td.reset(0.0);
  for (int k = 0; k < 2000; ++k) td.advance(1.0, kH);
  EXPECT_GT(std::abs(td.state().v1 - 1.0), 1e3);
}

TEST(TdParams, RejectNonHurwitzAndNonPositive) {
  EXPECT_THROW(TrackingDifferentiator3(Td3Params{20.0, 10.0, 3.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(TrackingDifferentiator3(Td3Params{0.0}), std::invalid_argument);
  EXPECT_THROW(TrackingDifferentiator2(Td2Params{20.0, -1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(FirstOrderDerivativeFilter(0.0), std::invalid_argument);
}

TEST(TdFirstOrderFilter, SinusoidDerivativesMatchDiscreteResponse) {
  // d1 = s_e / (1 + T s_e) u and d2 = s_e^2 / (1 + T s_e)^2 u exactly in steady state;
  // continuous part A w^n |1 / (1 + j w T)^n - 1|, Euler allowance as for the TD with N = n and
  // 1 / T in place of iota.
  const double T = 0.05;
  FirstOrderDerivativeFilter f1(T);
  CascadedDerivativeFilter f2(T);
  f1.reset(0.0);
  f2.reset(0.0);
  const cd jw(0.0, kW), se = s_euler(kW, kH);
  auto G = [&](cd s, int n) { return std::pow(1.0 / (1.0 + T * s), n); };
  double e1 = 0.0, e1c = 0.0, e2 = 0.0;
  for (long k = 0; k <= std::lround(kTEnd / kH); ++k) {
    const double t = k * kH, in = kA * std::sin(kW * t);
    const Derivative1 a = f1.step(in, kH);
    const Derivative2 b = f2.step(in, kH);
    if (t < kT0) continue;
    e1 = std::max(e1, std::abs(a.d1 - kA * kW * std::cos(kW * t)));
    e1c = std::max(e1c, std::abs(b.d1 - kA * kW * std::cos(kW * t)));
    e2 = std::max(e2, std::abs(b.d2 + kA * kW * kW * std::sin(kW * t)));
  }
  const double exact1 = kA * std::abs(se * G(se, 1) - jw);
  const double exact2 = kA * std::abs(se * se * G(se, 2) - jw * jw);
  const double bound1 =
      kA * kW * std::abs(G(jw, 1) - 1.0) + kA * std::abs(se - jw) * (1.0 + kW * T) * 1.01;
  const double bound2 = kA * kW * kW * std::abs(G(jw, 2) - 1.0) +
                        kA * std::abs(se - jw) * kW * (2.0 + 2.0 * kW * T) * 1.01;
  EXPECT_LE(e1, bound1);
  EXPECT_LE(e1c, bound1);
  EXPECT_LE(e2, bound2);
  EXPECT_NEAR(e1, exact1, 1e-3 * exact1);
  EXPECT_NEAR(e2, exact2, 1e-3 * exact2);
}
