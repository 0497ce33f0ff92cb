// FCDO, eqs. (26)-(33), on the NOMINAL plant integrated by integrate_plant (RK4, zero deviation,
// fixed tau). Discrete-time facts the bounds below rest on (docs/equations.md, FCDO section):
//
// (i)  With p the true M nu at the sample instants and r(k) = (p(k+1) - p(k))/h - (tau - C nu(k)
//      - D nu(k) + d(k)) the plant's residual against the observer's left-point Euler model,
//      p_tilde(k+1) = p_tilde(k) + h (d_hat(k) - d(k) - r(k)) exactly. So the mean of d_hat over N
//      periods equals the mean of d + r plus (p_tilde(end) - p_tilde(start)) / (N h).
// (ii) Sign form, h D1 <= 1: the band |p_tilde| <= P* with P* = h (D2 P*^gamma + d_bar + max|d+r|)
//      is invariant once entered, and is entered no later than the continuous reaching time
//      T_reach = ln(1 + D1 |p_tilde(0)| / (d_bar - max|d|)) / D1 (+ one period).
// (iii) Boundary layer bl: inside it d_hat = -(K p + D2 |p|^gamma sign p), K = D1 + d_bar / bl, and
//      e(k) = d_hat(k) - d(k) - r(k) obeys e(k+1) = (1 - h Phi'(xi)) e(k) - Delta(d + r)(k) with
//      0 <= 1 - h Phi' <= 1 - h K away from p = 0: pointwise convergence, and for a slowly varying
//      d an error <= max|Delta(d + r)| / (h K) + max|r|.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "coxswain/observer/fcdo.hpp"
#include "coxswain/sim/integrator.hpp"

using namespace coxswain;

namespace {

constexpr double kH = 0.01;

const VesselParams kNominal{};  // paper-usv: m = (200, 250, 80), d = (70, 100, 50)

struct Sample {
  double t;
  BodyForce d, d_hat, p_tilde, r;  // truth, estimate, p_tilde, plant residual (i)
};

double axis(const BodyForce& f, int i) {
  return i == 0 ? f.u : (i == 1 ? f.v : f.r);
}

/// Runs FCDO and nominal plant together for `duration`; the observer starts from p_hat = M
/// nu_obs0 while the plant starts at s0.
std::vector<Sample> run(const FcdoParams& fp, const Disturbance& dist, const VesselState& s0,
                        const Wrench& tau, double duration, const ModelDeviation& dev = {},
                        double u_obs = NAN, double v_obs = NAN, double r_obs = NAN) {
  PlantTruth truth;
  truth.params = kNominal;
  truth.deviation = dev;
  truth.disturbance = dist;
  Fcdo obs(kNominal, fp);
  Fcdo::check_period(fp, kH);
  obs.reset(std::isnan(u_obs) ? s0.u : u_obs, std::isnan(v_obs) ? s0.v : v_obs,
            std::isnan(r_obs) ? s0.r : r_obs);
  std::vector<Sample> out;
  VesselState s = s0;
  const long n = std::lround(duration / kH);
  for (long k = 0; k < n; ++k) {
    const double t = k * kH;
    const FcdoEstimate e = obs.step(s.u, s.v, s.r, tau, kH);
    const VesselState next = integrate_plant(truth, IntegratorMethod::rk4, 1, t, s, tau, kH);
    const BodyForce d = dist(t);
    const BodyForce cd = obs.coriolis_damping(s.u, s.v, s.r);
    const BodyForce r{(kNominal.m11 * (next.u - s.u)) / kH - (tau.tau_u - cd.u + d.u),
                      (kNominal.m22 * (next.v - s.v)) / kH - (-cd.v + d.v),
                      (kNominal.m33 * (next.r - s.r)) / kH - (tau.tau_r - cd.r + d.r)};
    out.push_back({t, d, e.d_hat, e.p_tilde, r});
    s = next;
  }
  return out;
}

Disturbance constant(double du, double dv, double dr) {
  Disturbance d;
  d.u.constant = du;
  d.v.constant = dv;
  d.r.constant = dr;
  return d;
}

/// Smallest P >= h (D2 P^gamma + c): fixed-point iteration from 0 increases monotonically to it.
double band(double D2, double gamma, double c) {
  double P = 0.0;
  for (int i = 0; i < 200; ++i) P = kH * (D2 * std::pow(P, gamma) + c);
  return P;
}

double reaching_time(double D1, double p0, double margin) {
  return std::log(1.0 + D1 * std::abs(p0) / margin) / D1 + kH;
}

// The test case of the constant-disturbance tests: the plant at the equilibrium of tau and d, so
// nu stays constant (r = 0 to rounding), and the observer reset on a wrong nu.
constexpr double kDu = 3.0, kDv = 1.5, kDr = 2.0;  // (N, N, N m)
const VesselState kEq{0.0, 0.0, 0.0, 1.0, kDv / 100.0, 0.0};
const Wrench kTauEq{70.0 * 1.0 - kDu, -(200.0 - 250.0) * 1.0 * (kDv / 100.0) - kDr};
constexpr double kDnu[3] = {0.5, 0.2, 0.1};  // observer reset on nu - kDnu: p_tilde(0) = -M kDnu

FcdoParams test_params(double boundary_layer) {
  FcdoParams p;
  p.D1 = {10.0, 10.0, 10.0};
  p.D2 = {2.0, 2.0, 2.0};
  p.gamma = 0.6;
  p.d_bar = {4.0, 2.5, 3.0};  // above |d| by (1, 1, 1)
  p.boundary_layer = boundary_layer;
  return p;
}

}  // namespace

