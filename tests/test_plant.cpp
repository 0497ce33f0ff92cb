// Component tests of the core math, the vessel model (eqs. 3-6 with the errata), the actuator
// saturation and the disturbance presets (eqs. 94-95), against analytic facts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "coxswain/core/math.hpp"
#include "coxswain/environment/disturbance.hpp"
#include "coxswain/vessel/vessel_model.hpp"
#include "coxswain/vessel/vessel_presets.hpp"

using namespace coxswain;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kRandomCases = 2000;
constexpr std::uint64_t kSeed = 20220305;

// A handful of rounding errors per elementary operation chain: the expressions compared below
// are a few (< 8) multiplications and additions long, each contributing at most eps/2 relative.
constexpr double kFewUlps = 8.0 * kEps;

// Bound on the error of glibc's sin/cos (< 1 ulp) plus the rounding of their argument.
constexpr double kTrigUlps = 4.0 * kEps;

// Series switch of sinc and one_minus_cos_over_x (core/math.hpp).
constexpr double kSeriesSwitch = 1e-4;

// Reference for (1 - cos x)/x without cancellation: 2 sin^2(x/2) / x.
double one_minus_cos_over_x_reference(double x) {
  const double s = std::sin(0.5 * x);
  return 2.0 * s * s / x;
}

}  // namespace

// ---------------------------------------------------------------------------------- angles

TEST(AngleWrap, IntoHalfOpenIntervalAndPreservesAngleModTwoPi) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> moderate(-50.0, 50.0);
  std::uniform_real_distribution<double> log_mag(0.0, 12.0);
  std::uniform_int_distribution<int> coin(0, 1);
  for (int i = 0; i < kRandomCases; ++i) {
    double a = moderate(rng);
    if (i % 2 == 1) a = (coin(rng) ? 1.0 : -1.0) * std::pow(10.0, log_mag(rng));  // up to 1e12
    SCOPED_TRACE(a);
    const double w = wrap_to_pi(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    // w = a - 2 pi n: the rounding of a + pi (eps |a| / 2), n periods of the representation error
    // of kTwoPi (|a| / 2pi * eps 2pi / 2) and the final subtraction (eps pi): eps (|a| + pi),
    // doubled for the trig reference.
    const double tol = 2.0 * kEps * (std::abs(a) + kPi) + kTrigUlps;
    EXPECT_NEAR(std::sin(w), std::sin(a), tol);
    EXPECT_NEAR(std::cos(w), std::cos(a), tol);
  }
}

TEST(AngleWrap, BoundaryValues) {
  EXPECT_EQ(wrap_to_pi(kPi), kPi);   // pi belongs to the interval
  EXPECT_EQ(wrap_to_pi(-kPi), kPi);  // -pi does not: maps to +pi
  EXPECT_EQ(wrap_to_pi(0.0), 0.0);
  EXPECT_EQ(wrap_to_pi(1.0), 1.0);  // identity inside the interval
  EXPECT_NEAR(wrap_to_pi(kTwoPi + 0.5), 0.5, kFewUlps * kTwoPi);
  EXPECT_NEAR(wrap_to_pi(-kTwoPi - 0.5), -0.5, kFewUlps * kTwoPi);
  const double w3 = wrap_to_pi(3.0 * kPi);  // = pi mod 2pi: either pi or -pi + (rounding)
  EXPECT_GT(w3, -kPi);
  EXPECT_LE(w3, kPi);
  EXPECT_NEAR(std::cos(w3), -1.0, kFewUlps);
}

