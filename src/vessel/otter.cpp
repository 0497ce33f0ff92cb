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

/// The station x_i = -L/2 + i L/strips of the cross-flow sum, as PVS's crossFlowDrag places it.
double station(const OtterModel& m, int i) {
  return -0.5 * m.length + i * (m.length / m.strips);
}

/// station_moments[k][p] = sum_{i >= k} x_i^p - sum_{i < k} x_i^p (OtterModel).
void fill_station_moments(OtterModel& m) {
  const int n = m.strips + 1;
  m.station_x0 = -0.5 * m.length;
  m.station_dx = m.length / m.strips;
  m.station_inv_dx = m.strips / m.length;
  for (int k = 0; k <= n; ++k)
    for (int p = 0; p < 4; ++p) {
      double d = 0.0;
      for (int i = 0; i < n; ++i) d += (i >= k ? 1.0 : -1.0) * std::pow(station(m, i), p);
      m.station_moments[k][p] = d;
    }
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
  if (m.strips < 1 || m.strips > OtterModel::kMaxStrips)
    throw std::logic_error("otter: the station table holds at most kMaxStrips strips");
  fill_station_moments(m);

  m.n_max = std::sqrt(0.5 * kBollardForward * g / m.k_pos);
  m.n_min = -std::sqrt(0.5 * kBollardReverse * g / m.k_neg);
  m.lever = kPontoonY;
  return m;
}

namespace {

/// otter_thrust() for the derivative: the public function may be interposed in a shared library
/// (-fPIC), so the compiler would not inline it there.
inline void thrust_of(const OtterModel& m, const double n[2], double thrust[2]) {
  for (int i = 0; i < 2; ++i) {
    const double ni = std::clamp(n[i], m.n_min, m.n_max);
    thrust[i] = (ni > 0.0 ? m.k_pos : m.k_neg) * ni * std::abs(ni);
  }
}

}  // namespace

void otter_thrust(const OtterModel& m, const double n[2], double thrust[2]) {
  thrust_of(m, n, thrust);
}

namespace {

/// cos a and sin a. For |a| <= 0.25 rad (the roll and pitch of an upright craft) by their Taylor
/// series to a^12 and a^13, whose first omitted terms (a^14/14!, a^15/15!) lie below 5e-20:
/// the library's value to rounding, at a quarter of its cost; otherwise the library's.
void cos_sin_small(double a, double& c, double& s) {
  if (std::abs(a) <= 0.25) {
    // 1/(2k)! and 1/(2k+1)!, k = 0..6, by Horner's rule in a^2
    static constexpr double kc[] = {1.0,           -1.0 / 2.0,       1.0 / 24.0,       -1.0 / 720.0,
                                    1.0 / 40320.0, -1.0 / 3628800.0, 1.0 / 479001600.0};
    static constexpr double ks[] = {1.0,
                                    -1.0 / 6.0,
                                    1.0 / 120.0,
                                    -1.0 / 5040.0,
                                    1.0 / 362880.0,
                                    -1.0 / 39916800.0,
                                    1.0 / 6227020800.0};
    const double a2 = a * a;
    c = kc[6];
    s = ks[6];
    for (int k = 5; k >= 0; --k) {
      c = kc[k] + a2 * c;
      s = ks[k] + a2 * s;
    }
    s *= a;
  } else {
    c = std::cos(a);
    s = std::sin(a);
  }
}

}  // namespace

AttitudeTrig attitude_trig(const OtterState& s) {
  AttitudeTrig t;
  cos_sin_small(s.eta[3], t.cphi, t.sphi);
  cos_sin_small(s.eta[4], t.cth, t.sth);
  t.cpsi = std::cos(s.eta[5]);
  t.spsi = std::sin(s.eta[5]);
  return t;
}