TEST(FcdoModel, EquilibriumIsAnEquilibrium) {
  PlantTruth truth;
  truth.disturbance = constant(kDu, kDv, kDr);
  const VesselState ds = state_derivative(truth.params, {}, kEq, kTauEq, truth.disturbance(0));
  EXPECT_NEAR(ds.u, 0.0, 1e-15);
  EXPECT_NEAR(ds.v, 0.0, 1e-15);
  EXPECT_NEAR(ds.r, 0.0, 1e-15);
  // C(nu) nu + D nu of the observer is the nominal f of eq. (5) times M, with the sign of (26).
  Fcdo obs(kNominal, FcdoParams{});
  const NominalAccel f = nominal_accel(kNominal, 0.7, -0.3, 0.2);
  const BodyForce cd = obs.coriolis_damping(0.7, -0.3, 0.2);
  EXPECT_NEAR(cd.u, -kNominal.m11 * f.f_u, 1e-12);
  EXPECT_NEAR(cd.v, -kNominal.m22 * f.f_v, 1e-12);
  EXPECT_NEAR(cd.r, -kNominal.m33 * f.f_r, 1e-12);
}

TEST(FcdoConstant, SignFormBandAndWindowMeanWithinOnePercent) {
  const FcdoParams fp = test_params(0.0);  // the paper's sign()
  const double d[3] = {kDu, kDv, kDr};
  const double m[3] = {kNominal.m11, kNominal.m22, kNominal.m33};
  const auto rec = run(fp, constant(kDu, kDv, kDr), kEq, kTauEq, 30.0, {}, kEq.u - kDnu[0],
                       kEq.v - kDnu[1], kEq.r - kDnu[2]);
  double max_r = 0.0;
  for (const auto& s : rec)
    for (int i = 0; i < 3; ++i) max_r = std::max(max_r, std::abs(axis(s.r, i)));
  EXPECT_LT(max_r, 1e-9);  // plant at rest in nu: the residual (i) is rounding only

  for (int i = 0; i < 3; ++i) {
    const double P = band(fp.D2[i], fp.gamma, fp.d_bar[i] + d[i] + max_r);  // (ii)
    const double T_reach = reaching_time(fp.D1[i], m[i] * kDnu[i], fp.d_bar[i] - d[i]);
    // Window such that 2 P / T_w <= 1 % |d|: the "finite time" is T_reach + T_w.
    const double T_w = std::ceil(2.0 * P / (0.01 * d[i]) / kH) * kH;
    const long N = std::lround(T_w / kH), k_reach = std::lround(std::ceil(T_reach / kH));
    double max_p = 0.0, max_mean_err = 0.0, max_chatter = 0.0;
    for (std::size_t k = k_reach; k < rec.size(); ++k) {
      max_p = std::max(max_p, std::abs(axis(rec[k].p_tilde, i)));
      max_chatter = std::max(max_chatter, std::abs(axis(rec[k].d_hat, i) - d[i]));
      if (k >= static_cast<std::size_t>(k_reach + N)) {
        double sum = 0.0;
        for (std::size_t j = k - N; j < k; ++j) sum += axis(rec[j].d_hat, i);
        max_mean_err = std::max(max_mean_err, std::abs(sum / N - d[i]));
      }
    }
    EXPECT_LE(max_p, P) << "axis " << i;  // band (ii)
    EXPECT_LE(max_mean_err, 0.01 * d[i]) << "axis " << i << ", window " << T_w << " s";
    // The chattering, measured: pointwise d_hat jumps by about d_bar + D2 P^gamma around d.
    EXPECT_LE(max_chatter,
              fp.D1[i] * P + fp.D2[i] * std::pow(P, fp.gamma) + fp.d_bar[i] + d[i] + 1e-12);
    EXPECT_GT(max_chatter, 0.5 * fp.d_bar[i]);
    RecordProperty("axis" + std::to_string(i) + "_finite_time_s", std::to_string(T_reach + T_w));
    RecordProperty("axis" + std::to_string(i) + "_chatter", std::to_string(max_chatter));
  }
}

