#include "coxswain/vessel/otter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "coxswain/core/math.hpp"

namespace coxswain {
namespace {

// Constants of the craft as PVS otter.py gives them (Fossen 2021 for the methods).
constexpr double kRho = 1025.0;           // kg/m^3, sea water
constexpr double kRhoCrossflow = 1026.0;  // kg/m^3, PVS crossFlowDrag's own value
constexpr double kLength = 2.0, kBeam = 1.08;
constexpr double kHullCg[3] = {0.2, 0.0, -0.2};  // m, CG of the hull alone
constexpr double kPontoonBeam = 0.25;            // m
constexpr double kPontoonY = 0.395;              // m, centreline to a pontoon's waterline centroid
constexpr double kPontoonCw = 0.75, kPontoonCb = 0.4;
constexpr double kTSway = 1.0, kTYaw = 1.0;  // s, time constants the damping is sized by
constexpr double kUMax = 6.0 * 0.5144;       // m/s, 6 knots at full thrust
constexpr double kBollardForward = 24.4, kBollardReverse = 13.6;  // kgf, both propellers

void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/// -S(a)^2 = |a|^2 I - a a^T (Fossen 2021, ch. 3: the parallel-axis term).
void minus_s_squared(const double a[3], double scale, double out[3][3]) {
  const double aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = scale * ((i == j ? aa : 0.0) - a[i] * a[j]);
}

/// Hoerner's 2-D cross-flow drag coefficient against B / (2T), the digitised curve PVS's
/// Hoerner() interpolates (Hoerner 1965, Fluid-Dynamic Drag), linear between points, clamped.
double hoerner(double B, double T) {
  static constexpr double x[] = {0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933,
                                 0.5585, 0.6464, 0.8336, 0.9880, 1.3081, 1.6392, 1.8600,
                                 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031};
  static constexpr double y[] = {1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108,
                                 1.0836, 0.9986, 0.8796, 0.8284, 0.7599, 0.6914, 0.6571,
                                 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593};
  const double r = B / (2.0 * T);
  constexpr int n = sizeof x / sizeof x[0];
  if (r <= x[0]) return y[0];
  if (r >= x[n - 1]) return y[n - 1];
  int i = 0;
  while (x[i + 1] < r) ++i;
  return y[i] + (y[i + 1] - y[i]) * (r - x[i]) / (x[i + 1] - x[i]);
}

/// Inverse of a symmetric positive definite 6x6 matrix by Gauss-Jordan elimination; false if a
/// pivot is not positive (not positive definite).
bool invert_spd(const double A[6][6], double inv[6][6]) {
  double a[6][12];
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 12; ++j) a[i][j] = j < 6 ? A[i][j] : (j - 6 == i ? 1.0 : 0.0);
  for (int k = 0; k < 6; ++k) {
    if (!(a[k][k] > 0.0)) return false;  // no pivoting needed for an SPD matrix
    const double p = a[k][k];
    for (int j = 0; j < 12; ++j) a[k][j] /= p;
    for (int i = 0; i < 6; ++i) {
      if (i == k) continue;
      const double f = a[i][k];
      for (int j = 0; j < 12; ++j) a[i][j] -= f * a[k][j];
    }
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) inv[i][j] = a[i][j + 6];
  return true;
}

}  // namespace