namespace {

/// The cross-flow drag of the strips in closed form (Yh, Nh) = -c sum_i (1, x_i) |v + x_i r|
/// (v + x_i r), the sum PVS's crossFlowDrag forms strip by strip. Each term is +-(v + x_i r)^2,
/// the sign that of v + x_i r, which is monotone in i: the stations split at one index k, and the
/// sum is v^2 D_0 + 2 v r D_1 + r^2 D_2 (x-weighted: D_1, D_2, D_3) with D_p the signed moment
/// sums of the stations on either side of k (station_moments). k is found as the reference loop
/// would classify the stations (the sign of v + x_i r, computed alike), so only the rounding
/// differs from the loop (OtterDerivative.EqualsTheStraightforwardEvaluation).
/// k: on entry a guess of the split (the previous stage's, or -1 for none), on exit the split.
inline void crossflow_drag(const OtterModel& m, double v, double r, int& k, double& Yh,
                           double& Nh) {
  const int n = m.strips + 1;
  const double x0 = m.station_x0, dx = m.station_dx;
  // side(i): station i is on the k-or-later side (v + x_i r > 0 when r >= 0, <= 0 when r < 0).
  const bool rising = r >= 0.0;
  auto later = [&](int i) { return (v + (x0 + i * dx) * r > 0.0) == rising; };
  if (k >= 0 && k <= n) {
    // the stages of a step move the crossing by a station at most: no division on their path
  } else if (r != 0.0) {
    const double est = (-v / r - x0) * m.station_inv_dx;          // the zero crossing, in stations
    k = est >= 0.0 ? (est <= n ? static_cast<int>(est) : n) : 0;  // NaN: 0
  } else {
    k = v > 0.0 ? 0 : n;
  }
  while (k > 0 && later(k - 1)) --k;
  while (k < n && !later(k)) ++k;
  const double* D = m.station_moments[k];
  const double c = rising ? -m.crossflow : m.crossflow;
  const double vv = v * v, vr2 = 2.0 * v * r, rr = r * r;
  Yh = c * (vv * D[0] + vr2 * D[1] + rr * D[2]);
  Nh = c * (vv * D[1] + vr2 * D[2] + rr * D[3]);
}

/// otter_derivative() for commands n_c already clamped to the limits and inv_Tn = 1 / T_n: what
/// stays the same for the four stages of a step is computed once by otter_rk4_step().
/// State and Rates: OtterState, or the Stage of an RK4 step below (no zero initialisation).
/// kCurrent false: in still water (current_north = current_east = 0), the current's terms left
/// out (they are exact zeros there), so the velocities' rates do not wait for the heading's trig.
/// k_split: crossflow_drag()'s guess and result.
template <bool kCurrent, class State, class Rates>
inline void derivative(const OtterModel& m, double inv_Tn, const State& s, const AttitudeTrig& tr,
                       const double n_c[2], double current_north, double current_east,
                       const BodyForce& b, int& k_split, Rates& ds) {
  // The craft is symmetric about its centreline plane: rg, rp have no y component and Ig no
  // xy, yz products (make_otter_model), so M and its inverse split into the longitudinal
  // block (u, w, q) and the lateral one (v, p, r), and the cross products below are written
  // with those zeros left out.
  const double* nu = s.nu;
  // Current in BODY (irrotational, constant in NED), relative velocity and the acceleration of
  // the current's body components as the craft turns (PVS: Dnu_c = [r v_c, -r u_c, 0, ...]).
  const double u_c = kCurrent ? current_north * tr.cpsi + current_east * tr.spsi : 0.0;
  const double v_c = kCurrent ? -current_north * tr.spsi + current_east * tr.cpsi : 0.0;
  const double ur = nu[0] - u_c, vr = nu[1] - v_c, wr = nu[2];
  const double p = nu[3], q = nu[4], r = nu[5];  // angular velocity, relative and absolute
  const double xg = m.rg[0], zg = m.rg[2], mt = m.m_total;

  // Coriolis and centripetal forces C_RB(nu_r) nu_r + C_A(nu_r) nu_r. C_RB as PVS forms it
  // (CRB_CG = [m S(w), 0; 0, -S(Ig w)] moved to the CO by H(rg)): force f = w x m (v + w x rg),
  // moment rg x f + w x (Ig w). C_A of a diagonal M_A (m2c, Fossen 2021, ch. 6) with
  // a = M_A11 nu_r1, b = M_A22 w: force w x a, moment nu_r1 x a + w x b. The two w x terms of
  // the moment are summed before the cross product (w x Ig w + w x b = w x (Ig w + b)).
  const double g0 = mt * (ur + q * zg), g1 = mt * (vr + r * xg - p * zg), g2 = mt * (wr - q * xg);
  const double f0 = q * g2 - r * g1, f1 = r * g0 - p * g2, f2 = p * g1 - q * g0;  // C_RB force
  const double a0 = m.MA[0] * ur, a1 = m.MA[1] * vr, a2 = m.MA[2] * wr;
  const double h0 = m.Ig[0][0] * p + m.Ig[0][2] * r + m.MA[3] * p;  // Ig w + b
  const double h1 = (m.Ig[1][1] + m.MA[4]) * q;
  const double h2 = m.Ig[2][0] * p + m.Ig[2][2] * r + m.MA[5] * r;
  const double fc0 = f0 + (q * a2 - r * a1), fc1 = f1 + (r * a0 - p * a2),
               fc2 = f2 + (p * a1 - q * a0);                              // C_RB + C_A force
  const double mc0 = -zg * f1 + (q * h2 - r * h1) + (vr * a2 - wr * a1);  // and moment
  const double mc1 = zg * f0 - xg * f2 + (r * h0 - p * h2) + (wr * a0 - ur * a2);
  const double mc2 = xg * f1 + (p * h1 - q * h0) + (ur * a1 - vr * a0);

  // Propellers: T = k n|n| of the actual shaft speeds; surge force and yaw moment.
  double thrust[2];
  thrust_of(m, s.n, thrust);
  const double l1 = -m.lever, l2 = m.lever;

  double Yh, Nh;
  crossflow_drag(m, vr, r, k_split, Yh, Nh);

  // Restoring forces G eta of the pontoons, G = H(r_cf)^T diag(0, 0, G33, G44, G55, 0) H(r_cf)
  // with the centre of flotation at x = lcf: heave and pitch coupled through lcf.
  const double heave = m.G33 * (s.eta[2] - m.lcf * s.eta[4]);
  const double pitch = m.G55 * s.eta[4] - m.lcf * heave;
  // Payload weight as an external force in BODY (PVS g_0): R^T [0, 0, mp g] and its moment
  // rp x f_p (rp = (xp, 0, zp)).
  const double wp = m.params.payload_mass * m.gravity;
  const double fp0 = -tr.sth * wp, fp1 = tr.cth * tr.sphi * wp, fp2 = tr.cth * tr.cphi * wp;
  const double xp = m.rp[0], zp = m.rp[2];

  // Linear damping on the relative velocity plus the quadratic yaw term N_r 10 |r| r.
  const double* D = m.D;
  double sum[6];
  sum[0] = -D[0] * ur + thrust[0] + thrust[1] - fc0 + fp0 + b.u;
  sum[1] = -D[1] * vr + Yh - fc1 + fp1 + b.v;
  sum[2] = -D[2] * wr - heave - fc2 + fp2;
  sum[3] = -D[3] * p - m.G44 * s.eta[3] - mc0 - zp * fp1;
  sum[4] = -D[4] * q - pitch - mc1 + (zp * fp0 - xp * fp2);
  sum[5] = -D[5] * r - m.yaw_quadratic * D[5] * std::abs(r) * r - l1 * thrust[0] - l2 * thrust[1] +
           Nh - mc2 + xp * fp1 + b.r;

  // nu' = M^-1 sum, block by block, plus the current's apparent acceleration.
  const double(*Mi)[6] = m.Minv;
  ds.nu[0] = Mi[0][0] * sum[0] + Mi[0][2] * sum[2] + Mi[0][4] * sum[4];
  ds.nu[2] = Mi[2][0] * sum[0] + Mi[2][2] * sum[2] + Mi[2][4] * sum[4];
  ds.nu[4] = Mi[4][0] * sum[0] + Mi[4][2] * sum[2] + Mi[4][4] * sum[4];
  ds.nu[1] = Mi[1][1] * sum[1] + Mi[1][3] * sum[3] + Mi[1][5] * sum[5];
  if constexpr (kCurrent) {
    ds.nu[0] += r * v_c;
    ds.nu[1] -= r * u_c;
  }
  ds.nu[3] = Mi[3][1] * sum[1] + Mi[3][3] * sum[3] + Mi[3][5] * sum[5];
  ds.nu[5] = Mi[5][1] * sum[1] + Mi[5][3] * sum[3] + Mi[5][5] * sum[5];

  // Kinematics (Fossen 2021, ch. 2): position rate R_zyx(phi, theta, psi) nu1, Euler angle
  // rates T(phi, theta) nu2.
  const double cf = tr.cphi, sf = tr.sphi, ct = tr.cth, st = tr.sth, cp = tr.cpsi, sp = tr.spsi;
  const double u = nu[0], v = nu[1], ww = nu[2];
  const double sfst = sf * st, cfst = cf * st;
  ds.eta[0] = cp * ct * u + (-sp * cf + cp * sfst) * v + (sp * sf + cp * cfst) * ww;
  ds.eta[1] = sp * ct * u + (cp * cf + sp * sfst) * v + (-cp * sf + sp * cfst) * ww;
  ds.eta[2] = -st * u + ct * sf * v + ct * cf * ww;
  const double inv_ct = 1.0 / ct, a = sf * q + cf * r;
  ds.eta[3] = p + st * inv_ct * a;
  ds.eta[4] = cf * q - sf * r;
  ds.eta[5] = a * inv_ct;

  // Shaft dynamics: first-order lag towards the command (PVS otter.py: n' = (n_c - n) / T_n),
  // and a bound on the shaft acceleration |n'| <= propeller_rate_limit (ours: PVS and MSS have
  // none; +infinity, the default, leaves the lag alone).
  const double lim = m.params.propeller_rate_limit;
  for (int i = 0; i < 2; ++i) ds.n[i] = std::clamp((n_c[i] - s.n[i]) * inv_Tn, -lim, lim);
}

}  // namespace

