// Fixed-step integration (sim/integrator.hpp) against systems with known solutions: the global
// error at a fixed end time must shrink by 2^4 = 16 per halving of the step for RK4 and by 2 for
// Euler, in a regime where truncation dominates round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "coxswain/sim/integrator.hpp"

using namespace coxswain;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Order p => error ratio 2^p per halving, up to a relative O(h) correction of the leading error
// term. The band +-12.5 % around 2^p is wide enough for that correction at the steps used below
// (dt / T <= 0.14) and narrow enough to tell order 4 from 3 or 5, and 1 from 2.
constexpr double kRk4RatioLo = 14.0, kRk4RatioHi = 18.0;
constexpr double kEulerRatioLo = 1.75, kEulerRatioHi = 2.25;

// Round-off of one step: each state component picks up a few ulps of its magnitude. Over N steps
// that accumulates to at most N * kRoundoffUlps * eps * |state|. The finest step of every study
// must keep the truncation error above kRoundoffMargin times that worst case: round-off then moves
// each error by <= 1 % and a ratio by <= 2 %, well inside the bands above.
constexpr double kRoundoffUlps = 8.0;
constexpr double kRoundoffMargin = 100.0;

/// Runs `error_at(N)` for N, 2N, 4N, 8N steps and checks the ratios of successive errors.
void expect_convergence_ratio(const std::function<double(int)>& error_at, int n0, double lo,
                              double hi, double state_scale) {
  std::vector<double> err;
  for (int n = n0, k = 0; k < 4; ++k, n *= 2) err.push_back(error_at(n));
  const int n_finest = n0 * 8;
  const double roundoff = n_finest * kRoundoffUlps * kEps * state_scale;
  ASSERT_GT(err.back(), kRoundoffMargin * roundoff) << "round-off would spoil the ratio";
  for (std::size_t k = 0; k + 1 < err.size(); ++k) {
    const double ratio = err[k] / err[k + 1];
    testing::Test::RecordProperty("ratio_" + std::to_string(n0 * (1 << k)), std::to_string(ratio));
    SCOPED_TRACE(testing::Message() << "N = " << n0 * (1 << k) << " -> " << n0 * (2 << k)
                                    << ": errors " << err[k] << ", " << err[k + 1]);
    EXPECT_GE(ratio, lo);
    EXPECT_LE(ratio, hi);
  }
}

PlantTruth calm_plant() {
  PlantTruth truth;  // default paper-usv parameters, no deviation, no disturbance
  return truth;
}

/// Pure surge decay: tau = d = 0, v = r = 0 => u = u0 exp(-t/T), T = m11 / d11, and the position
/// moves along the constant heading by u0 T (1 - exp(-t/T)).
struct SurgeDecay {
  PlantTruth truth = calm_plant();
  VesselState s0{4.0, -3.0, 0.6, 2.0, 0.0, 0.0};
  double t_end = 10.0;
  double T() const { return truth.params.m11 / truth.params.d11; }
  VesselState exact() const {
    const double e = std::exp(-t_end / T());
    const double travelled = s0.u * T() * (1.0 - e);
    return {s0.x + std::cos(s0.psi) * travelled,
            s0.y + std::sin(s0.psi) * travelled,
            s0.psi,
            s0.u * e,
            0.0,
            0.0};
  }
  double error(IntegratorMethod m, int n) const {
    const VesselState s = integrate_plant(truth, m, n, 0.0, s0, {}, t_end);
    const VesselState x = exact();
    EXPECT_EQ(s.v, 0.0);  // the decoupled axes stay exactly at rest
    EXPECT_EQ(s.r, 0.0);
    EXPECT_EQ(s.psi, s0.psi);
    return std::hypot(s.x - x.x, s.y - x.y) + std::abs(s.u - x.u);
  }
};

}  // namespace

TEST(Rk4Convergence, SurgeDecayGlobalErrorShrinks16x) {
  const SurgeDecay p;
  ASSERT_LE(p.t_end / 25 / p.T(), 0.15);  // coarsest dt / T
  expect_convergence_ratio([&](int n) { return p.error(IntegratorMethod::rk4, n); }, 25,
                           kRk4RatioLo, kRk4RatioHi, 10.0);
}

