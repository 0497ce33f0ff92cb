// Reading a battery's `field` section (field.hpp, docs/field.md "The battery file").
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../../scenario/yaml_reader.hpp"
#include "../campaign/plan.hpp"
#include "../campaign/random.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/environment/disturbance.hpp"
#include "coxswain/environment/weather.hpp"
#include "coxswain/experiment/field.hpp"
#include "coxswain/experiment/run.hpp"
#include "coxswain/sensor/sensor_config.hpp"

namespace coxswain {
namespace {

using detail::describe_node;
using detail::format_double;
using detail::MapReader;
using detail::ReadContext;

const std::vector<std::string> kMotions = {"rest", "cruising"};
const std::vector<std::string> kDisturbancePresets = {"none", "paper-weak", "paper-strong"};

/// Locates `issue` at `at` (when YAML knows where it is).
void locate(InputIssue& issue, const YAML::Node& at) {
  if (at.IsDefined() && at.Mark().line >= 0) {
    issue.line = at.Mark().line + 1;
    issue.column = at.Mark().column + 1;
  }
}

/// A list of one kind of entry: a non-empty sequence, or an error.
bool non_empty_list(const YAML::Node& n, const std::string& path, const std::string& what,
                    ReadContext& ctx) {
  if (n.IsSequence() && n.size() > 0) return true;
  ctx.error(n, path,
            "found " + (n.IsSequence() ? std::string("an empty list") : describe_node(n)) +
                ", expected a non-empty list of " + what);
  return false;
}

/// A list of numbers in `range`, each given once.
void read_numbers(MapReader& r, const char* key, const std::string& what, Range range,
                  std::vector<double>& out) {
  ReadContext& ctx = r.context();
  const std::string path = r.key_path(key);
  const YAML::Node n = r.node(key);
  if (!non_empty_list(n, path, what, ctx)) return;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string kp = path + "." + std::to_string(i);
    double x = 0.0;
    if (!detail::scalar_number(n[i], kp, ctx, x)) continue;
    if (!range.contains(x)) {
      ctx.error(n[i], kp, "found " + describe_node(n[i]) + ", expected " + range.describe());
      continue;
    }
    if (std::find(out.begin(), out.end(), x) != out.end()) {
      ctx.error(n[i], kp, "the value " + format_double(x) + " is listed twice");
      continue;
    }
    out.push_back(x);
  }
}

/// A name given once on its axis.
bool unique_name(const std::string& name, std::set<std::string>& seen, const YAML::Node& at,
                 const std::string& path, ReadContext& ctx) {
  if (name.empty()) {
    ctx.error(at, path, "expected a name (a non-empty text)");
    return false;
  }
  if (!seen.insert(name).second) {
    ctx.error(at, path, "the name '" + shown(name) + "' is given twice");
    return false;
  }
  return true;
}

/// Calls read(entry, its key path, the names seen so far) for each entry of the list
/// field.<key>, which must not be empty; with `map` not empty, only for the entries that are
/// maps (the others are reported: expected `map`).
template <class Read>
void read_list(MapReader& f, const char* key, const std::string& what, const std::string& map,
               Read&& read) {
  ReadContext& ctx = f.context();
  const YAML::Node n = f.node(key);
  const std::string path = f.key_path(key);
  if (!non_empty_list(n, path, what, ctx)) return;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string kp = path + "." + std::to_string(i);
    if (!map.empty() && !n[i].IsMap())
      ctx.error(n[i], kp, "found " + describe_node(n[i]) + ", expected " + map);
    else
      read(n[i], kp, seen);
  }
}

