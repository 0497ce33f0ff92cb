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

double steady_surge_thrust(const VesselParams& p, double u, const ModelDeviation& dev) {
  return (1.0 + dev.k_u) * p.d11 * u;
}

SteadyDemand steady_demand(const VesselParams& p, const ModelDeviation& dev, double u,
                           double kappa_max, const BodyForce& disturbance_bound) {
  SteadyDemand d;
  d.turn = steady_turn(p, u, std::abs(kappa_max), dev);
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

std::vector<std::string> steady_shortfalls(const SteadyDemand& d, const ActuatorLimits& lim,
                                           const FeasibilityThresholds& th) {
  std::vector<std::string> out;
  if (!d.turn.exists) {
    out.push_back(
        "no steady turn exists at this speed and curvature (the sway balance needs a "
        "sideslip of 90 degrees or more)");
    return out;
  }
  const double pct = 100.0 * th.thrust_fraction;
  const double u_avail = th.thrust_fraction * lim.tau_u_max;
  if (!(d.tau_u <= u_avail))
    out.push_back(format("steady surge force %.4g N exceeds %.0f %% of tau_u_max (%.4g N)", d.tau_u,
                         pct, u_avail));
  const double r_avail = th.thrust_fraction * std::min(std::abs(lim.tau_r_min), lim.tau_r_max);
  if (!(d.tau_r <= r_avail))
    out.push_back(format("steady yaw moment %.4g N m exceeds %.0f %% of the yaw limit (%.4g N m)",
                         d.tau_r, pct, r_avail));
  if (!(d.sideslip <= th.max_sideslip))
    out.push_back(
        format("steady sideslip %.3g rad exceeds %.3g rad (the small-sideslip "
               "assumption)",
               d.sideslip, th.max_sideslip));
  return out;
}

}  // namespace coxswain
