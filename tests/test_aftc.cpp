// AFTC: the auxiliary systems (52)-(53), (65)-(66), the single-parameter network (51), (64), the
// controller (34)-(67) and its Lyapunov function (88), in the closed loop of sim/closed_loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "coxswain/control/aftc.hpp"
#include "coxswain/control/auxiliary_system.hpp"
#include "coxswain/control/single_parameter_nn.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/sim/closed_loop.hpp"
#include "coxswain/sim/lyapunov_monitor.hpp"

using namespace coxswain;

namespace {

constexpr double kH = 0.01;
constexpr double kLine = 0.7853981633974483;  // straight path heading (rad)

ControllerContext context(double h = kH) {
  ControllerContext ctx;
  ctx.path = StraightLine{0.0, 0.0, kLine};
  ctx.control_period = h;
  return ctx;
}

bool all_finite(const AftcState& s) {
  const double v[] = {s.guidance.theta,
                      s.guidance.beta_hat,
                      s.guidance.psi_d_unwrapped,
                      s.td3.v1,
                      s.td3.v2,
                      s.td3.v3,
                      s.td2.v4,
                      s.td2.v5,
                      s.psi_filter.x1,
                      s.psi_filter.x2,
                      s.vartheta_filter,
                      s.fcdo.p_u,
                      s.fcdo.p_v,
                      s.fcdo.p_r,
                      s.Theta_r_hat,
                      s.Theta_u_hat,
                      s.zeta_r,
                      s.zeta_u,
                      s.units.side_force.filter.y1,
                      s.units.side_force.filter.y2,
                      s.units.side_force.frequency.level.y1,
                      s.units.side_force.frequency.level.y2,
                      s.units.side_force.frequency.prefilter.y1,
                      s.units.side_force.frequency.prefilter.y2,
                      s.units.side_force.frequency.power[0],
                      s.units.side_force.frequency.power[1],
                      s.units.side_force.frequency.curvature[0],
                      s.units.side_force.frequency.curvature[1],
                      s.units.actuator_lag.produced.tau_u,
                      s.units.actuator_lag.produced.tau_r};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

bool same(const AftcState& a, const AftcState& b) {
  return a.guidance.theta == b.guidance.theta && a.guidance.beta_hat == b.guidance.beta_hat &&
         a.guidance.psi_d_unwrapped == b.guidance.psi_d_unwrapped && a.td3.v1 == b.td3.v1 &&
         a.td3.v2 == b.td3.v2 && a.td3.v3 == b.td3.v3 && a.td2.v4 == b.td2.v4 &&
         a.td2.v5 == b.td2.v5 && a.fcdo.p_u == b.fcdo.p_u && a.fcdo.p_v == b.fcdo.p_v &&
         a.fcdo.p_r == b.fcdo.p_r && a.Theta_r_hat == b.Theta_r_hat &&
         a.Theta_u_hat == b.Theta_u_hat && a.zeta_r == b.zeta_r && a.zeta_u == b.zeta_u &&
         a.units.side_force.filter.y1 == b.units.side_force.filter.y1 &&
         a.units.side_force.filter.y2 == b.units.side_force.filter.y2 &&
         a.units.side_force.filter.started == b.units.side_force.filter.started &&
         a.units.side_force.frequency.level.y1 == b.units.side_force.frequency.level.y1 &&
         a.units.side_force.frequency.level.y2 == b.units.side_force.frequency.level.y2 &&
         a.units.side_force.frequency.level.started == b.units.side_force.frequency.level.started &&
         a.units.side_force.frequency.prefilter.y1 == b.units.side_force.frequency.prefilter.y1 &&
         a.units.side_force.frequency.prefilter.y2 == b.units.side_force.frequency.prefilter.y2 &&
         a.units.side_force.frequency.prefilter.started ==
             b.units.side_force.frequency.prefilter.started &&
         a.units.side_force.frequency.power[0] == b.units.side_force.frequency.power[0] &&
         a.units.side_force.frequency.power[1] == b.units.side_force.frequency.power[1] &&
         a.units.side_force.frequency.curvature[0] == b.units.side_force.frequency.curvature[0] &&
         a.units.side_force.frequency.curvature[1] == b.units.side_force.frequency.curvature[1] &&
         a.units.actuator_lag.produced.tau_u == b.units.actuator_lag.produced.tau_u &&
         a.units.actuator_lag.produced.tau_r == b.units.actuator_lag.produced.tau_r;
}

/// Collects keys; optionally poisons one key (-inf, or an unknown choice; NaN would be `auto`).
struct KeyVisitor {
  std::vector<std::string> keys;
  std::string poison;
  void number(const char* k, double& x, Range, const char*, const char*) {
    keys.emplace_back(k);
    if (poison == k) x = -INFINITY;
  }
  void flag(const char* k, bool&, const char*) { keys.emplace_back(k); }
  void choice(const char* k, std::string& x, std::initializer_list<const char*>, const char*) {
    keys.emplace_back(k);
    if (poison == k) x = "bogus";
  }
};

struct RunOut {
  RunResult result;
  LyapunovTerms first, last;
};

/// The closed-loop smoke scenario: straight line at 45 deg, paper-weak disturbance (eq. 94),
/// 10 % deviation (Sec. 6.1.1), paper-usv, vessel at rest 20 m to the side, heading north.
RunOut smoke(const AftcParams& p, double duration = 200.0) {
  ControllerContext ctx = context();
  PlantTruth truth;
  truth.disturbance = *find_disturbance_preset("paper-weak");
  truth.deviation = {0.1, 0.1, 0.1};
  ctx.limits = truth.limits;
  AftcController c(ctx, p);
  struct Capture final : RunMonitor {
    AftcLyapunovMonitor inner;
    LyapunovTerms first, last;
    bool have = false;
    explicit Capture(const AftcController& c) : inner(c) {}
    const char* column_name() const override { return inner.column_name(); }
    double evaluate(double t, const VesselState& s, const Controller& c,
                    const PlantTruth& pt) override {
      const double V = inner.evaluate(t, s, c, pt);
      if (!have) first = inner.terms(), have = true;
      last = inner.terms();
      return V;
    }
  } mon(c);
  LoopConfig cfg;
  cfg.duration = duration;
  cfg.control_period = kH;
  cfg.metrics.tail_start = 0.8 * duration;
  const VesselState s0{0.0, 20.0, 0.0, 0.0, 0.0, 0.0};
  RunOut out;
  out.result = simulate(cfg, truth, s0, c, nullptr, &mon);
  out.first = mon.first;
  out.last = mon.last;
  return out;
}

}  // namespace

// ------------------------------------------------------------------ S(z), eqs. (53), (66)

TEST(AuxSmoothSqrt, OddAndC1AtEps) {
  std::mt19937_64 rng(1);
  for (double eps : {1e-4, 0.01, 1.0, 100.0}) {
    std::uniform_real_distribution<double> uni(-3.0 * eps, 3.0 * eps);
    for (int i = 0; i < 1000; ++i) {
      const double z = uni(rng);
      ASSERT_EQ(smooth_sqrt_sign(-z, eps), -smooth_sqrt_sign(z, eps));  // odd, exactly
      ASSERT_GT(smooth_sqrt_sign_derivative(z, eps), 0.0);              // increasing
    }
    EXPECT_EQ(smooth_sqrt_sign(0.0, eps), 0.0);
    // At |z| = eps from both sides: value sqrt(eps), slope eps^-1/2 / 2. With z = eps (1 +- eta)
    // the one-sided values differ by at most 2 eta eps S' (value) and 2 eta eps max|S''|
    // = 2 eta / sqrt(eps) (slope); 1e-12 relative covers rounding.
    const double eta = 1e-9, se = std::sqrt(eps);
    for (double sgn : {-1.0, 1.0}) {
      const double in = sgn * eps * (1.0 - eta), out = sgn * eps * (1.0 + eta);
      EXPECT_NEAR(smooth_sqrt_sign(in, eps), sgn * se, 2.0 * eta * eps * 0.5 / se + 1e-12 * se);
      EXPECT_NEAR(smooth_sqrt_sign(out, eps), sgn * se, 2.0 * eta * eps * 0.5 / se + 1e-12 * se);
      EXPECT_NEAR(smooth_sqrt_sign_derivative(in, eps), 0.5 / se, 2.0 * eta / se + 1e-12 / se);
      EXPECT_NEAR(smooth_sqrt_sign_derivative(out, eps), 0.5 / se, 2.0 * eta / se + 1e-12 / se);
      // The inner branch's formula evaluated exactly at |z| = eps meets the outer one.
      const double z = sgn * eps;
      EXPECT_NEAR(1.5 / se * z - 0.5 / (eps * se) * z * std::abs(z), sgn * se, 1e-14 * se);
    }
    // The derivative function is the derivative (central differences away from the joint).
    for (double z : {0.3 * eps, -0.7 * eps, 2.0 * eps, -5.0 * eps}) {
      const double dz = 1e-6 * eps;
      const double fd =
          (smooth_sqrt_sign(z + dz, eps) - smooth_sqrt_sign(z - dz, eps)) / (2.0 * dz);
      EXPECT_NEAR(fd, smooth_sqrt_sign_derivative(z, eps), 1e-6 / se);
    }
    // The branch as printed in the paper (z^2) is not odd: the errata's correction matters.
    const double z = -0.5 * eps;
    const double printed = 1.5 / se * z - 0.5 / (eps * se) * z * z;
    EXPECT_GT(std::abs(printed + (1.5 / se * -z - 0.5 / (eps * se) * z * z)), 0.1 * se);
  }
}

// ------------------------------------------------------------------ auxiliary systems (52), (65)

TEST(AuxSystem, LinearDecaysToZero) {
  FiniteTimeAuxiliary a(AuxiliaryParams{1.0, 0.0, 0.01});  // k_zeta0 = 0: linear (ANNC, ablation)
  a.reset(50.0);
  for (int k = 1; k <= 3000; ++k) {
    a.advance(0.0, kH);
    ASSERT_NEAR(a.value(), 50.0 * std::pow(1.0 - kH, k), 1e-9);  // Euler of zeta' = -k1 zeta
  }
  EXPECT_LT(std::abs(a.value()), 50.0 * std::exp(-30.0) * 1.01);
}

TEST(AuxSystem, FiniteTimeReachesBandAtDerivedTime) {
  // |zeta| >= eps: w = |zeta|^1/2 obeys w' = -(k1 w + k0)/2, so
  // T_eps = 2/k1 ln((sqrt|zeta0| + k0/k1) / (sqrt(eps) + k0/k1)); inside the band the decay rate
  // is >= k1 + k0 eps^-1/2 (S(z)/z >= eps^-1/2). Euler at h = 1e-4 is within 0.5 % of T_eps:
  // its local error is O(h^2 zeta''), one part in 1e4 per unit time here.
  const double h = 1e-4;
  for (double k0 : {5.0, 0.01}) {  // a strong square-root gain, and the paper's k_zeta0
    const AuxiliaryParams p{1.0, k0, 0.01};
    for (double z0 : {100.0, -100.0, 0.5}) {
      const double T = FiniteTimeAuxiliary::time_to_band(p, z0);
      const double T_lin = std::log(std::abs(z0) / p.eps) / p.k1;
      EXPECT_LT(T, T_lin);
      FiniteTimeAuxiliary a(p);
      a.reset(z0);
      double t = 0.0, t_hit = -1.0;
      const double rate_in = p.k1 + p.k0 / std::sqrt(p.eps);
      while (t < T + 2.0) {
        a.advance(0.0, h);
        t += h;
        if (t_hit < 0.0 && std::abs(a.value()) <= p.eps) t_hit = t;
        if (t_hit >= 0.0) {
          ASSERT_LE(std::abs(a.value()), p.eps * std::exp(-rate_in * (t - t_hit)) * (1 + 1e-9));
          ASSERT_GE(a.value() * z0, 0.0);  // no overshoot through 0
        }
      }
      ASSERT_GT(t_hit, 0.0);
      EXPECT_NEAR(t_hit, T, 0.005 * T + 2.0 * h) << "k0 " << k0 << " z0 " << z0;
    }
  }
  // The square-root term is what makes it fast: with k0 = 5 the band is reached in 2.16 s, the
  // linear system needs ln(1e4) = 9.21 s; the paper's k_zeta0 = 0.01 barely changes that.
  EXPECT_NEAR(FiniteTimeAuxiliary::time_to_band({1.0, 5.0, 0.01}, 100.0),
              2.0 * std::log(15.0 / 5.1), 1e-12);
  EXPECT_GT(FiniteTimeAuxiliary::time_to_band({1.0, 0.01, 0.01}, 100.0), 9.0);
}

TEST(AuxSystem, EulerStabilityCondition) {
  const AuxiliaryParams p{1.0, 0.01, 0.01};  // slope at 0: 1 + 1.5 * 0.01 / 0.1 = 1.15 1/s
  EXPECT_TRUE(FiniteTimeAuxiliary::euler_stable(p, kH));
  EXPECT_TRUE(FiniteTimeAuxiliary::euler_stable(p, 1.7));
  EXPECT_FALSE(FiniteTimeAuxiliary::euler_stable(p, 1.75));
  // Driven by a constant Delta_tau the linear system settles at Delta_tau / k1.
  FiniteTimeAuxiliary a(AuxiliaryParams{2.0, 0.0, 0.01});
  for (int k = 0; k < 5000; ++k) a.advance(-3.0, kH);
  EXPECT_NEAR(a.value(), -1.5, 1e-12);
}

// ------------------------------------------------------------------ network, eqs. (51), (64)

TEST(AftcAdaptive, ThetaHatStaysNonNegative) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double sigma = trial % 4 == 0 ? 0.0 : 10.0 * uni(rng);
    const double h = trial % 3 == 0 ? (sigma > 0.0 ? 1.0 / sigma : 1.0) : 0.1 * uni(rng);
    SingleParameterEstimator est(SingleParameterParams{5.0 * uni(rng) + 1e-3, sigma});
    est.reset(trial % 2 == 0 ? 0.0 : 3.0 * uni(rng));
    for (int k = 0; k < 500; ++k) {
      const double phi = trial % 5 == 0 ? 0.0 : 10.0 * uni(rng);
      const double e = 20.0 * (uni(rng) - 0.5);
      est.advance(phi, e, h);
      ASSERT_GE(est.value(), 0.0) << trial << " " << k;
    }
  }
  // And inside the controller, over random measurements.
  AftcParams p = AftcParams::paper();
  p.law.Theta_r_hat0 = 0.0;
  AftcController c(context(), p);
  c.reset(Measurement{});
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    c.update(Measurement{k * kH, 50 * sym(rng), 50 * sym(rng), kPi * sym(rng), 3 * sym(rng),
                         sym(rng), sym(rng)});
    ASSERT_GE(c.state().Theta_r_hat, 0.0);
    ASSERT_GE(c.state().Theta_u_hat, 0.0);
  }
}