TEST(AngleUnwrap, NearestRepresentativeAndRampReconstruction) {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> any(-100.0, 100.0);
  for (int i = 0; i < kRandomCases; ++i) {
    const double a = any(rng), ref = any(rng);
    const double r = unwrap_near(a, ref);
    const double tol = 4.0 * kEps * (std::abs(a) + std::abs(ref) + kPi);
    EXPECT_LE(std::abs(r - ref), kPi + tol);
    EXPECT_NEAR(std::sin(r), std::sin(a), tol + kTrigUlps);
    EXPECT_NEAR(std::cos(r), std::cos(a), tol + kTrigUlps);
  }
  // A ramp crossing +-pi many times, wrapped, then unwrapped sample by sample, comes back.
  constexpr double kRampStep = 0.3;  // < pi: consecutive samples are unambiguous
  constexpr int kRampSamples = 400;  // reaches 120 rad
  double prev = 0.0;
  for (int k = 1; k < kRampSamples; ++k) {
    const double truth = -kRampStep * k;
    const double u = unwrap_near(wrap_to_pi(truth), prev);
    // each step re-derives u from the wrapped sample: errors do not accumulate beyond a few ulps
    // of the magnitude
    EXPECT_NEAR(u, truth, 8.0 * kEps * (std::abs(truth) + kPi));
    prev = u;
  }
}

TEST(AngleSeries, SincEqualsClosedFormAndIsContinuousAtSwitch) {
  EXPECT_EQ(sinc(0.0), 1.0);
  // sin(x)/x has no cancellation: the closed form is accurate to a few ulps everywhere, so the
  // series branch must agree with it to a few ulps (its truncation x^4/120 < 1e-18 at the switch).
  for (double x : {1e-12, 1e-8, 3e-5, 9.99e-5, 1e-4, 1.0001e-4, 1e-3, 0.5, 2.0, -1e-6, -9.99e-5}) {
    SCOPED_TRACE(x);
    EXPECT_NEAR(sinc(x), std::sin(x) / x, kFewUlps);
    EXPECT_EQ(sinc(x), sinc(-x));  // even
  }
  const double below = std::nextafter(kSeriesSwitch, 0.0);  // series branch
  const double at = kSeriesSwitch;                          // closed-form branch
  // |sinc'| <= |x|/3 near 0, so over one ulp of x the function moves by far less than an ulp.
  EXPECT_NEAR(sinc(below), sinc(at), kFewUlps);
}

TEST(AngleSeries, OneMinusCosOverXEqualsClosedFormAndIsContinuousAtSwitch) {
  EXPECT_EQ(one_minus_cos_over_x(0.0), 0.0);
  for (double x :
       {1e-12, 1e-8, 3e-5, 9.99e-5, 1e-4, 1.0001e-4, 1e-3, 0.5, 2.0, -1e-6, -9.99e-5, -2.0}) {
    SCOPED_TRACE(x);
    const double ref = one_minus_cos_over_x_reference(x);
    // The closed form 1 - cos(x) cancels: cos(x) carries an absolute error <= eps, so the
    // quotient an absolute error <= eps / |x|. The series branch is off by its truncation x^5/720.
    const double tol = std::abs(x) >= kSeriesSwitch
                           ? kEps / std::abs(x) + kFewUlps * std::abs(ref)
                           : std::pow(std::abs(x), 5) / 720.0 + kFewUlps * std::abs(ref);
    EXPECT_NEAR(one_minus_cos_over_x(x), ref, tol);
    EXPECT_EQ(one_minus_cos_over_x(x), -one_minus_cos_over_x(-x));  // odd
  }
  const double below = std::nextafter(kSeriesSwitch, 0.0);
  const double at = kSeriesSwitch;
  // Jump at the switch: the cancellation error of the closed form (eps / x) plus the change of
  // the function over one ulp of x (slope 1/2 times ulp), far below the value x/2 = 5e-5.
  const double jump_tol = kEps / kSeriesSwitch + 0.5 * (at - below) + kFewUlps * 0.5 * at;
  EXPECT_NEAR(one_minus_cos_over_x(below), one_minus_cos_over_x(at), jump_tol);
}

// ------------------------------------------------------------------------------ kinematics

