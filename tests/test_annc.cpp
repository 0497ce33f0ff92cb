// Tests of the ANNC comparison controller (docs/annc.md, equations (A1)-(A19)).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "coxswain/control/annc.hpp"
#include "coxswain/sim/closed_loop.hpp"

using namespace coxswain;

namespace {

constexpr double kDeg45 = 0.7853981633974483;
constexpr double kDeg60 = 1.0471975511965976;

ControllerContext straight_context(double heading = kDeg45) {
  ControllerContext ctx;
  ctx.path = StraightLine{0, 0, heading};
  return ctx;
}

/// A measurement on the 45-degree line at arc length s, aligned with it, at speed u_d.
Measurement on_path(double t, double s, double u = 1.0) {
  return {t, s * std::cos(kDeg45), s * std::sin(kDeg45), kDeg45, u, 0.0, 0.0};
}

double norm(const AnncRbfBasis::Vector& a) {
  double s = 0.0;
  for (double x : a) s += x * x;
  return std::sqrt(s);
}

}  // namespace

// ---- Parameters ---------------------------------------------------------------------------------

TEST(AnncParams, DefaultsAreValid) {
  EXPECT_NO_THROW(AnncParams{}.validate());
}

TEST(AnncParams, InvalidFieldIsNamed) {
  auto message = [](auto mutate) {
    AnncParams p;
    mutate(p);
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message([](AnncParams& p) { p.k_psi = -1.0; }).find("annc.k_psi"), std::string::npos);
  EXPECT_NE(message([](AnncParams& p) { p.T_r = 0.0; }).find("annc.T_r"), std::string::npos);
  EXPECT_NE(message([](AnncParams& p) { p.gamma_u = NAN; }).find("annc.gamma_u"),
            std::string::npos);
  EXPECT_NE(message([](AnncParams& p) { p.beta_max = 2.0; }).find("annc.beta_max"),
            std::string::npos);
}

TEST(AnncParams, ConstructorChecksAgainstControlPeriod) {
  ControllerContext ctx = straight_context();
  ctx.control_period = 0.05;
  AnncParams p;  // T_psi = T_r = 0.02 < h
  EXPECT_THROW(AnncController(ctx, p), std::invalid_argument);
  p.T_psi = p.T_r = 0.05;
  EXPECT_NO_THROW(AnncController(ctx, p));
}

// ---- RBF basis (A9)-(A10)
// -------------------------------------------------------------------------

TEST(AnncRbf, BasisValuesInUnitIntervalAndOneAtCentres) {
  const AnncParams p;
  const AnncRbfBasis b(p.rbf_u_span, p.rbf_v_span, p.rbf_r_span, p.rbf_width);
  AnncRbfBasis::Vector s{};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(-1.5, 1.5);  // up to 1.5 x the envelope
  for (int k = 0; k < 2000; ++k) {
    const double u = uni(rng) * p.rbf_u_span, v = uni(rng) * p.rbf_v_span,
                 r = uni(rng) * p.rbf_r_span;
    b.evaluate(u, v, r, s);
    for (double x : s) {
      ASSERT_GT(x, 0.0);  // no underflow: exponent >= -3 * 6^2 at 1.5 x the envelope
      ASSERT_LE(x, 1.0);
    }
  }
  for (std::size_t n : {std::size_t{0}, AnncRbfBasis::kNodes / 2, AnncRbfBasis::kNodes - 1}) {
    const auto c = b.centre(n);
    b.evaluate(c[0], c[1], c[2], s);
    EXPECT_EQ(s[n], 1.0);
    for (std::size_t m = 0; m < s.size(); ++m)
      if (m != n) {
        EXPECT_LT(s[m], 1.0);
      }
  }
  // The grid spans the envelope: corner nodes sit on its corners.
  EXPECT_DOUBLE_EQ(b.centre(0)[0], -p.rbf_u_span);
  EXPECT_DOUBLE_EQ(b.centre(AnncRbfBasis::kNodes - 1)[2], p.rbf_r_span);
}

// ---- Single updates -----------------------------------------------------------------------------