TEST(AftcAdaptive, TrueThetaOfEqs46And62) {
  const VesselParams m{};                                           // paper-usv
  EXPECT_DOUBLE_EQ(theta_yaw_true(m, 0.1), 0.1 * 50.0 / 80.0);      // |m11 - m22| = d33 = 50
  EXPECT_DOUBLE_EQ(theta_surge_true(m, 0.2), 0.2 * 250.0 / 200.0);  // m22 > d11
  EXPECT_DOUBLE_EQ(phi_yaw(2.0, -3.0, -0.5), 6.5);                  // eq. (45)
  EXPECT_DOUBLE_EQ(phi_surge(-2.0, 3.0, -0.5), 3.5);                // eq. (61)
  // The bound of eq. (44) holds for the deviation it is built from.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> sym(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const double u = sym(rng), v = sym(rng), r = sym(rng), k = 0.5 * sym(rng);
    const NominalAccel f = nominal_accel(m, u, v, r);
    ASSERT_LE(std::abs(k * f.f_r), theta_yaw_true(m, k) * phi_yaw(u, v, r) + 1e-12);      // (44)
    ASSERT_LE(std::abs(k * f.f_u), theta_surge_true(m, k) * phi_surge(u, v, r) + 1e-12);  // (60)
  }
}

// ------------------------------------------------------------------ parameters