OtterModel make_otter_model(const OtterParams& p) {
  OtterParams checked = p;
  check_ranges(checked);
  OtterModel m;
  m.params = p;
  m.length = kLength;
  m.beam = kBeam;
  const double g = m.gravity, mh = p.hull_mass, mp = p.payload_mass;
  m.m_total = mh + mp;
  m.rp[0] = p.payload_x;
  m.rp[1] = 0.0;
  m.rp[2] = p.payload_z;
  for (int i = 0; i < 3; ++i) m.rg[i] = (mh * kHullCg[i] + mp * m.rp[i]) / m.m_total;

  // Inertia dyadic: hull radii of gyration 0.4 B, 0.25 L, 0.25 L about its CG, then the
  // parallel-axis terms of hull and payload as PVS otter.py forms them (-m S(rg)^2 - mp S(rp)^2).
  const double R44 = 0.4 * kBeam, R55 = 0.25 * kLength, R66 = 0.25 * kLength;
  double hull[3][3], pay[3][3];
  minus_s_squared(m.rg, mh, hull);
  minus_s_squared(m.rp, mp, pay);
  const double radii[3] = {R44 * R44, R55 * R55, R66 * R66};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m.Ig[i][j] = (i == j ? mh * radii[i] : 0.0) + hull[i][j] + pay[i][j];

  // M_RB in the CO = H(rg)^T diag(m I, Ig) H(rg) = [m I, -m S(rg); m S(rg), Ig - m S(rg)^2]
  // (Fossen 2021, ch. 3).
  const double mt = m.m_total, *r = m.rg;
  const double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
  double shift[3][3];
  minus_s_squared(r, mt, shift);
  for (int i = 0; i < 3; ++i) {
    m.M[i][i] = mt;
    for (int j = 0; j < 3; ++j) {
      m.M[i][3 + j] = -mt * S[i][j];
      m.M[3 + i][j] = mt * S[i][j];
      m.M[3 + i][3 + j] = m.Ig[i][j] + shift[i][j];
    }
  }
  // Added mass, "best practice" of PVS: -X_udot = 0.1 m, -Y_vdot = 1.5 m, -Z_wdot = m,
  // -K_pdot = 0.2 Ig_xx, -M_qdot = 0.8 Ig_yy, -N_rdot = 1.7 Ig_zz (m the hull mass).
  const double ma[6] = {0.1 * mh,         1.5 * mh,         1.0 * mh,
                        0.2 * m.Ig[0][0], 0.8 * m.Ig[1][1], 1.7 * m.Ig[2][2]};
  for (int i = 0; i < 6; ++i) {
    m.MA[i] = ma[i];
    m.M[i][i] += ma[i];
  }
  if (!invert_spd(m.M, m.Minv))
    throw std::invalid_argument("otter: the mass matrix is not positive definite");

  // Hydrostatics of two pontoons (Fossen 2021, ch. 4): draft from the displaced volume,
  // waterline area and its moments, metacentric heights.
  const double nabla = mt / kRho;
  m.draft = nabla / (2.0 * kPontoonCb * kPontoonBeam * kLength);
  const double T = m.draft, Cw = kPontoonCw;
  const double Aw = Cw * kLength * kPontoonBeam;  // one pontoon
  const double I_T = 2.0 * (1.0 / 12.0) * kLength * std::pow(kPontoonBeam, 3) *
                         (6.0 * Cw * Cw * Cw / ((1.0 + Cw) * (1.0 + 2.0 * Cw))) +
                     2.0 * Aw * kPontoonY * kPontoonY;
  const double I_L = 0.8 * 2.0 * (1.0 / 12.0) * kPontoonBeam * std::pow(kLength, 3);
  const double KB = (1.0 / 3.0) * (5.0 * T / 2.0 - 0.5 * nabla / (kLength * kPontoonBeam));
  const double KG = T - m.rg[2];
  const double GM_T = KB + I_T / nabla - KG, GM_L = KB + I_L / nabla - KG;
  if (!(GM_T > 0.0) || !(GM_L > 0.0))
    throw std::invalid_argument("otter: the payload makes the craft unstable (GM <= 0)");
  m.G33 = kRho * g * 2.0 * Aw;
  m.G44 = kRho * g * nabla * GM_T;
  m.G55 = kRho * g * nabla * GM_L;
  m.lcf = -0.2;

  // Linear damping: surge sized so that full thrust (24.4 kgf) holds 6 knots, sway and yaw by
  // time constants of 1 s, heave, roll, pitch by relative damping 0.3, 0.2, 0.4 of the natural
  // frequencies sqrt(G_ii / M_ii).
  const double w3 = std::sqrt(m.G33 / m.M[2][2]), w4 = std::sqrt(m.G44 / m.M[3][3]),
               w5 = std::sqrt(m.G55 / m.M[4][4]);
  m.D[0] = kBollardForward * g / kUMax;
  m.D[1] = m.M[1][1] / kTSway;
  m.D[2] = 2.0 * 0.3 * w3 * m.M[2][2];
  m.D[3] = 2.0 * 0.2 * w4 * m.M[3][3];
  m.D[4] = 2.0 * 0.4 * w5 * m.M[4][4];
  m.D[5] = m.M[5][5] / kTYaw;

  // Cross-flow drag of one strip: 1/2 rho T C_d(B/2T) dx (PVS crossFlowDrag, 20 strips).
  m.crossflow = 0.5 * kRhoCrossflow * T * hoerner(kPontoonBeam, T) * (kLength / m.strips);

  m.n_max = std::sqrt(0.5 * kBollardForward * g / m.k_pos);
  m.n_min = -std::sqrt(0.5 * kBollardReverse * g / m.k_neg);
  m.lever = kPontoonY;
  return m;
}

