#include "coxswain/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coxswain/core/math.hpp"
#include "coxswain/core/text.hpp"
#include "coxswain/scenario/mission_file.hpp"
#include "input_file.hpp"
#include "navigation_section.hpp"
#include "sensor_section.hpp"
#include "yaml_reader.hpp"

namespace coxswain {
namespace detail {
const std::vector<std::pair<const char*, const char*>>& embedded_scenarios();
const std::vector<std::pair<const char*, const char*>>& embedded_files();
}  // namespace detail

namespace {

using detail::MapReader;
using detail::ReadContext;

constexpr double kMaxPeriods = 1e12;

// ---------------------------------------------------------------- --set overrides

/// Applies "a.b.c=value" to the YAML tree, creating maps on the way. Returns "" or an error; a
/// value with a key given twice (or a NUL) adds its issues to `issues`.
std::string apply_override(YAML::Node root, const std::string& assignment, std::string& key_out,
                           const std::string& file, std::vector<InputIssue>& issues) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    return "--set '" + shown(assignment) + "': expected KEY=VALUE, e.g. --set initial_state.y=20";
  const std::string key = assignment.substr(0, eq);
  key_out = key;
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {  // every component, a trailing empty one included
    const auto dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? dot : dot - from);
    if (part.empty())
      return "--set '" + shown(assignment) + "': empty component in key path '" + shown(key) + "'";
    parts.push_back(part);
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  const std::string raw = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(raw);
  } catch (const YAML::Exception&) {
    value = YAML::Node(raw);
  }
  const std::size_t before = issues.size();
  detail::check_tree(value, key, file, issues, key);
  if (issues.size() != before) return "";
  // The free-text keys take the value as written: "a: b" is a sentence there, not a map.
  const bool text_key = key == "name" || key == "description";
  if (text_key || !value.IsDefined() || value.IsNull()) value = YAML::Node(raw);
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (node.IsSequence()) {
      // At most 9 digits: std::stoul would throw std::out_of_range on 20 of them.
      const auto is_digit = [](unsigned char c) { return std::isdigit(c) != 0; };
      const bool digits = !p.empty() && p.size() <= 9 && std::all_of(p.begin(), p.end(), is_digit);
      if (!digits || std::stoul(p) >= node.size())
        return "--set " + shown(key) + ": '" + shown(p) + "' is not an index of the list (size " +
               std::to_string(node.size()) + ")";
      const std::size_t idx = std::stoul(p);
      if (last) {
        node[idx] = value;
        return "";
      }
      YAML::Node child = node[idx];
      node.reset(child);  // rebind (operator= would overwrite the node's content)
      continue;
    }
    if (node.IsScalar()) {
      if (i == 0)
        return "--set " + shown(key) + ": the scenario is a single value, not a map of keys";
      return "--set " + shown(key) + ": '" + shown(parts[i - 1]) + "' holds a value, not keys";
    }
    if (last) {
      node[p] = value;
      return "";
    }
    YAML::Node child = node[p];
    if (!child.IsDefined() || child.IsNull()) {
      node[p] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[p]);
    }
    node.reset(child);
  }
  return "";
}

// ---------------------------------------------------------------- sections

template <class Params>
struct ParamsReader {
  static void read(MapReader& r, Params& p) {
    visit_params(r, p);
    r.finish();
  }
};

void read_integrator(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  if (!n.IsDefined() || n.IsNull()) return;
  std::string method = s.loop.integrator == IntegratorMethod::rk4 ? "rk4" : "euler";
  if (n.IsScalar()) {
    YAML::Node wrapped(YAML::NodeType::Map);
    wrapped["method"] = n;
    MapReader r(wrapped, "integrator", ctx);
    r.choice("method", method, {"rk4", "euler"}, "integration method");
  } else {
    MapReader r(n, "integrator", ctx);
    r.choice("method", method, {"rk4", "euler"}, "integration method");
    r.integer("substeps", s.loop.substeps, 1, 10000, "plant steps per control period");
    r.finish();
  }
  s.loop.integrator = method == "rk4" ? IntegratorMethod::rk4 : IntegratorMethod::euler;
}

void apply_vessel_preset(Scenario& s, const VesselPreset& p) {
  s.vessel_preset = std::string(p.name);
  s.truth.params = p.params;
  s.truth.terms = p.terms;
  s.truth.limits = p.limits;
  s.vessel.length = p.length;
  s.vessel.nominal_speed = p.nominal_speed;
  s.truth.otter.reset();
  if (p.otter) s.truth.otter = make_otter_model(*p.otter);
  s.truth.twin = p.twin;
  s.truth.hull = p.hull;
  s.vessel.wind = p.wind;
}