TEST(AftcParams, DefaultsAreThePaperValues) {
  const AftcLawConfig p = resolve_aftc_params(AftcParams::paper(), context()).law;  // Sec. 6.1.1
  EXPECT_EQ(p.k_beta, 6.0);
  EXPECT_EQ(p.Delta, 10.0);
  EXPECT_EQ(p.k_s, 10.0);
  EXPECT_EQ(p.k_r, 10.0);
  EXPECT_EQ(p.k_psi, 12.0);
  EXPECT_EQ(p.c_r, 0.83);
  EXPECT_EQ(p.sigma_r, 0.001);
  EXPECT_EQ(p.k_zeta_r, 0.01);
  EXPECT_EQ(p.k_zeta_r1, 1.0);
  EXPECT_EQ(p.k_zeta_r0, 0.01);
  EXPECT_EQ(p.k_u, 25.0);
  EXPECT_EQ(p.c_u, 0.95);
  EXPECT_EQ(p.sigma_u, 0.001);
  EXPECT_EQ(p.k_zeta_u, 0.01);
  EXPECT_EQ(p.k_zeta_u1, 1.0);
  EXPECT_EQ(p.k_zeta_u0, 0.01);
  EXPECT_EQ(p.fcdo.gamma, 0.6);
  EXPECT_EQ(p.beta_source, BetaSource::estimate);
  EXPECT_EQ(p.differentiator, Differentiator::td);
  EXPECT_TRUE(p.use_fcdo && p.use_nn && p.finite_time_aux);
  EXPECT_NO_THROW(validate(AftcParams::paper()));
  EXPECT_NO_THROW(validate(resolved_params(resolve_aftc_params(AftcParams::paper(), context()))));
}

TEST(AftcParams, KeysAreThePaperNames) {
  KeyVisitor v;
  AftcParams p = AftcParams::paper();
  visit_params(v, p);
  const std::vector<std::string> expected = {"k_beta",
                                             "Delta",
                                             "k_s",
                                             "k_psi",
                                             "k_r",
                                             "c_r",
                                             "sigma_r",
                                             "k_zeta_r",
                                             "k_zeta_r1",
                                             "k_zeta_r0",
                                             "k_u",
                                             "c_u",
                                             "sigma_u",
                                             "k_zeta_u",
                                             "k_zeta_u1",
                                             "k_zeta_u0",
                                             "gamma",
                                             "eps_r",
                                             "eps_u",
                                             "Theta_r_hat0",
                                             "Theta_u_hat0",
                                             "Theta_r_max",
                                             "Theta_u_max",
                                             "beta_hat0",
                                             "iota1",
                                             "a1",
                                             "a2",
                                             "a3",
                                             "iota2",
                                             "a4",
                                             "a5",
                                             "D1_u",
                                             "D1_v",
                                             "D1_r",
                                             "D2_u",
                                             "D2_v",
                                             "D2_r",
                                             "d_bar_u",
                                             "d_bar_v",
                                             "d_bar_r",
                                             "fcdo_boundary_layer",
                                             "beta_source",
                                             "use_fcdo",
                                             "use_nn",
                                             "finite_time_aux",
                                             "differentiator",
                                             "filter_time_constant",
                                             "profile",
                                             "beta_hat_max",
                                             "beta_windup_guard",
                                             "beta_settle_time",
                                             "sideslip_compensation",
                                             "sideslip_filter_time",
                                             "sideslip_preview_time",
                                             "side_force_filter_time",
                                             "side_force_frequency_time",
                                             "shaping_turn_zero",
                                             "cross_term_length",
                                             "r_d_max",
                                             "nn_gain_max_r",
                                             "nn_gain_max_u",
                                             "conditional_adaptation",
                                             "turn_slowdown",
                                             "fcdo_power_layer",
                                             "heading_cross_weight",
                                             "actuator_lag",
                                             "command_filter",
                                             "noise_filter"};
  EXPECT_EQ(std::set<std::string>(v.keys.begin(), v.keys.end()),
            std::set<std::string>(expected.begin(), expected.end()));
  EXPECT_EQ(v.keys.size(), expected.size());  // no key twice
}

TEST(AftcParams, ValidateNamesTheField) {
  KeyVisitor names;
  AftcParams def = AftcParams::paper();
  visit_params(names, def);
  for (const std::string& key : names.keys) {
    if (key == "use_fcdo" || key == "use_nn" || key == "finite_time_aux") continue;
    AftcParams p = AftcParams::paper();
    KeyVisitor poison;
    poison.poison = key;
    try {  // a choice is refused as it is read (parsed into its enum), a number by validate()
      visit_params(poison, p);
      validate(p);
      ADD_FAILURE() << key << " accepted an invalid value";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key, 0), 0u) << e.what();
    }
  }
  AftcParams p = AftcParams::paper();
  p.law.k_r = -1.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = AftcParams::paper();
  p.law.td3.a1 = 20.0;  // a3 a2 = 9 < a1: not Hurwitz
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = AftcParams::paper();
  p.law.fcdo.gamma = 1.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