TEST(AnncController, OnPathEquilibriumGivesNominalFeedforward) {
  ControllerContext ctx = straight_context();
  AnncController c(ctx, AnncParams{});
  const Measurement m = on_path(0.0, 5.0);
  c.reset(m);
  const Wrench w = c.update(m);
  // (A15) at u = u_d, v = r = 0: tau_u = -m11 f_u = d11 u_d; (A14): every term vanishes.
  EXPECT_NEAR(w.tau_u, ctx.nominal.d11 * ctx.u_d, 1e-9);
  EXPECT_NEAR(w.tau_r, 0.0, 1e-9);
  EXPECT_NEAR(c.guidance().y_e, 0.0, 1e-9);
  EXPECT_NEAR(c.guidance().psi_d, kDeg45, 1e-9);
  EXPECT_FALSE(c.fault());
  EXPECT_EQ(c.signal_names().size(), static_cast<std::size_t>(AnncController::kSignalCount));
}

// After reset(m), the first update(m) has W = 0, zeta = 0 and r_d_dot = 0 (the filters start on
// their inputs), so (A14)-(A15) reduce to a closed form bounded by the envelope of the measurement.
TEST(AnncController, FirstUpdateMatchesClosedFormAndIsBounded) {
  ControllerContext ctx = straight_context();
  const AnncParams p;
  const VesselParams& n = ctx.nominal;
  AnncController c(ctx, p);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pos(-100, 100), ang(-kPi, kPi), uu(-2, 2), vv(-1, 1),
      rr(-1, 1);
  // Envelope bounds of |f_u|, |f_r| (eq. 5) for |u| <= 2, |v| <= 1, |r| <= 1.
  const double fu_max = (n.m22 * 1 * 1 + n.d11 * 2) / n.m11;
  const double fr_max = (std::abs(n.m11 - n.m22) * 2 * 1 + n.d33 * 1) / n.m33;
  for (int k = 0; k < 2000; ++k) {
    const Measurement m{0.0, pos(rng), pos(rng), ang(rng), uu(rng), vv(rng), rr(rng)};
    c.reset(m);
    const Wrench w = c.update(m);
    ASSERT_FALSE(c.fault());
    const double z1 = wrap_to_pi(m.psi - c.guidance().psi_d);
    const NominalAccel f = nominal_accel(n, m.u, m.v, m.r);
    const double tau_r = -p.k_r * (m.r + p.k_psi * z1) - z1 - n.m33 * f.f_r;
    const double tau_u = -p.k_u * (m.u - ctx.u_d) - n.m11 * f.f_u;
    ASSERT_NEAR(w.tau_r, tau_r, 1e-9 * (1 + std::abs(tau_r)));
    ASSERT_NEAR(w.tau_u, tau_u, 1e-9 * (1 + std::abs(tau_u)));
    ASSERT_LE(std::abs(w.tau_r), p.k_r * (1 + p.k_psi * kPi) + kPi + n.m33 * fr_max);
    ASSERT_LE(std::abs(w.tau_u), p.k_u * (2 + ctx.u_d) + n.m11 * fu_max);
  }
}

// Random and extreme measurement sequences: the command is always finite; where the law itself
// would overflow (|values| ~ 1e200) the controller raises fault() and returns the safe command.
TEST(AnncController, RandomAndExtremeSequencesGiveFiniteCommands) {
  for (const Path& path : {Path{StraightLine{0, 0, kDeg45}}, Path{SineCurve{20, 20}}}) {
    ControllerContext ctx;
    ctx.path = path;
    AnncController c(ctx, AnncParams{});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> unit(-1, 1), expo(-3, 200);
    c.reset(Measurement{});
    long faults = 0, in_envelope_faults = 0;
    for (int k = 0; k < 20000; ++k) {
      Measurement m;
      m.t = 0.01 * k;
      const bool extreme = k % 2 == 1;
      auto draw = [&](double scale) {
        return extreme ? unit(rng) * std::pow(10.0, expo(rng)) : unit(rng) * scale;
      };
      m.x = draw(200);
      m.y = draw(200);
      m.psi = draw(kPi);
      m.u = draw(2);
      m.v = draw(1);
      m.r = draw(1);
      const Wrench w = c.update(m);
      ASSERT_TRUE(std::isfinite(w.tau_u) && std::isfinite(w.tau_r)) << "k = " << k;
      for (double s : c.signal_values()) ASSERT_TRUE(std::isfinite(s));
      if (c.fault()) {
        ++faults;
        in_envelope_faults += !extreme;
        EXPECT_EQ(w.tau_u, 0.0);
        EXPECT_EQ(w.tau_r, 0.0);
      }
    }
    EXPECT_EQ(in_envelope_faults, 0);
    EXPECT_GT(faults, 0);  // the overflow guard was exercised
  }
}