/// vessel.wind and vessel.hull: what the vessel offers the wind and the waves (the preset's
/// values, overridden key by key).
void read_vessel_weather_data(MapReader& r, Scenario& s, ReadContext& ctx) {
  {
    MapReader w(r.node("wind"), "vessel.wind", ctx);
    visit_params(w, s.vessel.wind);
    w.finish();
    if (s.vessel.wind.model == "blendermann" && !find_blendermann_ship(s.vessel.wind.ship_type)) {
      std::vector<std::string> names;
      std::string list;
      for (const auto& b : blendermann_ships()) {
        names.emplace_back(b.name);
        list += (list.empty() ? "" : ", ") + std::string(b.name);
      }
      std::string msg = "found '" + s.vessel.wind.ship_type +
                        "', expected a ship type of Blendermann's table (" + list + ")";
      const std::string near = closest_match(s.vessel.wind.ship_type, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      const YAML::Node at = w.has("ship_type") ? w.yaml()["ship_type"] : w.key_node("model");
      ctx.error(at.IsDefined() ? at : r.yaml(), "vessel.wind.ship_type", msg);
    }
  }
  MapReader h(r.node("hull"), "vessel.hull", ctx);
  visit_params(h, s.truth.hull);
  h.finish();
}

/// The Otter's section: its own keys, the 3-DOF keys refused (they do not describe it).
void read_otter(MapReader& r, Scenario& s, ReadContext& ctx) {
  for (const char* key : {"m11", "m22", "m33", "d11", "d22", "d33", "limits", "deviation"})
    if (r.has(key))
      ctx.error(r.key_node(key), r.key_path(key),
                std::string("the otter preset is a 6-DOF model built from vessel.otter.*; '") +
                    key + "' belongs to the 3-DOF models (its limits come from the propellers)");
  ManeuveringTerms unused;
  visit_params(r, unused);
  if (!unused.diagonal())
    ctx.error(r.yaml(), r.path(), "the otter preset takes no 3-DOF model terms (m23, d23, ...)");
  r.accept("limits");
  r.accept("deviation");
  for (const char* key : {"m11", "m22", "m33", "d11", "d22", "d33"}) r.accept(key);
  MapReader o(r.node("otter"), "vessel.otter", ctx);
  OtterParams op = s.truth.otter->params;
  visit_params(o, op);
  o.finish();
  try {
    s.truth.otter = make_otter_model(op);
  } catch (const std::invalid_argument& e) {
    ctx.error(r.node("otter"), "vessel.otter", e.what());
    return;
  }
  s.truth.params = otter_nominal(*s.truth.otter);
  s.truth.limits = otter_thrusters(*s.truth.otter).bounding_box();
  r.number("length", s.vessel.length, Range::nonnegative(), "m",
           "overall length, told to the controller (0: not known)");
  r.number("nominal_speed", s.vessel.nominal_speed, Range::positive(), "m/s",
           "cruising speed the controllers' nominal surge damping is taken at");
}

void read_vessel(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "vessel", ctx);
  std::vector<std::string> names;
  for (const auto& p : vessel_presets()) names.emplace_back(p.name);
  std::string preset_list;
  for (const auto& x : names) preset_list += (preset_list.empty() ? "" : ", ") + x;
  const YAML::Node preset = r.node("preset");
  if (!r.refuse_empty("preset", "a vessel preset (" + preset_list + ")") && preset.IsDefined()) {
    const std::string name = preset.IsScalar() ? preset.Scalar() : "";
    if (auto p = find_vessel_preset(name)) {
      apply_vessel_preset(s, *p);
    } else {
      std::string msg = "found " + detail::describe_node(preset) + ", expected a vessel preset (" +
                        preset_list + ")";
      const std::string near = closest_match(name, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      ctx.error(preset, "vessel.preset", msg);
    }
  }
  r.record_choice("preset", s.vessel_preset);
  if (s.truth.otter) {
    read_otter(r, s, ctx);
    read_vessel_weather_data(r, s, ctx);
    r.finish();
    return;
  }
  read_vessel_weather_data(r, s, ctx);
  if (s.truth.twin && r.has("limits"))
    ctx.error(r.key_node("limits"), "vessel.limits",
              "the " + s.vessel_preset +
                  " preset's limits come from its two propellers' thrust (docs/vessels.md); "
                  "vessel.limits belongs to the vessels with eq. (6)'s box");
  if (r.has("otter"))
    ctx.error(r.key_node("otter"), "vessel.otter", "only with vessel.preset: otter");
  VesselParams& p = s.truth.params;
  r.number("m11", p.m11, Range::positive(), "kg", "surge inertia incl. added mass");
  r.number("m22", p.m22, Range::positive(), "kg", "sway inertia incl. added mass");
  r.number("m33", p.m33, Range::positive(), "kg m^2", "yaw inertia incl. added mass");
  r.number("d11", p.d11, Range::positive(), "kg/s", "linear surge damping");
  r.number("d22", p.d22, Range::positive(), "kg/s", "linear sway damping");
  r.number("d33", p.d33, Range::positive(), "kg m^2/s", "linear yaw damping");
  visit_params(r, s.truth.terms);  // the general model's further terms (docs/vessels.md)
  // M = [m11 0 0; 0 m22 m23; 0 m23 m33] must be positive definite (a kinetic energy)
  const ManeuveringTerms& t = s.truth.terms;
  if (p.m22 > 0 && p.m33 > 0 && !(p.m22 * p.m33 - t.m23 * t.m23 > 0))
    ctx.error(r.node("m23"), r.key_path("m23"),
              "the mass matrix is not positive definite: m23^2 = " + std::to_string(t.m23 * t.m23) +
                  " must be < m22 m33 = " + std::to_string(p.m22 * p.m33));
  r.number("length", s.vessel.length, Range::nonnegative(), "m",
           "overall length, told to the controller (0: not known)");
  r.number("nominal_speed", s.vessel.nominal_speed, Range::positive(), "m/s",
           "cruising speed the controllers' nominal surge damping is taken at");
  {
    MapReader lim(r.node("limits"), "vessel.limits", ctx);
    ActuatorLimits& l = s.truth.limits;
    lim.number("tau_u_min", l.tau_u_min, Range::any(), "N", "lower surge force limit");
    lim.number("tau_u_max", l.tau_u_max, Range::any(), "N", "upper surge force limit");
    lim.number("tau_r_min", l.tau_r_min, Range::any(), "N m", "lower yaw moment limit");
    lim.number("tau_r_max", l.tau_r_max, Range::any(), "N m", "upper yaw moment limit");
    lim.finish();
    if (!(l.tau_u_min < l.tau_u_max))
      ctx.error(lim.node("tau_u_min"), "vessel.limits.tau_u_min",
                "tau_u_min (" + std::to_string(l.tau_u_min) + ") must be < tau_u_max (" +
                    std::to_string(l.tau_u_max) + ")");
    if (!(l.tau_r_min < l.tau_r_max))
      ctx.error(lim.node("tau_r_min"), "vessel.limits.tau_r_min",
                "tau_r_min (" + std::to_string(l.tau_r_min) + ") must be < tau_r_max (" +
                    std::to_string(l.tau_r_max) + ")");
  }
  {
    MapReader dev(r.node("deviation"), "vessel.deviation", ctx);
    visit_params(dev, s.truth.deviation);
    dev.finish();
  }
  r.finish();
}

void read_initial_state(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "initial_state", ctx);
  VesselState& x = s.initial;
  r.number("x", x.x, Range::any(), "m", "north position");
  r.number("y", x.y, Range::any(), "m", "east position");
  r.degrees("psi_deg", x.psi, Range::any(), "heading from north, clockwise");
  r.number("u", x.u, Range::any(), "m/s", "surge velocity");
  r.number("v", x.v, Range::any(), "m/s", "sway velocity");
  r.number("r", x.r, Range::any(), "rad/s", "yaw rate");
  r.finish();
}

/// The text of a mission file named in the scenario: an absolute path, or one relative to the
/// scenario's folder (for a shipped scenario, among the shipped files). Empty optional (and an
/// issue) when it cannot be read.
std::optional<std::string> read_mission_text(const std::string& name, const YAML::Node& at,
                                             ReadContext& ctx, std::string& resolved) {
  namespace fs = std::filesystem;
  const fs::path p(name);
  if (ctx.shipped && p.is_relative()) {
    resolved = (fs::path(ctx.base_dir) / p).lexically_normal().generic_string();
    if (const char* text = shipped_file_text(resolved)) return std::string(text);
    ctx.error(at, "path.file", "no shipped file '" + resolved + "' beside the shipped scenario");
    return std::nullopt;
  }
  resolved =
      p.is_absolute() || ctx.base_dir.empty() ? p.string() : (fs::path(ctx.base_dir) / p).string();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) {
    ctx.error(
        at, "path.file",
        "cannot open mission file '" + resolved + "'" +
            (p.is_relative() ? " (relative names resolve against the scenario's folder)" : ""));
    return std::nullopt;
  }
  detail::InputFile f = detail::read_input_file(resolved, detail::kMaxMissionFileBytes);
  if (!f.ok) {
    ctx.error(at, "path.file", "mission file '" + resolved + "' " + f.problem);
    return std::nullopt;
  }
  return std::move(f.text);
}

/// path.end: stop (the default for a mission) or continue (for a waypoint path).
void read_path_end(MapReader& r, Scenario& s, bool mission) {
  std::string end = mission ? "stop" : "continue";
  r.choice("end", end, {"stop", "continue"},
           "at the last waypoint: stop there (the run ends when the vessel reaches it) or continue "
           "along the last leg");
  s.route.stop_at_end = end == "stop";
}