TEST(KinematicsEq3, RotationByJPsiAndSpeedPreserved) {
  std::mt19937_64 rng(kSeed + 2);
  std::uniform_real_distribution<double> ang(-10.0, 10.0), vel(-3.0, 3.0);
  const VesselParams p;
  for (int i = 0; i < kRandomCases; ++i) {
    const VesselState s{vel(rng), vel(rng), ang(rng), vel(rng), vel(rng), vel(rng)};
    const VesselState ds = state_derivative(p, {}, s, {}, {});
    const double c = std::cos(s.psi), sn = std::sin(s.psi);
    const double scale = std::abs(s.u) + std::abs(s.v);
    // J(psi) of eq. (2) applied to [u, v, r]
    EXPECT_NEAR(ds.x, c * s.u - sn * s.v, kFewUlps * scale);
    EXPECT_NEAR(ds.y, sn * s.u + c * s.v, kFewUlps * scale);
    EXPECT_EQ(ds.psi, s.r);
    // a rotation preserves the speed U = hypot(u, v) ...
    EXPECT_NEAR(std::hypot(ds.x, ds.y), std::hypot(s.u, s.v), kFewUlps * scale);
    // ... and the course over ground is heading + sideslip: chi = psi + atan2(v, u)
    if (std::hypot(s.u, s.v) > 1e-3) {
      const double chi = std::atan2(ds.y, ds.x);
      // rounding: cos/sin of psi (few ulps of |psi| + pi) and the components relative to U
      const double tol = kFewUlps * (std::abs(s.psi) + kPi + scale / std::hypot(s.u, s.v));
      EXPECT_NEAR(wrap_to_pi(chi - s.psi - std::atan2(s.v, s.u)), 0.0, tol);
    }
  }
}

TEST(KinematicsEq3, NedAxes) {
  const VesselParams p;
  // heading east (psi = pi/2 clockwise from north): surge moves +y (east)
  VesselState ds = state_derivative(p, {}, {0, 0, kPi / 2, 1.0, 0.0, 0.0}, {}, {});
  EXPECT_NEAR(ds.x, 0.0, kFewUlps);
  EXPECT_NEAR(ds.y, 1.0, kFewUlps);
  // heading north: positive sway (starboard) moves +y (east)
  ds = state_derivative(p, {}, {0, 0, 0.0, 0.0, 1.0, 0.0}, {}, {});
  EXPECT_NEAR(ds.x, 0.0, kFewUlps);
  EXPECT_NEAR(ds.y, 1.0, kFewUlps);
}

// ------------------------------------------------------------------------------- dynamics

namespace {

struct Eq4Terms {  // eq. (4) written out from the paper, with the errata's tau_r / m33
  double du, dv, dr;
  double scale_u, scale_v, scale_r;  // sum of |terms| for the rounding bound
};

Eq4Terms eq4(const VesselParams& p, const VesselState& s, const Wrench& tau, const BodyForce& d) {
  const double tu[] = {p.m22 / p.m11 * s.v * s.r, -p.d11 / p.m11 * s.u, (tau.tau_u + d.u) / p.m11};
  const double tv[] = {-p.m11 / p.m22 * s.u * s.r, -p.d22 / p.m22 * s.v, d.v / p.m22};
  const double tr[] = {(p.m11 - p.m22) / p.m33 * s.u * s.v, -p.d33 / p.m33 * s.r,
                       (tau.tau_r + d.r) / p.m33};
  Eq4Terms e{};
  for (int i = 0; i < 3; ++i) {
    e.du += tu[i];
    e.dv += tv[i];
    e.dr += tr[i];
    e.scale_u += std::abs(tu[i]);
    e.scale_v += std::abs(tv[i]);
    e.scale_r += std::abs(tr[i]);
  }
  return e;
}

VesselState random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-100.0, 100.0), ang(-4.0, 4.0), vel(-2.5, 2.5),
      rate(-1.0, 1.0);
  return {pos(rng), pos(rng), ang(rng), vel(rng), vel(rng), rate(rng)};
}

}  // namespace