// The networks' one pass per period (AnncController::network_pass) against (A10), (A12)-(A13)
// written out: over a run of random in-envelope measurements, each period's nn = W^T S, the
// weights' norms and the stepped weights, from the weights held before the period.
TEST(AnncController, NetworkPassEqualsTheAdaptiveLawsTermByTerm) {
  ControllerContext ctx = straight_context();
  const AnncParams p;
  AnncController c(ctx, p);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-20, 20), ang(-kPi, kPi), uu(-2, 2), vv(-1, 1),
      rr(-1, 1);
  c.reset(on_path(0.0, 0.0));
  AnncRbfBasis::Vector s{};
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const Measurement m{0.01 * k, pos(rng), pos(rng), ang(rng), uu(rng), vv(rng), rr(rng)};
    const AnncController::State before = c.state();
    const double z2 = m.r - c.alpha_f(), z_u = m.u - ctx.u_d;  // (A8), (A11): r_d = alpha_f
    c.update(m);
    ASSERT_FALSE(c.fault());
    c.basis().evaluate(m.u, m.v, m.r, s);
    double nn_u = 0.0, nn_r = 0.0;
    for (std::size_t i = 0; i < AnncRbfBasis::kNodes; ++i) {
      nn_u += before.W_u[i] * s[i];
      nn_r += before.W_r[i] * s[i];
      const double wu = before.W_u[i] + 0.01 * (p.gamma_u * s[i] * z_u - p.sigma_u * before.W_u[i]);
      const double wr = before.W_r[i] + 0.01 * (p.gamma_r * s[i] * z2 - p.sigma_r * before.W_r[i]);
      worst = std::max({worst, std::abs(c.state().W_u[i] - wu) / (1 + std::abs(wu)),
                        std::abs(c.state().W_r[i] - wr) / (1 + std::abs(wr))});
    }
    const auto sig = c.signal_values();
    ASSERT_NEAR(sig[AnncController::kNnU], nn_u, 1e-12 * (1 + std::abs(nn_u)));
    ASSERT_NEAR(sig[AnncController::kNnR], nn_r, 1e-12 * (1 + std::abs(nn_r)));
    ASSERT_NEAR(sig[AnncController::kWuNorm], norm(before.W_u), 1e-12 * (1 + norm(before.W_u)));
    ASSERT_NEAR(sig[AnncController::kWrNorm], norm(before.W_r), 1e-12 * (1 + norm(before.W_r)));
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_GT(norm(c.state().W_u), 1.0);  // the weights did move: the comparison is not of zeros
}

// The weight step's finiteness is judged by a bound (network_pass): a step that does overflow is
// refused (gamma_u = 1e308 at u = -1, a node's centre: gamma S z_u = -2e308), and so,
// conservatively, is one past the bound that would still be finite (u = 1e300: every S is 0
// there and the step only leaks, but h gamma_u |z_u| = 3e300 > 1e300). Both: fault, the safe
// command, no weight touched; the next good period runs.
TEST(AnncController, WeightStepPastTheFiniteBoundIsRefused) {
  for (const bool overflowing : {true, false}) {
    ControllerContext ctx = straight_context();
    AnncParams p;
    if (overflowing) p.gamma_u = 1e308;
    AnncController c(ctx, p);
    const Measurement good = on_path(0.0, 5.0, ctx.u_d);  // z_u = 0: the weights only leak
    c.reset(good);
    for (int k = 0; k < 10; ++k) c.update(on_path(0.01 * k, 5.0, ctx.u_d));
    ASSERT_FALSE(c.fault());
    const AnncController::State before = c.state();
    Measurement bad = good;
    bad.u = overflowing ? -1.0 : 1e300;
    const Wrench w = c.update(bad);
    EXPECT_TRUE(c.fault()) << overflowing;
    EXPECT_EQ(w.tau_u, 0.0);
    EXPECT_EQ(c.state().W_u, before.W_u);
    EXPECT_EQ(c.state().W_r, before.W_r);
    c.update(good);
    EXPECT_FALSE(c.fault());
  }
}