/// path: {type: mission, file: route.plan | route.waypoints | route.csv, corner_radius,
/// acceptance_radius, end}.
void read_mission(MapReader& r, Scenario& s, ReadContext& ctx) {
  double corner = 5.0, acceptance = 5.0;
  r.number("corner_radius", corner, Range::nonnegative(), "m", "fillet radius at corners");
  const bool radius_given = r.has("acceptance_radius");
  r.number("acceptance_radius", acceptance, Range::positive(), "m",
           "acceptance radius of CSV waypoints without one, and of .plan waypoints with 0 (the "
           "vehicle's default in MAVLink)");
  std::string file;
  r.text("file", file,
         "QGroundControl .plan, ArduPilot .waypoints or waypoint .csv, relative to the scenario's "
         "folder");
  const YAML::Node at = r.node("file");
  if (file.empty()) {
    ctx.error(at.IsDefined() ? at : r.yaml(), "path.file",
              "a mission path needs file: a QGroundControl .plan, an ArduPilot / Mission Planner "
              ".waypoints or a waypoint .csv");
    return;
  }
  std::string ext = std::filesystem::path(file).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".plan" && ext != ".csv" && ext != ".waypoints") {
    ctx.error(at, "path.file",
              "found '" + shown(file) +
                  "', expected a .plan (QGroundControl), .waypoints (ArduPilot / Mission Planner, "
                  "QGC WPL 110) or .csv file of waypoints");
    return;
  }
  std::string resolved;
  const auto text = read_mission_text(file, at, ctx, resolved);
  if (!text) return;
  const std::size_t before = ctx.issues.size();
  const std::optional<double> zero_radius =
      radius_given ? std::optional<double>(acceptance) : std::nullopt;
  Mission m = ext == ".plan" ? read_qgc_plan(*text, resolved, zero_radius, ctx.issues)
              : ext == ".waypoints"
                  ? read_ardupilot_waypoints(*text, resolved, zero_radius, ctx.issues)
                  : read_waypoint_csv(*text, resolved, acceptance, ctx.issues);
  if (ctx.issues.size() != before) return;
  // A reversal (a 180 degree turn) cannot be filleted: located at the waypoint's source.
  for (std::size_t k = 1; k + 1 < m.waypoints.size(); ++k) {
    const auto& a = m.waypoints[k - 1];
    const auto& b = m.waypoints[k];
    const auto& c = m.waypoints[k + 1];
    const double t = std::atan2((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x),
                                (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y));
    if (std::abs(t) > kPi - 1e-6)
      ctx.issues.push_back({resolved, 0, 0, m.source[k],
                            "the route turns back on itself here (a 180 degree turn), which no "
                            "path can follow; add a waypoint to the side"});
  }
  if (ctx.issues.size() != before) return;
  try {
    s.path = PolylinePath(m.waypoints, corner);
  } catch (const std::invalid_argument& e) {
    ctx.error(at, "path.file", std::string("degenerate geometry: ") + e.what());
    return;
  }
  s.route = Route{m.acceptance_radius, m.leg_speed, s.route.stop_at_end};
  s.loop.geodetic = m.frame;
  s.mission = std::move(m);
}

void read_path(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "path", ctx);
  if (!r.valid()) return;
  std::string type = path_type_name(s.path);
  r.choice("type", type, {"straight", "sine", "circle", "waypoints", "mission"}, "path type");
  if (type != "mission") s.mission.reset();
  if (type == "straight") {
    StraightLine p = std::holds_alternative<StraightLine>(s.path) ? std::get<StraightLine>(s.path)
                                                                  : StraightLine{};
    r.number("x0", p.x0, Range::any(), "m", "a point of the line, north");
    r.number("y0", p.y0, Range::any(), "m", "a point of the line, east");
    r.degrees("heading_deg", p.heading, Range::any(), "course of the line from north");
    s.path = p;
  } else if (type == "sine") {
    SineCurve p;
    r.number("amplitude", p.amplitude, Range::any(), "m",
             "A of p = [A sin(theta/lambda) + theta, theta]");
    r.number("wavelength", p.wavelength, Range::positive(), "m", "lambda");
    r.number("x0", p.x0, Range::any(), "m", "offset north");
    r.number("y0", p.y0, Range::any(), "m", "offset east");
    s.path = p;
  } else if (type == "circle") {
    CirclePath p;
    r.number("cx", p.cx, Range::any(), "m", "centre north");
    r.number("cy", p.cy, Range::any(), "m", "centre east");
    r.number("radius", p.radius, Range::positive(), "m", "radius");
    r.degrees("start_angle_deg", p.start_angle, Range::any(),
              "bearing of the start from the centre");
    std::string dir = p.clockwise ? "clockwise" : "counterclockwise";
    r.choice("direction", dir, {"clockwise", "counterclockwise"}, "direction of travel");
    p.clockwise = dir == "clockwise";
    s.path = p;
  } else if (type == "mission") {
    read_path_end(r, s, true);
    read_mission(r, s, ctx);
  } else {
    read_path_end(r, s, false);
    double corner = 5.0, acceptance = 5.0;
    r.number("corner_radius", corner, Range::nonnegative(), "m", "fillet radius at corners");
    r.number("acceptance_radius", acceptance, Range::positive(), "m",
             "radius of every waypoint's acceptance circle (waypoint switching, reach times)");
    const YAML::Node pts = r.node("points");
    std::vector<PolylinePath::Waypoint> wps;
    bool ok = true;
    if (!pts.IsDefined() || !pts.IsSequence()) {
      ctx.error(pts.IsDefined() ? pts : n, "path.points",
                "found " + detail::describe_node(pts) + ", expected a list of [x, y] waypoints");
      ok = false;
    } else {
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::string kp = "path.points." + std::to_string(i);
        const YAML::Node pt = pts[i];
        if (!pt.IsSequence() || pt.size() != 2) {
          ctx.error(pt, kp, "found " + detail::describe_node(pt) + ", expected [x, y] in metres");
          ok = false;
          continue;
        }
        double x = 0, y = 0;
        ok = detail::scalar_number(pt[0], kp + ".0", ctx, x) && ok;
        ok = detail::scalar_number(pt[1], kp + ".1", ctx, y) && ok;
        wps.push_back({x, y});
      }
    }
    if (ok) {
      try {
        s.route = Route{std::vector<double>(wps.size(), acceptance), {}, s.route.stop_at_end};
        s.path = PolylinePath(std::move(wps), corner);
      } catch (const std::invalid_argument& e) {
        ctx.error(pts, "path.points", std::string("degenerate geometry: ") + e.what());
      }
    }
  }
  r.finish();
}

