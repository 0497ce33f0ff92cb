// The Otter's steady turn by Newton's method (otter_steady_state.hpp).
#include "coxswain/vessel/otter_steady_state.hpp"

#include <algorithm>
#include <cmath>

#include "coxswain/core/math.hpp"
#include "coxswain/vessel/thrusters.hpp"

namespace coxswain {
namespace {

constexpr int kUnknowns = 8;           // v, w, z, phi, theta, omega, tau_u, tau_r
constexpr double kMaxTrimAngle = 0.2;  // rad: the largest heel or trim a start is put in

/// The state of a steady turn from the unknowns (surge u given).
OtterState turn_state(double u, const double x[kUnknowns]) {
  OtterState s;
  const double phi = x[3], theta = x[4], omega = x[5];
  s.eta[2] = x[2];
  s.eta[3] = phi;
  s.eta[4] = theta;
  s.nu[0] = u;
  s.nu[1] = x[0];
  s.nu[2] = x[1];
  s.nu[3] = -std::sin(theta) * omega;
  s.nu[4] = std::cos(theta) * std::sin(phi) * omega;
  s.nu[5] = std::cos(theta) * std::cos(phi) * omega;
  return s;  // propellers idle: n = 0
}

/// The residual of the equilibrium (header comment) at the unknowns x.
void residual(const OtterModel& m, double u, double kappa, const double x[kUnknowns],
              double f[kUnknowns]) {
  const OtterState s = turn_state(u, x);
  const double idle[2] = {0.0, 0.0};
  OtterState ds;
  otter_derivative(m, s, attitude_trig(s), idle, 0.0, 0.0, BodyForce{x[6], 0.0, x[7]}, ds);
  for (int i = 0; i < 6; ++i) f[i] = ds.nu[i];
  f[6] = ds.eta[2];
  f[7] = x[5] - kappa * std::hypot(ds.eta[0], ds.eta[1]);
}

double norm(const double f[kUnknowns]) {
  double s = 0.0;
  for (int i = 0; i < kUnknowns; ++i) s += f[i] * f[i];
  return std::sqrt(s);
}

/// Solves J dx = -f by Gaussian elimination with partial pivoting; false when J is singular.
bool solve(double J[kUnknowns][kUnknowns], double f[kUnknowns], double dx[kUnknowns]) {
  for (int c = 0; c < kUnknowns; ++c) {
    int piv = c;
    for (int r = c + 1; r < kUnknowns; ++r)
      if (std::abs(J[r][c]) > std::abs(J[piv][c])) piv = r;
    if (!(std::abs(J[piv][c]) > 1e-300)) return false;
    for (int k = 0; k < kUnknowns; ++k) std::swap(J[c][k], J[piv][k]);
    std::swap(f[c], f[piv]);
    for (int r = c + 1; r < kUnknowns; ++r) {
      const double a = J[r][c] / J[c][c];
      for (int k = c; k < kUnknowns; ++k) J[r][k] -= a * J[c][k];
      f[r] -= a * f[c];
    }
  }
  for (int c = kUnknowns - 1; c >= 0; --c) {
    double s = -f[c];
    for (int k = c + 1; k < kUnknowns; ++k) s -= J[c][k] * dx[k];
    dx[c] = s / J[c][c];
  }
  return true;
}

}  // namespace

OtterSteadyState otter_steady_state(const OtterModel& m, double u, double kappa) {
  OtterSteadyState out;
  // Start: the nominal diagonal model's horizontal turn, level, at the hull's static draft
  // (heave from the payload weight on G33).
  const SteadyTurn guess = steady_turn(otter_nominal(m), u, kappa);
  double x[kUnknowns] = {guess.exists ? guess.v : 0.0,
                         0.0,
                         m.params.payload_mass * m.gravity / m.G33,
                         0.0,
                         0.0,
                         guess.exists ? guess.r : kappa * u,
                         guess.exists ? guess.tau_u : 0.0,
                         guess.exists ? guess.tau_r : 0.0};
  double f[kUnknowns];
  residual(m, u, kappa, x, f);
  double fn = norm(f);
  for (int it = 0; it < 60 && !(fn < 1e-9); ++it) {
    // Forward-difference Jacobian, steps scaled to each unknown.
    double J[kUnknowns][kUnknowns];
    for (int j = 0; j < kUnknowns; ++j) {
      double xp[kUnknowns];
      std::copy(x, x + kUnknowns, xp);
      const double step = 1e-7 * std::max(1.0, std::abs(x[j]));
      xp[j] += step;
      double fp[kUnknowns];
      residual(m, u, kappa, xp, fp);
      for (int i = 0; i < kUnknowns; ++i) J[i][j] = (fp[i] - f[i]) / step;
    }
    double rhs[kUnknowns], dx[kUnknowns];
    std::copy(f, f + kUnknowns, rhs);
    if (!solve(J, rhs, dx)) return out;
    // Backtracking: halve the step until the residual falls.
    double lambda = 1.0, xn[kUnknowns], fnew[kUnknowns], nn = fn;
    for (int k = 0; k < 30; ++k, lambda *= 0.5) {
      for (int i = 0; i < kUnknowns; ++i) xn[i] = x[i] + lambda * dx[i];
      residual(m, u, kappa, xn, fnew);
      nn = norm(fnew);
      if (nn < fn) break;
    }
    if (!(nn < fn)) break;
    std::copy(xn, xn + kUnknowns, x);
    std::copy(fnew, fnew + kUnknowns, f);
    fn = nn;
  }
  if (!(fn < 1e-9)) return out;
  out.state = turn_state(u, x);
  // the sideslip against the direction of travel (astern too; +0 and -0 alike)
  if (!(std::atan2(std::abs(x[0]), std::abs(u)) < kSteadyTurnMaxSideslip)) return out;
  out.exists = true;
  out.tau_u = x[6];
  out.tau_r = x[7];
  return out;
}

SteadyTurn otter_steady_turn(const OtterModel& m, double u, double kappa) {
  SteadyTurn out;
  out.u = u;
  const OtterSteadyState st = otter_steady_state(m, u, kappa);
  if (!st.exists) return out;
  out.exists = true;
  out.v = st.state.nu[1];
  out.r = st.state.nu[5];
  out.beta = std::atan2(out.v, out.u);
  out.tau_u = st.tau_u;
  out.tau_r = st.tau_r;
  out.roll = st.state.eta[3];
  return out;
}

OtterState otter_start_state(const OtterModel& m, const VesselState& s) {
  // The trim is taken where it is one: the thrust that holds it achievable, the hull in the water
  // (z > -draft: the keel below the surface; z is measured from the rest draft of the hull
  // without payload) and its heel and trim small; else the waterline (Newton may find an
  // unphysical root far above the top speed: the hull lifted, 0.27 rad bow up at 6 m/s).
  const TwinThrusters t = otter_thrusters(m);
  const ActuatorLimits box = t.bounding_box();  // tau_u in [2 T_min, 2 T_max]
  const OtterSteadyState trim =
      m.params.start == "trim" ? otter_steady_state(m, s.u, 0.0) : OtterSteadyState{};
  const bool trimmed = trim.exists && trim.tau_u >= box.tau_u_min && trim.tau_u <= box.tau_u_max &&
                       trim.state.eta[2] > -m.draft &&
                       std::abs(trim.state.eta[3]) < kMaxTrimAngle &&
                       std::abs(trim.state.eta[4]) < kMaxTrimAngle;
  OtterState o = trimmed ? trim.state : OtterState{};
  o.eta[0] = s.x;
  o.eta[1] = s.y;
  o.eta[5] = wrap_to_pi(s.psi);
  o.nu[0] = s.u;
  o.nu[1] = s.v;
  o.nu[5] = s.r;
  allocate_twin(t, {trimmed ? trim.tau_u : m.D[0] * s.u, 0.0}, o.n);
  return o;
}

}  // namespace coxswain