TEST(AftcParams, ConstructorRejectsUnstableControlPeriod) {
  try {
    AftcController c(context(0.2), AftcParams::paper());  // iota1 h = 4
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("iota1"), std::string::npos) << e.what();
  }
  AftcParams p = AftcParams::paper();
  p.law.differentiator = Differentiator::first_order;
  p.law.filter_time_constant = 0.005;
  EXPECT_THROW(AftcController(context(), p), std::invalid_argument);
  p = AftcParams::paper();
  p.law.fcdo.D1 = {150.0, 10.0, 10.0};  // h D1 = 1.5
  EXPECT_THROW(AftcController(context(), p), std::invalid_argument);
  p.law.use_fcdo = false;  // the FCDO is not run: its gains do not matter
  EXPECT_NO_THROW(AftcController(context(), p));
}

// ------------------------------------------------------------------ controller

TEST(AftcController, ReadsNoTruth) {
  // Built from what an onboard computer has, updated from a measurement: nothing else.
  static_assert(std::is_constructible_v<AftcController, ControllerContext, AftcParams>);
  static_assert(!std::is_constructible_v<AftcController, PlantTruth, AftcParams>);
  static_assert(std::is_same_v<decltype(&AftcController::update),
                               Wrench (AftcController::*)(const Measurement&)>);
  static_assert(std::is_same_v<decltype(&AftcController::reset),
                               void (AftcController::*)(const Measurement&)>);
  static_assert(sizeof(Measurement) == 7 * sizeof(double));  // t, x, y, psi, u, v, r
  // And it is a function of the measurements only: two controllers fed the same sequence agree.
  AftcController a(context(), AftcParams::paper()), b(context(), AftcParams::paper());
  const Measurement m0{0.0, 1.0, 8.0, 0.3, 0.5, 0.05, -0.02};
  a.reset(m0);
  b.reset(m0);
  for (int k = 0; k < 100; ++k) {
    const Measurement m{k * kH, 1.0 + 0.01 * k, 8.0, 0.3, 0.5, 0.05, -0.02};
    const Wrench wa = a.update(m), wb = b.update(m);
    ASSERT_EQ(wa.tau_u, wb.tau_u);
    ASSERT_EQ(wa.tau_r, wb.tau_r);
  }
}

TEST(AftcController, SignalsAreNamedAsDocumented) {
  AftcController c(context(), AftcParams::paper());
  const std::vector<std::string> expected = {"psi_dc",  "beta_hat",    "d_u_hat",     "d_v_hat",
                                             "d_r_hat", "Theta_u_hat", "Theta_r_hat", "zeta_u",
                                             "zeta_r",  "r_d",         "psi_tilde",   "r_tilde",
                                             "u_tilde", "vartheta_c",  "delta"};
  EXPECT_EQ(c.signal_names(), expected);
  EXPECT_EQ(c.signal_values().size(), static_cast<std::size_t>(AftcController::kSignalCount));
  EXPECT_STREQ(c.type(), "aftc");
}

TEST(AftcController, ResetPutsEveryStateAtRest) {
  AftcParams p = AftcParams::paper();
  p.law.Theta_r_hat0 = 0.2;
  p.law.Theta_u_hat0 = 0.3;
  p.law.beta_hat0 = 0.05;
  AftcController c(context(), p);
  const Measurement m{0.0, 3.0, 12.0, 1.0, 0.8, 0.1, 0.05};
  c.reset(m);
  const AftcState& s = c.state();
  EXPECT_DOUBLE_EQ(s.guidance.theta, initial_theta(context().path, 3.0, 12.0));
  EXPECT_EQ(s.guidance.beta_hat, 0.05);
  EXPECT_EQ(s.td3.v2, 0.0);
  EXPECT_EQ(s.td3.v3, 0.0);
  EXPECT_EQ(s.td3.v1, s.guidance.psi_d_unwrapped);  // at rest on the first psi_d
  EXPECT_EQ(s.td2.v5, 0.0);
  EXPECT_EQ(s.fcdo.p_u, 200.0 * 0.8);  // p_hat = M nu
  EXPECT_EQ(s.fcdo.p_v, 250.0 * 0.1);
  EXPECT_EQ(s.fcdo.p_r, 80.0 * 0.05);
  EXPECT_EQ(s.Theta_r_hat, 0.2);
  EXPECT_EQ(s.Theta_u_hat, 0.3);
  EXPECT_EQ(s.zeta_r, 0.0);
  EXPECT_EQ(s.zeta_u, 0.0);
  // The first update sees TD2 at rest on the vartheta it is fed, and p_tilde = 0.
  c.update(m);
  EXPECT_EQ(c.last_step().vartheta_c.value, c.last_step().vartheta);
  EXPECT_EQ(c.last_step().vartheta_c.d1, 0.0);
  EXPECT_EQ(c.last_step().fcdo.p_tilde.u, 0.0);
}

TEST(AftcController, OnThePathAtCruiseCommandsTheDampingFeedforward) {
  // psi = gamma_p, u = u_d, v = r = 0 on the path: psi_tilde = y_e = 0, delta = 1 (eq. 24 at
  // psi_e = 0, beta = beta_hat = 0), vartheta = 0, r_d = 0, and eqs. (54), (67) reduce to
  // tau_r = -m33 f_r = 0, tau_u = -m11 f_u = d11 u_d.
  AftcController c(context(), AftcParams::paper());
  const Measurement m{0.0, 30.0, 30.0, kLine, 1.0, 0.0, 0.0};
  c.reset(m);
  const Wrench w = c.update(m);
  EXPECT_NEAR(w.tau_u, 70.0, 1e-9);
  EXPECT_NEAR(w.tau_r, 0.0, 1e-9);
  EXPECT_NEAR(c.last_step().delta, 1.0, 1e-12);
  EXPECT_NEAR(c.last_step().psi_tilde, 0.0, 1e-12);
  EXPECT_NEAR(c.guidance().y_e, 0.0, 1e-12);
  EXPECT_NEAR(c.guidance().psi_d, kLine, 1e-12);
}