TEST(AnncController, NanMeasurementGivesSafeCommandAndFault) {
  ControllerContext ctx = straight_context();
  AnncController c(ctx, AnncParams{});
  const Measurement good = on_path(0.0, 5.0, 0.5);
  c.reset(good);
  c.update(good);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int field = 0; field < 7; ++field) {
    Measurement m = good;
    double* f[7] = {&m.t, &m.x, &m.y, &m.psi, &m.u, &m.v, &m.r};
    *f[field] = field % 2 ? nan : std::numeric_limits<double>::infinity();
    const AnncController::State before = c.state();
    const double zeta_before = c.zeta_u(), alpha_before = c.alpha_f();
    const Wrench w = c.update(m);
    EXPECT_TRUE(c.fault());
    EXPECT_EQ(w.tau_u, 0.0);
    EXPECT_EQ(w.tau_r, 0.0);
    // No state touched.
    EXPECT_EQ(c.state().theta, before.theta);
    EXPECT_EQ(c.state().beta_hat, before.beta_hat);
    EXPECT_EQ(c.state().W_u, before.W_u);
    EXPECT_EQ(c.zeta_u(), zeta_before);
    EXPECT_EQ(c.alpha_f(), alpha_before);
  }
  c.update(good);
  EXPECT_FALSE(c.fault());
}

TEST(AnncController, SafeCommandRespectsAsymmetricLimits) {
  ControllerContext ctx = straight_context();
  ctx.limits = {10.0, 400.0, -200.0, 200.0};  // thrust cannot be zero
  AnncController c(ctx, AnncParams{});
  c.reset(on_path(0, 0));
  Measurement m = on_path(0, 0);
  m.u = NAN;
  const Wrench w = c.update(m);
  EXPECT_TRUE(c.fault());
  EXPECT_EQ(w.tau_u, 10.0);
  EXPECT_EQ(w.tau_r, 0.0);
}

// ---- Leakage (A12)-(A13), bound (A18) -----------------------------------------------------------

// Under persistent excitation the sigma-modification keeps ||W|| inside the ball of (A18):
// ||W_k|| <= max(||W_0||, Gamma sup_j ||S(X_j)|| |z_j| / sigma) for h sigma <= 1. Without leakage
// (sigma = 0) the same excitation with a biased error drives ||W|| past that ball.
TEST(AnncLeakage, WeightNormStaysInsideSigmaModificationBound) {
  ControllerContext ctx = straight_context();
  const double h = ctx.control_period;
  AnncParams p;
  p.gamma_u = 10.0;
  p.gamma_r = 10.0;
  p.sigma_u = 0.5;
  p.sigma_r = 0.5;
  AnncController c(ctx, p);
  AnncParams p0 = p;
  p0.sigma_u = p0.sigma_r = 0.0;
  AnncController c0(ctx, p0);
  const AnncRbfBasis& b = c.basis();
  AnncRbfBasis::Vector s{};
  double sup_u = 0.0, sup_r = 0.0;  // running sup of ||S|| |z|
  double last_bound_u = 0.0, w_u_late = 0.0;
  const int n = 4000;  // 40 s = 20 leakage time constants
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    // Biased, persistently exciting velocities; position and heading drift along the path.
    Measurement m = on_path(t, 0.8 * t);
    m.u = 1.3 + 0.5 * std::sin(1.1 * t);
    m.v = 0.4 * std::sin(0.7 * t);
    m.r = 0.3 + 0.4 * std::sin(1.3 * t);
    m.psi = kDeg45 + 0.2 * std::sin(0.9 * t);
    if (k == 0) {
      c.reset(m);
      c0.reset(m);
    }
    const double alpha_f = c.alpha_f();  // r_d used in this period
    c.update(m);
    c0.update(m);
    // The weights reported in this period are W_k; check them against the sup up to k - 1.
    const double wu = c.signal_values()[AnncController::kWuNorm];
    const double wr = c.signal_values()[AnncController::kWrNorm];
    ASSERT_LE(wu, p.gamma_u * sup_u / p.sigma_u * (1 + 1e-12) + 1e-12) << "k = " << k;
    ASSERT_LE(wr, p.gamma_r * sup_r / p.sigma_r * (1 + 1e-12) + 1e-12) << "k = " << k;
    b.evaluate(m.u, m.v, m.r, s);
    sup_u = std::max(sup_u, norm(s) * std::abs(m.u - ctx.u_d));
    sup_r = std::max(sup_r, norm(s) * std::abs(m.r - alpha_f));
    last_bound_u = p.gamma_u * sup_u / p.sigma_u;
    if (k == n) w_u_late = wu;
  }
  // The bound is not vacuous: the weights reach a sizeable part of it ...
  EXPECT_GT(w_u_late, 0.05 * last_bound_u);
  // ... and without leakage the same excitation leaves it behind.
  EXPECT_GT(c0.signal_values()[AnncController::kWuNorm], 2.0 * last_bound_u);
}

