// Steady states of the 3-DOF model (steady_state.hpp).
#include "coxswain/vessel/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coxswain {

SteadyTurn steady_turn(const VesselParams& p, double u, double kappa, const ModelDeviation& dev) {
  SteadyTurn t;
  t.u = u;
  const double sin_beta = -p.m11 * kappa * u / p.d22;  // sway balance with r = kappa U
  if (!(std::abs(sin_beta) < 1.0)) return t;
  t.exists = true;
  const double cos_beta = std::sqrt(1.0 - sin_beta * sin_beta);
  const double speed = u / cos_beta;  // U = u / cos(beta)
  t.v = speed * sin_beta;
  t.r = kappa * speed;
  t.beta = std::atan2(t.v, t.u);
  t.tau_u = (1.0 + dev.k_u) * (p.d11 * u - p.m22 * t.v * t.r);
  t.tau_r = (1.0 + dev.k_r) * (p.d33 * t.r - (p.m11 - p.m22) * u * t.v);
  return t;
}

namespace {

/// g(v) of the general model's sway balance (steady_state.hpp) and the turn it gives.
struct SwayBalance {
  const VesselParams& p;
  const ManeuveringTerms& t;
  const ModelDeviation& dev;
  double u, kappa;
  double r_of(double v) const { return kappa * std::hypot(u, v); }
  double operator()(double v) const {
    const NominalAccel f = maneuvering_accel(p, t, u, v, r_of(v));
    return (1.0 + dev.k_v) * f.f_v + t.m23 / p.m22 * (1.0 + dev.k_r) * f.f_r;
  }
};

/// The root of g in [a, b] (g(a), g(b) of opposite signs or zero) by bisection to the last bit.
double bisect(const SwayBalance& g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    if (m == a || m == b) break;
    const double gm = g(m);
    if (gm == 0.0) return m;
    if ((gm < 0.0) == (ga < 0.0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

SteadyTurn steady_turn(const VesselParams& p, const ManeuveringTerms& t, double u, double kappa,
                       const ModelDeviation& dev) {
  if (t.diagonal()) return steady_turn(p, u, kappa, dev);
  SteadyTurn out;
  out.u = u;
  const SwayBalance g{p, t, dev, u, kappa};
  // Scan outwards from v = 0 on both sides at once over sideslips up to 80 degrees: the first
  // bracket with a sign change holds the root nearest the straight run.
  const int n = 4000;
  const double dv = std::abs(u) * std::tan(kSteadyTurnMaxSideslip) / n;
  const double g0 = g(0.0);
  bool found = g0 == 0.0;
  double best = 0.0;
  double prev[2] = {g0, g0};
  for (int i = 1; i <= n && !found; ++i) {
    for (int k = 0; k < 2; ++k) {
      const double side = k == 0 ? 1.0 : -1.0, a = side * dv * (i - 1), b = side * dv * i;
      const double gb = g(b);
      if ((prev[k] < 0.0) != (gb < 0.0) || gb == 0.0) {
        const double root = gb == 0.0 ? b : bisect(g, a, b);
        if (!found || std::abs(root) < std::abs(best)) best = root;
        found = true;
      }
      prev[k] = gb;
    }
  }
  if (!found) return out;
  out.exists = true;
  out.v = best;
  out.r = g.r_of(best);
  out.beta = std::atan2(out.v, out.u);
  const NominalAccel f = maneuvering_accel(p, t, u, out.v, out.r);
  const double det = p.m22 * p.m33 - t.m23 * t.m23;
  out.tau_r = -(1.0 + dev.k_r) * f.f_r * det / p.m22;
  out.tau_u = -(1.0 + dev.k_u) * p.m11 * f.f_u;
  return out;
}

namespace {

/// steady_turn_sway()'s search on the balance g.
double held_turn_root(const HeldTurnBalance& g, double v_max, int iterations) {
  const double g0 = g(0.0);
  if (g0 == 0.0 || !std::isfinite(g0) || !(v_max > 0.0) || !std::isfinite(v_max)) return 0.0;
  const double side = g0 > 0.0 ? v_max : -v_max;  // g falls with v: the root lies where g0 points
  double a = 0.0, b = side, ga = g0, gb = g(side);
  if ((gb > 0.0) == (g0 > 0.0)) return side;  // no root within the allowed sideslip
  // The Illinois variant of regula falsi: the bracket [a, b] kept, the stale end's value halved
  // so that both ends move; a few evaluations where bisection needs thirty.
  const double tolerance = 1e-10 * v_max;  // a sideslip to about 1e-10 rad
  for (int i = 0; i < iterations && std::abs(b - a) > tolerance; ++i) {
    const double c = b - gb * (b - a) / (gb - ga);
    const double gc = g(c);
    if (gc == 0.0) return c;
    if ((gc > 0.0) != (gb > 0.0)) {
      a = b;
      ga = gb;
    } else {
      ga *= 0.5;
    }
    b = c;
    gb = gc;
  }
  return b;
}

}  // namespace

double steady_turn_sway(const VesselParams& p, const ManeuveringTerms& t, double u, double kappa,
                        double v_max, double side_force, int iterations) {
  return held_turn_root(HeldTurnBalance{p, t, u, kappa, side_force, t.extra_damping()}, v_max,
                        iterations);
}

double steady_turn_sway_near(const VesselParams& p, const ManeuveringTerms& t, double u,
                             double kappa, double v_max, double side_force, SwayGuess& guess) {
  return steady_turn_sway_near(p, t, u, kappa, v_max, side_force, guess, t.extra_damping());
}

double steady_turn_sway_search(const HeldTurnBalance& g, double v_max, SwayGuess& guess) {
  const double v = held_turn_root(g, v_max, 30);  // steady_turn_sway()'s default iterations
  // The slope at the root for the next period's Newton step, by a difference over 1e-6 v_max
  // (two evaluations more): left unknown (0), the next period would start its secant steps from
  // a probe and, four steps short of the tolerance, search again, every period while the turn
  // changes (docs/performance.md).
  const double dv = (v > 0.0 ? -1e-6 : 1e-6) * v_max;
  const double slope = (g(v + dv) - g(v)) / dv;
  // Not at +-v_max, where no root lies within the bound: a Newton step from there would point
  // beyond it (the secant steps and the search below keep to the bound).
  const bool root = std::abs(v) < v_max;
  guess = {v, root && std::isfinite(slope) && slope < 0.0 ? slope : 0.0};
  return v;
}

double steady_surge_thrust(const VesselParams& p, double u, const ModelDeviation& dev) {
  return (1.0 + dev.k_u) * p.d11 * u;
}

SteadyDemand steady_demand(const VesselParams& p, const ModelDeviation& dev, double u,
                           double kappa_max, const BodyForce& disturbance_bound) {
  return demand_of(steady_turn(p, u, std::abs(kappa_max), dev), p, u, disturbance_bound);
}

SteadyDemand demand_of(const SteadyTurn& turn, const VesselParams& p, double u,
                       const BodyForce& disturbance_bound) {
  SteadyDemand d;
  d.turn = turn;
  d.tau_u = d.turn.tau_u + std::abs(disturbance_bound.u);
  d.tau_r = std::abs(d.turn.tau_r) + std::abs(disturbance_bound.r);
  // A constant side force b_v alone holds v = b_v / d22 on a straight line (sway of eq. 4).
  d.sideslip = std::abs(d.turn.beta) + std::atan(std::abs(disturbance_bound.v) / (p.d22 * u));
  return d;
}

namespace {
template <class... Args>
std::string format(const char* fmt, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}
}  // namespace

namespace {

/// The shortfalls every check shares: the turn's existence (then nothing else is said) and the
/// sideslip; `forces` adds those of the actuators.
template <class Forces>
std::vector<std::string> shortfalls(const SteadyDemand& d, const FeasibilityThresholds& th,
                                    Forces forces) {
  std::vector<std::string> out;
  if (!d.turn.exists) {
    out.push_back(
        "no steady turn exists at this speed and curvature (the sway balance has no solution "
        "below 80 degrees of sideslip)");
    return out;
  }
  forces(out, 100.0 * th.thrust_fraction);
  if (!(d.sideslip <= th.max_sideslip))
    out.push_back(
        format("steady sideslip %.3g rad exceeds %.3g rad (the small-sideslip "
               "assumption)",
               d.sideslip, th.max_sideslip));
  return out;
}

}  // namespace

std::vector<std::string> steady_shortfalls(const SteadyDemand& d, const ActuatorLimits& lim,
                                           const FeasibilityThresholds& th) {
  return shortfalls(d, th, [&](std::vector<std::string>& out, double pct) {
    const double u_avail = th.thrust_fraction * lim.tau_u_max;
    if (!(d.tau_u <= u_avail))
      out.push_back(format("steady surge force %.4g N exceeds %.0f %% of tau_u_max (%.4g N)",
                           d.tau_u, pct, u_avail));
    const double r_avail = th.thrust_fraction * std::min(std::abs(lim.tau_r_min), lim.tau_r_max);
    if (!(d.tau_r <= r_avail))
      out.push_back(format("steady yaw moment %.4g N m exceeds %.0f %% of the yaw limit (%.4g N m)",
                           d.tau_r, pct, r_avail));
  });
}

std::vector<std::string> steady_shortfalls(const SteadyDemand& d, const TwinThrusters& tw,
                                           const FeasibilityThresholds& th) {
  return shortfalls(d, th, [&](std::vector<std::string>& out, double pct) {
    // tau_u = T1 + T2, tau_r = l (T1 - T2) (thrusters.hpp): the propeller on the turn's outside
    // carries tau_u / 2 + tau_r / (2 l), the other tau_u / 2 - tau_r / (2 l).
    const double high = 0.5 * d.tau_u + 0.5 * d.tau_r / tw.lever;
    const double low = 0.5 * d.tau_u - 0.5 * d.tau_r / tw.lever;
    const double t_max = th.thrust_fraction * tw.thrust_max();
    const double t_min = th.thrust_fraction * tw.thrust_min();
    if (!(high <= t_max))
      out.push_back(
          format("steady thrust %.4g N of one propeller exceeds %.0f %% of its maximum "
                 "(%.4g N)",
                 high, pct, t_max));
    if (!(low >= t_min))
      out.push_back(
          format("steady thrust %.4g N of one propeller is below %.0f %% of its astern "
                 "limit (%.4g N)",
                 low, pct, t_min));
  });
}

}  // namespace coxswain