TEST(AftcController, CommandIsEqs54And67AsPrinted) {
  // After a saturated transient (TD, Theta_hat, zeta, FCDO all non-trivial), the command equals
  // the laws written out as in the paper (with the errata), term by term.
  AftcParams params = AftcParams::paper();
  params.law.beta_source = BetaSource::measured;
  ControllerContext ctx = context();
  ctx.limits = {-50.0, 50.0, -20.0, 20.0};  // tight: Delta_tau != 0
  AftcController c(ctx, params);
  const AftcLawConfig& p = c.config().law;
  PlantTruth truth;
  truth.limits = ctx.limits;
  truth.deviation = {0.1, 0.1, 0.1};
  truth.disturbance = *find_disturbance_preset("paper-weak");
  VesselState s{0.0, 15.0, 1.0, 0.3, 0.0, 0.0};
  c.reset(Measurement{0.0, s.x, s.y, s.psi, s.u, s.v, s.r});
  for (int k = 0; k < 300; ++k) {
    const Wrench cmd = c.update(Measurement{k * kH, s.x, s.y, s.psi, s.u, s.v, s.r});
    s = integrate_plant(truth, IntegratorMethod::rk4, 1, k * kH, s, saturate(cmd, ctx.limits), kH);
  }
  const Measurement m{3.0, s.x, s.y, s.psi, s.u, s.v, s.r};
  const Wrench w = c.update(m);
  const AftcStep& st = c.last_step();
  const AftcState& z = st.state;
  const VesselParams& M = ctx.nominal;
  const NominalAccel f = nominal_accel(M, m.u, m.v, m.r);
  const double r_tilde = m.r - (-p.k_psi * st.psi_tilde + z.td3.v2 - st.vartheta);  // (37)-(38)
  const double phi_r = std::abs(m.u * m.v) + std::abs(m.r);
  const double tau_rc = -p.k_r * r_tilde - M.m33 * p.k_psi * (m.r - z.td3.v2) + M.m33 * z.td3.v3 -
                        M.m33 * z.td2.v5 - st.fcdo.d_hat.r - M.m33 * f.f_r -
                        M.m33 * p.c_r * z.Theta_r_hat * phi_r * phi_r * r_tilde - st.psi_tilde +
                        M.m33 * p.k_zeta_r * z.zeta_r;  // eq. (54), errata
  const double u_tilde = m.u - ctx.u_d;
  const double phi_u = std::abs(m.v * m.r) + std::abs(m.u);
  const double tau_uc = -p.k_u * u_tilde - M.m11 * f.f_u - st.fcdo.d_hat.u -
                        M.m11 * p.c_u * z.Theta_u_hat * phi_u * phi_u * u_tilde +
                        M.m11 * p.k_zeta_u * z.zeta_u;  // eq. (67)
  EXPECT_NEAR(w.tau_r, tau_rc, 1e-9 * (1.0 + std::abs(tau_rc)));
  EXPECT_NEAR(w.tau_u, tau_uc, 1e-9 * (1.0 + std::abs(tau_uc)));
  EXPECT_NE(z.zeta_r, 0.0);
  EXPECT_GT(z.Theta_r_hat, 0.0);
  EXPECT_EQ(st.beta, std::atan2(m.v, m.u));
  // Delta_tau with the controller's own limits, and the states advanced with it.
  const Wrench sat = saturate(w, ctx.limits);
  EXPECT_EQ(st.delta_tau.tau_u, sat.tau_u - w.tau_u);
  EXPECT_EQ(st.delta_tau.tau_r, sat.tau_r - w.tau_r);
  const double eps = p.eps_r, k0 = p.k_zeta_r0, k1 = p.k_zeta_r1;
  EXPECT_NEAR(
      c.state().zeta_r,
      z.zeta_r + kH * (-k1 * z.zeta_r - k0 * smooth_sqrt_sign(z.zeta_r, eps) + st.delta_tau.tau_r),
      1e-12 * (1.0 + std::abs(z.zeta_r)));  // eq. (52)
  EXPECT_NEAR(
      c.state().Theta_r_hat,
      z.Theta_r_hat + kH * (p.c_r * phi_r * phi_r * r_tilde * r_tilde - p.sigma_r * z.Theta_r_hat),
      1e-12 * (1.0 + z.Theta_r_hat));  // eq. (51)
  EXPECT_NEAR(
      c.state().Theta_u_hat,
      z.Theta_u_hat + kH * (p.c_u * phi_u * phi_u * u_tilde * u_tilde - p.sigma_u * z.Theta_u_hat),
      1e-12 * (1.0 + z.Theta_u_hat));  // eq. (64), errata: u_tilde^2
}

TEST(AftcController, FiniteForRandomAndExtremeMeasurements) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  const Path paths[] = {StraightLine{0.0, 0.0, kLine}, SineCurve{}, CirclePath{}};
  // Plausible (1), far and fast (1e2, 1e3), absurd (1e6, 1e12).
  const double scales[] = {1.0, 1e2, 1e3, 1e6, 1e12};
  long faults = 0, plausible_faults = 0;
  for (const Path& path : paths)
    for (const std::string diff : {"td", "first_order"})
      for (int trial = 0; trial < 50; ++trial) {
        ControllerContext ctx = context();
        ctx.path = path;
        AftcParams p = AftcParams::paper();
        p.law.differentiator = parse_differentiator(diff);
        p.law.beta_source = trial % 2 ? BetaSource::measured : BetaSource::estimate;
        AftcController c(ctx, p);
        const double sc = scales[trial % 5];
        c.reset(Measurement{0.0, 100 * sc * sym(rng), 100 * sc * sym(rng), kPi * sym(rng),
                            sc * sym(rng), sc * sym(rng), sc * sym(rng)});
        for (int k = 0; k < 50; ++k) {
          const Measurement m{k * kH,        100 * sc * sym(rng), 100 * sc * sym(rng),
                              10 * sym(rng), 2 * sc * sym(rng),   sc * sym(rng),
                              sc * sym(rng)};
          const Wrench w = c.update(m);
          ASSERT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r));
          ASSERT_TRUE(all_finite(c.state()));
          for (double x : c.signal_values()) ASSERT_TRUE(std::isfinite(x));
          ASSERT_TRUE(std::isfinite(c.guidance().y_e) && std::isfinite(c.guidance().psi_d));
          faults += c.fault();
          if (sc <= 1e3) plausible_faults += c.fault();
        }
      }
  EXPECT_EQ(plausible_faults, 0);  // the overflow guard never triggers for plausible inputs
  RecordProperty("absurd_input_faults", std::to_string(faults));
}

TEST(AftcController, NonFiniteMeasurementReturnsSafeCommandAndRaisesFault) {
  ControllerContext ctx = context();
  AftcController c(ctx, AftcParams::paper());
  const Measurement good{0.0, 1.0, 10.0, 0.2, 0.9, 0.0, 0.01};
  c.reset(good);
  c.update(good);
  const AftcState before = c.state();
  for (int field = 0; field < 7; ++field)
    for (double bad : {NAN, INFINITY, -INFINITY}) {
      Measurement m = good;
      double* f[] = {&m.t, &m.x, &m.y, &m.psi, &m.u, &m.v, &m.r};
      *f[field] = bad;
      const Wrench w = c.update(m);
      EXPECT_TRUE(c.fault());
      EXPECT_EQ(w.tau_u, 0.0);  // safe command: zero, inside the symmetric limits
      EXPECT_EQ(w.tau_r, 0.0);
      EXPECT_TRUE(same(c.state(), before)) << "field " << field;
    }
  c.update(good);
  EXPECT_FALSE(c.fault());
  // Asymmetric limits that exclude 0: the limit nearest to 0.
  ctx.limits = {10.0, 400.0, -200.0, 200.0};
  AftcController d(ctx, AftcParams::paper());
  d.reset(good);
  const Wrench w = d.update(Measurement{0.0, NAN, 0, 0, 0, 0, 0});
  EXPECT_EQ(w.tau_u, 10.0);
  // A non-finite first measurement: reset does not poison the states.
  AftcController e(context(), AftcParams::paper());
  e.reset(Measurement{0.0, NAN, 0, 0, 0, 0, 0});
  EXPECT_TRUE(e.fault());
  EXPECT_TRUE(all_finite(e.state()));
  e.update(good);
  EXPECT_FALSE(e.fault());
}