void otter_derivative(const OtterModel& m, const OtterState& s, const AttitudeTrig& tr,
                      const double n_cmd[2], double current_north, double current_east,
                      const BodyForce& b, OtterState& ds) {
  const double n_c[2] = {std::clamp(n_cmd[0], m.n_min, m.n_max),
                         std::clamp(n_cmd[1], m.n_min, m.n_max)};
  const double inv_Tn = 1.0 / m.params.propeller_time_constant;
  int k = -1;
  if (current_north == 0.0 && current_east == 0.0)
    derivative<false>(m, inv_Tn, s, tr, n_c, 0.0, 0.0, b, k, ds);
  else
    derivative<true>(m, inv_Tn, s, tr, n_c, current_north, current_east, b, k, ds);
}

namespace {

/// A state or a rate of an RK4 stage: the members of OtterState, left uninitialised (every
/// member is written before it is read).
struct Stage {
  double eta[6];
  double nu[6];
  double n[2];
};

Stage axpy(const OtterState& s, double a, const Stage& d) {
  Stage r;
  for (int i = 0; i < 6; ++i) {
    r.eta[i] = s.eta[i] + a * d.eta[i];
    r.nu[i] = s.nu[i] + a * d.nu[i];
  }
  r.n[0] = s.n[0] + a * d.n[0];
  r.n[1] = s.n[1] + a * d.n[1];
  return r;
}

/// cos_sin_shifted() (core/math.hpp) with its series' divisions by constants replaced by
/// products with their reciprocals (a rounding of the last term's last bit; the same series and
/// threshold), nine of these a step, whose divisions cost more than the rest of the series; and
/// two terms fewer for the small changes of roll and pitch (|delta| < 2e-3).
void cos_sin_shifted_fast(double c, double s, double delta, double angle, double& c_out,
                          double& s_out) {
  const double d2 = delta * delta;
  if (std::abs(delta) < 2e-3) {  // first omitted terms delta^6/6!, delta^7/7! below 1e-19
    const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 * (1.0 / 12.0));
    const double sd = delta * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0)));
    c_out = c * cd - s * sd;
    s_out = s * cd + c * sd;
  } else if (std::abs(delta) < 0.02) {
    const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0)));
    const double sd =
        delta * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
    c_out = c * cd - s * sd;
    s_out = s * cd + c * sd;
  } else {
    c_out = std::cos(angle);
    s_out = std::sin(angle);
  }
}