TEST(FcdoConstant, BoundaryLayerPointwiseWithinOnePercent) {
  const double bl = 0.1;
  const FcdoParams fp = test_params(bl);
  const double d[3] = {kDu, kDv, kDr};
  const double m[3] = {kNominal.m11, kNominal.m22, kNominal.m33};
  const auto rec = run(fp, constant(kDu, kDv, kDr), kEq, kTauEq, 10.0, {}, kEq.u - kDnu[0],
                       kEq.v - kDnu[1], kEq.r - kDnu[2]);
  for (int i = 0; i < 3; ++i) {
    // Outside the layer the switching term is +-d_bar as with sign(): same reaching bound (ii).
    const double T_reach = reaching_time(fp.D1[i], m[i] * kDnu[i], fp.d_bar[i] - d[i]);
    // Inside (iii): |e| <= e0 rho^k with rho = 1 - h K, e0 = D1 bl + D2 bl^gamma + d_bar + |d|.
    const double K = fp.D1[i] + fp.d_bar[i] / bl, rho = 1.0 - kH * K;
    const double e0 = fp.D1[i] * bl + fp.D2[i] * std::pow(bl, fp.gamma) + fp.d_bar[i] + d[i];
    const double k_c = std::ceil(std::log(0.01 * d[i] / e0) / std::log(rho));
    const double T = T_reach + (k_c + 1.0) * kH;
    EXPECT_LT(T, 1.0);
    RecordProperty("axis" + std::to_string(i) + "_time_to_1pct_s", std::to_string(T));
    for (const auto& s : rec)
      if (s.t >= T) {
        ASSERT_LE(std::abs(axis(s.d_hat, i) - d[i]), 0.01 * d[i]) << i << " " << s.t;
      }
    // And it settles to the disturbance to rounding: no chattering.
    EXPECT_NEAR(axis(rec.back().d_hat, i), d[i], 1e-9);
  }
}

