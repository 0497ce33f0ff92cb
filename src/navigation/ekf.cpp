#include "coxswain/navigation/ekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coxswain/core/math.hpp"
#include "coxswain/navigation/chi_squared.hpp"

namespace coxswain {
namespace {

constexpr int N = NavigationEkf::kStates;
using ConstMatrixMap = Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>>;

/// F - I of one prediction, by its structure: in each of the rows x and y the columns psi, u, v,
/// r; in psi's the column r; with the nominal model in each of u, v, r the columns u, v, r and,
/// with the unmodelled accelerations, that row's d. Every other entry of F - I is 0.
struct Jacobian {
  double pose[2][4];  // rows x, y; columns psi, u, v, r
  double psi_r;       // row psi, column r
  double vel[3][3];   // rows u, v, r; columns u, v, r (nominal model only)
  double dist;        // rows u, v, r; column d_u, d_v, d_r respectively (with the disturbance)
};

/// The model of the header over one period h, with its Jacobian (F - I) when `jac` is given.
/// Position by the heading at the period's middle, psi + h r / 2: second order in h for a
/// steady turn at the cost of the same one sine and cosine as Euler's step.
void step_model(const NavigationSettings& s, NavigationEkf::Vector& x, const Wrench& input,
                Jacobian* jac) {
  using E = NavigationEkf;
  const double h = s.control_period;
  const double psi = x[E::kPsi], u = x[E::kU], v = x[E::kV], r = x[E::kR];
  const double psi_mid = psi + 0.5 * h * r;
  const double c = std::cos(psi_mid), sn = std::sin(psi_mid);
  const double vx = u * c - v * sn, vy = u * sn + v * c;  // eq. (3)
  x[E::kX] += h * vx;
  x[E::kY] += h * vy;
  x[E::kPsi] = wrap_to_pi(psi + h * r);
  if (jac) {
    jac->pose[0][0] = -h * vy;
    jac->pose[0][1] = h * c;
    jac->pose[0][2] = -h * sn;
    jac->pose[0][3] = -0.5 * h * h * vy;
    jac->pose[1][0] = h * vx;
    jac->pose[1][1] = h * sn;
    jac->pose[1][2] = h * c;
    jac->pose[1][3] = 0.5 * h * h * vx;
    jac->psi_r = h;
  }
  if (s.model != NavigationModel::nominal) return;
  const VesselParams& p = s.nominal;
  const NominalAccel f = nominal_accel(p, u, v, r);  // eq. (5), errata's /m33
  x[E::kU] += h * (f.f_u + input.tau_u / p.m11 + x[E::kDu]);
  x[E::kV] += h * (f.f_v + x[E::kDv]);
  x[E::kR] += h * (f.f_r + input.tau_r / p.m33 + x[E::kDr]);
  if (!jac) return;
  // d f / d (u, v, r) of eq. (5).
  const double j[3][3] = {
      {-p.d11 / p.m11, p.m22 * r / p.m11, p.m22 * v / p.m11},
      {-p.m11 * r / p.m22, -p.d22 / p.m22, -p.m11 * u / p.m22},
      {(p.m11 - p.m22) * v / p.m33, (p.m11 - p.m22) * u / p.m33, -p.d33 / p.m33}};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) jac->vel[i][k] = h * j[i][k];
  jac->dist = h;
}

bool finite_all(const double* a, int n) {
  bool ok = true;
  for (int i = 0; i < n; ++i) ok &= std::isfinite(a[i]);
  return ok;
}

}  // namespace