// ---- Linear auxiliary system (A16)-(A17), decay (A19) -------------------------------------------

// Charged by one saturated period, then fed the on-path equilibrium: wherever the yaw command is
// inside the limits (Delta_tau_r = 0), zeta_r obeys zeta_{k+1} = (1 - h k_zeta_r1) zeta_k exactly,
// i.e. decays exponentially at rate k_zeta_r1 (to forward Euler's O(h k^2)).
TEST(AnncAuxiliary, DecaysExponentiallyAtKZetaR1WithoutSaturation) {
  for (double k1 : {1.0, 2.5}) {
    ControllerContext ctx = straight_context();
    const double h = ctx.control_period;
    AnncParams p;
    p.k_zeta_r1 = k1;
    p.use_nn = false;  // isolate the auxiliary state
    AnncController c(ctx, p);
    Measurement kick = on_path(0.0, 0.0);
    kick.psi += 0.5;  // heading error: saturates tau_r in the first period
    kick.r = 1.0;
    c.reset(on_path(0.0, 0.0));
    const Wrench w0 = c.update(kick);
    ASSERT_GT(std::abs(w0.tau_r), ctx.limits.tau_r_max);  // Delta_tau_r != 0 in period 0
    double prev = c.zeta_r();
    ASSERT_NE(prev, 0.0);
    int exact = 0;
    double zeta_start = 0.0, t_start = -1.0, zeta_end = 0.0, t_end = 0.0;
    for (int k = 1; k <= 300; ++k) {
      const Wrench w = c.update(on_path(k * h, 0.0));
      const bool unsat = w.tau_r > ctx.limits.tau_r_min && w.tau_r < ctx.limits.tau_r_max;
      const double next = c.zeta_r();  // advanced with this period's Delta_tau_r
      if (unsat) {
        ASSERT_NEAR(next, (1.0 - h * k1) * prev, 1e-12 * std::abs(prev)) << "k = " << k;
        ++exact;
        if (t_start < 0) {
          t_start = k * h;
          zeta_start = prev;
        }
        zeta_end = next;
        t_end = (k + 1) * h;
      } else {
        t_start = -1.0;  // restart the window
      }
      prev = next;
    }
    ASSERT_GT(exact, 200);
    ASSERT_GT(t_end - t_start, 1.0);
    const double T = t_end - t_start;
    const double ratio = zeta_end / zeta_start;
    // Forward Euler's rate is -ln(1 - h k) / h = k (1 + h k / 2 + (h k)^2 / 3 + ...), which lies
    // within h k^2 of k for h k <= 1/2.
    const double euler_rate = -std::log1p(-h * k1) / h;
    EXPECT_NEAR(std::log(ratio) / -T, euler_rate, 1e-9);
    EXPECT_NEAR(euler_rate, k1, h * k1 * k1);
  }
}

// ---- Closed loop --------------------------------------------------------------------------------

namespace {

struct LoopCase {
  Path path;
  Disturbance disturbance;
  double deviation;
  VesselState s0;
  ActuatorLimits limits;  // PlantTruth's defaults: +-400 N, +-200 N m
};

using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&)>;

RunResult run_case(const LoopCase& c, const ControllerFactory& make, double duration = 200.0) {
  ControllerContext ctx;
  ctx.path = c.path;
  PlantTruth truth;
  truth.disturbance = c.disturbance;
  truth.deviation = {c.deviation, c.deviation, c.deviation};
  truth.limits = c.limits;
  ctx.limits = truth.limits;
  ctx.nominal = truth.params;
  std::unique_ptr<Controller> ctl = make(ctx);
  LoopConfig cfg;
  cfg.duration = duration;
  cfg.metrics.tail_start = 0.8 * duration;
  return simulate(cfg, truth, c.s0, *ctl, nullptr);
}