TEST(Rk4Convergence, EulerSurgeDecayGlobalErrorShrinks2x) {
  const SurgeDecay p;
  expect_convergence_ratio([&](int n) { return p.error(IntegratorMethod::euler, n); }, 100,
                           kEulerRatioLo, kEulerRatioHi, 10.0);
}

TEST(Rk4Convergence, ConstantYawRateCircleKinematics) {
  // eq. (3) with constant body velocity (u, v, r): psi = psi0 + r t and the vessel runs on a
  // circle, x = x0 + (u (sin psi - sin psi0) + v (cos psi - cos psi0)) / r,
  //         y = y0 + (-u (cos psi - cos psi0) + v (sin psi - sin psi0)) / r.
  // The dynamics are frozen so that only the kinematics are integrated, by rk4_step directly.
  const VesselParams params;
  const VesselState s0{1.0, 2.0, -0.4, 1.5, 0.3, 0.2};
  const double t_end = 10.0;  // 2 rad of turn
  const auto rhs = [&](double, const VesselState& s) {
    VesselState d = state_derivative(params, {}, s, {}, {});
    d.u = d.v = d.r = 0.0;
    return d;
  };
  const double psi_end = s0.psi + s0.r * t_end;
  const double xe = s0.x + (s0.u * (std::sin(psi_end) - std::sin(s0.psi)) +
                            s0.v * (std::cos(psi_end) - std::cos(s0.psi))) /
                               s0.r;
  const double ye = s0.y + (-s0.u * (std::cos(psi_end) - std::cos(s0.psi)) +
                            s0.v * (std::sin(psi_end) - std::sin(s0.psi))) /
                               s0.r;
  const auto run = [&](int n, bool rk4) {
    VesselState s = s0;
    const double dt = t_end / n;
    for (int i = 0; i < n; ++i)
      s = rk4 ? rk4_step(rhs, i * dt, s, dt) : axpy(s, dt, rhs(i * dt, s));
    // psi is linear in t: every method integrates it exactly up to rounding
    EXPECT_NEAR(s.psi, psi_end, n * kRoundoffUlps * kEps * std::abs(psi_end) + kEps);
    return std::hypot(s.x - xe, s.y - ye);
  };
  expect_convergence_ratio([&](int n) { return run(n, true); }, 10, kRk4RatioLo, kRk4RatioHi, 20.0);
  expect_convergence_ratio([&](int n) { return run(n, false); }, 200, kEulerRatioLo, kEulerRatioHi,
                           20.0);
}

TEST(Rk4Convergence, TimeVaryingDisturbanceFromNonzeroStartTime) {
  // u' = -u/T + c sin(w t) (a surge disturbance of amplitude a = c m11), integrated from t0 = 3 s.
  // Exact: u = u_p(t) + (u0 - u_p(t0)) exp(-(t - t0)/T), u_p = c (sin(w t)/T - w cos(w t)) /
  // (1/T^2 + w^2). A wrong time argument in the RK4 stages would break the 4th order.
  // The global error e(t) = C(t) h^4 + O(h^5) of a forced oscillation has a C(t) that changes sign
  // (at t = 13 s it nearly vanishes, and the ratio there only reaches 16 below h = 0.03 s), so the
  // error is measured as the largest over kCheckpoints control periods: sup |C| h^4 halves cleanly.
  PlantTruth truth = calm_plant();
  const double a = 50.0, w = 0.8;
  truth.disturbance.u.add(a, w, 0.0);
  const double T = truth.params.m11 / truth.params.d11, c = a / truth.params.m11;
  const double t0 = 3.0, t_end = 13.0;
  constexpr int kCheckpoints = 10;  // control periods of 1 s, each integrated in n / 10 substeps
  const double H = (t_end - t0) / kCheckpoints;
  const VesselState s0{0.0, 0.0, 0.0, 1.0, 0.0, 0.0};
  const auto u_p = [&](double t) {
    return c * (std::sin(w * t) / T - w * std::cos(w * t)) / (1.0 / (T * T) + w * w);
  };
  const auto u_exact = [&](double t) {
    return u_p(t) + (s0.u - u_p(t0)) * std::exp(-(t - t0) / T);
  };
  const auto err = [&](IntegratorMethod m, int n) {
    VesselState s = s0;
    double worst = 0.0;
    for (int j = 0; j < kCheckpoints; ++j) {
      s = integrate_plant(truth, m, n / kCheckpoints, t0 + j * H, s, {}, H);
      worst = std::max(worst, std::abs(s.u - u_exact(t0 + (j + 1) * H)));
    }
    return worst;
  };
  expect_convergence_ratio([&](int n) { return err(IntegratorMethod::rk4, n); }, 20, kRk4RatioLo,
                           kRk4RatioHi, 2.0);
  expect_convergence_ratio([&](int n) { return err(IntegratorMethod::euler, n); }, 200,
                           kEulerRatioLo, kEulerRatioHi, 2.0);
}