TEST(AftcController, FaultKeepsTheSideForceFilterAndTheProducedForce) {
  // The robust profile's own states (side-force filter and its frequency estimate, actuator lag)
  // are kept on a fault like the others: non-finite measurements, and a finite one that
  // overflows the law (u = 1.7e308: the states are restored), leave them as they were.
  AftcParams p;  // robust
  p.course_to_heading.sideslip_compensation = SideslipCompensation::model;
  p.side_force.side_force_filter_time = 2.0;
  p.side_force.side_force_frequency_time = 50.0;  // on even without a zero (paper-usv's has none)
  p.actuator_lag.actuator_lag = 0.1;
  AftcController c(context(), p);
  const Measurement good{0.0, 1.0, 10.0, 0.2, 0.9, 0.05, 0.01};
  c.reset(good);
  for (int k = 0; k < 20; ++k)
    c.update(Measurement{k * kH, 1.0 + k * kH, 10.0, 0.2, 0.9, 0.05, 0.01});
  ASSERT_FALSE(c.fault());
  const AftcState before = c.state();
  ASSERT_TRUE(before.units.side_force.filter.started);
  ASSERT_NE(before.units.side_force.filter.y1,
            0.0);  // both states in play, so the check means something
  ASSERT_NE(before.units.actuator_lag.produced.tau_u, 0.0);
  ASSERT_NE(before.units.side_force.frequency.power[1], 0.0);
  for (const Measurement& bad : {Measurement{0.3, NAN, 10.0, 0.2, 0.9, 0.05, 0.01},
                                 Measurement{0.3, 1.2, 10.0, 0.2, 0.9, 0.05, INFINITY},
                                 Measurement{0.3, 1.2, 10.0, 0.2, 1.7e308, 0.05, 0.01}}) {
    c.update(bad);
    EXPECT_TRUE(c.fault());
    EXPECT_TRUE(same(c.state(), before));
    EXPECT_TRUE(all_finite(c.state()));
  }
  c.update(Measurement{0.3, 1.2, 10.0, 0.2, 0.9, 0.05, 0.01});
  EXPECT_FALSE(c.fault());
}

TEST(AftcController, ResetOfAUsedRobustControllerIsAFreshOne) {
  // Every robust state (side-force filter, its frequency estimate and level, the actuator lag)
  // goes back to its start on reset(): a used controller then runs as a fresh one, bit for bit.
  AftcParams p;  // robust
  p.course_to_heading.sideslip_compensation = SideslipCompensation::model;
  p.side_force.side_force_filter_time = 2.0;
  p.side_force.side_force_frequency_time = 50.0;
  p.actuator_lag.actuator_lag = 0.1;
  AftcController used(context(), p), fresh(context(), p);
  const Measurement m0{0.0, 1.0, 10.0, 0.2, 0.9, 0.05, 0.01};
  used.reset(m0);
  for (int k = 0; k < 50; ++k)
    used.update(Measurement{k * kH, 1.0 + k * kH, 10.0 - 0.01 * k, 0.2, 0.9, 0.05, 0.01});
  ASSERT_NE(used.state().units.side_force.frequency.power[1], 0.0);
  used.reset(m0);
  fresh.reset(m0);
  EXPECT_TRUE(same(used.state(), fresh.state()));
  for (int k = 0; k < 50; ++k) {
    const Measurement m{k * kH, 1.0 + k * kH, 10.0 - 0.02 * k, 0.2, 0.9, 0.05, 0.01};
    const Wrench a = used.update(m), b = fresh.update(m);
    ASSERT_EQ(a.tau_u, b.tau_u);
    ASSERT_EQ(a.tau_r, b.tau_r);
  }
}

TEST(AftcController, AblationsSwitchTheirParts) {
  const Measurement m0{0.0, 0.0, 10.0, 0.0, 0.5, 0.05, 0.02};
  auto run = [&](AftcParams p) {
    ControllerContext ctx = context();
    ctx.limits = {-50.0, 50.0, -20.0, 20.0};
    auto c = std::make_unique<AftcController>(ctx, p);
    c->reset(m0);
    for (int k = 0; k < 200; ++k)
      c->update(Measurement{k * kH, 0.01 * k, 10.0, 0.001 * k, 0.5, 0.05 + 0.001 * k, 0.02});
    return c;
  };
  AftcParams p = AftcParams::paper();
  p.law.use_fcdo = false;
  auto a = run(p);
  EXPECT_EQ(a->signal_values()[AftcController::kDuHat], 0.0);
  EXPECT_EQ(a->signal_values()[AftcController::kDrHat], 0.0);
  p = AftcParams::paper();
  p.law.use_nn = false;
  p.law.Theta_r_hat0 = 1.0;  // frozen at 0 regardless
  auto b = run(p);
  EXPECT_EQ(b->state().Theta_r_hat, 0.0);
  EXPECT_EQ(b->state().Theta_u_hat, 0.0);
  p = AftcParams::paper();
  p.law.differentiator = Differentiator::first_order;
  auto c = run(p);
  EXPECT_EQ(c->state().td3.v2, 0.0);  // the TDs are not run
  EXPECT_NE(c->state().psi_filter.x2, 0.0);
  p = AftcParams::paper();
  p.law.finite_time_aux = false;
  auto d = run(p);
  const AftcStep& st = d->last_step();
  EXPECT_NEAR(
      d->state().zeta_u,
      st.state.zeta_u + kH * (-d->config().law.k_zeta_u1 * st.state.zeta_u + st.delta_tau.tau_u),
      1e-12 * (1.0 + std::abs(st.state.zeta_u)));  // linear: k_zeta0 dropped
  auto e = run(AftcParams::paper());
  EXPECT_GT(e->state().Theta_r_hat, 0.0);
  EXPECT_NE(e->signal_values()[AftcController::kDuHat], 0.0);
}

// ------------------------------------------------------------------ Lyapunov function (88)

TEST(AftcLyapunov, ZeroAtTheEquilibriumAndNaNForAnotherController) {
  // On the path at cruise, zero deviation (Theta = 0 = Theta_hat), p_tilde = 0, zeta = 0,
  // r_d = 0, beta = beta_hat = 0: every term of eq. (88) vanishes.
  AftcController c(context(), AftcParams::paper());
  const Measurement m{0.0, 30.0, 30.0, kLine, 1.0, 0.0, 0.0};
  c.reset(m);
  c.update(m);
  AftcLyapunovMonitor mon(c);
  PlantTruth truth;
  const VesselState s{30.0, 30.0, kLine, 1.0, 0.0, 0.0};
  EXPECT_NEAR(mon.evaluate(0.0, s, c, truth), 0.0, 1e-20);
  // With a true deviation the Theta_tilde terms appear: m33 Theta_r^2/2 + m11 Theta_u^2/2.
  truth.deviation = {0.1, 0.0, 0.1};
  const double Tr = 0.1 * 50.0 / 80.0, Tu = 0.1 * 250.0 / 200.0;
  EXPECT_NEAR(mon.evaluate(0.0, s, c, truth), 0.5 * 80.0 * Tr * Tr + 0.5 * 200.0 * Tu * Tu, 1e-12);
  EXPECT_STREQ(mon.column_name(), "lyapunov_V");
  AftcController other(context(), AftcParams::paper());
  EXPECT_TRUE(std::isnan(mon.evaluate(0.0, s, other, truth)));
}