ControllerFactory annc(const AnncParams& p) {
  return [p](const ControllerContext& ctx) { return std::make_unique<AnncController>(ctx, p); };
}

/// Amplitude of the sideslip that the sway disturbance forces on a straight line:
/// m22 v' = -(1 + k) d22 v + b_v, so |beta| ~ |b_v| / ((1 + k) d22 u_d) at low frequency.
double forced_sideslip(double bv, double k, const VesselParams& n, double u_d) {
  return bv / ((1 + k) * n.d22 * u_d);
}

/// |y_e / beta| of the linearised ALOS loop (A1)-(A2) at frequency w (docs/annc.md, (A20)):
/// y' = -(U/Delta) y + U (beta - beta_hat), beta_hat' = k_beta (U y - sigma_beta beta_hat).
double alos_gain(const AnncParams& p, double U, double w) {
  const std::complex<double> s(0.0, w);
  const std::complex<double> a = s + p.k_beta * p.sigma_beta;
  return std::abs(U * a / ((s + U / p.lookahead) * a + p.k_beta * U * U));
}

}  // namespace

// Straight line, paper-weak disturbance (eq. 94), 10 % deviation, start 14 m off the path.
// Bound on the tail RMS of y_e: the sway disturbance b_v = sin(0.05 t) forces a sideslip of
// amplitude beta_1 (forced_sideslip), which the linearised ALOS loop passes to y_e with gain
// |G(j 0.05)| (alos_gain): rms ~ |G| beta_1 / sqrt(2) (~0.018 m). The bound allows twice that for
// the parts the linear estimate leaves out (heading error from b_r, sway-yaw coupling).
TEST(AnncClosedLoop, StraightWeakConverges) {
  const AnncParams p;
  const LoopCase c{StraightLine{0, 0, kDeg45},
                   *find_disturbance_preset("paper-weak"),
                   0.1,
                   {0, 20, 0, 0, 0, 0},
                   ActuatorLimits{}};
  const RunResult r = run_case(c, annc(p));
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  EXPECT_EQ(r.fault_periods, 0);
  const double beta_1 = forced_sideslip(1.0, 0.1, VesselParams{}, 1.0);
  const double rms_pred = alos_gain(p, 1.0, 0.05) * beta_1 / std::sqrt(2.0);
  std::printf("straight-weak: iea_xe %.3f iea_ye %.2f rms_ye_tail %.4f (pred %.4f) max %.4f\n",
              r.metrics.iea_xe, r.metrics.iea_ye, r.metrics.rms_ye_tail, rms_pred,
              r.metrics.max_abs_ye_tail);
  EXPECT_LT(r.metrics.rms_ye_tail, 2.0 * rms_pred);
  EXPECT_LT(r.metrics.max_abs_ye_tail, 2.0 * std::sqrt(2.0) * rms_pred);
  ASSERT_TRUE(r.metrics.settling_time_ye.has_value());
  EXPECT_LT(*r.metrics.settling_time_ye, 150.0);
  EXPECT_LT(std::abs(r.final_state.u - 1.0), 0.05);  // surge tracks u_d
}

// The paper curve under weak interference converges too (bounded tail, no divergence).
TEST(AnncClosedLoop, CurveWeakStaysBounded) {
  const LoopCase c{SineCurve{20, 20},
                   *find_disturbance_preset("paper-weak"),
                   0.1,
                   {0, 20, 0, 0, 0, 0},
                   ActuatorLimits{}};
  const RunResult r = run_case(c, annc(AnncParams{}));
  ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
  std::printf("curve-weak: iea_xe %.3f iea_ye %.2f rms_ye_tail %.4f max %.4f\n", r.metrics.iea_xe,
              r.metrics.iea_ye, r.metrics.rms_ye_tail, r.metrics.max_abs_ye_tail);
  EXPECT_LT(r.metrics.rms_ye_tail, 0.1);
}

// ---- Gain search (docs/annc.md, "Gain selection"): run by hand, not part of the suite ----------
//   coxswain_tests --gtest_filter='AnncTuning.*' --gtest_also_run_disabled_tests
// Controller-agnostic: it takes any factory; only the grid below is ANNC's.

