// The Otter's derivative and RK4 step as src/vessel/otter.cpp computes them (block-diagonal
// inverse mass matrix, the cross-flow sum in closed form, series for the small angles) against a
// straightforward evaluation of the same equations kept here: generic cross products, the full
// 6x6 inverse, the strip loop of PVS's crossFlowDrag, the library's sin and cos.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "coxswain/vessel/otter.hpp"

using namespace coxswain;

namespace {

void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/// The derivative as otter.cpp formed it before it was made cheaper (same equations and
/// sources: docs/vessels.md), every term evaluated on its own.
OtterState reference_derivative(const OtterModel& m, const OtterState& s, const double n_cmd[2],
                                double cn, double ce, const BodyForce& b) {
  const double cf = std::cos(s.eta[3]), sf = std::sin(s.eta[3]);
  const double ct = std::cos(s.eta[4]), st = std::sin(s.eta[4]);
  const double cp = std::cos(s.eta[5]), sp = std::sin(s.eta[5]);
  const double* nu = s.nu;
  const double u_c = cn * cp + ce * sp, v_c = -cn * sp + ce * cp;
  const double nr[6] = {nu[0] - u_c, nu[1] - v_c, nu[2], nu[3], nu[4], nu[5]};
  const double* w = nu + 3;
  double wxrg[3], vcg[3], f_rb[3], m_rb[3], Igw[3], wIgw[3];
  cross(w, m.rg, wxrg);
  for (int i = 0; i < 3; ++i) vcg[i] = nr[i] + wxrg[i];
  cross(w, vcg, f_rb);
  for (double& f : f_rb) f *= m.m_total;
  for (int i = 0; i < 3; ++i) Igw[i] = m.Ig[i][0] * w[0] + m.Ig[i][1] * w[1] + m.Ig[i][2] * w[2];
  cross(m.rg, f_rb, m_rb);
  cross(w, Igw, wIgw);
  for (int i = 0; i < 3; ++i) m_rb[i] += wIgw[i];
  const double p1[3] = {m.MA[0] * nr[0], m.MA[1] * nr[1], m.MA[2] * nr[2]};
  const double p2[3] = {m.MA[3] * w[0], m.MA[4] * w[1], m.MA[5] * w[2]};
  double f_a[3], m_a1[3], m_a2[3];
  cross(w, p1, f_a);
  cross(nr, p1, m_a1);
  cross(w, p2, m_a2);
  double thrust[2];
  otter_thrust(m, s.n, thrust);
  double Yh = 0.0, Nh = 0.0;
  const double dx = m.length / m.strips;
  for (int i = 0; i <= m.strips; ++i) {
    const double x = -0.5 * m.length + i * dx;
    const double vx = nr[1] + x * nr[5];
    Yh -= m.crossflow * std::abs(vx) * vx;
    Nh -= m.crossflow * x * std::abs(vx) * vx;
  }
  const double heave = m.G33 * (s.eta[2] - m.lcf * s.eta[4]);
  const double Geta[6] = {0, 0, heave, m.G44 * s.eta[3], m.G55 * s.eta[4] - m.lcf * heave, 0};
  const double wp = m.params.payload_mass * m.gravity;
  const double f_p[3] = {-st * wp, ct * sf * wp, ct * cf * wp};
  double m_p[3];
  cross(m.rp, f_p, m_p);
  double sum[6];
  for (int i = 0; i < 6; ++i) sum[i] = -m.D[i] * nr[i] - Geta[i];
  sum[5] -= m.yaw_quadratic * m.D[5] * std::abs(nr[5]) * nr[5];
  sum[0] += thrust[0] + thrust[1] - f_rb[0] - f_a[0] + f_p[0] + b.u;
  sum[1] += Yh - f_rb[1] - f_a[1] + f_p[1] + b.v;
  sum[2] += -f_rb[2] - f_a[2] + f_p[2];
  sum[3] += -m_rb[0] - m_a1[0] - m_a2[0] + m_p[0];
  sum[4] += -m_rb[1] - m_a1[1] - m_a2[1] + m_p[1];
  sum[5] += m.lever * (thrust[0] - thrust[1]) + Nh - m_rb[2] - m_a1[2] - m_a2[2] + m_p[2] + b.r;
  OtterState ds;
  for (int i = 0; i < 6; ++i) {
    double a = 0.0;
    for (int j = 0; j < 6; ++j) a += m.Minv[i][j] * sum[j];
    ds.nu[i] = a;
  }
  ds.nu[0] += nu[5] * v_c;
  ds.nu[1] -= nu[5] * u_c;
  const double u = nu[0], v = nu[1], ww = nu[2];
  ds.eta[0] = cp * ct * u + (-sp * cf + cp * st * sf) * v + (sp * sf + cp * cf * st) * ww;
  ds.eta[1] = sp * ct * u + (cp * cf + sf * st * sp) * v + (-cp * sf + st * sp * cf) * ww;
  ds.eta[2] = -st * u + ct * sf * v + ct * cf * ww;
  ds.eta[3] = w[0] + sf * st / ct * w[1] + cf * st / ct * w[2];
  ds.eta[4] = cf * w[1] - sf * w[2];
  ds.eta[5] = (sf * w[1] + cf * w[2]) / ct;
  const double lim = m.params.propeller_rate_limit;
  for (int i = 0; i < 2; ++i) {
    double rate =
        (std::clamp(n_cmd[i], m.n_min, m.n_max) - s.n[i]) / m.params.propeller_time_constant;
    if (std::abs(rate) > lim) rate = std::copysign(lim, rate);
    ds.n[i] = rate;
  }
  return ds;
}

/// Classical RK4 of the reference derivative.
OtterState reference_step(const OtterModel& m, const OtterState& s, const double n_cmd[2],
                          double cn, double ce, double h, const BodyForce b[3]) {
  auto axpy = [](const OtterState& x, double a, const OtterState& d) {
    OtterState r = x;
    for (int i = 0; i < 6; ++i) {
      r.eta[i] += a * d.eta[i];
      r.nu[i] += a * d.nu[i];
    }
    for (int i = 0; i < 2; ++i) r.n[i] += a * d.n[i];
    return r;
  };
  const OtterState k1 = reference_derivative(m, s, n_cmd, cn, ce, b[0]);
  const OtterState k2 = reference_derivative(m, axpy(s, 0.5 * h, k1), n_cmd, cn, ce, b[1]);
  const OtterState k3 = reference_derivative(m, axpy(s, 0.5 * h, k2), n_cmd, cn, ce, b[1]);
  const OtterState k4 = reference_derivative(m, axpy(s, h, k3), n_cmd, cn, ce, b[2]);
  OtterState r = s;
  for (int i = 0; i < 6; ++i) {
    r.eta[i] += h / 6.0 * (k1.eta[i] + 2.0 * (k2.eta[i] + k3.eta[i]) + k4.eta[i]);
    r.nu[i] += h / 6.0 * (k1.nu[i] + 2.0 * (k2.nu[i] + k3.nu[i]) + k4.nu[i]);
  }
  for (int i = 0; i < 2; ++i) r.n[i] += h / 6.0 * (k1.n[i] + 2.0 * (k2.n[i] + k3.n[i]) + k4.n[i]);
  return r;
}

/// Random states over and beyond what the craft meets: roll and pitch to 0.4 rad (past the
/// small-angle series' 0.25), headings of several turns, shaft speeds past their limits.
struct Sample {
  OtterState s;
  double n_cmd[2];
  double current_speed, current_direction;
  BodyForce b[3];
};

Sample random_sample(std::mt19937_64& g) {
  auto U = [&](double a) { return std::uniform_real_distribution<double>(-a, a)(g); };
  Sample x;
  const double eta[6] = {100, 100, 0.2, 0.4, 0.4, 20};
  const double nu[6] = {4, 2, 0.5, 1, 1, 1.5};
  for (int i = 0; i < 6; ++i) {
    x.s.eta[i] = U(eta[i]);
    x.s.nu[i] = U(nu[i]);
  }
  x.s.n[0] = U(120);
  x.s.n[1] = U(120);
  x.n_cmd[0] = U(120);
  x.n_cmd[1] = U(120);
  x.current_speed = 0.5 + U(0.5);
  x.current_direction = U(3.2);
  for (BodyForce& f : x.b) f = {U(20), U(20), U(10)};
  return x;
}

/// |a - b| <= tol max(1, |b|) for every component of the 14.
void expect_close(const OtterState& a, const OtterState& b, double tol, int k) {
  auto near = [&](double x, double y, const char* what, int i) {
    EXPECT_LE(std::abs(x - y), tol * std::max(1.0, std::abs(y))) << what << i << " sample " << k;
  };
  for (int i = 0; i < 6; ++i) {
    near(a.eta[i], b.eta[i], "eta", i);
    near(a.nu[i], b.nu[i], "nu", i);
  }
  for (int i = 0; i < 2; ++i) near(a.n[i], b.n[i], "n", i);
}

}  // namespace