TEST(FcdoSinusoid, BoundaryLayerTracksPaperFrequenciesPointwise) {
  const double bl = 0.1;
  const FcdoParams fp = test_params(bl);
  const Disturbance dist = *find_disturbance_preset("paper-weak");  // eq. (94): 0.1, 0.05 rad/s
  // Plant at rest, the equilibrium of d(0) = (1, 0, 0.2) with tau = -d(0); it then drifts with
  // d(t). (At cruise speed the open-loop sway-yaw dynamics of this vessel are a saddle, m22 > m11:
  // with a fixed rudder it would diverge into a turn, a plant effect, not the observer's.)
  const VesselState s0{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const Wrench tau{-1.0, -0.2};
  const auto rec = run(fp, dist, s0, tau, 200.0);
  const double d_max[3] = {dist.u.bound(), dist.v.bound(), dist.r.bound()};
  for (int i = 0; i < 3; ++i) {
    const double K = fp.D1[i] + fp.d_bar[i] / bl;
    double max_step = 0.0, max_r = 0.0;  // max |Delta(d + r)| and max |r|, from the truth
    for (std::size_t k = 1; k < rec.size(); ++k) {
      const double a = axis(rec[k].d, i) + axis(rec[k].r, i);
      const double b = axis(rec[k - 1].d, i) + axis(rec[k - 1].r, i);
      max_step = std::max(max_step, std::abs(a - b));
      max_r = std::max(max_r, std::abs(axis(rec[k].r, i)));
    }
    // The infinite slope of |p|^gamma at 0 breaks the contraction within p_c of 0, where
    // h (K + D2 gamma p_c^(gamma-1)) = 2: allow the limit cycle it can cause there.
    const double p_c = std::pow(kH * fp.D2[i] * fp.gamma / (2.0 - kH * K), 1.0 / (1.0 - fp.gamma));
    const double bound =
        max_step / (kH * K) + max_r + 2.0 * (K * p_c + fp.D2[i] * std::pow(p_c, fp.gamma));
    double max_err = 0.0;
    for (const auto& s : rec)
      if (s.t >= 5.0) max_err = std::max(max_err, std::abs(axis(s.d_hat, i) - axis(s.d, i)));
    EXPECT_LE(max_err, bound) << "axis " << i;
    // The bound is small against the disturbance: about 0.3 % of its amplitude in surge.
    EXPECT_LT(bound, 0.005 * d_max[i] + 0.005);
    RecordProperty("axis" + std::to_string(i) + "_error", std::to_string(max_err));
    RecordProperty("axis" + std::to_string(i) + "_bound", std::to_string(bound));
  }
}

TEST(FcdoSinusoid, SignFormWindowMeanTracksPaperFrequencies) {
  const FcdoParams fp = test_params(0.0);
  const Disturbance dist = *find_disturbance_preset("paper-weak");
  const double d_max[3] = {dist.u.bound(), dist.v.bound(), dist.r.bound()};
  const VesselState s0{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // as in the test above
  const Wrench tau{-1.0, -0.2};
  const auto rec = run(fp, dist, s0, tau, 200.0);
  const double T_w = 5.0;  // window (s): 2 P / T_w ~ 1 % of the amplitude, and w T_w <= 0.5
  const long N = std::lround(T_w / kH);
  for (int i = 0; i < 3; ++i) {
    double max_r = 0.0;
    for (const auto& s : rec) max_r = std::max(max_r, std::abs(axis(s.r, i)));
    ASSERT_GT(fp.d_bar[i], d_max[i] + max_r);  // sliding possible
    const double P = band(fp.D2[i], fp.gamma, fp.d_bar[i] + d_max[i] + max_r);
    const double bound = 2.0 * P / T_w + max_r;  // (i) + (ii)
    double max_err = 0.0;
    for (std::size_t k = 100 + N; k < rec.size(); k += 7) {  // from t = 1 s (band reached)
      double mean_hat = 0.0, mean_d = 0.0;
      for (std::size_t j = k - N; j < k; ++j) {
        mean_hat += axis(rec[j].d_hat, i);
        mean_d += axis(rec[j].d, i);
      }
      max_err = std::max(max_err, std::abs(mean_hat - mean_d) / N);
    }
    EXPECT_LE(max_err, bound) << "axis " << i;
    RecordProperty("axis" + std::to_string(i) + "_window_error", std::to_string(max_err));
    EXPECT_LT(bound, 0.02 * d_max[i] + 0.005);  // about 1-2 % of the disturbance amplitude
  }
}

TEST(FcdoDeviation, AbsorbsTheModelDeviationIntoDhat) {
  // Deviated plant, no disturbance, at its own equilibrium nu = (1, 0, 0): the nominal model
  // misses M k f = k (m22 v r - d11 u) = -k d11 in surge, which d_hat then reports.
  const double k = 0.1;
  const FcdoParams fp = test_params(0.1);
  const VesselState s0{0.0, 0.0, 0.0, 1.0, 0.0, 0.0};
  const Wrench tau{(1.0 + k) * 70.0, 0.0};
  const auto rec = run(fp, Disturbance{}, s0, tau, 10.0, ModelDeviation{k, k, k});
  const double lumped = -k * kNominal.d11;
  // Outside the layer the linear part contracts by 1 - h D1 per period: ~ ln(1e-3)/ln(0.9) h
  // = 0.7 s to 1 %; 5 s is ample.
  for (const auto& s : rec)
    if (s.t >= 5.0) {
      ASSERT_NEAR(s.d_hat.u, lumped, 0.01 * std::abs(lumped)) << s.t;
    }
  EXPECT_NEAR(rec.back().d_hat.v, 0.0, 1e-9);
  EXPECT_NEAR(rec.back().d_hat.r, 0.0, 1e-9);
}

TEST(FcdoParams, RejectInvalidAndUnstablePeriod) {
  FcdoParams p;
  p.gamma = 1.0;
  EXPECT_THROW(Fcdo(kNominal, p), std::invalid_argument);
  p = FcdoParams{};
  p.D1[1] = 0.0;
  try {
    Fcdo f(kNominal, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("D1_v"), std::string::npos);
  }
  p = FcdoParams{};
  EXPECT_NO_THROW(Fcdo::check_period(p, kH));
  EXPECT_THROW(Fcdo::check_period(p, 0.2), std::invalid_argument);  // h D1 = 2
  p.boundary_layer = 0.01;  // D1 + d_bar / bl = 2010 1/s: h K = 20
  EXPECT_THROW(Fcdo::check_period(p, kH), std::invalid_argument);
}

TEST(FcdoReset, StartsWithZeroErrorAndEstimate) {
  Fcdo obs(kNominal, FcdoParams{});
  obs.reset(1.2, -0.1, 0.05);
  const FcdoEstimate e = obs.estimate(1.2, -0.1, 0.05);
  EXPECT_EQ(e.p_tilde.u, 0.0);
  EXPECT_EQ(e.p_tilde.v, 0.0);
  EXPECT_EQ(e.p_tilde.r, 0.0);
  EXPECT_EQ(e.d_hat.u, 0.0);  // sign(0) = 0
  EXPECT_EQ(obs.state().p_u, kNominal.m11 * 1.2);
}