namespace {

Disturbance shifted(const char* preset, double dphase) {
  Disturbance d = *find_disturbance_preset(preset);
  for (DisturbanceSignal* s : {&d.u, &d.v, &d.r})
    for (std::size_t k = 0; k < s->count; ++k) s->terms[k].phase += dphase;
  return d;
}

/// The tuning scenarios, none of them a paper case: a 60-degree line from two start poses and a
/// 30 m circle (curvature like the paper curve's sharpest bends), the paper's disturbance
/// amplitudes with shifted phases, 10 %, 20 % and 15 % deviation.
std::vector<LoopCase> tuning_cases() {
  return {{StraightLine{0, 0, kDeg60},
           shifted("paper-weak", 1.0),
           0.1,
           {-10, 10, 0, 0, 0, 0},
           ActuatorLimits{}},
          {StraightLine{0, 0, kDeg60},
           shifted("paper-strong", 2.0),
           0.2,
           {15, 0, kPi / 2, 0, 0, 0},
           ActuatorLimits{}},
          {CirclePath{0, 0, 30, 0, true},
           shifted("paper-weak", 3.0),
           0.15,
           {38, -5, kPi / 2, 0, 0, 0},
           ActuatorLimits{}}};
}

struct Score {
  double J = 0.0;                 // sum over cases of IEA(x_e) + IEA(y_e) (m s)
  double tv_u = 0.0, tv_r = 0.0;  // largest total variation of the applied inputs over the cases
  double rms_tail = 0.0;          // largest tail RMS of y_e over the cases (m)
  bool ok = true;                 // no divergence
  /// Admissible: at most five full-scale swings of each input per run (actuator wear).
  bool admissible(const ActuatorLimits& l) const {
    return ok && tv_u <= 5 * (l.tau_u_max - l.tau_u_min) && tv_r <= 5 * (l.tau_r_max - l.tau_r_min);
  }
};

Score score(const ControllerFactory& make) {
  Score s;
  for (const LoopCase& c : tuning_cases()) {
    const RunResult r = run_case(c, make);
    s.ok = s.ok && r.status == RunStatus::ok;
    s.J += r.metrics.iea_xe + r.metrics.iea_ye;
    s.tv_u = std::max(s.tv_u, r.metrics.tv_tau_u);
    s.tv_r = std::max(s.tv_r, r.metrics.tv_tau_r);
    s.rms_tail = std::max(s.rms_tail, r.metrics.rms_ye_tail);
  }
  return s;
}

}  // namespace