/// The attitude trig of s + a d from that of s (no library call for the small angle changes of
/// a stage).
AttitudeTrig shifted(const AttitudeTrig& t, const Stage& x, double a, const Stage& d) {
  AttitudeTrig o;
  cos_sin_shifted_fast(t.cphi, t.sphi, a * d.eta[3], x.eta[3], o.cphi, o.sphi);
  cos_sin_shifted_fast(t.cth, t.sth, a * d.eta[4], x.eta[4], o.cth, o.sth);
  cos_sin_shifted_fast(t.cpsi, t.spsi, a * d.eta[5], x.eta[5], o.cpsi, o.spsi);
  return o;
}

/// The classical RK4 step of otter_rk4_step(), the current's terms kept or not (derivative()).
template <bool kCurrent>
OtterState rk4(const OtterModel& m, double inv_Tn, const OtterState& s, const AttitudeTrig& t1,
               const double n_c[2], double cn, double ce, const BodyForce b[3], double dt) {
  Stage k1, k2, k3, k4;
  int split = -1;  // the cross-flow split, handed from stage to stage
  derivative<kCurrent>(m, inv_Tn, s, t1, n_c, cn, ce, b[0], split, k1);
  const Stage x2 = axpy(s, 0.5 * dt, k1);
  derivative<kCurrent>(m, inv_Tn, x2, shifted(t1, x2, 0.5 * dt, k1), n_c, cn, ce, b[1], split, k2);
  const Stage x3 = axpy(s, 0.5 * dt, k2);
  derivative<kCurrent>(m, inv_Tn, x3, shifted(t1, x3, 0.5 * dt, k2), n_c, cn, ce, b[1], split, k3);
  const Stage x4 = axpy(s, dt, k3);
  derivative<kCurrent>(m, inv_Tn, x4, shifted(t1, x4, dt, k3), n_c, cn, ce, b[2], split, k4);
  const double w = dt / 6.0;
  OtterState r;
  for (int i = 0; i < 6; ++i) {
    r.eta[i] = s.eta[i] + w * (k1.eta[i] + 2.0 * (k2.eta[i] + k3.eta[i]) + k4.eta[i]);
    r.nu[i] = s.nu[i] + w * (k1.nu[i] + 2.0 * (k2.nu[i] + k3.nu[i]) + k4.nu[i]);
  }
  for (int i = 0; i < 2; ++i) r.n[i] = s.n[i] + w * (k1.n[i] + 2.0 * (k2.n[i] + k3.n[i]) + k4.n[i]);
  return r;
}

}  // namespace