// ------------------------------------------------------------------ closed loop

TEST(AftcClosedLoop, StraightLineWeakDisturbanceConverges) {
  const RunOut out = smoke(AftcParams::paper());
  const RunResult& r = out.result;
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  EXPECT_EQ(r.fault_periods, 0);
  const Metrics& mt = r.metrics;
  std::printf(
      "AFTC straight/paper-weak/10%%: iea_xe %.3f iea_ye %.2f rms_ye_tail %.4f max_ye_tail %.4f "
      "settle_ye %.2f s overshoot %.3f sat_u %.4f sat_r %.4f tv_u %.0f tv_r %.0f\n",
      mt.iea_xe, mt.iea_ye, mt.rms_ye_tail, mt.max_abs_ye_tail, mt.settling_time_ye.value_or(-1),
      mt.overshoot_ye, mt.saturated_fraction_tau_u, mt.saturated_fraction_tau_r, mt.tv_tau_u,
      mt.tv_tau_r);
  std::printf("  V: initial %.1f max %.1f final %.1f (V_g %.2e V_p %.2e V_ra %.1f V_ua %.2f)\n",
              r.monitor->initial, r.monitor->max, r.monitor->final, out.last.V_g, out.last.V_p,
              out.last.V_ra, out.last.V_ua);
  // Tail over the last 40 s: the IALOS steady-state offset Delta beta / (1 + U Delta) with the
  // sway the disturbance causes (|b_v| / d22 = 0.01 m/s) is ~ 1 cm.
  EXPECT_LT(mt.rms_ye_tail, 0.02);
  EXPECT_LT(mt.max_abs_ye_tail, 0.03);
  ASSERT_TRUE(mt.settling_time_ye.has_value());
  EXPECT_LT(*mt.settling_time_ye, 60.0);
  EXPECT_GT(mt.saturated_fraction_tau_r, 0.0);  // saturation is active in the transient
  // Lyapunov function (88): finite, and its path-error part has collapsed. What remains is the
  // Theta_tilde terms: Theta_hat leaks at sigma = 0.001 1/s only (UUB, not convergence).
  ASSERT_TRUE(r.monitor->finite);
  EXPECT_LT(out.last.V_g, 1e-3 * out.first.V_g);
  EXPECT_LT(r.monitor->final, r.monitor->max);
}

TEST(AftcClosedLoop, AblationsAndOptionsStayBounded) {
  struct Case {
    const char* name;
    AftcParams p = AftcParams::paper();
  };
  std::vector<Case> cases;
  auto add = [&](const char* n, auto edit) {
    AftcParams p = AftcParams::paper();
    edit(p);
    cases.push_back({n, p});
  };
  add("no_fcdo", [](AftcParams& p) { p.law.use_fcdo = false; });
  add("no_nn", [](AftcParams& p) { p.law.use_nn = false; });
  add("linear_aux", [](AftcParams& p) { p.law.finite_time_aux = false; });
  add("first_order", [](AftcParams& p) { p.law.differentiator = Differentiator::first_order; });
  add("beta_measured", [](AftcParams& p) { p.law.beta_source = BetaSource::measured; });
  add("boundary_layer", [](AftcParams& p) { p.law.fcdo.boundary_layer = 0.5; });
  for (const Case& cs : cases) {
    const RunOut out = smoke(cs.p);
    ASSERT_EQ(out.result.status, RunStatus::ok) << cs.name << ": " << out.result.reason;
    EXPECT_LT(out.result.metrics.rms_ye_tail, 0.05) << cs.name;
    std::printf("  %-15s iea_ye %.2f rms_ye_tail %.4f tv_u %.0f tv_r %.0f\n", cs.name,
                out.result.metrics.iea_ye, out.result.metrics.rms_ye_tail,
                out.result.metrics.tv_tau_u, out.result.metrics.tv_tau_r);
  }
}

TEST(AftcCommandFilter, FirstOrderStepFromTheHoldingForceOnlyWithNoisyMeasurements) {
  // tau_f(k) = hold + (1 - a^k) (cmd - hold), a = exp(-h / T_f), for a command held constant.
  const double h = 0.01, T = 0.2;
  CommandFilter f({T}, h);
  ASSERT_TRUE(f.on());
  const Wrench hold{10.0, -2.0}, cmd{50.0, 6.0};
  f.reset(hold);
  const double a = std::exp(-h / T);
  for (int k = 1; k <= 100; ++k) {
    Wrench c = cmd;
    f.smooth(c);
    EXPECT_NEAR(c.tau_u, hold.tau_u + (1.0 - std::pow(a, k)) * (cmd.tau_u - hold.tau_u), 1e-9);
    EXPECT_NEAR(c.tau_r, hold.tau_r + (1.0 - std::pow(a, k)) * (cmd.tau_r - hold.tau_r), 1e-9);
    EXPECT_EQ(c.tau_u, f.state().filtered.tau_u);
  }
  EXPECT_FALSE(CommandFilter({0.0}, h).on());
  // The rule: two control periods in the robust profile where the measurements are noisy, else
  // off; off in the paper profile; a value given wins.
  const ControllerContext ctx = context();
  ControllerContext noisy = context(0.02);
  noisy.measurement_noise.heading = 0.0035;
  EXPECT_EQ(resolve_aftc_params(AftcParams{}, ctx).command_filter.time_constant, 0.0);
  EXPECT_EQ(resolve_aftc_params(AftcParams{}, noisy).command_filter.time_constant, 0.04);
  EXPECT_EQ(resolve_aftc_params(AftcParams::paper(), ctx).command_filter.time_constant, 0.0);
  EXPECT_EQ(resolve_aftc_params(AftcParams::paper(), noisy).command_filter.time_constant, 0.0);
  AftcParams given;
  given.command_filter.command_filter = 0.3;
  EXPECT_EQ(resolve_aftc_params(given, ctx).command_filter.time_constant, 0.3);
  EXPECT_EQ(resolve_aftc_params(given, noisy).command_filter.time_constant, 0.3);
  // At the Nyquist frequency the filter passes a / (2 - a) of a command alternating each period:
  // a quarter at T_f = 2 h (a = 1 - exp(-1/2)).
  CommandFilter jitter({CommandFilter::kNoisyPeriods * h}, h);
  jitter.reset({0.0, 0.0});
  Wrench c{};
  for (int k = 0; k < 400; ++k) {
    c = {0.0, k % 2 == 0 ? 1.0 : -1.0};
    jitter.smooth(c);
  }
  const double an = 1.0 - std::exp(-0.5);
  EXPECT_NEAR(std::abs(c.tau_r), an / (2.0 - an), 1e-12);
  EXPECT_NEAR(an / (2.0 - an), 0.245, 5e-4);
}

