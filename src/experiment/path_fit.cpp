// Whether the vessel can follow the scenario's path at its desired speed (path_fit.hpp).
#include "coxswain/experiment/path_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "coxswain/control/aftc.hpp"
#include "coxswain/core/text.hpp"
#include "coxswain/vessel/otter_steady_state.hpp"
#include "coxswain/vessel/steady_state.hpp"

namespace coxswain {
namespace {

/// The fastest desired speed of the run: u_d, or the fastest leg of a mission.
double fastest_speed(const Scenario& s) {
  double u = s.controller.u_d;
  for (double v : s.route.leg_speed) u = std::max(u, v);
  return u;
}

}  // namespace

SteadyDemand plant_steady_demand(const Scenario& s, double u, double kappa,
                                 const BodyForce& bound) {
  const double k = std::abs(kappa);
  if (s.truth.otter)
    return demand_of(otter_steady_turn(*s.truth.otter, u, k), s.truth.params, u, bound);
  return demand_of(steady_turn(s.truth.params, s.truth.terms, u, k, s.truth.deviation),
                   s.truth.params, u, bound);
}

std::vector<std::string> plant_steady_shortfalls(const Scenario& s, const SteadyDemand& d,
                                                 const FeasibilityThresholds& th) {
  if (s.truth.otter) return steady_shortfalls(d, otter_thrusters(*s.truth.otter), th);
  if (s.truth.twin) return steady_shortfalls(d, *s.truth.twin, th);
  return steady_shortfalls(d, s.truth.limits, th);
}

std::vector<std::string> path_fit_warnings(const Scenario& s, const std::string& controller_type) {
  std::vector<std::string> w;
  const std::string type = controller_type.empty() ? s.controller.type : controller_type;
  const double u = fastest_speed(s), radius = smallest_radius(s.path);
  const double kappa = std::isfinite(radius) && radius > 0.0 ? 1.0 / radius : 0.0;
  const std::string where =
      kappa > 0.0 ? "on the path's tightest turn (radius " + short_number(radius) + " m)"
                  : "on a straight leg";
  const std::string at = " at u_d = " + short_number(u) + " m/s " + where;

  // The steady demand on the true plant with the largest disturbance on each axis, as the field
  // battery's feasibility check (docs/field.md), against the limits themselves. Sharp corners
  // (radius 0) are turned at the waypoints, not sailed as arcs: only the legs are checked.
  {
    const BodyForce bound{s.truth.disturbance.u.bound(), s.truth.disturbance.v.bound(),
                          s.truth.disturbance.r.bound()};
    const SteadyDemand d = plant_steady_demand(s, u, kappa, bound);
    for (const std::string& why : plant_steady_shortfalls(s, d, {1.0, 0.5}))
      w.push_back("the vessel cannot follow the path" + at + ": " + why +
                  "; lower u_d (controller.u_d, the legs' speeds) or widen the path's turns");
  }

  // A look-ahead longer than the tightest radius aims the LOS vector across the bend.
  double Delta = 0.0;
  std::string key;
  if (type == "aftc") {
    Delta = resolve_aftc_params(s.controller.aftc, controller_context(s)).law.Delta;
    key = "controller.aftc.Delta";
  } else if (type == "los-pid") {
    const GuidanceParams& g = s.controller.los_pid.guidance;
    Delta = g.Delta + g.lookahead_time * u;
    key = "controller.los_pid.guidance.Delta";
  }
  if (Delta > radius && radius > 0.0)
    w.push_back(key + " = " + short_number(Delta) +
                " m is longer than the path's smallest radius of " + "curvature (" +
                short_number(radius) + " m): the LOS vector cuts across the bend, " +
                "and the vessel follows a wider curve than the path");
  return w;
}

}  // namespace coxswain