OtterState otter_rk4_step(const OtterModel& m, const OtterState& s, const double n_cmd[2],
                          const CurrentVelocity& current, double dt, const BodyForce* b) {
  static constexpr BodyForce kNone[3] = {};
  if (!b) b = kNone;
  double cn = 0.0, ce = 0.0;  // NED components; no trig for still water
  if (current.speed != 0.0) {
    cn = current.speed * std::cos(current.direction);
    ce = current.speed * std::sin(current.direction);
  }
  const double n_c[2] = {std::clamp(n_cmd[0], m.n_min, m.n_max),
                         std::clamp(n_cmd[1], m.n_min, m.n_max)};
  const double inv_Tn = 1.0 / m.params.propeller_time_constant;
  const AttitudeTrig t1 = attitude_trig(s);
  return cn == 0.0 && ce == 0.0 ? rk4<false>(m, inv_Tn, s, t1, n_c, cn, ce, b, dt)
                                : rk4<true>(m, inv_Tn, s, t1, n_c, cn, ce, b, dt);
}

double otter_kinetic_energy(const OtterModel& m, const OtterState& s) {
  double e = 0.0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) e += s.nu[i] * m.M[i][j] * s.nu[j];
  return 0.5 * e;
}

TwinThrusters otter_thrusters(const OtterModel& m) {
  return {m.lever, m.k_pos, m.k_neg, m.n_min, m.n_max, m.params.propeller_time_constant};
}

VesselParams otter_nominal(const OtterModel& m) {
  return {m.M[0][0], m.M[1][1], m.M[5][5], m.D[0], m.D[1], m.D[5]};
}

}  // namespace coxswain