void otter_thrust(const OtterModel& m, const double n[2], double thrust[2]) {
  for (int i = 0; i < 2; ++i) {
    const double ni = std::clamp(n[i], m.n_min, m.n_max);
    thrust[i] = (ni > 0.0 ? m.k_pos : m.k_neg) * ni * std::abs(ni);
  }
}

AttitudeTrig attitude_trig(const OtterState& s) {
  return {std::cos(s.eta[3]), std::sin(s.eta[3]), std::cos(s.eta[4]),
          std::sin(s.eta[4]), std::cos(s.eta[5]), std::sin(s.eta[5])};
}

void otter_derivative(const OtterModel& m, const OtterState& s, const AttitudeTrig& tr,
                      const double n_cmd[2], double current_north, double current_east,
                      const BodyForce& b, OtterState& ds) {
  const double* nu = s.nu;
  // Current in BODY (irrotational, constant in NED), relative velocity and the acceleration of
  // the current's body components as the craft turns (PVS: Dnu_c = [r v_c, -r u_c, 0, ...]).
  const double u_c = current_north * tr.cpsi + current_east * tr.spsi;
  const double v_c = -current_north * tr.spsi + current_east * tr.cpsi;
  const double nr[6] = {nu[0] - u_c, nu[1] - v_c, nu[2], nu[3], nu[4], nu[5]};
  const double* w = nu + 3;  // angular velocity, the same relative and absolute

  // C_RB(nu_r) nu_r, the parametrisation independent of the linear velocity (PVS: CRB_CG =
  // [m S(w), 0; 0, -S(Ig w)] moved to the CO by H(rg)): force m w x (v + w x rg), moment
  // rg x force + w x (Ig w).
  double wxrg[3], vcg[3], f_rb[3], m_rb[3], Igw[3], wIgw[3];
  cross(w, m.rg, wxrg);
  for (int i = 0; i < 3; ++i) vcg[i] = nr[i] + wxrg[i];
  cross(w, vcg, f_rb);
  for (int i = 0; i < 3; ++i) f_rb[i] *= m.m_total;
  for (int i = 0; i < 3; ++i) Igw[i] = m.Ig[i][0] * w[0] + m.Ig[i][1] * w[1] + m.Ig[i][2] * w[2];
  cross(m.rg, f_rb, m_rb);
  cross(w, Igw, wIgw);
  for (int i = 0; i < 3; ++i) m_rb[i] += wIgw[i];
  // C_A(nu_r) nu_r of a diagonal M_A (m2c, Fossen 2021 ch. 6): with p1 = M_A11 nu_r1,
  // p2 = M_A22 w: [w x p1; nu_r1 x p1 + w x p2].
  const double p1[3] = {m.MA[0] * nr[0], m.MA[1] * nr[1], m.MA[2] * nr[2]};
  const double p2[3] = {m.MA[3] * w[0], m.MA[4] * w[1], m.MA[5] * w[2]};
  double f_a[3], m_a1[3], m_a2[3];
  cross(w, p1, f_a);
  cross(nr, p1, m_a1);
  cross(w, p2, m_a2);

  // Propellers: T = k n|n| of the actual shaft speeds; surge force and yaw moment.
  double thrust[2];
  otter_thrust(m, s.n, thrust);
  const double l1 = -m.lever, l2 = m.lever;

  // Cross-flow drag by strip theory (PVS crossFlowDrag): stations x = -L/2 ... L/2.
  double Yh = 0.0, Nh = 0.0;
  const double dx = m.length / m.strips;
  for (int i = 0; i <= m.strips; ++i) {
    const double x = -0.5 * m.length + i * dx;
    const double vx = nr[1] + x * nr[5];
    const double ucf = std::abs(vx) * vx;
    Yh -= m.crossflow * ucf;
    Nh -= m.crossflow * x * ucf;
  }

  // Restoring forces G eta of the pontoons, G = H(r_cf)^T diag(0, 0, G33, G44, G55, 0) H(r_cf)
  // with the centre of flotation at x = lcf: heave and pitch coupled through lcf.
  const double heave = m.G33 * (s.eta[2] - m.lcf * s.eta[4]);
  const double Geta[6] = {0.0, 0.0, heave, m.G44 * s.eta[3], m.G55 * s.eta[4] - m.lcf * heave, 0.0};
  // Payload weight as an external force in BODY (PVS g_0): R^T [0, 0, mp g] and its moment.
  const double wp = m.params.payload_mass * m.gravity;
  const double f_p[3] = {-tr.sth * wp, tr.cth * tr.sphi * wp, tr.cth * tr.cphi * wp};
  double m_p[3];
  cross(m.rp, f_p, m_p);

  // Linear damping on the relative velocity plus the quadratic yaw term N_r 10 |r| r.
  double sum[6];
  for (int i = 0; i < 6; ++i) sum[i] = -m.D[i] * nr[i] - Geta[i];
  sum[5] -= m.yaw_quadratic * m.D[5] * std::abs(nr[5]) * nr[5];
  sum[0] += thrust[0] + thrust[1] - f_rb[0] - f_a[0] + f_p[0] + b.u;
  sum[1] += Yh - f_rb[1] - f_a[1] + f_p[1] + b.v;
  sum[2] += -f_rb[2] - f_a[2] + f_p[2];
  sum[3] += -m_rb[0] - m_a1[0] - m_a2[0] + m_p[0];
  sum[4] += -m_rb[1] - m_a1[1] - m_a2[1] + m_p[1];
  sum[5] += -l1 * thrust[0] - l2 * thrust[1] + Nh - m_rb[2] - m_a1[2] - m_a2[2] + m_p[2] + b.r;

  const double nu_c_dot[2] = {nu[5] * v_c, -nu[5] * u_c};
  for (int i = 0; i < 6; ++i) {
    double a = 0.0;
    for (int j = 0; j < 6; ++j) a += m.Minv[i][j] * sum[j];
    ds.nu[i] = a + (i < 2 ? nu_c_dot[i] : 0.0);
  }

  // Kinematics (Fossen 2021, ch. 2): position rate R_zyx(phi, theta, psi) nu1, Euler angle
  // rates T(phi, theta) nu2.
  const double cf = tr.cphi, sf = tr.sphi, ct = tr.cth, st = tr.sth, cp = tr.cpsi, sp = tr.spsi;
  const double u = nu[0], v = nu[1], ww = nu[2];
  ds.eta[0] = cp * ct * u + (-sp * cf + cp * st * sf) * v + (sp * sf + cp * cf * st) * ww;
  ds.eta[1] = sp * ct * u + (cp * cf + sf * st * sp) * v + (-cp * sf + st * sp * cf) * ww;
  ds.eta[2] = -st * u + ct * sf * v + ct * cf * ww;
  const double tt = st / ct;
  ds.eta[3] = w[0] + sf * tt * w[1] + cf * tt * w[2];
  ds.eta[4] = cf * w[1] - sf * w[2];
  ds.eta[5] = (sf * w[1] + cf * w[2]) / ct;

  // Shaft dynamics: first-order lag towards the (clamped) command, optionally rate limited.
  const double T_n = m.params.propeller_time_constant, lim = m.params.propeller_rate_limit;
  for (int i = 0; i < 2; ++i) {
    double rate = (std::clamp(n_cmd[i], m.n_min, m.n_max) - s.n[i]) / T_n;
    if (lim > 0.0) rate = std::clamp(rate, -lim, lim);
    ds.n[i] = rate;
  }
}