TEST(AnncTuning, DISABLED_GridSearch) {
  const std::vector<double> kbs = {0.0025, 0.005, 0.01, 0.02, 0.04};
  const std::vector<double> bms = {0.05, 0.1, 0.2, 0.35};
  const std::vector<double> gus = {0, 10, 100, 300, 1000, 4000};
  const std::vector<double> grs = {0, 10, 30, 100, 300, 1000};
  const ActuatorLimits lim{};
  struct Row {
    double kb, bm, gu, gr;
    std::size_t iu, ir;
    Score s;
  };
  std::vector<Row> rows;
  for (double kb : kbs)
    for (double bm : bms)
      for (std::size_t iu = 0; iu < gus.size(); ++iu)
        for (std::size_t ir = 0; ir < grs.size(); ++ir) {
          AnncParams p;
          p.k_beta = kb;
          p.beta_max = bm;
          p.gamma_u = gus[iu];
          p.gamma_r = grs[ir];
          rows.push_back({kb, bm, gus[iu], grs[ir], iu, ir, score(annc(p))});
        }
  double best = INFINITY;
  for (const Row& r : rows)
    if (r.s.admissible(lim)) best = std::min(best, r.s.J);
  // Selection: among admissible points within 1 % of the best, the smallest adaptation gains
  // (smallest grid-index sum iu + ir), then the smallest J.
  const Row* pick = nullptr;
  for (const Row& r : rows) {
    if (!r.s.admissible(lim) || r.s.J > 1.01 * best) continue;
    if (!pick || r.iu + r.ir < pick->iu + pick->ir ||
        (r.iu + r.ir == pick->iu + pick->ir && r.s.J < pick->s.J))
      pick = &r;
  }
  ASSERT_NE(pick, nullptr);
  std::printf(
      "best admissible J = %.2f; pick k_beta = %g, beta_max = %g, gamma_u = %g, gamma_r = %g, "
      "J = %.2f\n",
      best, pick->kb, pick->bm, pick->gu, pick->gr, pick->s.J);
  // Table 1: J over (gamma_u, gamma_r) at the picked k_beta, beta_max; '*' = inadmissible.
  std::printf("\n| gamma_u \\ gamma_r |");
  for (double g : grs) std::printf(" %g |", g);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < grs.size(); ++i) std::printf("---|");
  for (double gu : gus) {
    std::printf("\n| %g |", gu);
    for (const Row& r : rows)
      if (r.kb == pick->kb && r.bm == pick->bm && r.gu == gu)
        std::printf(" %.1f%s |", r.s.J, r.s.admissible(lim) ? "" : "*");
  }
  // Table 2: J over (k_beta, beta_max) at the picked gammas, with the tail RMS of y_e.
  std::printf("\n\n| k_beta \\ beta_max |");
  for (double bm : bms) std::printf(" %g |", bm);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < bms.size(); ++i) std::printf("---|");
  for (double kb : kbs) {
    std::printf("\n| %g |", kb);
    for (const Row& r : rows)
      if (r.kb == kb && r.gu == pick->gu && r.gr == pick->gr)
        std::printf(" %.1f (%.3f)%s |", r.s.J, r.s.rms_tail, r.s.admissible(lim) ? "" : "*");
  }
  std::printf("\n");
  // Table 3: sensitivity to the filter time constants (fixed by rule) at the pick.
  std::printf(
      "\n| T_psi = T_r (s) | J | TV tau_u | TV tau_r | rms_ye_tail |\n|---|---|---|---|---|\n");
  for (double T : {0.01, 0.02, 0.05, 0.1}) {
    AnncParams p;
    p.k_beta = pick->kb;
    p.beta_max = pick->bm;
    p.gamma_u = pick->gu;
    p.gamma_r = pick->gr;
    p.T_psi = p.T_r = T;
    const Score s = score(annc(p));
    std::printf("| %g | %.1f | %.0f | %.0f | %.4f |\n", T, s.J, s.tv_u, s.tv_r, s.rms_tail);
  }
  // Table 4: ablations at the pick (what each part contributes).
  std::printf("\n| variant | J | TV tau_u | TV tau_r | rms_ye_tail |\n|---|---|---|---|---|\n");
  for (int v = 0; v < 4; ++v) {
    AnncParams p;
    p.k_beta = pick->kb;
    p.beta_max = pick->bm;
    p.gamma_u = pick->gu;
    p.gamma_r = pick->gr;
    const char* name = "full";
    if (v == 1) {
      p.use_nn = false;
      name = "no NN";
    }
    if (v == 2) {
      p.use_auxiliary = false;
      name = "no auxiliary";
    }
    if (v == 3) {
      p.adaptive_sideslip = false;
      name = "no beta_hat (plain LOS)";
    }
    const Score s = score(annc(p));
    std::printf("| %s | %.1f | %.0f | %.0f | %.4f |\n", name, s.J, s.tv_u, s.tv_r, s.rms_tail);
  }
}

// Report: the four paper-like cases with the shipped gains (numbers for docs/annc.md).
TEST(AnncTuning, DISABLED_Report) {
  const char* names[4] = {"straight-weak", "straight-strong", "curve-weak", "curve-strong"};
  for (const ActuatorLimits& lim : {ActuatorLimits{}, ActuatorLimits{-200, 200, -100, 100}})
    for (int i = 0; i < 4; ++i) {
      const bool strong = i % 2 == 1;
      const Path path = i < 2 ? Path{StraightLine{0, 0, kDeg45}} : Path{SineCurve{20, 20}};
      for (double y0 : {20.0, 10.0}) {
        const LoopCase c{path,
                         *find_disturbance_preset(strong ? "paper-strong" : "paper-weak"),
                         strong ? 0.2 : 0.1,
                         {0, y0, 0, 0, 0, 0},
                         lim};
        const RunResult r = run_case(c, annc(AnncParams{}));
        std::printf("| %s | +-%g/%g | %g | %s | %.3f | %.2f | %.4f | %.3f |\n", names[i],
                    lim.tau_u_max, lim.tau_r_max, y0, r.status == RunStatus::ok ? "ok" : "div",
                    r.metrics.iea_xe, r.metrics.iea_ye, r.metrics.rms_ye_tail,
                    r.metrics.saturated_fraction_tau_r);
      }
    }
}