TEST(PlantEq4, StateDerivativeMatchesEq4WithErrata) {
  std::mt19937_64 rng(kSeed + 3);
  std::uniform_real_distribution<double> force(-500.0, 500.0), dist(-5.0, 5.0);
  // Two parameter sets with very different m11 and m33, so that tau_r / m11 (the printed typo)
  // and tau_r / m33 cannot agree by accident.
  const VesselParams sets[] = {VesselParams{}, VesselParams{25.8, 33.8, 2.76, 0.72, 0.89, 1.90}};
  for (const VesselParams& p : sets) {
    for (int i = 0; i < kRandomCases; ++i) {
      const VesselState s = random_state(rng);
      const Wrench tau{force(rng), force(rng)};
      const BodyForce d{dist(rng), dist(rng), dist(rng)};
      const VesselState ds = state_derivative(p, {}, s, tau, d);
      const Eq4Terms e = eq4(p, s, tau, d);
      EXPECT_NEAR(ds.u, e.du, kFewUlps * e.scale_u);
      EXPECT_NEAR(ds.v, e.dv, kFewUlps * e.scale_v);
      EXPECT_NEAR(ds.r, e.dr, kFewUlps * e.scale_r);
    }
  }
  // Pure yaw moment at rest: r_dot = tau_r / m33 exactly (errata), not tau_r / m11.
  const VesselParams p;
  const VesselState ds = state_derivative(p, {}, {}, {0.0, 8.0}, {});
  EXPECT_DOUBLE_EQ(ds.r, 8.0 / p.m33);
  EXPECT_EQ(ds.u, 0.0);
  EXPECT_EQ(ds.v, 0.0);
}

TEST(PlantEq4, NominalAccelIsEq5Corrected) {
  std::mt19937_64 rng(kSeed + 4);
  const VesselParams p;
  for (int i = 0; i < kRandomCases; ++i) {
    const VesselState s = random_state(rng);
    const NominalAccel f = nominal_accel(p, s.u, s.v, s.r);
    const Eq4Terms e = eq4(p, s, {}, {});  // tau = d = 0 leaves f
    EXPECT_NEAR(f.f_u, e.du, kFewUlps * e.scale_u);
    EXPECT_NEAR(f.f_v, e.dv, kFewUlps * e.scale_v);
    EXPECT_NEAR(f.f_r, e.dr, kFewUlps * e.scale_r);  // errata: /m33, not /m22
  }
}

TEST(PlantDeviation, MultipliesFByOnePlusKPerAxisOnly) {
  std::mt19937_64 rng(kSeed + 5);
  std::uniform_real_distribution<double> force(-500.0, 500.0), dist(-5.0, 5.0), kd(-0.5, 0.5);
  const VesselParams p;
  for (int i = 0; i < kRandomCases; ++i) {
    const VesselState s = random_state(rng);
    const Wrench tau{force(rng), force(rng)};
    const BodyForce d{dist(rng), dist(rng), dist(rng)};
    const ModelDeviation dev{kd(rng), kd(rng), kd(rng)};
    const VesselState nominal = state_derivative(p, {}, s, tau, d);
    const VesselState deviated = state_derivative(p, dev, s, tau, d);
    const NominalAccel f = nominal_accel(p, s.u, s.v, s.r);
    const Eq4Terms e = eq4(p, s, tau, d);
    // the difference is k * f per axis, and nothing else
    EXPECT_NEAR(deviated.u - nominal.u, dev.k_u * f.f_u, kFewUlps * 2.0 * e.scale_u);
    EXPECT_NEAR(deviated.v - nominal.v, dev.k_v * f.f_v, kFewUlps * 2.0 * e.scale_v);
    EXPECT_NEAR(deviated.r - nominal.r, dev.k_r * f.f_r, kFewUlps * 2.0 * e.scale_r);
    EXPECT_EQ(deviated.x, nominal.x);  // kinematics untouched
    EXPECT_EQ(deviated.y, nominal.y);
    EXPECT_EQ(deviated.psi, nominal.psi);
    // one axis at a time: the other two accelerations stay bit-identical
    const VesselState only_u = state_derivative(p, {dev.k_u, 0.0, 0.0}, s, tau, d);
    EXPECT_EQ(only_u.v, nominal.v);
    EXPECT_EQ(only_u.r, nominal.r);
    const VesselState only_r = state_derivative(p, {0.0, 0.0, dev.k_r}, s, tau, d);
    EXPECT_EQ(only_r.u, nominal.u);
    EXPECT_EQ(only_r.v, nominal.v);
  }
  // The deviation scales f only, not the input: at rest f = 0, so tau passes through unchanged.
  const VesselState at_rest = state_derivative(p, {0.3, 0.3, 0.3}, {}, {100.0, 10.0}, {});
  EXPECT_DOUBLE_EQ(at_rest.u, 100.0 / p.m11);
  EXPECT_DOUBLE_EQ(at_rest.r, 10.0 / p.m33);
}