TEST(AftcCourseToHeading, TheMeasuredSideslipIsFilteredTwiceAsLongWithNoisyMeasurements) {
  // The measured sideslip's low pass: 0.1 Delta / u_d with exact measurements, 0.2 Delta / u_d
  // with noisy ones (the corner of the model's compensation); the paper profile: off.
  AftcParams p;  // robust
  p.course_to_heading.sideslip_compensation = SideslipCompensation::on;
  ControllerContext exact = context(), noisy = context();
  noisy.measurement_noise.velocity = 0.05;
  const AftcConfig e = resolve_aftc_params(p, exact), n = resolve_aftc_params(p, noisy);
  ASSERT_EQ(e.course_to_heading.mode, CourseToHeading::Mode::measured);
  ASSERT_EQ(n.course_to_heading.mode, CourseToHeading::Mode::measured);
  ASSERT_EQ(e.law.Delta, n.law.Delta);
  EXPECT_NEAR(e.course_to_heading.filter_time, 0.1 * e.law.Delta / exact.u_d, 1e-12);
  EXPECT_NEAR(n.course_to_heading.filter_time, 0.2 * n.law.Delta / noisy.u_d, 1e-12);
  p.course_to_heading.sideslip_filter_time = 0.7;
  EXPECT_EQ(resolve_aftc_params(p, noisy).course_to_heading.filter_time, 0.7);
  EXPECT_EQ(resolve_aftc_params(AftcParams::paper(), noisy).course_to_heading.filter_time, 0.0);
}

TEST(AftcCommandFilter, TheControllerReturnsTheFilteredCommand) {
  // The same controller with and without the filter from the same measurements: the filtered
  // one returns its filter's state, which differs from the unfiltered command.
  AftcParams p;  // robust
  AftcParams pf = p;
  pf.command_filter.command_filter = 0.5;
  AftcController plain(context(), p), filtered(context(), pf);
  const Measurement m0{0.0, 1.0, 10.0, 0.2, 0.9, 0.05, 0.01};
  plain.reset(m0);
  filtered.reset(m0);
  for (int k = 1; k <= 10; ++k) {
    const Measurement m{k * kH, 1.0 + 0.9 * k * kH, 10.0, 0.2, 0.9, 0.05, 0.01};
    const Wrench raw = plain.update(m);
    const Wrench smooth = filtered.update(m);
    EXPECT_EQ(smooth.tau_u, filtered.state().units.command_filter.filtered.tau_u);
    EXPECT_EQ(smooth.tau_r, filtered.state().units.command_filter.filtered.tau_r);
    EXPECT_NE(raw.tau_u, smooth.tau_u);
  }
}

TEST(AftcNoiseFilter, FirstOrderStepFromRestOnlyWithNoisyMeasurements) {
  // x_f(k) = (1 - a^k) x for an input x held from rest, a = exp(-h / T_n).
  const double h = 0.01, T = 0.5;
  NoiseFilter f({T}, h);
  ASSERT_TRUE(f.on());
  f.reset();
  const double a = std::exp(-h / T);
  for (int k = 1; k <= 200; ++k) {
    BodyForce d{30.0, -7.0, 4.0};
    double psi2 = 0.02;
    f.smooth(d, psi2);
    const double g = 1.0 - std::pow(a, k);
    EXPECT_NEAR(d.u, g * 30.0, 1e-9);
    EXPECT_EQ(d.v, -7.0);  // sway: not a term of eqs. (54), (67)
    EXPECT_NEAR(d.r, g * 4.0, 1e-9);
    EXPECT_NEAR(psi2, g * 0.02, 1e-12);
  }
  EXPECT_FALSE(NoiseFilter({0.0}, h).on());
  // The rule: on in the robust profile where the measurements are noisy, else off.
  ControllerContext exact = context(), noisy = context();
  noisy.measurement_noise.velocity = 0.05;
  EXPECT_EQ(resolve_aftc_params(AftcParams{}, exact).noise_filter.time_constant, 0.0);
  EXPECT_EQ(resolve_aftc_params(AftcParams{}, noisy).noise_filter.time_constant,
            NoiseFilter::kNoisyTimeConstant);
  EXPECT_EQ(resolve_aftc_params(AftcParams::paper(), noisy).noise_filter.time_constant, 0.0);
  AftcParams given;
  given.noise_filter.noise_filter = 0.2;
  EXPECT_EQ(resolve_aftc_params(given, exact).noise_filter.time_constant, 0.2);
}

TEST(AftcNoiseFilter, TheLawsUseTheFilteredObserverEstimate) {
  // Robust AFTC with noisy measurements in its context: the unit's state is the first-order
  // filter of the FCDO's own (unfiltered) estimate d_hat of every period, from rest.
  ControllerContext ctx = context();
  ctx.measurement_noise = {1.0, 0.013, 0.05, 0.005};
  AftcController c(ctx, AftcParams{});
  ASSERT_TRUE(c.units().noise_filter().on());
  const double a = 1.0 - std::exp(-kH / NoiseFilter::kNoisyTimeConstant);
  const Measurement m0{0.0, 1.0, 10.0, 0.2, 0.9, 0.05, 0.01};
  c.reset(m0);
  double d_u = 0.0, d_r = 0.0, psi2 = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const double wobble = 0.02 * std::sin(0.7 * k);  // a noisy velocity
    const Measurement m{k * kH, 1.0 + 0.9 * k * kH, 10.0, 0.2, 0.9 + wobble, 0.05, 0.01 + wobble};
    c.update(m);
    const AftcStep& st = c.last_step();
    d_u += a * (st.fcdo.d_hat.u - d_u);
    d_r += a * (st.fcdo.d_hat.r - d_r);
    psi2 += a * (st.psi_dc.d2 - psi2);
    const NoiseFilter::State& s = c.state().units.noise_filter;
    EXPECT_NEAR(s.d_u, d_u, 1e-9 * (1.0 + std::abs(d_u)));
    EXPECT_NEAR(s.d_r, d_r, 1e-9 * (1.0 + std::abs(d_r)));
    EXPECT_NEAR(s.psi_dc_ddot, psi2, 1e-12 * (1.0 + std::abs(psi2)));
  }
  EXPECT_GT(std::abs(d_u), 0.0);  // the observer did estimate something
}

TEST(ControllerContextNoise, ANegativeOrNonFiniteNoiseFigureIsAContextProblem) {
  ControllerContext ctx = context();
  EXPECT_EQ(context_problem(ctx), "");
  ctx.measurement_noise.yaw_rate = -0.01;
  EXPECT_NE(context_problem(ctx).find("context.measurement_noise.yaw_rate"), std::string::npos);
  ctx.measurement_noise.yaw_rate = std::nan("");
  EXPECT_NE(context_problem(ctx).find("context.measurement_noise.yaw_rate"), std::string::npos);
}