namespace {

OtterState axpy(const OtterState& s, double a, const OtterState& d) {
  OtterState r;
  for (int i = 0; i < 6; ++i) {
    r.eta[i] = s.eta[i] + a * d.eta[i];
    r.nu[i] = s.nu[i] + a * d.nu[i];
  }
  r.n[0] = s.n[0] + a * d.n[0];
  r.n[1] = s.n[1] + a * d.n[1];
  return r;
}

/// The attitude trig of s + a d from that of s (cos_sin_shifted: no library call for the small
/// angle changes of a stage).
AttitudeTrig shifted(const AttitudeTrig& t, const OtterState& x, double a, const OtterState& d) {
  AttitudeTrig o;
  cos_sin_shifted(t.cphi, t.sphi, a * d.eta[3], x.eta[3], o.cphi, o.sphi);
  cos_sin_shifted(t.cth, t.sth, a * d.eta[4], x.eta[4], o.cth, o.sth);
  cos_sin_shifted(t.cpsi, t.spsi, a * d.eta[5], x.eta[5], o.cpsi, o.spsi);
  return o;
}

}  // namespace

OtterState otter_rk4_step(const OtterModel& m, const OtterState& s, const double n_cmd[2],
                          const CurrentVelocity& current, double dt, const BodyForce* b) {
  static constexpr BodyForce kNone[3] = {};
  if (!b) b = kNone;
  const double cn = current.speed * std::cos(current.direction);
  const double ce = current.speed * std::sin(current.direction);
  const AttitudeTrig t1 = attitude_trig(s);
  OtterState k1, k2, k3, k4;
  otter_derivative(m, s, t1, n_cmd, cn, ce, b[0], k1);
  const OtterState x2 = axpy(s, 0.5 * dt, k1);
  otter_derivative(m, x2, shifted(t1, x2, 0.5 * dt, k1), n_cmd, cn, ce, b[1], k2);
  const OtterState x3 = axpy(s, 0.5 * dt, k2);
  otter_derivative(m, x3, shifted(t1, x3, 0.5 * dt, k2), n_cmd, cn, ce, b[1], k3);
  const OtterState x4 = axpy(s, dt, k3);
  otter_derivative(m, x4, shifted(t1, x4, dt, k3), n_cmd, cn, ce, b[2], k4);
  const double w = dt / 6.0;
  OtterState r;
  for (int i = 0; i < 6; ++i) {
    r.eta[i] = s.eta[i] + w * (k1.eta[i] + 2.0 * (k2.eta[i] + k3.eta[i]) + k4.eta[i]);
    r.nu[i] = s.nu[i] + w * (k1.nu[i] + 2.0 * (k2.nu[i] + k3.nu[i]) + k4.nu[i]);
  }
  for (int i = 0; i < 2; ++i) r.n[i] = s.n[i] + w * (k1.n[i] + 2.0 * (k2.n[i] + k3.n[i]) + k4.n[i]);
  return r;
}

double otter_kinetic_energy(const OtterModel& m, const OtterState& s) {
  double e = 0.0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) e += s.nu[i] * m.M[i][j] * s.nu[j];
  return 0.5 * e;
}

TwinThrusters otter_thrusters(const OtterModel& m) {
  return {m.lever, m.k_pos, m.k_neg, m.n_min, m.n_max};
}

VesselParams otter_nominal(const OtterModel& m) {
  return {m.M[0][0], m.M[1][1], m.M[5][5], m.D[0], m.D[1], m.D[5]};
}

}  // namespace coxswain