/// A vessel's weather list: weather presets, one per value of the axis; a preset other than
/// calm at most once (calm may repeat: a vessel that meets no other weather).
void read_vessel_weather(const YAML::Node& list, const std::string& path, FieldVessel& vessel,
                         ReadContext& ctx) {
  vessel.weather.clear();
  if (!non_empty_list(list, path, "weather presets (environment.weather)", ctx)) return;
  std::vector<std::string> names;
  std::string all;
  for (const auto& w : weather_presets()) {
    names.emplace_back(w.name);
    all += (all.empty() ? "" : ", ") + std::string(w.name);
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string name = list[i].IsScalar() ? list[i].Scalar() : "";
    const std::string ip = path + "." + std::to_string(i);
    if (!find_weather_preset(name)) {
      std::string msg =
          "found " + describe_node(list[i]) + ", expected a weather preset (" + all + ")";
      const std::string near = closest_match(name, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      ctx.error(list[i], ip, msg);
      vessel.weather.push_back(name);  // counted: the axis's size is not wrong as well
    } else if (name != "calm" && std::find(vessel.weather.begin(), vessel.weather.end(), name) !=
                                     vessel.weather.end()) {
      ctx.error(list[i], ip, "the weather '" + name + "' is listed twice");
    } else {
      vessel.weather.push_back(name);
    }
  }
}

void read_vessels(MapReader& f, FieldSpec& spec) {
  ReadContext& ctx = f.context();
  std::vector<std::string> presets;
  for (const auto& p : vessel_presets()) presets.emplace_back(p.name);
  std::string list;
  for (const auto& p : presets) list += (list.empty() ? "" : ", ") + p;
  read_list(
      f, "vessels", "vessels {preset, speed, deviation}", "{preset: NAME, speed: m/s}",
      [&](const YAML::Node& e, const std::string& kp, std::set<std::string>& seen) {
        MapReader v(e, kp, ctx);
        FieldVessel vessel;
        const YAML::Node preset = v.node("preset");
        vessel.preset = preset.IsScalar() ? preset.Scalar() : "";
        if (!find_vessel_preset(vessel.preset)) {
          std::string msg =
              "found " + describe_node(preset) + ", expected a vessel preset (" + list + ")";
          const std::string near = closest_match(vessel.preset, presets);
          if (!near.empty()) msg += " (did you mean '" + near + "'?)";
          ctx.error(preset.IsDefined() ? preset : e, kp + ".preset", msg);
          return;
        }
        if (!v.has("speed"))
          ctx.error(e, kp + ".speed", "missing: the vessel's nominal speed (m/s, > 0)");
        v.number("speed", vessel.nominal_speed, Range::positive(), "m/s", "nominal speed");
        v.number("path_scale", vessel.path_scale, Range::closed(1e-3, 1e3), "-",
                 "factor on every length of the missions (paths, distances, offsets)");
        if (v.has("deviation")) {
          if (find_vessel_preset(vessel.preset)->otter) {
            ctx.error(v.key_node("deviation"), kp + ".deviation",
                      "the otter is a 6-DOF model: its deviation from the controllers' "
                      "nominal model is its own dynamics, not Remark 1's k_u, k_v, k_r");
          } else {
            MapReader d(v.node("deviation"), kp + ".deviation", ctx);
            ModelDeviation dev;
            visit_params(d, dev);
            d.finish();
            vessel.deviation = dev;
          }
        }
        if (v.has("sensors")) {
          const YAML::Node list = v.node("sensors");
          vessel.sensors.clear();
          if (non_empty_list(list, kp + ".sensors", "sensor sets (perfect or a sensor preset)",
                             ctx))
            for (std::size_t i = 0; i < list.size(); ++i) {
              const std::string name = list[i].IsScalar() ? list[i].Scalar() : "";
              const std::string ip = kp + ".sensors." + std::to_string(i);
              if (name != "perfect" && !find_sensor_preset(name)) {
                std::string all;
                for (const auto& sp : sensor_presets())
                  all += (all.empty() ? "" : ", ") + std::string(sp.name);
                ctx.error(
                    list[i], ip,
                    "found " + describe_node(list[i]) + ", expected a sensor preset (" + all + ")");
              } else if (std::find(vessel.sensors.begin(), vessel.sensors.end(), name) !=
                         vessel.sensors.end()) {
                ctx.error(list[i], ip, "the sensor set '" + name + "' is listed twice");
              } else {
                vessel.sensors.push_back(name);
              }
            }
        }
        if (v.has("weather")) read_vessel_weather(v.node("weather"), kp + ".weather", vessel, ctx);
        v.finish();
        if (!spec.vessels.empty() && vessel.weather.size() != spec.vessels.front().weather.size())
          ctx.error(v.key_node("weather").IsDefined() ? v.node("weather") : e, kp + ".weather",
                    "expected " + std::to_string(spec.vessels.front().weather.size()) +
                        " weathers, as the first vessel (one per value of the axis)");
        if (!spec.vessels.empty() && vessel.sensors.size() != spec.vessels.front().sensors.size())
          ctx.error(v.key_node("sensors").IsDefined() ? v.node("sensors") : e, kp + ".sensors",
                    "expected " + std::to_string(spec.vessels.front().sensors.size()) +
                        " sensor sets, as the first vessel (one per value of the axis)");
        if (unique_name(vessel.preset, seen, preset, kp + ".preset", ctx))
          spec.vessels.push_back(vessel);
      });
}

/// One line of YAML for a node (flow style), to hand it to the loader as an override value.
std::string flow_yaml(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

/// A corner mission: a first leg along x, a turn of turn_deg to port, a long final leg.
std::string corner_section(MapReader& c, FieldPath& path) {
  double first = 100.0, final_leg = 1000.0, radius = 20.0, acceptance = 5.0;
  c.number("turn_deg", path.turn_deg, Range::open(0.0, 180.0), "deg",
           "course change at the corner (to port)");
  c.number("first_leg", first, Range::positive(), "m", "length of the leg before the corner");
  c.number("final_leg", final_leg, Range::positive(), "m", "length of the leg after it");
  c.number("corner_radius", radius, Range::nonnegative(), "m", "fillet radius");
  c.number("acceptance_radius", acceptance, Range::positive(), "m", "waypoint acceptance");
  const double a = path.turn_deg * kPi / 180.0;
  const double x2 = first + final_leg * std::cos(a), y2 = -final_leg * std::sin(a);
  return "{type: waypoints, points: [[0, 0], [" + format_double(first) + ", 0], [" +
         format_double(x2) + ", " + format_double(y2) +
         "]], corner_radius: " + format_double(radius) +
         ", acceptance_radius: " + format_double(acceptance) + "}";
}

void read_paths(MapReader& f, FieldSpec& spec, std::vector<YAML::Node>& nodes) {
  ReadContext& ctx = f.context();
  read_list(
      f, "paths", "paths {name, length, path or corner}",
      "{name, length, path: {...}} or {name, length, corner: {turn_deg, ...}}",
      [&](const YAML::Node& e, const std::string& kp, std::set<std::string>& seen) {
        MapReader p(e, kp, ctx);
        FieldPath path;
        p.text("name", path.name, "name of the path in the reports");
        p.number("length", path.length, Range::positive(), "m", "distance sailed before the tail");
        p.number("start_theta", path.start_theta, Range::any(), "m",
                 "path variable of the point the starts are placed from");
        const bool has_path = p.has("path"), has_corner = p.has("corner");
        const std::size_t before = ctx.issues.size();
        if (has_path == has_corner) {
          ctx.error(e, kp, "expected exactly one of path (a scenario path section) and corner");
        } else if (has_path) {
          const YAML::Node section = p.node("path");
          if (!section.IsMap()) {
            ctx.error(section, kp + ".path",
                      "found " + describe_node(section) +
                          ", expected a path section, e.g. "
                          "{type: circle, radius: 50}");
          } else {
            path.section = flow_yaml(section);
            // (a const node's absent key is a zombie: IsDefined() is the one safe question)
            const YAML::Node type = section["type"];
            path.type = type.IsDefined() && type.IsScalar() ? type.Scalar() : "straight";
          }
        } else {
          MapReader c(p.node("corner"), kp + ".corner", ctx);
          path.section = corner_section(c, path);
          path.type = "waypoints";
          c.finish();
        }
        p.finish();
        if (ctx.issues.size() != before) return;
        if (!unique_name(path.name, seen, p.key_node("name").IsDefined() ? p.node("name") : e,
                         kp + ".name", ctx))
          return;
        spec.paths.push_back(path);
        nodes.push_back(e);
      });
}

void read_disturbances(MapReader& f, FieldSpec& spec) {
  ReadContext& ctx = f.context();
  read_list(f, "disturbances", "disturbances {name, preset, constant}",
            "{name, preset, constant: {u, v, r}}",
            [&](const YAML::Node& e, const std::string& kp, std::set<std::string>& seen) {
              MapReader d(e, kp, ctx);
              FieldDisturbance dist;
              d.text("name", dist.name, "name of the disturbance in the reports");
              const YAML::Node preset = d.node("preset");
              if (preset.IsDefined()) {
                dist.preset = preset.IsScalar() ? preset.Scalar() : "";
                if (!find_disturbance_preset(dist.preset)) {
                  std::string msg =
                      "found " + describe_node(preset) +
                      ", expected a disturbance preset (none, paper-weak, paper-strong)";
                  const std::string near = closest_match(dist.preset, kDisturbancePresets);
                  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
                  ctx.error(preset, kp + ".preset", msg);
                }
              }
              MapReader c(d.node("constant"), kp + ".constant", ctx);
              c.number("u", dist.constant.u, Range::any(), "N", "constant surge force");
              c.number("v", dist.constant.v, Range::any(), "N", "constant sway force");
              c.number("r", dist.constant.r, Range::any(), "N m", "constant yaw moment");
              c.finish();
              d.finish();
              if (unique_name(dist.name, seen, d.key_node("name").IsDefined() ? d.node("name") : e,
                              kp + ".name", ctx))
                spec.disturbances.push_back(dist);
            });
}

void read_motions(MapReader& f, FieldSpec& spec) {
  ReadContext& ctx = f.context();
  read_list(f, "motions", "motions (rest, cruising)", "",
            [&](const YAML::Node& e, const std::string& kp, std::set<std::string>& seen) {
              const std::string m = e.IsScalar() ? e.Scalar() : "";
              if (std::find(kMotions.begin(), kMotions.end(), m) == kMotions.end()) {
                std::string msg = "found " + describe_node(e) + ", expected rest or cruising";
                const std::string near = closest_match(m, kMotions);
                if (!near.empty()) msg += " (did you mean '" + near + "'?)";
                ctx.error(e, kp, msg);
                return;
              }
              if (unique_name(m, seen, e, kp, ctx)) spec.motions.push_back(m);
            });
}

void read_currents(MapReader& f, FieldSpec& spec) {
  ReadContext& ctx = f.context();
  if (!f.has("currents")) {
    spec.currents.push_back({"none"});
    return;
  }
  read_list(f, "currents", "currents {name, speed, speed_std, direction_std_deg, time_constant}",
            "{name, speed: fraction of the nominal speed, ...}",
            [&](const YAML::Node& e, const std::string& kp, std::set<std::string>& seen) {
              MapReader c(e, kp, ctx);
              FieldCurrent cur;
              c.text("name", cur.name, "name of the current in the reports");
              c.number("speed", cur.speed_fraction, Range::nonnegative(), "-",
                       "mean current speed over the vessel's nominal speed");
              c.number("speed_std", cur.speed_std_fraction, Range::nonnegative(), "-",
                       "Gauss-Markov: sigma of the speed over the vessel's nominal speed");
              c.number("direction_std_deg", cur.direction_std_deg, Range::nonnegative(), "deg",
                       "Gauss-Markov: sigma of the direction");
              c.number("time_constant", cur.time_constant, Range::nonnegative(), "s",
                       "Gauss-Markov time constant (0: a constant current)");
              c.finish();
              if (cur.time_constant == 0.0 &&
                  (cur.speed_std_fraction > 0.0 || cur.direction_std_deg > 0.0))
                ctx.error(e, kp + ".time_constant",
                          "a varying current (speed_std or direction_std_deg > 0) needs a "
                          "time_constant > 0 (s)");
              if (unique_name(cur.name, seen, c.key_node("name").IsDefined() ? c.node("name") : e,
                              kp + ".name", ctx))
                spec.currents.push_back(cur);
            });
}

/// The path section `section` (one line of YAML, a straight, sine, circle or waypoints path) with
/// every length multiplied by `scale`; empty for a section with no lengths to scale (a mission
/// file).
std::string scaled_section(const std::string& section, double scale) {
  if (scale == 1.0) return section;
  YAML::Node n = YAML::Load(section);
  const YAML::Node type = n["type"];
  if (type.IsDefined() && type.IsScalar() && type.Scalar() == "mission") return "";
  for (const char* key : {"x0", "y0", "amplitude", "wavelength", "cx", "cy", "radius",
                          "corner_radius", "acceptance_radius"})
    if (n[key].IsDefined() && n[key].IsScalar())
      n[key] = format_double(scale * n[key].as<double>());
  if (n["points"].IsDefined() && n["points"].IsSequence())
    for (std::size_t i = 0; i < n["points"].size(); ++i)
      for (std::size_t j = 0; j < n["points"][i].size(); ++j)
        n["points"][i][j] = format_double(scale * n["points"][i][j].as<double>());
  return flow_yaml(n);
}

/// Each vessel's path sections at its path_scale; a scale on a mission-file path is an error at
/// the vessel's entry.
void scale_paths(FieldSpec& spec, const YAML::Node& vessels, ReadContext& ctx) {
  for (std::size_t v = 0; v < spec.vessels.size(); ++v) {
    FieldVessel& vessel = spec.vessels[v];
    vessel.path_sections.clear();
    for (const FieldPath& p : spec.paths) {
      vessel.path_sections.push_back(scaled_section(p.section, vessel.path_scale));
      if (vessel.path_sections.back().empty())
        ctx.error(vessels[v]["path_scale"], "field.vessels." + std::to_string(v) + ".path_scale",
                  "the path '" + p.name +
                      "' is a mission file, whose lengths cannot be scaled; expected 1 or no "
                      "path_scale");
    }
  }
}

/// Checks each path section with the loader (path=... as an override on the battery's scenario),
/// reporting its problems at the path's entry in the battery.
void check_paths(const FieldSpec& spec, const std::vector<YAML::Node>& nodes,
                 std::vector<InputIssue>& issues, const std::atomic<bool>* stop) {
  for (std::size_t i = 0; i < spec.paths.size(); ++i) {
    if (stop && stop->load()) throw RunStopped();
    std::vector<std::string> ov = {"path=" + spec.paths[i].section};
    try {
      (void)load_scenario_text(spec.text, spec.source, ov);
    } catch (const ScenarioError& e) {
      for (const InputIssue& is : e.issues()) {
        if (is.key_path != "path" && is.key_path.rfind("path.", 0) != 0) continue;
        InputIssue mapped;
        mapped.file = spec.source;
        const std::string sub = is.key_path.size() > 4 ? is.key_path.substr(4) : "";
        const std::string base = "field.paths." + std::to_string(i);
        mapped.key_path = base + (nodes[i]["path"].IsDefined() ? ".path" : ".corner") + sub;
        std::string msg = is.message;
        const auto from = msg.find(" (from --set ");
        if (from != std::string::npos) msg.erase(from, msg.find(')', from) + 1 - from);
        mapped.message = msg;
        locate(mapped, nodes[i]);
        issues.push_back(std::move(mapped));
      }
    }
  }
}

/// Checks each vessel's weather other than calm with the loader (the vessel and the weather as
/// overrides on the battery's scenario: the weather presets need the vessel's length, wind and
/// hull data), reporting its problems at the vessel's weather entry.
void check_weather(const FieldSpec& spec, const YAML::Node& vessels,
                   std::vector<InputIssue>& issues, const std::atomic<bool>* stop) {
  for (std::size_t v = 0; v < spec.vessels.size(); ++v)
    for (std::size_t w = 0; w < spec.vessels[v].weather.size(); ++w) {
      const std::string& name = spec.vessels[v].weather[w];
      if (name == "calm") continue;
      if (stop && stop->load()) throw RunStopped();
      std::vector<std::string> ov = {"vessel.preset=" + spec.vessels[v].preset,
                                     "environment.weather=" + name};
      ov.insert(ov.end(), spec.overrides.begin(), spec.overrides.end());
      try {
        (void)load_scenario_text(spec.text, spec.source, ov);
      } catch (const ScenarioError& e) {
        for (const InputIssue& is : e.issues()) {
          InputIssue mapped;
          mapped.file = spec.source;
          mapped.key_path = "field.vessels." + std::to_string(v) + ".weather." + std::to_string(w);
          std::string msg = is.message;
          const auto from = msg.find(" (from --set ");
          if (from != std::string::npos) msg.erase(from, msg.find(')', from) + 1 - from);
          mapped.message = spec.vessels[v].preset + " in " + name + " weather: " + msg;
          locate(mapped, vessels[v]["weather"][w]);
          issues.push_back(std::move(mapped));
        }
      }
    }
}

}  // namespace

const char* field_axis_name(FieldAxis axis) {
  static const char* const names[kFieldAxes] = {"vessel",      "path",   "offset", "heading",
                                                "disturbance", "motion", "speed",  "sensors",
                                                "current",     "weather"};
  return names[static_cast<std::size_t>(axis)];
}

std::size_t FieldSpec::axis_size(FieldAxis axis) const {
  const std::size_t sizes[kFieldAxes] = {
      vessels.size(),       paths.size(),
      offsets.size(),       headings_deg.size(),
      disturbances.size(),  motions.size(),
      speed_factors.size(), vessels.empty() ? 0 : vessels.front().sensors.size(),
      currents.size(),      vessels.empty() ? 0 : vessels.front().weather.size()};
  return sizes[static_cast<std::size_t>(axis)];
}

std::string FieldSpec::axis_value(FieldAxis axis, std::size_t i) const {
  switch (axis) {
    case FieldAxis::vessel:
      return vessels[i].preset;
    case FieldAxis::path:
      return paths[i].name;
    case FieldAxis::offset:
      return format_double(offsets[i]);
    case FieldAxis::heading:
      return format_double(headings_deg[i]);
    case FieldAxis::disturbance:
      return disturbances[i].name;
    case FieldAxis::motion:
      return motions[i];
    case FieldAxis::speed:
      return format_double(speed_factors[i]);
    case FieldAxis::sensors:
    case FieldAxis::weather: {
      std::vector<std::string> names;
      for (const auto& v : vessels) {
        const std::string& n = axis == FieldAxis::sensors ? v.sensors[i] : v.weather[i];
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
      }
      std::string out;
      for (const auto& n : names) out += (out.empty() ? "" : "/") + n;
      return out;
    }
    case FieldAxis::current:
      return currents[i].name;
  }
  return "";
}

std::string FieldSpec::case_value(FieldAxis axis,
                                  const std::array<std::size_t, kFieldAxes>& at) const {
  const FieldVessel& vessel = vessels[at[static_cast<std::size_t>(FieldAxis::vessel)]];
  if (axis == FieldAxis::sensors) return vessel.sensors[at[static_cast<std::size_t>(axis)]];
  if (axis == FieldAxis::weather) return vessel.weather[at[static_cast<std::size_t>(axis)]];
  return axis_value(axis, at[static_cast<std::size_t>(axis)]);
}

FieldSpec read_field_spec(const std::string& battery, const std::vector<std::string>& overrides,
                          const std::atomic<bool>* stop) {
  FieldSpec spec;
  spec.battery = battery;
  spec.overrides = overrides;
  const detail::ScenarioText st = detail::resolve_scenario(battery);
  spec.text = st.text;
  spec.source = st.source;
  for (const auto& o : overrides)
    if (o.rfind("field", 0) == 0 && (o.size() == 5 || o[5] == '.' || o[5] == '='))
      throw ScenarioError({{"--set", 0, 0, o.substr(0, o.find('=')),
                            "the field section cannot be changed by --set; edit a copy of the "
                            "battery file instead"}});
  // The scenario itself, with the user's overrides: every problem outside the field section.
  const Scenario base = load_scenario_text(spec.text, spec.source, overrides);
  spec.name = base.name;

  ReadContext ctx;
  ctx.file = spec.source;
  YAML::Node root = YAML::Load(spec.text);  // parsed once already by the loader: no syntax error
  const YAML::Node section = root.IsMap() ? root["field"] : YAML::Node();
  if (!section.IsDefined() || !section.IsMap()) {
    InputIssue i{spec.source, 0, 0, "field",
                 section.IsDefined()
                     ? "found " + describe_node(section) + ", expected a map of the battery's axes"
                     : "the scenario has no field section: not a battery "
                       "(docs/field.md; the shipped one is field/battery)"};
    locate(i, section);
    throw ScenarioError({i});
  }
  MapReader f(section, "field", ctx);
  std::vector<YAML::Node> path_nodes;
  read_vessels(f, spec);
  read_paths(f, spec, path_nodes);
  read_numbers(f, "offsets", "distances from the path (m, >= 0)", Range::nonnegative(),
               spec.offsets);
  read_numbers(f, "headings_deg", "headings relative to the path (deg)",
               Range::closed(-detail::kMaxAngleDeg, detail::kMaxAngleDeg), spec.headings_deg);
  read_disturbances(f, spec);
  read_motions(f, spec);
  read_numbers(f, "speed_factors", "factors of the nominal speed (> 0)", Range::positive(),
               spec.speed_factors);
  read_currents(f, spec);
  {
    MapReader ref(f.node("reference_limits"), "field.reference_limits", ctx);
    ref.number("tau_u_max", spec.reference_tau_u_max, Range::positive(), "N",
               "surge limit the disturbances are written for");
    ref.number("tau_r_max", spec.reference_tau_r_max, Range::positive(), "N m",
               "yaw limit the disturbances are written for");
    ref.finish();
  }
  f.number("margin_time_constants", spec.margin_time_constants, Range::nonnegative(), "-",
           "duration margin in surge time constants m11 / d11");
  {
    MapReader fe(f.node("feasibility"), "field.feasibility", ctx);
    fe.number("thrust_fraction", spec.feasibility.thrust_fraction, Range::positive(), "-",
              "share of each limit the steady inputs may use");
    fe.finish();
  }
  f.finish();
  if (ctx.issues.empty()) scale_paths(spec, section["vessels"], ctx);
  if (ctx.issues.empty()) check_paths(spec, path_nodes, ctx.issues, stop);
  if (ctx.issues.empty()) check_weather(spec, section["vessels"], ctx.issues, stop);
  if (!ctx.issues.empty()) throw ScenarioError(std::move(ctx.issues));
  return spec;
}

}  // namespace coxswain