/// A signal {constant, terms}; with `input`, an open-loop input, which also takes
/// steps: [[t, delta], ...] (control/open_loop.hpp).
void read_signal(const YAML::Node& n, const std::string& path, DisturbanceSignal& sig,
                 ReadContext& ctx, ScheduledInput* input = nullptr) {
  MapReader r(n, path, ctx);
  if (!r.valid() || !n.IsDefined() || n.IsNull()) return;
  sig = DisturbanceSignal{};
  r.number("constant", sig.constant, Range::any(), "N or N m", "constant part");
  if (input) {
    input->step_count = 0;
    const YAML::Node steps = r.node("steps");
    if (!r.refuse_empty("steps", "a list of [t, delta]") && steps.IsDefined()) {
      if (!steps.IsSequence())
        ctx.error(steps, path + ".steps",
                  "found " + detail::describe_node(steps) + ", expected a list of [t, delta]");
      for (std::size_t i = 0; steps.IsSequence() && i < steps.size(); ++i) {
        const std::string kp = path + ".steps." + std::to_string(i);
        const YAML::Node st = steps[i];
        double tv[2] = {0.0, 0.0};
        if (!st.IsSequence() || st.size() != 2) {
          ctx.error(st, kp,
                    "found " + detail::describe_node(st) +
                        ", expected [t, delta]: the time (s, >= 0) and the jump of the input");
          continue;
        }
        if (!detail::scalar_number(st[0], kp + ".0", ctx, tv[0]) ||
            !detail::scalar_number(st[1], kp + ".1", ctx, tv[1]))
          continue;
        if (tv[0] < 0.0) {
          ctx.error(st[0], kp + ".0", "found a step time < 0, expected a time >= 0 (s)");
          continue;
        }
        if (input->step_count == ScheduledInput::kMaxSteps) {
          ctx.error(st, kp, "too many steps: at most " + std::to_string(ScheduledInput::kMaxSteps));
          break;
        }
        input->steps[input->step_count++] = {tv[0], tv[1]};
      }
    }
  }
  const YAML::Node terms = r.node("terms");
  if (!r.refuse_empty("terms", "a list of {amplitude, omega, phase}") && terms.IsDefined()) {
    if (!terms.IsSequence()) {
      ctx.error(terms, path + ".terms",
                "found " + detail::describe_node(terms) +
                    ", expected a list of {amplitude, omega, phase}");
    } else {
      for (std::size_t i = 0; i < terms.size(); ++i) {
        const std::string kp = path + ".terms." + std::to_string(i);
        if (terms[i].IsNull()) {
          ctx.error(terms[i], kp, "found an empty value, expected {amplitude, omega, phase}");
          continue;
        }
        MapReader t(terms[i], kp, ctx);
        SinusoidTerm term;
        t.number("amplitude", term.amplitude, Range::any(), "N or N m", "amplitude");
        t.number("omega", term.omega, Range::nonnegative(), "rad/s", "angular frequency");
        const bool rad = t.has("phase"), deg = t.has("phase_deg");
        t.number("phase", term.phase, Range::any(), "rad", "phase");
        t.degrees("phase_deg", term.phase, Range::any(), "phase");
        if (rad && deg) ctx.error(terms[i], kp, "give phase or phase_deg, not both");
        t.finish();
        if (!sig.add(term.amplitude, term.omega, term.phase))
          ctx.error(terms[i], kp,
                    "too many terms: at most " + std::to_string(DisturbanceSignal::kMaxTerms));
      }
    }
  }
  r.finish();
}

/// environment.current: the mean current and, under `variation`, its Gauss-Markov variation
/// (environment/current.hpp); bounds default to the mean +- 3 sigma (speed >= 0).
void read_current(const YAML::Node& n, CurrentSpec& cur, ReadContext& ctx) {
  MapReader c(n, "environment.current", ctx);
  c.number("speed", cur.mean.speed, Range::nonnegative(), "m/s", "current speed (the mean)");
  c.degrees("direction_deg", cur.mean.direction, Range::any(),
            "direction the current flows towards, from north, clockwise (the mean)");
  if (c.has("variation") && !c.refuse_empty("variation", "a map {time_constant, speed_std, ...}")) {
    MapReader v(c.node("variation"), "environment.current.variation", ctx);
    CurrentVariation& g = cur.variation;
    v.number("time_constant", g.time_constant, Range::positive(), "s",
             "correlation time T = 1/mu of the Gauss-Markov processes");
    v.number("speed_std", g.speed_std, Range::nonnegative(), "m/s",
             "stationary standard deviation of the speed");
    v.degrees("direction_std_deg", g.direction_std, Range::nonnegative(),
              "stationary standard deviation of the direction");
    g.speed_min = std::max(0.0, cur.mean.speed - 3.0 * g.speed_std);
    g.speed_max = cur.mean.speed + 3.0 * g.speed_std;
    g.direction_bound = 3.0 * g.direction_std;
    v.number("speed_min", g.speed_min, Range::nonnegative(), "m/s", "lower bound of the speed");
    v.number("speed_max", g.speed_max, Range::nonnegative(), "m/s", "upper bound of the speed");
    v.degrees("direction_bound_deg", g.direction_bound, Range::nonnegative(),
              "largest deviation of the direction from its mean");
    v.unsigned64("seed", g.seed, "seed of the speed and direction noise");
    if (!(g.speed_min <= cur.mean.speed && cur.mean.speed <= g.speed_max))
      ctx.error(v.key_node(v.has("speed_min") ? "speed_min" : "speed_max"),
                "environment.current.variation." +
                    std::string(v.has("speed_min") ? "speed_min" : "speed_max"),
                "the mean speed " + std::to_string(cur.mean.speed) +
                    " m/s must lie in [speed_min, "
                    "speed_max] = [" +
                    std::to_string(g.speed_min) + ", " + std::to_string(g.speed_max) + "]");
    v.finish();
  }
  c.finish();
}