TEST(PlantEnergy, CoriolisDoesNoWorkAndDampingDissipates) {
  // E = 1/2 (m11 u^2 + m22 v^2 + m33 r^2); with tau = d = 0 and the nominal model,
  // dE/dt = m11 u u_dot + m22 v v_dot + m33 r r_dot = -(d11 u^2 + d22 v^2 + d33 r^2):
  // the Coriolis terms m22 v r u - m11 u r v + (m11 - m22) u v r cancel identically.
  std::mt19937_64 rng(kSeed + 6);
  const VesselParams sets[] = {VesselParams{}, VesselParams{25.8, 33.8, 2.76, 0.72, 0.89, 1.90}};
  for (const VesselParams& p : sets) {
    for (int i = 0; i < kRandomCases; ++i) {
      const VesselState s = random_state(rng);
      const VesselState ds = state_derivative(p, {}, s, {}, {});
      const double power = p.m11 * s.u * ds.u + p.m22 * s.v * ds.v + p.m33 * s.r * ds.r;
      const double dissipation = p.d11 * s.u * s.u + p.d22 * s.v * s.v + p.d33 * s.r * s.r;
      // rounding: each of the six products is carried with a few ulps of its magnitude
      const double coriolis_scale =
          std::abs(p.m11 * s.u * s.v * s.r) + std::abs(p.m22 * s.u * s.v * s.r);
      EXPECT_NEAR(power, -dissipation, kFewUlps * 4.0 * (coriolis_scale + dissipation));
      EXPECT_LE(power, kFewUlps * 4.0 * coriolis_scale);  // never generates energy
    }
  }
}

TEST(PlantPresets, PaperUsvMatchesErrataParameters) {
  const auto preset = find_vessel_preset("paper-usv");
  ASSERT_TRUE(preset.has_value());
  EXPECT_EQ(preset->params.m11, 200.0);
  EXPECT_EQ(preset->params.m22, 250.0);
  EXPECT_EQ(preset->params.m33, 80.0);
  EXPECT_EQ(preset->params.d11, 70.0);
  EXPECT_EQ(preset->params.d22, 100.0);
  EXPECT_EQ(preset->params.d33, 50.0);
  EXPECT_LT(preset->limits.tau_u_min, preset->limits.tau_u_max);
  EXPECT_LT(preset->limits.tau_r_min, preset->limits.tau_r_max);
  EXPECT_FALSE(find_vessel_preset("no-such-vessel").has_value());
  for (const VesselPreset& v : vessel_presets()) {
    SCOPED_TRACE(std::string(v.name));
    EXPECT_GT(v.params.m11, 0.0);
    EXPECT_GT(v.params.m22, 0.0);
    EXPECT_GT(v.params.m33, 0.0);
    EXPECT_GT(v.params.d11, 0.0);
    EXPECT_GT(v.params.d22, 0.0);
    EXPECT_GT(v.params.d33, 0.0);
  }
}

// ----------------------------------------------------------------------------- saturation