NavigationEkf::NavigationEkf(const NavigationSettings& s) : s_(s) {
  const std::string problem = navigation_settings_problem(s);
  if (!problem.empty()) throw std::invalid_argument("navigation." + problem);
  const double h = s.control_period;
  q_[kU] = q_[kV] = s.accel_noise * s.accel_noise * h;
  q_[kR] = s.yaw_accel_noise * s.yaw_accel_noise * h;
  if (s.disturbance) {
    q_[kDu] = q_[kDv] = s.disturbance_walk * s.disturbance_walk * h;
    q_[kDr] = s.yaw_disturbance_walk * s.yaw_disturbance_walk * h;
  }
  if (s.gyro_bias) q_[kGyroBias] = s.gyro_bias_random_walk * s.gyro_bias_random_walk * h;
  if (s.gnss_bias)
    q_[kGnssBiasN] = q_[kGnssBiasE] = s.gnss_bias_random_walk * s.gnss_bias_random_walk * h;
  // The bias states come last: those off at the end are never touched (their rows and columns
  // stay those of reset(), uncoupled), so the loops stop before them.
  n_ = s.gnss_bias ? kStates : (s.gyro_bias ? kGyroBias + 1 : kGyroBias);
  gate_ = {chi_squared_quantile(s.gate_probability, 1.0),
           chi_squared_quantile(s.gate_probability, 2.0)};
  reset(Measurement{});
}

bool NavigationEkf::active(int i) const {
  if (i == kDu || i == kDv || i == kDr) return s_.disturbance;
  if (i == kGyroBias) return s_.gyro_bias;
  if (i == kGnssBiasN || i == kGnssBiasE) return s_.gnss_bias;
  return i >= 0 && i < kStates;
}

void NavigationEkf::reset(const Measurement& fix) {
  x_.fill(0.0);
  x_[kX] = fix.x;
  x_[kY] = fix.y;
  x_[kPsi] = wrap_to_pi(fix.psi);
  x_[kU] = fix.u;
  x_[kV] = fix.v;
  x_[kR] = fix.r;
  p_.fill(0.0);
  const auto var = [&](int i, double sd) { p_[i * kStates + i] = sd * sd; };
  var(kX, s_.initial_position_sd);
  var(kY, s_.initial_position_sd);
  var(kPsi, s_.initial_heading_sd);
  var(kU, s_.initial_velocity_sd);
  var(kV, s_.initial_velocity_sd);
  var(kR, s_.initial_yaw_rate_sd);
  var(kDu, s_.disturbance ? s_.initial_disturbance_sd : 1.0);
  var(kDv, s_.disturbance ? s_.initial_disturbance_sd : 1.0);
  var(kDr, s_.disturbance ? s_.initial_yaw_disturbance_sd : 1.0);
  // A bias that is on shares the first fix's error: the fix is truth + bias + noise, so the
  // error of truth estimated by the fix is -(bias + noise), correlated -sigma_b^2 with the bias.
  const auto bias = [&](int b, int of, double sd) {
    p_[b * kStates + b] = sd * sd;
    p_[of * kStates + of] += sd * sd;
    p_[b * kStates + of] = p_[of * kStates + b] = -sd * sd;
  };
  if (s_.gyro_bias)
    bias(kGyroBias, kR, s_.gyro_bias_sd);
  else
    var(kGyroBias, 1.0);  // uncoupled (see the header)
  if (s_.gnss_bias) {
    bias(kGnssBiasN, kX, s_.gnss_bias_sd);
    bias(kGnssBiasE, kY, s_.gnss_bias_sd);
  } else {
    var(kGnssBiasN, 1.0);
    var(kGnssBiasE, 1.0);
  }
  // A bias state with no initial uncertainty and no walk is a known zero: variance 1 keeps P
  // positive definite and, uncoupled from every measurement, changes nothing.
  for (int b : {kGyroBias, kGnssBiasN, kGnssBiasE})
    if (p_[b * kStates + b] == 0.0) p_[b * kStates + b] = 1.0;
  last_nis_ = 0.0;
}

void NavigationEkf::propagate(const NavigationSettings& s, Vector& x, const Wrench& input) {
  step_model(s, x, input, nullptr);
}