TEST(Rk4Step, IntegratePlantIsSubstepsOfRk4WithInputHeld) {
  PlantTruth truth = calm_plant();
  truth.disturbance = *find_disturbance_preset("paper-strong");
  truth.deviation = {0.2, -0.1, 0.15};
  const VesselState s0{1.0, -2.0, 0.3, 1.2, -0.2, 0.05};
  const Wrench tau{150.0, -40.0};
  const double t = 7.0, h = 0.1;
  constexpr int kSub = 4;
  const auto rhs = [&](double tt, const VesselState& s) {
    return state_derivative(truth.params, truth.deviation, s, tau, truth.disturbance(tt));
  };
  VesselState manual = s0;
  const double dt = h / kSub;
  for (int i = 0; i < kSub; ++i) manual = rk4_step(rhs, t + i * dt, manual, dt);
  const VesselState s = integrate_plant(truth, IntegratorMethod::rk4, kSub, t, s0, tau, h);
  // integrate_plant may evaluate the disturbance at stage times computed differently (t + i dt + dt
  // vs t + (i + 1) dt), which differ by rounding: a few ulps of each component per substep.
  const auto tol = [&](double v) { return kSub * kRoundoffUlps * kEps * (std::abs(v) + 1.0); };
  EXPECT_NEAR(s.x, manual.x, tol(manual.x));
  EXPECT_NEAR(s.y, manual.y, tol(manual.y));
  EXPECT_NEAR(s.psi, manual.psi, tol(manual.psi));
  EXPECT_NEAR(s.u, manual.u, tol(manual.u));
  EXPECT_NEAR(s.v, manual.v, tol(manual.v));
  EXPECT_NEAR(s.r, manual.r, tol(manual.r));
  // Euler: one step is s + h f(t, s)
  const VesselState e = integrate_plant(truth, IntegratorMethod::euler, 1, t, s0, tau, h);
  const VesselState expected = axpy(s0, h, rhs(t, s0));
  EXPECT_NEAR(e.u, expected.u, tol(expected.u));
  EXPECT_NEAR(e.r, expected.r, tol(expected.r));
}

TEST(Rk4Step, EnergyNonIncreasingAlongUnforcedNominalTrajectory) {
  // With tau = d = 0, dE/dt = -(d11 u^2 + d22 v^2 + d33 r^2) < 0 (Coriolis does no work): over a
  // step E drops by about h P, while RK4's local error is O(h^5). A Coriolis sign error would
  // inject energy (2 m11 u v r of power) and break this on the way.
  const PlantTruth truth = calm_plant();
  const VesselParams& p = truth.params;
  const auto energy = [&](const VesselState& s) {
    return 0.5 * (p.m11 * s.u * s.u + p.m22 * s.v * s.v + p.m33 * s.r * s.r);
  };
  VesselState s{0.0, 0.0, 0.0, 2.0, -1.0, 0.8};
  constexpr double kH = 1e-2;
  for (int k = 0; k < 2000; ++k) {  // 20 s: the state decays by about exp(-7)
    const VesselState next = integrate_plant(truth, IntegratorMethod::rk4, 1, k * kH, s, {}, kH);
    ASSERT_LT(energy(next), energy(s)) << "step " << k;
    s = next;
  }
}