/// environment.weather, .wind and .waves: a weather preset scaled to the vessel, then the wind's
/// and the waves' own keys over it; then what the vessel must offer them (docs/model.md).
void read_weather(MapReader& r, Scenario& s, ReadContext& ctx) {
  const YAML::Node preset = r.node("weather");
  std::vector<std::string> names;
  std::string list;
  for (const auto& p : weather_presets()) {
    names.emplace_back(p.name);
    list += (list.empty() ? "" : ", ") + std::string(p.name);
  }
  bool from_preset = false;
  if (!r.refuse_empty("weather", "a weather preset (" + list + ")") && preset.IsDefined()) {
    const std::string name = preset.IsScalar() ? preset.Scalar() : "";
    if (auto p = find_weather_preset(name)) {
      s.weather_preset = name;
      if (p->wind10 > 0.0 && !(s.vessel.length > 0.0)) {
        ctx.error(preset, "environment.weather",
                  "the weather presets scale to the vessel's length, and this vessel's is not "
                  "known (vessel.length is 0): give vessel.length, or the wind and waves "
                  "themselves (environment.wind, environment.waves)");
      } else {
        const Weather w = weather_for(*p, s.vessel.length, s.vessel.wind.height);
        s.truth.wind = w.wind;
        s.truth.waves = w.waves;
        from_preset = p->wind10 > 0.0;
      }
    } else {
      std::string msg =
          "found " + detail::describe_node(preset) + ", expected a weather preset (" + list + ")";
      const std::string near = closest_match(name, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      ctx.error(preset, "environment.weather", msg);
    }
  }
  if (!s.weather_preset.empty()) r.record_choice("weather", s.weather_preset);
  const std::size_t before = ctx.issues.size();
  MapReader w(r.node("wind"), "environment.wind", ctx);
  visit_params(w, s.truth.wind);
  {
    MapReader g(w.node("gusts"), "environment.wind.gusts", ctx);
    visit_params(g, s.truth.wind.gusts);
    g.finish();
    if (s.truth.wind.gusts.std > 0.0 && !(s.truth.wind.gusts.time_constant > 0.0))
      ctx.error(g.has("time_constant") ? g.yaml()["time_constant"] : w.key_node("gusts"),
                "environment.wind.gusts.time_constant",
                "gusts with std > 0 need a correlation time: a number > 0 (s)");
  }
  w.finish();
  MapReader v(r.node("waves"), "environment.waves", ctx);
  visit_params(v, s.truth.waves);
  v.finish();
  // Under a preset the waves come from the wind's direction unless told otherwise.
  if (from_preset && !v.has("direction_deg")) s.truth.waves.direction = s.truth.wind.direction;
  if (ctx.issues.size() != before) return;
  // Where to point an error about a datum: its key if given, else the preset, else the section.
  const auto at = [&](MapReader& m, const char* key) {
    if (m.has(key)) return m.yaml()[key];
    if (from_preset) return preset;
    return m.yaml().IsDefined() ? m.yaml() : r.yaml();
  };
  const auto path = [&](MapReader& m, const char* key) {
    return m.has(key) || !from_preset ? m.key_path(key) : std::string("environment.weather");
  };
  if (s.truth.wind.active()) {
    if (!s.vessel.wind.known()) {
      ctx.error(at(w, "speed"), path(w, "speed"),
                "wind on a vessel with no wind data: give vessel.wind (model areas or "
                "blendermann, frontal_area, lateral_area, ...; docs/model.md, Wind), or use a "
                "preset with them (otter, wam-v)");
    } else {
      try {
        s.truth.wind_load = make_wind_load(s.vessel.wind, s.vessel.length);
      } catch (const std::invalid_argument& e) {
        ctx.error(at(w, "speed"), "vessel.wind", e.what());
      }
    }
  }
  if (s.truth.waves.active()) {
    if (!s.truth.hull.known()) {
      ctx.error(at(v, "hs"), path(v, "hs"),
                "waves on a vessel whose hull is not described: give vessel.hull "
                "(waterline_length, waterline_beam, draft; docs/model.md, Waves), or use a "
                "preset with them (otter, wam-v)");
    } else {
      try {
        (void)make_sea(s.truth.waves);
      } catch (const std::invalid_argument& e) {
        ctx.error(at(v, "tp"), path(v, "tp"), e.what());
      }
    }
  }
}

void read_environment(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "environment", ctx);
  read_weather(r, s, ctx);
  MapReader d(r.node("disturbance"), "environment.disturbance", ctx);
  const YAML::Node preset = d.node("preset");
  if (!d.refuse_empty("preset", "a disturbance preset (none, paper-weak, paper-strong)") &&
      preset.IsDefined()) {
    const std::string name = preset.IsScalar() ? preset.Scalar() : "";
    if (auto p = find_disturbance_preset(name)) {
      s.truth.disturbance = *p;
      s.disturbance_preset = name;
    } else {
      std::string msg = "found " + detail::describe_node(preset) +
                        ", expected a disturbance preset (none, paper-weak, paper-strong)";
      const std::string near = closest_match(name, {"none", "paper-weak", "paper-strong"});
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      ctx.error(preset, "environment.disturbance.preset", msg);
    }
  }
  if (!s.disturbance_preset.empty()) d.record_choice("preset", s.disturbance_preset);
  read_current(r.node("current"), s.truth.current, ctx);
  // An axis with no value is ambiguous ({} is a zero signal, no key keeps the preset's axis).
  const std::pair<const char*, DisturbanceSignal*> axes[] = {
      {"u", &s.truth.disturbance.u}, {"v", &s.truth.disturbance.v}, {"r", &s.truth.disturbance.r}};
  for (const auto& [axis, signal] : axes)
    if (!d.refuse_empty(axis, "a map {constant, terms} ({} for a zero signal)"))
      read_signal(d.node(axis), d.key_path(axis), *signal, ctx);
  d.finish();
  r.finish();
}

/// A controller's guidance section: the keys of visit_params(GuidanceParams), then the
/// combinations the laws refuse (validate()) and a waypoint reference without waypoints.
void read_guidance(MapReader& r, GuidanceParams& p, const Path& path) {
  const std::size_t before = r.context().issues.size();
  ParamsReader<GuidanceParams>::read(r, p);
  if (r.context().issues.size() != before) return;  // ranges first
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    r.context().error(r.yaml(), r.path(), e.what());
  }
  if (p.reference == "waypoints" && !std::holds_alternative<PolylinePath>(path))
    r.context().error(r.yaml()["reference"], r.key_path("reference"),
                      std::string("reference 'waypoints' needs a path of type waypoints or "
                                  "mission (the path is of type ") +
                          path_type_name(path) + ")");
}

/// controller.aftc.guidance: AFTC's backstepping yaw law is derived for IALOS (its delta of
/// eq. (24) and the beta_hat law of eq. (18) come from eq. (17)), and goes through for LOS, IALOS
/// with beta_hat frozen at 0; law ialos or los on the path variable are the combinations it
/// accepts; their gains are AFTC's own (k_beta, Delta, k_s). Every other choice is refused with
/// the reason (docs/guidance.md, "AFTC").
void read_aftc_guidance(MapReader& a, ReadContext& ctx, AftcParams& p) {
  if (!a.has("guidance")) return;
  MapReader g(a.node("guidance"), "controller.aftc.guidance", ctx);
  if (!g.valid()) return;
  std::string law = "ialos", reference = "path";
  g.choice("law", law, {"los", "ilos", "alos", "ialos"}, "heading law (AFTC: ialos or los)");
  g.choice("reference", reference, {"path", "waypoints"}, "reference (AFTC: path only)");
  g.finish();
  if (law == "ialos" || law == "los")
    p.law.guidance_law = law == "los" ? AftcGuidanceLaw::los : AftcGuidanceLaw::ialos;
  else
    ctx.error(g.yaml()["law"], "controller.aftc.guidance.law",
              "AFTC takes law ialos or los only: its yaw law (eqs. (24), (38), (54)) is the "
              "backstepping of eq. (17) with the sideslip law (18), and the derivation for '" +
                  law +
                  "' has not been done (docs/guidance.md, AFTC); use controller type los-pid "
                  "for that law");
  if (reference != "path")
    ctx.error(g.yaml()["reference"], "controller.aftc.guidance.reference",
              "AFTC takes reference path only: eq. (19) moves theta along the (filleted) path; "
              "waypoint switching makes gamma_p jump, which the tracking differentiator of "
              "eq. (47) and the term psi_dc'' of eq. (49) cannot follow");
}

/// controller.open_loop: tau_u, tau_r, or (twin propellers) n1, n2, each a scheduled input.
void read_open_loop(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "controller.open_loop", ctx);
  OpenLoopParams& p = s.controller.open_loop;
  const bool tau = r.has("tau_u") || r.has("tau_r"), speeds = r.has("n1") || r.has("n2");
  if (tau && speeds)
    ctx.error(n, "controller.open_loop",
              "give the forces (tau_u, tau_r) or the shaft speeds (n1, n2), not both");
  if (speeds && !s.truth.otter)
    ctx.error(r.key_node(r.has("n1") ? "n1" : "n2"), r.key_path(r.has("n1") ? "n1" : "n2"),
              "shaft speeds need a vessel with twin propellers (the otter preset); this vessel "
              "takes tau_u, tau_r");
  if (speeds) p.propellers = true;
  const std::pair<const char*, ScheduledInput*> inputs[] = {
      {"tau_u", &p.tau_u}, {"tau_r", &p.tau_r}, {"n1", &p.n1}, {"n2", &p.n2}};
  for (const auto& [key, input] : inputs)
    if (!r.refuse_empty(key, "a map {constant, steps, terms}"))
      read_signal(r.node(key), r.key_path(key), input->smooth, ctx, input);
  r.finish();
}