bool NavigationEkf::predict(const Wrench& input) {
  Jacobian g{};
  step_model(s_, x_, input, &g);
  const bool nominal = s_.model == NavigationModel::nominal, dist = nominal && s_.disturbance;
  // P = F P F' + Q with F = I + G, G non-zero in the rows of the pose and the velocities only
  // (kMoved of them) and in the columns of Jacobian. A = F P differs from P in those rows,
  // A_i = P_i + sum_j g_ij P_j; F P F' = A F' differs from A in those columns,
  // B_.i = A_.i + sum_j g_ij A_.j; the rest of P stays. The sums run in the column order psi, u,
  // v, r, d, written out for the compiler to vectorize along the rows.
  constexpr int kMoved = kR + 1;
  const double* p = p_.data();
  const auto row = [&](int i) { return p + i * N; };
  double a[kMoved][N];
  for (int i = kX; i <= kY; ++i) {
    const double* gi = g.pose[i];
    const double *pi = row(i), *ppsi = row(kPsi), *pu = row(kU), *pv = row(kV), *pr = row(kR);
    for (int k = 0; k < N; ++k)
      a[i][k] = pi[k] + gi[0] * ppsi[k] + gi[1] * pu[k] + gi[2] * pv[k] + gi[3] * pr[k];
  }
  for (int k = 0; k < N; ++k) a[kPsi][k] = row(kPsi)[k] + g.psi_r * row(kR)[k];
  for (int i = kU; i <= kR; ++i) {
    const double *pi = row(i), *pu = row(kU), *pv = row(kV), *pr = row(kR);
    const double* pd = row(kDu + (i - kU));
    const double* gi = g.vel[i - kU];
    if (dist)
      for (int k = 0; k < N; ++k)
        a[i][k] = pi[k] + gi[0] * pu[k] + gi[1] * pv[k] + gi[2] * pr[k] + g.dist * pd[k];
    else if (nominal)
      for (int k = 0; k < N; ++k) a[i][k] = pi[k] + gi[0] * pu[k] + gi[1] * pv[k] + gi[2] * pr[k];
    else
      for (int k = 0; k < N; ++k) a[i][k] = pi[k];
  }
  double b[kMoved][kMoved];  // B's columns 0 .. kMoved - 1 in those rows (the others are A's)
  for (int i = 0; i < kMoved; ++i) {
    const double* ai = a[i];
    for (int j = kX; j <= kY; ++j) {
      const double* gj = g.pose[j];
      b[i][j] = ai[j] + gj[0] * ai[kPsi] + gj[1] * ai[kU] + gj[2] * ai[kV] + gj[3] * ai[kR];
    }
    b[i][kPsi] = ai[kPsi] + g.psi_r * ai[kR];
    for (int j = kU; j <= kR; ++j) {
      const double* gj = g.vel[j - kU];
      const double d = ai[kDu + (j - kU)];
      if (dist)
        b[i][j] = ai[j] + gj[0] * ai[kU] + gj[1] * ai[kV] + gj[2] * ai[kR] + g.dist * d;
      else if (nominal)
        b[i][j] = ai[j] + gj[0] * ai[kU] + gj[1] * ai[kV] + gj[2] * ai[kR];
      else
        b[i][j] = ai[j];
    }
  }
  double* out = p_.data();  // rows and columns 0 .. kMoved - 1 replaced, in place
  for (int i = 0; i < kMoved; ++i) {
    for (int j = 0; j < i; ++j) {  // symmetric to the bit (A F' is so only up to rounding)
      const double v = 0.5 * (b[i][j] + b[j][i]);
      out[i * N + j] = out[j * N + i] = v;
    }
    out[i * N + i] = b[i][i];
    for (int j = kMoved; j < N; ++j) out[i * N + j] = out[j * N + i] = a[i][j];
  }
  for (int i = 0; i < N; ++i) out[i * N + i] += q_[i];
  return plausible();  // healthy() checks the whole covariance
}