TEST(OtterDerivative, EqualsTheStraightforwardEvaluation) {
  // 2000 random states, in a current or in still water, with and without a shaft rate limit,
  // plus the cross-flow sum's special cases: no yaw rate, no sway and no yaw rate, and a station
  // exactly at the zero crossing of v + x r (v = 0.5, r = 1: x = -0.5, station 5).
  OtterModel m = make_otter_model({});
  std::mt19937_64 g(20261216);
  for (int k = 0; k < 2003; ++k) {
    Sample x = random_sample(g);
    if (k % 4 == 1) x.current_speed = 0.0;
    m.params.propeller_rate_limit = k % 3 == 0 ? 200.0 : std::numeric_limits<double>::infinity();
    if (k == 2000) x.s.nu[5] = 0.0;
    if (k == 2001) x.s.nu[1] = x.s.nu[5] = 0.0;
    if (k == 2002) {
      x.current_speed = 0.0;
      x.s.nu[1] = 0.5;
      x.s.nu[5] = 1.0;
    }
    const double cn = x.current_speed * std::cos(x.current_direction);
    const double ce = x.current_speed * std::sin(x.current_direction);
    OtterState d;
    otter_derivative(m, x.s, attitude_trig(x.s), x.n_cmd, cn, ce, x.b[0], d);
    expect_close(d, reference_derivative(m, x.s, x.n_cmd, cn, ce, x.b[0]), 1e-12, k);
  }
}