void read_controller(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "controller", ctx);
  std::string type = s.controller.type;
  r.choice("type", type, {"aftc", "annc", "los-pid", "open-loop"}, "controller type");
  s.controller.type = type;
  r.number("u_d", s.controller.u_d, Range::positive(), "m/s", "desired surge speed");
  {
    MapReader sp(r.node("speed"), "controller.speed", ctx);
    ParamsReader<SpeedParams>::read(sp, s.controller.speed);
  }
  {
    MapReader a(r.node("aftc"), "controller.aftc", ctx);
    read_aftc_guidance(a, ctx, s.controller.aftc);
    ParamsReader<AftcParams>::read(a, s.controller.aftc);
  }
  {
    MapReader a(r.node("annc"), "controller.annc", ctx);
    ParamsReader<AnncParams>::read(a, s.controller.annc);
  }
  {
    MapReader a(r.node("los_pid"), "controller.los_pid", ctx);
    MapReader g(a.node("guidance"), "controller.los_pid.guidance", ctx);
    read_guidance(g, s.controller.los_pid.guidance, s.path);
    ParamsReader<LosPidParams>::read(a, s.controller.los_pid);
  }
  read_open_loop(r.node("open_loop"), s, ctx);
  r.finish();
}

void read_output(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "output", ctx);
  r.integer("record_every", s.loop.record_every, 1, 1000000000, "record every k-th period");
  r.flag("stream", s.output.stream, "write timeseries.csv while running");
  r.flag("lyapunov", s.output.lyapunov, "AFTC: evaluate the Lyapunov monitor of eq. (88)");
  r.flag("mcap", s.output.mcap, "also write run.mcap, the record for Foxglove");
  r.number("settling_band", s.loop.metrics.settling_band, Range::positive(), "m",
           "band of the settling-time metrics");
  MapReader b(r.node("bounds"), "output.bounds", ctx);
  b.number("max_position", s.loop.bounds.max_position, Range::positive(), "m", "divergence bound");
  b.number("max_speed", s.loop.bounds.max_speed, Range::positive(), "m/s", "divergence bound");
  b.number("max_yaw_rate", s.loop.bounds.max_yaw_rate, Range::positive(), "rad/s",
           "divergence bound");
  b.finish();
  const YAML::Node ex = r.node("export");
  if (ex.IsDefined() && !ex.IsNull()) {
    if (!ex.IsSequence()) {
      ctx.error(
          ex, "output.export",
          "found " + detail::describe_node(ex) + ", expected a list of formats: [geojson, gpx]");
    } else {
      for (std::size_t i = 0; i < ex.size(); ++i) {
        const YAML::Node f = ex[i];
        const std::string v = f.IsScalar() ? f.Scalar() : "";
        if (v != "geojson" && v != "gpx") {
          ctx.error(f, "output.export." + std::to_string(i),
                    "found " + detail::describe_node(f) + ", expected geojson or gpx");
          continue;
        }
        if (std::find(s.output.exports.begin(), s.output.exports.end(), v) ==
            s.output.exports.end())
          s.output.exports.push_back(v);
      }
    }
  }
  if (r.has("origin")) {
    MapReader o(r.node("origin"), "output.origin", ctx);
    GeoPoint g{NAN, NAN};
    o.number("lat", g.lat_deg, Range{-90.0, 90.0, false, false}, "deg",
             "latitude of the NED origin (WGS-84)");
    o.number("lon", g.lon_deg, Range{-180.0, 180.0, false, false}, "deg",
             "longitude of the NED origin (WGS-84)");
    o.finish();
    if (!o.has("lat") || !o.has("lon"))
      ctx.error(r.node("origin"), "output.origin", "expected {lat, lon} in degrees");
    else if (std::abs(g.lat_deg) == 90.0)
      ctx.error(r.node("origin"), "output.origin.lat",
                "the origin cannot be a pole (east is undefined there)");
    else if (std::isfinite(g.lat_deg) && std::isfinite(g.lon_deg))
      s.output.origin = g;
  }
  r.finish();
}

/// What would end a run through no dynamics of its own is the input's fault: a start beyond
/// output.bounds, a desired speed or a current faster than the speed bound, or a true plant whose
/// surge, sway or yaw time constant is too short for the integration step (RK4 is stable on the
/// real axis below 2.785 steps per time constant, forward Euler below 2; the linear damping alone
/// is checked, so this catches what cannot run, not every stiff model).
void check_start_and_plant(const YAML::Node& root, const Scenario& s, ReadContext& ctx) {
  // The node of `key` under `n`, or an undefined one: a const node's absent key is a zombie,
  // whose every question but IsDefined() throws.
  const auto child = [](const YAML::Node& n, const char* key) {
    if (!n.IsDefined() || !n.IsMap()) return YAML::Node();
    const YAML::Node c = n[key];
    return c.IsDefined() ? c : YAML::Node();
  };
  const DivergenceBounds& b = s.loop.bounds;
  const YAML::Node start = child(root, "initial_state");
  const auto beyond = [&](const char* key, double v, double bound, const char* bound_key,
                          const char* unit) {
    if (std::abs(v) <= bound) return;
    ctx.error(child(start, key), std::string("initial_state.") + key,
              "found " + short_number(v) + " " + unit + ", beyond output.bounds." + bound_key +
                  " (" + short_number(bound) + " " + unit +
                  "): the run would end as diverged at t = 0; expected a start inside the "
                  "bounds (or wider bounds)");
  };
  beyond("x", s.initial.x, b.max_position, "max_position", "m");
  beyond("y", s.initial.y, b.max_position, "max_position", "m");
  beyond("u", s.initial.u, b.max_speed, "max_speed", "m/s");
  beyond("v", s.initial.v, b.max_speed, "max_speed", "m/s");
  beyond("r", s.initial.r, b.max_yaw_rate, "max_yaw_rate", "rad/s");
  // A desired speed beyond the speed bound: the run would count as diverged on reaching it (and
  // 1e300 m/s overflows every law).
  const auto too_fast = [&](double u, const YAML::Node& at, const std::string& key,
                            const std::string& what) {
    if (u > b.max_speed)
      ctx.error(at, key,
                what + " " + short_number(u) + " m/s is beyond output.bounds.max_speed (" +
                    short_number(b.max_speed) +
                    " m/s): the run would count as diverged on reaching it; expected a slower "
                    "speed (or a wider bound)");
  };
  too_fast(s.controller.u_d, child(child(root, "controller"), "u_d"), "controller.u_d",
           "the desired speed");
  for (const double leg : s.route.leg_speed)
    if (leg > b.max_speed) {
      too_fast(leg, child(child(root, "path"), "file"), "path.file",
               "a leg's speed of the mission:");
      break;
    }
  const CurrentSpec& cur = s.truth.current;
  const double fastest = std::max(cur.mean.speed, cur.varying() ? cur.variation.speed_max : 0.0);
  if (fastest > b.max_speed) {
    ctx.error(child(child(root, "environment"), "current"), "environment.current.speed",
              "a current of up to " + short_number(fastest) +
                  " m/s is faster than output.bounds.max_speed (" + short_number(b.max_speed) +
                  " m/s): the vessel it carries would count as diverged; expected a slower "
                  "current (or a wider bound)");
  }
  if (s.truth.otter) return;  // the 6-DOF model has its own integration (docs/vessels.md)
  const double step = s.loop.control_period / s.loop.substeps;
  const bool rk4 = s.loop.integrator == IntegratorMethod::rk4;
  const double limit = rk4 ? 2.785 : 2.0;
  const VesselParams& p = s.truth.params;
  const ModelDeviation& k = s.truth.deviation;
  const struct {
    const char *axis, *m, *d, *k;
    double mass, damping, dev;
  } axes[] = {{"surge", "m11", "d11", "k_u", p.m11, p.d11, k.k_u},
              {"sway", "m22", "d22", "k_v", p.m22, p.d22, k.k_v},
              {"yaw", "m33", "d33", "k_r", p.m33, p.d33, k.k_r}};
  const YAML::Node vessel = child(root, "vessel");
  for (const auto& a : axes) {
    const double tc = a.mass / ((1.0 + a.dev) * a.damping);  // s
    if (!(step < limit * tc))
      ctx.error(vessel, "vessel",
                std::string("the true ") + a.axis + " time constant " + a.m + " / ((1 + " + a.k +
                    ") " + a.d + ") = " + short_number(tc) +
                    " s is too short for the integration "
                    "step control_period / integrator.substeps = " +
                    short_number(step) + " s: " + (rk4 ? "RK4" : "forward Euler") +
                    " is unstable beyond " + short_number(limit) +
                    " time constants per step; raise integrator.substeps "
                    "or check vessel." +
                    a.m + ", vessel." + a.d + " and vessel.deviation." + a.k);
  }
}