template <int M>
NavigationEkf::Fusion NavigationEkf::fuse(const double* z, const int* rows, const double* r_diag,
                                          bool heading) {
  // rows: two state indices per component (the second -1 or a bias state): H's ones. Every
  // vector below is stored per component along the states ([M][N]), so that the loops over the
  // states run over contiguous doubles (and vectorize); P's column a is read as its row a (P is
  // symmetric to the bit).
  for (int i = 0; i < M; ++i)
    if (!std::isfinite(z[i])) return Fusion::invalid;
  const int n = n_;
  double nu[M], pht[M][N];  // innovation, P H' (component j's column as pht[j])
  for (int i = 0; i < M; ++i) {
    const int a = rows[2 * i], b = rows[2 * i + 1];
    nu[i] = z[i] - x_[a] - (b >= 0 ? x_[b] : 0.0);
    const double* pa = p_.data() + a * N;
    if (b >= 0) {  // every state (those off give 0): a fixed count of contiguous doubles
      const double* pb = p_.data() + b * N;
      for (int k = 0; k < N; ++k) pht[i][k] = pa[k] + pb[k];
    } else {
      for (int k = 0; k < N; ++k) pht[i][k] = pa[k] + 0.0;
    }
  }
  if (heading) nu[0] = wrap_to_pi(nu[0]);
  double s[M][M], sr[M][M];  // S = H P H' + R and S - R
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) {
      const int a = rows[2 * i], b = rows[2 * i + 1];
      s[i][j] = pht[j][a] + (b >= 0 ? pht[j][b] : 0.0) + (i == j ? r_diag[i] : 0.0);
    }
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) sr[i][j] = s[i][j] - (i == j ? r_diag[j] : 0.0);
  double si[M][M];
  if constexpr (M == 1) {
    si[0][0] = 1.0 / s[0][0];
  } else {
    const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    si[0][0] = s[1][1] / det;
    si[1][1] = s[0][0] / det;
    si[0][1] = -s[0][1] / det;
    si[1][0] = -s[1][0] / det;
  }
  double nis = 0.0;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) nis += nu[i] * si[i][j] * nu[j];
  last_nis_ = nis;
  if (!std::isfinite(nis) || nis < 0.0) return Fusion::invalid;  // S not positive definite
  if (nis > gate_[M - 1]) return Fusion::rejected;
  double k[M][N], kr[M][N];  // K = P H' S^-1 and K R
  for (int j = 0; j < M; ++j)
    for (int r = 0; r < n; ++r) {
      double acc = 0.0;
      for (int i = 0; i < M; ++i) acc += pht[i][r] * si[i][j];
      k[j][r] = acc;
      kr[j][r] = acc * r_diag[j];
    }
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < M; ++j) x_[r] += k[j][r] * nu[j];
  x_[kPsi] = wrap_to_pi(x_[kPsi]);
  // Joseph form (I - K H) P (I - K H)' + K R K' (Bucy and Joseph 1968; Brown and Hwang 2012,
  // Introduction to Random Signals and Applied Kalman Filtering, sec. 4.2), element by element
  // over the upper triangle without forming A = (I - K H) P: with A H' = P H' - K (S - R),
  // P'_rc = A_rc - (A H')_r K_c' + K_r R K_c', A_rc = P_rc - K_r (P H')_c'. O(N^2 M).
  double aht[M][N];
  for (int j = 0; j < M; ++j)
    for (int r = 0; r < n; ++r) {
      double acc = pht[j][r];
      for (int l = 0; l < M; ++l) acc -= k[l][r] * sr[l][j];
      aht[j][r] = acc;
    }
  double* p = p_.data();
  for (int r = 0; r < n; ++r) {
    double* row = p + r * N;
    for (int c = r; c < n; ++c) {
      double v = row[c];
      for (int j = 0; j < M; ++j)
        v -= k[j][r] * pht[j][c] + aht[j][r] * k[j][c] - kr[j][r] * k[j][c];
      row[c] = v;
    }
  }
  for (int r = 1; r < n; ++r)  // the upper triangle mirrored: symmetric to the bit
    for (int c = 0; c < r; ++c) p[r * N + c] = p[c * N + r];
  return Fusion::fused;
}

NavigationEkf::Fusion NavigationEkf::fuse_gnss(double x, double y) {
  const double z[2] = {x, y};
  const int rows[4] = {kX, s_.gnss_bias ? kGnssBiasN : -1, kY, s_.gnss_bias ? kGnssBiasE : -1};
  const double r = s_.gnss_sd * s_.gnss_sd, rd[2] = {r, r};
  return fuse<2>(z, rows, rd, false);
}