TEST(SaturationEq6, NeverExceedsLimitsIdentityInsideClampsOutside) {
  std::mt19937_64 rng(kSeed + 7);
  std::uniform_real_distribution<double> lim(-300.0, 300.0), cmd(-1000.0, 1000.0);
  for (int i = 0; i < kRandomCases; ++i) {
    // random, generally asymmetric limits, including both-positive and both-negative ranges
    double a = lim(rng), b = lim(rng), c = lim(rng), e = lim(rng);
    if (a > b) std::swap(a, b);
    if (c > e) std::swap(c, e);
    if (a == b || c == e) continue;
    const ActuatorLimits L{a, b, c, e};
    const Wrench in{cmd(rng), cmd(rng)};
    const Wrench out = saturate(in, L);
    EXPECT_GE(out.tau_u, L.tau_u_min);
    EXPECT_LE(out.tau_u, L.tau_u_max);
    EXPECT_GE(out.tau_r, L.tau_r_min);
    EXPECT_LE(out.tau_r, L.tau_r_max);
    const auto expect_axis = [](double x, double y, double lo, double hi) {
      if (x >= lo && x <= hi) {
        EXPECT_EQ(y, x);  // identity inside, bit-exact
      } else if (x > hi) {
        EXPECT_EQ(y, hi);
      } else {
        EXPECT_EQ(y, lo);
      }
    };
    expect_axis(in.tau_u, out.tau_u, L.tau_u_min, L.tau_u_max);
    expect_axis(in.tau_r, out.tau_r, L.tau_r_min, L.tau_r_max);
    const Wrench again = saturate(out, L);  // idempotent
    EXPECT_EQ(again.tau_u, out.tau_u);
    EXPECT_EQ(again.tau_r, out.tau_r);
  }
}

TEST(SaturationEq6, AsymmetricLimitsUseTheirOwnSide) {
  const ActuatorLimits L{-50.0, 400.0, 10.0, 30.0};  // surge reverse weaker; yaw only positive
  Wrench out = saturate({-100.0, 0.0}, L);
  EXPECT_EQ(out.tau_u, -50.0);
  EXPECT_EQ(out.tau_r, 10.0);  // 0 lies below a positive minimum
  out = saturate({300.0, 100.0}, L);
  EXPECT_EQ(out.tau_u, 300.0);
  EXPECT_EQ(out.tau_r, 30.0);
  out = saturate({1e300, -1e300}, L);
  EXPECT_EQ(out.tau_u, 400.0);
  EXPECT_EQ(out.tau_r, 10.0);
  out = saturate({-50.0, 30.0}, L);  // on the limits: unchanged
  EXPECT_EQ(out.tau_u, -50.0);
  EXPECT_EQ(out.tau_r, 30.0);
}

// ---------------------------------------------------------------------------- disturbance

namespace {
// Tolerance for comparing a cos(w t) with a sin(w t + pi/2) and sums of such terms: the argument
// w t + pi/2 is rounded (eps (|w t| + pi/2)), kPi/2 differs from pi/2 by < eps, and sin/cos
// carry < 1 ulp. Per unit amplitude:
double sinusoid_tol(double omega, double t) {
  return 2.0 * kEps * (std::abs(omega * t) + kPi) + kTrigUlps;
}
}  // namespace

TEST(DisturbancePresets, PaperWeakIsEq94) {
  const auto d = find_disturbance_preset("paper-weak");
  ASSERT_TRUE(d.has_value());
  std::mt19937_64 rng(kSeed + 8);
  std::uniform_real_distribution<double> time(0.0, 1000.0);
  for (int i = 0; i < kRandomCases; ++i) {
    const double t = time(rng);
    const BodyForce b = (*d)(t);
    EXPECT_NEAR(b.u, 2.0 * std::sin(0.1 * t) + 1.0 * std::cos(0.05 * t),
                3.0 * sinusoid_tol(0.1, t));
    EXPECT_NEAR(b.v, 1.0 * std::sin(0.05 * t), sinusoid_tol(0.05, t));
    EXPECT_NEAR(b.r, 2.0 * std::sin(0.1 * t) + 0.2 * std::cos(0.05 * t),
                2.2 * sinusoid_tol(0.1, t));
  }
  EXPECT_DOUBLE_EQ(d->u.bound(), 3.0);
  EXPECT_DOUBLE_EQ(d->v.bound(), 1.0);
  EXPECT_DOUBLE_EQ(d->r.bound(), 2.2);
}