TEST(OtterDerivative, Rk4StepEqualsTheStraightforwardStep) {
  // The step also shifts the stages' sines and cosines by series instead of calling the library,
  // hands the cross-flow split from stage to stage and leaves the current out in still water.
  const OtterModel m = make_otter_model({});
  std::mt19937_64 g(7);
  for (int k = 0; k < 1000; ++k) {
    Sample x = random_sample(g);
    if (k % 4 == 1) x.current_speed = 0.0;  // still water: the step leaves the current's terms out
    if (k % 50 == 7) {  // the yaw rate changes sign within the step: the cross-flow split moves
      x.s.nu[5] = k % 100 == 7 ? 1e-3 : -1e-3;
      x.b[0].r = x.b[1].r = x.b[2].r = k % 100 == 7 ? -60.0 : 60.0;
    }
    const double h = k % 2 ? 0.01 : 0.05;
    const CurrentVelocity c{x.current_speed, x.current_direction};
    const OtterState a = otter_rk4_step(m, x.s, x.n_cmd, c, h, x.b);
    const double cn = c.speed * std::cos(c.direction), ce = c.speed * std::sin(c.direction);
    expect_close(a, reference_step(m, x.s, x.n_cmd, cn, ce, h, x.b), 1e-12, k);
  }
}

TEST(OtterDerivative, SmallAngleSeriesIsTheLibrarysSineAndCosineToRounding) {
  // attitude_trig() evaluates roll and pitch by Taylor series up to |angle| = 0.25 rad.
  double worst = 0.0;
  for (int i = -5000; i <= 5000; ++i) {
    OtterState s;
    s.eta[3] = 0.3 * i / 5000.0;  // past 0.25: the library's values, exactly
    s.eta[4] = -s.eta[3];
    const AttitudeTrig t = attitude_trig(s);
    worst = std::max({worst, std::abs(t.cphi - std::cos(s.eta[3])),
                      std::abs(t.sphi - std::sin(s.eta[3])), std::abs(t.cth - std::cos(s.eta[4])),
                      std::abs(t.sth - std::sin(s.eta[4]))});
  }
  EXPECT_LE(worst, 2.3e-16);  // about one unit in the last place of a value near 1
}

TEST(OtterDerivative, MassMatrixSplitsIntoLongitudinalAndLateralBlocks) {
  // The derivative multiplies by the (u, w, q) and (v, p, r) blocks of M^-1 only: the craft is
  // symmetric about its centreline plane, so the other entries are zero, for any payload.
  OtterParams p;
  p.payload_mass = 40.0;
  p.payload_x = -0.3;
  p.payload_z = -0.1;
  for (const OtterModel& m : {make_otter_model({}), make_otter_model(p)}) {
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        if ((i + j) % 2) {
          EXPECT_EQ(m.M[i][j], 0.0) << i << j;
          EXPECT_EQ(m.Minv[i][j], 0.0) << i << j;
        }
    EXPECT_EQ(m.rg[1], 0.0);
    EXPECT_EQ(m.rp[1], 0.0);
    EXPECT_EQ(m.Ig[0][1], 0.0);
    EXPECT_EQ(m.Ig[1][2], 0.0);
    EXPECT_NE(m.Ig[0][2], 0.0);  // the xz product the blocks keep
  }
}