/// output.origin and output.export against the path: an origin for a scenario without a geodetic
/// mission; an export needs one of the two.
void resolve_geodetic(const YAML::Node& root, Scenario& s, ReadContext& ctx) {
  const YAML::Node out = root["output"];
  if (s.output.origin) {
    if (s.loop.geodetic)
      ctx.error(out["origin"], "output.origin",
                "this mission is planned in latitude and longitude: its home is the origin; "
                "output.origin is for scenarios in metres");
    else
      s.loop.geodetic.emplace(*s.output.origin);
  }
  if (!s.output.exports.empty() && !s.loop.geodetic)
    ctx.error(out["export"], "output.export",
              "the track is exported in latitude and longitude: the scenario needs a mission "
              "planned in them (.plan, .waypoints, a CSV with lat,lon) or output.origin: {lat, "
              "lon}");
}

Scenario read_root(const YAML::Node& root, ReadContext& ctx) {
  Scenario s;
  s.file = ctx.file;
  if (auto p = find_vessel_preset("paper-usv")) apply_vessel_preset(s, *p);
  MapReader r(root, "", ctx);
  if (!r.valid()) return s;
  r.text("name", s.name, "scenario name");
  r.text("description", s.description, "free text");
  // duration: auto runs a path that ends (path.end stop) until the vessel reaches its end, at
  // most duration_cap seconds (resolved below, once the path and the speeds are known).
  const YAML::Node duration_node = root["duration"];
  s.duration_auto =
      duration_node.IsDefined() && duration_node.IsScalar() && duration_node.Scalar() == "auto";
  if (s.duration_auto) {
    r.accept("duration");
    r.record_choice("duration", "auto");
  } else {
    r.number("duration", s.loop.duration, Range::positive(), "s",
             "simulated time, or auto (until the mission ends, at most duration_cap)");
  }
  double duration_cap = kAuto;  // auto: 3 times the route's planned time plus 60 s
  r.number("duration_cap", duration_cap, Range::positive().or_auto(), "s",
           "with duration: auto, the longest the run may take (auto: 3 times the route's "
           "length at its speeds, plus 60 s)");
  const bool cap_given = !is_auto(duration_cap);
  r.number("control_period", s.loop.control_period, Range::open(0.0, 10.0), "s", "h");
  read_integrator(r.node("integrator"), s, ctx);
  read_vessel(r.node("vessel"), s, ctx);
  read_initial_state(r.node("initial_state"), s, ctx);
  read_path(r.node("path"), s, ctx);
  read_environment(r.node("environment"), s, ctx);
  read_controller(r.node("controller"), s, ctx);
  read_output(r.node("output"), s, ctx);
  detail::read_sensors(r.node("sensors"), s, ctx);
  detail::read_navigation(r.node("navigation"), s, ctx);
  if (s.truth.otter && s.loop.integrator != IntegratorMethod::rk4)
    ctx.error(root["integrator"], "integrator", "the otter preset is integrated by rk4 only");
  r.accept("campaign");  // read by the campaign runner
  r.accept("field");     // read by the field battery (docs/field.md)
  r.finish();
  if (cap_given && !s.duration_auto)
    ctx.error(root["duration_cap"], "duration_cap",
              "applies to duration: auto only; this scenario gives a duration of " +
                  detail::describe_node(duration_node));
  if (s.duration_auto) {
    const auto* poly = std::get_if<PolylinePath>(&s.path);
    if (!poly || !s.route.stop_at_end) {
      ctx.error(duration_node, "duration",
                "auto runs until the vessel reaches the end of the path: it needs a waypoint or "
                "mission path with path.end: stop (a mission's default)");
    } else if (cap_given) {
      s.loop.duration = duration_cap;
    } else {
      // The route at its legs' speeds (u_d where a leg has none), three times over, plus a
      // minute: room for currents, corners and ramps; the user sets duration_cap to change it.
      double planned = 0.0;
      const auto& wps = poly->waypoints();
      for (std::size_t k = 0; k + 1 < wps.size(); ++k) {
        const double speed = k < s.route.leg_speed.size() && s.route.leg_speed[k] > 0.0
                                 ? s.route.leg_speed[k]
                                 : s.controller.u_d;
        planned += std::hypot(wps[k + 1].x - wps[k].x, wps[k + 1].y - wps[k].y) / speed;
      }
      s.loop.duration = 3.0 * planned + 60.0;
    }
  }
  if (s.loop.duration < s.loop.control_period && s.loop.duration > 0 && s.loop.control_period > 0)
    ctx.error(root["duration"], "duration", "must be at least control_period");
  // The number of periods must fit the loop's integer counter (lround of 1e300 is not a number
  // of periods: the loop would never end); 1e12 periods is weeks of computing.
  if (s.loop.duration > 0 && s.loop.control_period > 0 &&
      !(s.loop.duration / s.loop.control_period <= kMaxPeriods)) {
    char n[32];
    std::snprintf(n, sizeof n, "%.3g", s.loop.duration / s.loop.control_period);
    ctx.error(root["duration"], "duration",
              std::string("duration / control_period = ") + n +
                  " control periods; at most 1e12 are supported");
  }
  resolve_geodetic(root, s, ctx);
  if (ctx.issues.empty()) check_start_and_plant(root, s, ctx);
  if (s.name.empty()) s.name = std::filesystem::path(ctx.file).stem().string();
  s.loop.metrics.tail_start = 0.8 * s.loop.duration;
  if (ctx.issues.empty()) detail::resolve_navigation_section(root["navigation"], s, ctx);
  return s;
}

}  // namespace

