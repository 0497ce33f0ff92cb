// The grid of a battery, its thinning, and each case's scenario and feasibility (field.hpp,
// docs/field.md "The grid", "Starts and durations", "Feasibility").
#include "cases.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "../campaign/random.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/environment/disturbance.hpp"
#include "coxswain/environment/weather.hpp"
#include "coxswain/experiment/path_fit.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/path/path.hpp"

namespace coxswain {
namespace {

using detail::format_double;

constexpr double kDeg = kPi / 180.0;

/// The hash that thins the grid: the (i + 1)-th output of SplitMix64 started at 0.
std::uint64_t case_hash(std::uint64_t i) {
  return detail::splitmix64_mix((i + 1) * 0x9E3779B97F4A7C15ULL);
}

/// A disturbance signal scaled by `f`, as a scenario's {constant, terms} map.
std::string signal_yaml(const DisturbanceSignal& s, double constant, double f) {
  std::string out = "{constant: " + format_double(f * (s.constant + constant)) + ", terms: [";
  for (std::size_t k = 0; k < s.count; ++k)
    out += std::string(k ? ", " : "") + "{amplitude: " + format_double(f * s.terms[k].amplitude) +
           ", omega: " + format_double(s.terms[k].omega) +
           ", phase: " + format_double(s.terms[k].phase) + "}";
  return out + "]}";
}

/// The disturbance section of `d` for a vessel with `limits`: forces scaled by the surge limit,
/// the moment by the yaw limit, each over the battery's reference limits.
std::string disturbance_yaml(const FieldSpec& spec, const FieldDisturbance& d,
                             const ActuatorLimits& limits) {
  const Disturbance base = *find_disturbance_preset(d.preset);
  const double fu = limits.tau_u_max / spec.reference_tau_u_max;
  const double fr = limits.tau_r_max / spec.reference_tau_r_max;
  return "{u: " + signal_yaml(base.u, d.constant.u, fu) +
         ", v: " + signal_yaml(base.v, d.constant.v, fu) +
         ", r: " + signal_yaml(base.r, d.constant.r, fr) + "}";
}

/// The current section of `c` for a vessel of nominal speed `nominal`, flowing towards
/// `direction` (rad from north); seeded with the case. Empty for no current.
std::string current_yaml(const FieldCurrent& c, double nominal, double direction,
                         std::uint64_t seed) {
  if (c.speed_fraction == 0.0 && c.time_constant == 0.0) return "";
  std::string out = "{speed: " + format_double(c.speed_fraction * nominal) +
                    ", direction_deg: " + format_double(direction / kDeg);
  if (c.time_constant > 0.0)
    out += ", variation: {time_constant: " + format_double(c.time_constant) +
           ", speed_std: " + format_double(c.speed_std_fraction * nominal) +
           ", direction_std_deg: " + format_double(c.direction_std_deg) +
           ", seed: " + std::to_string(seed) + "}";
  return out + "}";
}

/// The range of the path variable a run may sail through from theta0: a polyline whole, other
/// paths over `distance` ahead (|p'| >= 1 for every other type, so theta covers the distance),
/// but no more than one period of their curvature: a line's is constant, a circle's repeats
/// every lap (2 pi r of theta), the sine's every 2 pi lambda. So the scan is bounded whatever the
/// speed (an absurd one sails absurdly far).
std::pair<double, double> sailed_range(const Path& path, double theta0, double distance) {
  if (const auto* poly = std::get_if<PolylinePath>(&path)) return {0.0, poly->length()};
  double period = 1.0;  // a straight line: any stretch holds its curvature
  if (const auto* c = std::get_if<CirclePath>(&path)) period = 2.0 * kPi * c->radius;
  if (const auto* sine = std::get_if<SineCurve>(&path)) period = 2.0 * kPi * sine->wavelength;
  return {theta0, theta0 + std::min(distance, period)};
}

}  // namespace

std::uint64_t field_grid_size(const FieldSpec& spec) {
  std::uint64_t n = 1;
  for (std::size_t a = 0; a < kFieldFactorialAxes; ++a) {
    const std::uint64_t k = spec.axis_size(static_cast<FieldAxis>(a));
    if (k == 0) return 0;
    if (n > std::numeric_limits<std::uint64_t>::max() / k)
      return std::numeric_limits<std::uint64_t>::max();
    n *= k;
  }
  return n;
}

std::array<std::size_t, kFieldAxes> field_axis_indices(const FieldSpec& spec, std::uint64_t index) {
  std::array<std::size_t, kFieldAxes> at{};
  std::uint64_t rest = index, sum = 0, weighted = 0, squares = 0;
  for (std::size_t a = kFieldFactorialAxes; a-- > 0;) {
    const std::uint64_t k = spec.axis_size(static_cast<FieldAxis>(a));
    at[a] = static_cast<std::size_t>(rest % k);
    rest /= k;
    sum += at[a];
    weighted += (a + 1) * at[a];
    squares += (a + 1) * (a + 1) * at[a];
  }
  at[static_cast<std::size_t>(FieldAxis::sensors)] =
      static_cast<std::size_t>(sum % spec.axis_size(FieldAxis::sensors));
  at[static_cast<std::size_t>(FieldAxis::current)] =
      static_cast<std::size_t>(weighted % spec.axis_size(FieldAxis::current));
  at[static_cast<std::size_t>(FieldAxis::weather)] =
      static_cast<std::size_t>(squares % spec.axis_size(FieldAxis::weather));
  const std::uint64_t speeds = spec.speed_factors.size();
  const std::uint64_t cycle = (sum % (spec.motions.size() * speeds));
  at[static_cast<std::size_t>(FieldAxis::motion)] = static_cast<std::size_t>(cycle / speeds);
  at[static_cast<std::size_t>(FieldAxis::speed)] = static_cast<std::size_t>(cycle % speeds);
  return at;
}

std::vector<std::uint64_t> field_selection(const FieldSpec& spec, std::uint64_t stride) {
  if (stride < 1)
    throw ScenarioError({{"--stride", 0, 0, "", "expected an integer >= 1 (1: every case)"}});
  const std::uint64_t n = field_grid_size(spec);
  if (n > detail::kFieldGridCap)
    throw ScenarioError({{spec.source, 0, 0, "field",
                          "the grid has " + std::to_string(n) + " cases; at most " +
                              std::to_string(detail::kFieldGridCap) + " are supported"}});
  std::vector<std::uint64_t> out;
  std::array<std::vector<bool>, kFieldAxes> covered;
  for (std::size_t a = 0; a < kFieldAxes; ++a)
    covered[a].assign(spec.axis_size(static_cast<FieldAxis>(a)), false);
  for (std::uint64_t i = 0; i < n; ++i) {
    if (case_hash(i) % stride != 0) continue;
    out.push_back(i);
    const auto at = field_axis_indices(spec, i);
    for (std::size_t a = 0; a < kFieldAxes; ++a) covered[a][at[a]] = true;
  }
  // Every value of every axis stays in the battery: a value no selected case has brings the case
  // of least hash that has it.
  std::array<std::vector<std::pair<std::uint64_t, std::uint64_t>>, kFieldAxes> best;
  bool missing = false;
  for (std::size_t a = 0; a < kFieldAxes; ++a) {
    best[a].assign(covered[a].size(), {std::numeric_limits<std::uint64_t>::max(), 0});
    missing = missing || std::find(covered[a].begin(), covered[a].end(), false) != covered[a].end();
  }
  if (!missing) return out;
  for (std::uint64_t i = 0; i < n; ++i) {
    const auto at = field_axis_indices(spec, i);
    const std::uint64_t h = case_hash(i);
    for (std::size_t a = 0; a < kFieldAxes; ++a)
      if (!covered[a][at[a]] && h < best[a][at[a]].first) best[a][at[a]] = {h, i};
  }
  for (std::size_t a = 0; a < kFieldAxes; ++a)
    for (std::size_t v = 0; v < covered[a].size(); ++v)
      if (!covered[a][v]) out.push_back(best[a][v].second);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace detail {

FieldCaseBuilder::FieldCaseBuilder(const FieldSpec& spec, const std::vector<std::uint64_t>& cases,
                                   const std::atomic<bool>* stop)
    : spec_(spec) {
  for (const std::uint64_t i : cases) {
    if (stop && stop->load()) throw RunStopped();
    const auto at = field_axis_indices(spec, i);
    const std::size_t v = at[static_cast<std::size_t>(FieldAxis::vessel)];
    const std::size_t p = at[static_cast<std::size_t>(FieldAxis::path)];
    const std::size_t key = v * spec.paths.size() + p;
    if (geometry_.count(key)) continue;
    std::vector<std::string> ov = {"vessel.preset=" + spec.vessels[v].preset,
                                   "path=" + spec.vessels[v].path_sections[p]};
    ov.insert(ov.end(), spec.overrides.begin(), spec.overrides.end());
    geometry_.emplace(key, load_scenario_text(spec.text, spec.source, ov));
  }
}

FieldCase FieldCaseBuilder::build(std::uint64_t index) const {
  FieldCase c;
  c.index = index;
  c.at = field_axis_indices(spec_, index);
  auto at = [&](FieldAxis a) { return c.at[static_cast<std::size_t>(a)]; };
  const FieldVessel& vessel = spec_.vessels[at(FieldAxis::vessel)];
  const FieldPath& fpath = spec_.paths[at(FieldAxis::path)];
  const Scenario& g =
      geometry_.at(at(FieldAxis::vessel) * spec_.paths.size() + at(FieldAxis::path));
  const double speed = vessel.nominal_speed * spec_.speed_factors[at(FieldAxis::speed)];
  const double scale = vessel.path_scale;
  const double offset = scale * spec_.offsets[at(FieldAxis::offset)];
  const double heading = spec_.headings_deg[at(FieldAxis::heading)] * kDeg;
  const bool cruising = spec_.motions[at(FieldAxis::motion)] == "cruising";

  // The start: `offset` from the path's start point along the normal of its tangent, on the
  // outside of the path's turn there (to starboard where it runs straight), heading `heading`
  // from the tangent. The path's start point is p(start_theta) (docs/field.md).
  const PathPoint p0 = evaluate(g.path, scale * fpath.start_theta);
  const double chi = std::atan2(p0.dy, p0.dx);
  const double side = curvature(p0) > 0.0 ? -1.0 : 1.0;  // a starboard turn: start to port
  const double x = p0.x - side * offset * std::sin(chi), y = p0.y + side * offset * std::cos(chi);
  const double psi = wrap_to_pi(chi + heading);

  // Duration: the way to the path and the distance along it at the commanded speed, plus
  // margin_time_constants surge time constants (speeding up from rest), as the 80 % of the run
  // before the judged tail; whole seconds.
  const VesselParams& p = g.truth.params;
  const double converge =
      (offset + scale * fpath.length) / speed + spec_.margin_time_constants * p.m11 / p.d11;
  const double duration = std::ceil(converge / (1.0 - kFieldTailFraction));

  const FieldDisturbance& dist = spec_.disturbances[at(FieldAxis::disturbance)];
  const std::string& sensors = vessel.sensors[at(FieldAxis::sensors)];
  const FieldCurrent& current = spec_.currents[at(FieldAxis::current)];
  c.overrides = {"vessel.preset=" + vessel.preset,
                 "path=" + vessel.path_sections[at(FieldAxis::path)],
                 "controller.u_d=" + format_double(speed),
                 "initial_state.x=" + format_double(x),
                 "initial_state.y=" + format_double(y),
                 "initial_state.psi_deg=" + format_double(psi / kDeg),
                 "initial_state.u=" + format_double(cruising ? speed : 0.0),
                 "initial_state.v=0",
                 "initial_state.r=0",
                 "environment.disturbance=" + disturbance_yaml(spec_, dist, g.truth.limits),
                 "duration=" + format_double(duration)};
  if (vessel.deviation)
    for (const auto& [key, k] :
         {std::pair{"k_u", vessel.deviation->k_u}, std::pair{"k_v", vessel.deviation->k_v},
          std::pair{"k_r", vessel.deviation->k_r}})
      c.overrides.push_back(std::string("vessel.deviation.") + key + "=" + format_double(k));
  // The sensors (the navigation filter at its default, ekf with a sensors section), seeded with
  // the case; the current across the path's tangent at the start point, towards its starboard.
  if (sensors != "perfect") {
    c.overrides.push_back("sensors.preset=" + sensors);
    c.overrides.push_back("sensors.seed=" + std::to_string(index + 1));
  }
  const std::string cur =
      current_yaml(current, vessel.nominal_speed, wrap_to_pi(chi + kPi / 2.0), index + 1);
  if (!cur.empty()) c.overrides.push_back("environment.current=" + cur);
  // The weather: a preset (none in calm weather), from across the path's tangent at the start
  // point on its port side, so that the wind and the sea push the way the current flows; the
  // gusts and the sea seeded with the case.
  const std::string& weather = vessel.weather[at(FieldAxis::weather)];
  if (weather != "calm") {
    c.overrides.push_back("environment.weather=" + weather);
    c.overrides.push_back("environment.wind.direction_deg=" +
                          format_double(wrap_to_pi(chi - kPi / 2.0) / kDeg));
    c.overrides.push_back("environment.wind.gusts.seed=" + std::to_string(index + 1));
    c.overrides.push_back("environment.waves.seed=" + std::to_string(index + 1));
  }
  c.overrides.insert(c.overrides.end(), spec_.overrides.begin(), spec_.overrides.end());

  const Scenario s = load_scenario_text(spec_.text, spec_.source, c.overrides);
  c.speed = s.controller.u_d;
  c.duration = s.loop.duration;
  c.start = s.initial;
  // Feasibility on the true plant (deviation included): the steady turn at the largest curvature
  // of the path sailed, with the largest disturbance on each axis.
  const double theta0 = initial_theta(s.path, s.initial.x, s.initial.y);
  const auto [lo, hi] = sailed_range(s.path, theta0, c.speed * c.duration);
  // At most a million samples (a path of absurd size is sampled more coarsely than 0.25 m).
  c.kappa_max = max_curvature(s.path, lo, hi, std::max(0.25, (hi - lo) / 1e6));
  const BodyForce bound{s.truth.disturbance.u.bound(), s.truth.disturbance.v.bound(),
                        s.truth.disturbance.r.bound()};
  // In a current the hull meets the water at up to u_d + V_c (heading into its largest speed)
  // while it turns at the path's rate r = kappa_max u_d: the steady turn at that speed through
  // the water, of curvature kappa_max u_d / (u_d + V_c).
  const CurrentSpec& cs = s.truth.current;
  const double v_c = cs.varying() ? cs.variation.speed_max : cs.mean.speed;
  c.water_speed = c.speed + v_c;
  // The weather's mean loads at that speed, at the heading where each is largest, added to the
  // disturbance's bound as a constant load (docs/field.md, "Feasibility").
  c.weather_load = mean_weather_load_bound(s.truth.wind, s.truth.wind_load, s.truth.waves,
                                           s.truth.hull, c.water_speed);
  const BodyForce load{bound.u + c.weather_load.u, bound.v + c.weather_load.v,
                       bound.r + c.weather_load.r};
  c.demand = plant_steady_demand(s, c.water_speed, c.kappa_max * c.speed / c.water_speed, load);
  c.infeasible = plant_steady_shortfalls(s, c.demand, spec_.feasibility);
  return c;
}

}  // namespace detail

FieldCase field_case(const FieldSpec& spec, std::uint64_t index) {
  const std::uint64_t n = field_grid_size(spec);
  if (index >= n)
    throw ScenarioError(
        {{"--case", 0, 0, "",
          "case " + std::to_string(index) + " is beyond the grid of " + spec.source + " (" +
              std::to_string(n) + " cases: 0 to " + std::to_string(n - 1) + ")"}});
  return detail::FieldCaseBuilder(spec, {index}).build(index);
}

Scenario field_case_scenario(const FieldSpec& spec, const FieldCase& c) {
  return load_scenario_text(spec.text, spec.source, c.overrides);
}

}  // namespace coxswain