NavigationEkf::Fusion NavigationEkf::fuse_heading(double psi) {
  const int rows[2] = {kPsi, -1};
  const double rd[1] = {s_.heading_sd * s_.heading_sd};
  return fuse<1>(&psi, rows, rd, true);
}

NavigationEkf::Fusion NavigationEkf::fuse_velocity(double u, double v) {
  const double z[2] = {u, v};
  const int rows[4] = {kU, -1, kV, -1};
  const double r = s_.velocity_sd * s_.velocity_sd, rd[2] = {r, r};
  return fuse<2>(z, rows, rd, false);
}

NavigationEkf::Fusion NavigationEkf::fuse_yaw_rate(double r) {
  const int rows[2] = {kR, s_.gyro_bias ? kGyroBias : -1};
  const double rd[1] = {s_.yaw_rate_sd * s_.yaw_rate_sd};
  return fuse<1>(&r, rows, rd, false);
}

void NavigationEkf::restart(int i, double value, double sd) {
  x_[i] = value;
  for (int k = 0; k < N; ++k) p_[i * N + k] = p_[k * N + i] = 0.0;
  p_[i * N + i] = sd * sd;
}

void NavigationEkf::restart_gnss(double x, double y) {
  restart(kX, x - x_[kGnssBiasN], s_.gnss_sd);
  restart(kY, y - x_[kGnssBiasE], s_.gnss_sd);
}

void NavigationEkf::restart_heading(double psi) {
  restart(kPsi, wrap_to_pi(psi), s_.heading_sd);
}

void NavigationEkf::restart_velocity(double u, double v) {
  restart(kU, u, s_.velocity_sd);
  restart(kV, v, s_.velocity_sd);
  if (s_.disturbance) {
    restart(kDu, 0.0, s_.initial_disturbance_sd);
    restart(kDv, 0.0, s_.initial_disturbance_sd);
  }
}

void NavigationEkf::restart_yaw_rate(double r) {
  restart(kR, r - x_[kGyroBias], s_.yaw_rate_sd);
  if (s_.disturbance) restart(kDr, 0.0, s_.initial_yaw_disturbance_sd);
}

bool NavigationEkf::plausible() const {
  // Finite is |a| <= the largest double (false for NaN): comparisons and no branch per state.
  constexpr double kMax = std::numeric_limits<double>::max();
  bool ok = true;
  for (int i = 0; i < N; ++i) {
    const double d = p_[i * N + i];
    ok &= (std::abs(x_[i]) <= kMax) & (d > 0.0) & (d <= kMax);
  }
  return ok;
}

bool NavigationEkf::healthy() const {
  if (!finite_all(x_.data(), kStates) || !finite_all(p_.data(), kStates * kStates)) return false;
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(ConstMatrixMap(p_.data()));
  return llt.info() == Eigen::Success;
}

double NavigationEkf::nees(const VesselState& truth) const {
  Eigen::Matrix<double, 6, 6> p = ConstMatrixMap(p_.data()).topLeftCorner<6, 6>();
  Eigen::Matrix<double, 6, 1> e;
  e << x_[kX] - truth.x, x_[kY] - truth.y, wrap_to_pi(x_[kPsi] - truth.psi), x_[kU] - truth.u,
      x_[kV] - truth.v, x_[kR] - truth.r;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(p);
  return e.dot(llt.solve(e));
}

void NavigationEkf::set(const Vector& x, const Matrix& p) {
  const Vector x0 = x_;
  const Matrix p0 = p_;
  x_ = x;
  p_ = p;
  bool symmetric = true;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < i; ++j) symmetric &= p[i * N + j] == p[j * N + i];
  if (!symmetric || !healthy()) {
    x_ = x0;
    p_ = p0;
    throw std::invalid_argument(
        "NavigationEkf::set: the state must be finite and the covariance symmetric positive "
        "definite");
  }
  x_[kPsi] = wrap_to_pi(x_[kPsi]);
}

}  // namespace coxswain