const std::vector<std::string>& controller_types() {
  static const std::vector<std::string> t = {"aftc", "annc", "los-pid"};
  return t;
}

namespace {
Scenario load_text(const std::string& yaml, const std::string& source,
                   const std::vector<std::string>& overrides, const std::string& base_dir,
                   bool shipped);
}  // namespace

Scenario load_scenario_text(const std::string& yaml, const std::string& source,
                            const std::vector<std::string>& overrides) {
  return load_text(yaml, source, overrides, "", false);
}

namespace {
Scenario load_text(const std::string& yaml, const std::string& source,
                   const std::vector<std::string>& overrides, const std::string& base_dir,
                   bool shipped) {
  ReadContext ctx;
  ctx.file = source;
  ctx.base_dir = base_dir;
  ctx.shipped = shipped;
  YAML::Node root = detail::parse_document(yaml, source);
  // An empty file, or one of comments only, is most likely the wrong file: refused, not run as
  // the defaults (which `{}` asks for explicitly).
  if (!root.IsDefined() || root.IsNull())
    throw ScenarioError({{source, 0, 0, "",
                          "the file holds no scenario (it is empty or holds only comments); "
                          "an explicit {} asks for the built-in defaults"}});
  for (const auto& o : overrides) {
    std::string key;
    std::string err;
    try {
      err = apply_override(root, o, key, source, ctx.issues);
    } catch (const YAML::Exception& e) {
      err = "--set '" + shown(o) + "': cannot be applied to this scenario's YAML tree";
    }
    if (!err.empty())
      ctx.issues.push_back({source, 0, 0, key, err});
    else
      ctx.overridden.insert(key);
  }
  Scenario s;
  try {
    s = read_root(root, ctx);
  } catch (const YAML::Exception& e) {
    // (not reached by any known input: the readers check a node's kind before using it)
    ctx.issues.push_back({source, e.mark.line + 1, e.mark.column + 1, "",
                          "this value cannot be read as part of a scenario"});
  }
  if (!ctx.issues.empty()) throw ScenarioError(std::move(ctx.issues));
  s.keys = std::move(ctx.keys);
  return s;
}
}  // namespace

std::string scenario_text_with(const std::string& yaml, const std::string& source,
                               const std::vector<std::string>& overrides) {
  YAML::Node root = detail::parse_document(yaml, source);
  std::vector<InputIssue> issues;
  for (const auto& o : overrides) {
    std::string key, err;
    try {
      err = apply_override(root, o, key, source, issues);
    } catch (const YAML::Exception&) {
      err = "--set '" + shown(o) + "': cannot be applied to this scenario's YAML tree";
    }
    if (!err.empty()) issues.push_back({source, 0, 0, key, err});
  }
  if (!issues.empty()) throw ScenarioError(std::move(issues));
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  detail::InputFile f = detail::read_input_file(path);
  if (!f.ok) throw ScenarioError({{path, 0, 0, "", "the scenario file " + f.problem}});
  return load_text(f.text, path, overrides, std::filesystem::path(path).parent_path().string(),
                   false);
}

Scenario default_scenario(const std::vector<std::string>& overrides) {
  return load_scenario_text("name: defaults\n", "<built-in defaults>", overrides);
}

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  for (const auto& [name, text] : detail::embedded_scenarios()) names.emplace_back(name);
  return names;
}

const char* shipped_file_text(const std::string& relative_path) {
  for (const auto& [n, text] : detail::embedded_files())
    if (relative_path == n) return text;
  return nullptr;
}

const char* shipped_scenario_text(const std::string& name) {
  for (const auto& [n, text] : detail::embedded_scenarios())
    if (name == n) return text;
  return nullptr;
}

Scenario load_scenario(const std::string& name_or_file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_file, ec))
    return load_scenario_file(name_or_file, overrides);
  std::string name = name_or_file;
  if (name.size() > 5 && name.ends_with(".yaml")) name.resize(name.size() - 5);
  if (const char* text = shipped_scenario_text(name)) {
    Scenario s = load_text(text, name + ".yaml (shipped)", overrides,
                           std::filesystem::path(name).parent_path().generic_string(), true);
    return s;
  }
  if (std::filesystem::exists(name_or_file, ec))
    throw ScenarioError({{name_or_file, 0, 0, "", "is not a regular file"}});
  const auto names = shipped_scenarios();
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  std::string msg = "no such file, and no shipped scenario of that name (shipped: " + list + ")";
  const std::string near = closest_match(name, names);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  throw ScenarioError({{name_or_file, 0, 0, "", msg}});
}

ControllerContext controller_context(const Scenario& s) {
  ControllerContext ctx;
  ctx.path = s.path;
  ctx.route = s.route;
  // The nominal model: diagonal, linear, of the vessel's own M and D at its nominal speed
  // (nominal_diagonal()), which the control laws use; the coupled and nonlinear terms as the
  // vessel's model states them, for the robust profile's rules. Remark 1's deviation stays on the
  // truth side: it is what the controller does not know.
  ctx.nominal = nominal_diagonal(s.truth.params, s.truth.terms, s.vessel.nominal_speed);
  ctx.nominal_terms = s.truth.terms;    // the published terms; the deviation is not among them
  ctx.limits = s.truth.limits;          // the vessel's own actuator limits
  ctx.vessel_length = s.vessel.length;  // 0 when the preset has none (paper-usv)
  ctx.control_period = s.loop.control_period;
  ctx.u_d = s.controller.u_d;
  ctx.speed = s.controller.speed;
  if (s.truth.otter) ctx.thrusters = otter_thrusters(*s.truth.otter);
  if (s.truth.twin) ctx.thrusters = *s.truth.twin;
  // The sensors' noise figures, as an onboard computer has them from the datasheets.
  if (const SensorConfig& c = s.loop.sensors; c.enabled)
    ctx.measurement_noise = {c.gnss.noise_sd, c.heading.noise_sd, c.velocity.noise_sd,
                             c.yaw_rate.noise_sd};
  return ctx;
}

std::unique_ptr<Controller> make_controller(const Scenario& s, const std::string& type_override) {
  const std::string type = type_override.empty() ? s.controller.type : type_override;
  const ControllerContext ctx = controller_context(s);
  // A controller refuses gains that do not fit together or the period (std::invalid_argument,
  // naming the gain): reported like every other input error, with the file and the section.
  try {
    if (type == "aftc") return std::make_unique<AftcController>(ctx, s.controller.aftc);
    if (type == "annc") return std::make_unique<AnncController>(ctx, s.controller.annc);
    if (type == "los-pid") return std::make_unique<LosPidController>(ctx, s.controller.los_pid);
    if (type == "open-loop")
      return std::make_unique<OpenLoopController>(ctx, s.controller.open_loop);
  } catch (const std::invalid_argument& e) {
    const std::string section =
        type == "los-pid" ? "los_pid" : (type == "open-loop" ? "open_loop" : type);
    throw ScenarioError({{s.file, 0, 0, "controller." + section, e.what()}});
  }
  throw ScenarioError(
      {{s.file, 0, 0, "controller.type",
        "found '" + shown(type) + "', expected one of: aftc, annc, los-pid, open-loop"}});
}

}  // namespace coxswain