TEST(DisturbancePresets, PaperStrongIsEq95) {
  const auto d = find_disturbance_preset("paper-strong");
  ASSERT_TRUE(d.has_value());
  std::mt19937_64 rng(kSeed + 9);
  std::uniform_real_distribution<double> time(0.0, 1000.0);
  for (int i = 0; i < kRandomCases; ++i) {
    const double t = time(rng);
    const BodyForce b = (*d)(t);
    EXPECT_NEAR(b.u, 3.0 * std::sin(0.1 * t) + 1.5 * std::cos(0.05 * t),
                4.5 * sinusoid_tol(0.1, t));
    EXPECT_NEAR(b.v, 2.0 * std::sin(0.05 * t), 2.0 * sinusoid_tol(0.05, t));
    EXPECT_NEAR(b.r, 2.0 * std::sin(0.1 * t) + 3.0 * std::cos(0.05 * t),
                5.0 * sinusoid_tol(0.1, t));
  }
  EXPECT_DOUBLE_EQ(d->u.bound(), 4.5);
  EXPECT_DOUBLE_EQ(d->v.bound(), 2.0);
  EXPECT_DOUBLE_EQ(d->r.bound(), 5.0);
}

TEST(DisturbancePresets, NoneIsZeroAndUnknownIsRejected) {
  const auto d = find_disturbance_preset("none");
  ASSERT_TRUE(d.has_value());
  for (double t : {0.0, 1.0, 123.4}) {
    const BodyForce b = (*d)(t);
    EXPECT_EQ(b.u, 0.0);
    EXPECT_EQ(b.v, 0.0);
    EXPECT_EQ(b.r, 0.0);
  }
  EXPECT_FALSE(find_disturbance_preset("paper-medium").has_value());
}

TEST(DisturbanceSignal, BoundHoldsAndIsAttainedByConstructiveSum) {
  DisturbanceSignal s;
  s.constant = -0.5;
  ASSERT_TRUE(s.add(2.0, 1.0, 0.0));
  ASSERT_TRUE(s.add(-1.0, 3.0, 0.3));
  EXPECT_DOUBLE_EQ(s.bound(), 3.5);  // |const| + sum |a_k|, signs ignored
  // |b(t)| <= bound for every t
  for (int i = 0; i <= 100000; ++i) {
    const double t = 1e-3 * i;
    EXPECT_LE(std::abs(s(t)), s.bound() + 4.0 * sinusoid_tol(3.0, t));
  }
  // Same-frequency terms in phase add up to the bound exactly at the crest.
  DisturbanceSignal crest;
  crest.constant = 1.0;
  crest.add(2.0, 0.5, 0.0);
  crest.add(3.0, 0.5, 0.0);
  const double t_crest = (kPi / 2.0) / 0.5;
  EXPECT_NEAR(crest(t_crest), crest.bound(), 6.0 * sinusoid_tol(0.5, t_crest));
  // capacity: the (kMaxTerms + 1)-th term is refused and does not change the signal
  DisturbanceSignal full;
  for (std::size_t k = 0; k < DisturbanceSignal::kMaxTerms; ++k) EXPECT_TRUE(full.add(1.0, 1.0, 0));
  EXPECT_FALSE(full.add(100.0, 1.0, 0.0));
  EXPECT_EQ(full.count, DisturbanceSignal::kMaxTerms);
  EXPECT_DOUBLE_EQ(full.bound(), static_cast<double>(DisturbanceSignal::kMaxTerms));
}
