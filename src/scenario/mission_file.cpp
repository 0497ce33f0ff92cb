#include "coxswain/scenario/mission_file.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coxswain/core/text.hpp"
#include "json_reader.hpp"
#include "mission_items.hpp"

namespace coxswain {
namespace {

using detail::MissionCommand;
using detail::RawMissionItem;
using nlohmann::json;

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

std::string describe(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number()) return fmt(j.get<double>());
  if (j.is_string()) return "\"" + shown(j.get<std::string>()) + "\"";
  if (j.is_array()) return "an array of " + std::to_string(j.size());
  return "an object";
}

/// The commands MAV_CMD_NAV_WAYPOINT, CONDITION_GATE, DO_JUMP, DO_CHANGE_SPEED and the camera's,
/// which read_mission_item() interprets; every other command is listed as unsupported.
bool interpreted(int c) {
  return c == 16 || c == 4501 || c == 177 || c == 178 || c == 203 || c == 206 || c == 214 ||
         c == 2000 || c == 2001;
}

/// Why a complex item coxswain does not fly is not flown (QGroundControl's complexItemType).
const char* aerial_pattern(const std::string& type) {
  if (type == "StructureScan")
    return "a structure scan circles a structure in layers of altitude, an aerial camera pattern";
  if (type == "fwLandingPattern") return "a fixed-wing aircraft's landing approach";
  if (type == "vtolLandingPattern") return "a VTOL aircraft's landing approach";
  return nullptr;
}

class PlanReader {
 public:
  PlanReader(const std::string& file, std::optional<double> radius_for_zero,
             std::vector<InputIssue>& issues)
      : file_(file), radius_for_zero_(radius_for_zero), issues_(issues) {}

  void error(const std::string& pointer, const std::string& message) {
    issues_.push_back({file_, 0, 0, pointer, message});
  }

  /// A finite number at j (pointer `at`), or an error naming what was expected.
  bool number(const json& j, const std::string& at, const std::string& expected, double& out) {
    if (!j.is_number() || !std::isfinite(j.get<double>())) {
      error(at, "found " + describe(j) + ", expected " + expected);
      return false;
    }
    out = j.get<double>();
    return true;
  }

  bool integer(const json& j, const std::string& at, const std::string& expected, int& out) {
    double x = 0.0;
    if (!number(j, at, expected, x)) return false;
    if (x != std::floor(x) || std::abs(x) > 1e9) {
      error(at, "found " + describe(j) + ", expected " + expected);
      return false;
    }
    out = static_cast<int>(x);
    return true;
  }

  bool latitude(const json& j, const std::string& at, double& out) {
    if (!number(j, at, "a latitude in degrees", out)) return false;
    if (!(std::abs(out) <= 90.0)) {
      error(at, "latitude " + fmt(out) + " deg is beyond +-90 deg");
      return false;
    }
    return true;
  }

  bool longitude(const json& j, const std::string& at, double& out) {
    if (!number(j, at, "a longitude in degrees", out)) return false;
    if (!(out >= -180.0 && out <= 180.0)) {
      error(at, "longitude " + fmt(out) + " deg is beyond +-180 deg");
      return false;
    }
    return true;
  }

  /// A SimpleItem (at the top level or generated inside a survey): its command is read into
  /// commands_ (or listed as unsupported).
  void simple_item(const json& it, const std::string& at) {
    ++running_seq_;
    int command = 0;
    if (!it.contains("command")) {
      error(at, "a SimpleItem needs a command (a MAVLink command number)");
      return;
    }
    if (!integer(it["command"], at + "/command", "a MAVLink command number", command)) return;
    if (!interpreted(command)) {
      const char* name = detail::mav_command_name(command);
      unsupported_.push_back(at + " (command " + std::to_string(command) +
                             (name ? std::string(", ") + name : std::string()) + ")");
      return;
    }
    RawMissionItem raw;
    raw.command = command;
    raw.source = at;
    // doJumpId: the item's sequence number, which DO_JUMP's param 1 names; QGroundControl numbers
    // the items from 1 (a survey's generated items included). Without it, the running count.
    raw.seq = running_seq_;
    if (it.contains("doJumpId") && it["doJumpId"].is_number_integer())
      raw.seq = it["doJumpId"].get<long>();
    const json params = it.contains("params") ? it["params"] : json();
    if (!params.is_array() || params.size() != 7) {
      error(at + "/params", "found " + describe(params) + ", expected the 7 MAVLink parameters");
      return;
    }
    bool ok = true;
    for (std::size_t k = 0; k < 7; ++k) {
      const json& v = params[k];
      if (v.is_null()) {
        raw.param[k] = std::nan("");  // QGroundControl writes NaN (yaw: unchanged) as null
      } else if (v.is_number() && std::isfinite(v.get<double>())) {
        raw.param[k] = v.get<double>();
      } else {
        error(at + "/params/" + std::to_string(k),
              "found " + describe(v) + ", expected a number or null");
        ok = false;
      }
    }
    const bool positional = command == 16 || command == 4501;
    if (positional && !it.contains("frame")) {
      error(at + "/frame",
            "found nothing, expected a MAVLink frame (3: MAV_FRAME_GLOBAL_RELATIVE_ALT)");
      return;
    }
    if (it.contains("frame") && !integer(it["frame"], at + "/frame", "a MAVLink frame", raw.frame))
      return;
    if (!ok) return;
    const auto locate = [&](int field, const std::string& message) {
      const std::string where = field == -3   ? at
                                : field == -1 ? at + "/command"
                                : field == -2 ? at + "/frame"
                                              : at + "/params/" + std::to_string(field);
      return InputIssue{file_, 0, 0, where, message};
    };
    detail::read_mission_item(raw, locate, radius_for_zero_, commands_, unsupported_, issues_);
  }

  /// A ComplexItem: a survey or corridor scan is flown as the items QGroundControl generated for
  /// it (TransectStyleComplexItem.Items: the transects and their turnarounds, in order).
  void complex_item(const json& it, const std::string& at) {
    const std::string type = it.contains("complexItemType") && it["complexItemType"].is_string()
                                 ? it["complexItemType"].get<std::string>()
                                 : "";
    if (type != "survey" && type != "CorridorScan") {
      const char* aerial = aerial_pattern(type);
      unsupported_.push_back(at + " (ComplexItem '" + shown(type) + "': " +
                             (aerial ? std::string(aerial) + ", not a route on the water"
                                     : std::string("not a kind of complex item coxswain reads; "
                                                   "supported: survey, CorridorScan")) +
                             ")");
      return;
    }
    const char* name = type == "survey" ? "a survey" : "a corridor scan";
    int version = 0;
    if (!it.contains("version") ||
        !integer(it["version"], at + "/version", "the item's version", version))
      return;
    // Survey versions 2 and 3 (QGroundControl before 3.4) kept only the polygon and grid, their
    // waypoints rebuilt on loading; 4 and 5 store them. CorridorScan: version 2.
    const bool stored = type == "survey" ? version == 4 || version == 5 : version == 2;
    if (!stored) {
      error(at + "/version",
            std::string(name) + " of version " + std::to_string(version) +
                (type == "survey" && (version == 2 || version == 3)
                     ? " stores no generated waypoints: open the plan in a current "
                       "QGroundControl and save it again"
                     : std::string(", expected version ") + (type == "survey" ? "4 or 5" : "2") +
                           " (QGroundControl's, with the generated items)"));
      return;
    }
    const std::string tat = at + "/TransectStyleComplexItem";
    if (!it.contains("TransectStyleComplexItem") || !it["TransectStyleComplexItem"].is_object()) {
      error(tat, std::string(name) +
                     " without its generated items: expected the TransectStyleComplexItem "
                     "object QGroundControl writes, with the transects' waypoints in Items");
      return;
    }
    const json& ts = it["TransectStyleComplexItem"];
    if (!ts.contains("Items") || !ts["Items"].is_array() || ts["Items"].empty()) {
      error(tat + "/Items", "found " + (ts.contains("Items") ? describe(ts["Items"]) : "nothing") +
                                ", expected the waypoints QGroundControl generated for " + name +
                                " (a non-empty list of SimpleItems)");
      return;
    }
    const std::size_t waypoints_before = count_waypoints();
    const json& items = ts["Items"];
    for (std::size_t j = 0; j < items.size(); ++j) {
      const std::string jat = tat + "/Items/" + std::to_string(j);
      const json& inner = items[j];
      if (!inner.is_object() || !inner.contains("type") || inner["type"] != "SimpleItem") {
        error(jat, "found " + describe(inner) + ", expected a SimpleItem (a generated item)");
        continue;
      }
      simple_item(inner, jat);
    }
    if (count_waypoints() == waypoints_before && unsupported_.empty())
      error(tat + "/Items", std::string(name) + " whose generated items hold no waypoint");
  }

  std::vector<MissionCommand>& commands() { return commands_; }
  std::vector<std::string>& unsupported() { return unsupported_; }

 private:
  std::size_t count_waypoints() const {
    std::size_t n = 0;
    for (const auto& c : commands_) n += c.kind == MissionCommand::Kind::waypoint;
    return n;
  }
  std::string file_;
  std::optional<double> radius_for_zero_;
  std::vector<InputIssue>& issues_;
  std::vector<MissionCommand> commands_;
  std::vector<std::string> unsupported_;
  long running_seq_ = 0;
};

}  // namespace

Mission read_qgc_plan(const std::string& text, const std::string& file,
                      std::optional<double> radius_for_zero, std::vector<InputIssue>& issues) {
  Mission m;
  m.file = file;
  const std::size_t before = issues.size();
  const detail::JsonCheck check = detail::check_json(text);
  if (check.kind == detail::JsonCheck::Kind::syntax) {
    issues.push_back({file, check.line, check.column, "",
                      "JSON syntax error: this is not a QGroundControl plan (a JSON object with "
                      "fileType \"Plan\")"});
    return m;
  }
  if (!check.ok()) {
    issues.push_back(detail::json_issue(check, file));
    return m;
  }
  const json root = json::parse(text);  // checked above: valid, within doubles, keys once
  PlanReader r(file, radius_for_zero, issues);
  if (!root.is_object()) {
    r.error("", "found " + describe(root) + ", expected a QGroundControl plan (a JSON object)");
    return m;
  }
  if (!root.contains("fileType") || root["fileType"] != "Plan") {
    r.error("/fileType",
            "found " + (root.contains("fileType") ? describe(root["fileType"]) : "no fileType") +
                ", expected \"Plan\" (a QGroundControl plan file)");
    return m;
  }
  if (!root.contains("mission") || !root["mission"].is_object()) {
    r.error("/mission", "a plan needs a mission object with items and plannedHomePosition");
    return m;
  }
  const json& mission = root["mission"];

  // The origin: plannedHomePosition [lat, lon, alt].
  std::optional<GeoPoint> home;
  if (!mission.contains("plannedHomePosition") || !mission["plannedHomePosition"].is_array() ||
      mission["plannedHomePosition"].size() < 2) {
    r.error("/mission/plannedHomePosition",
            "found " +
                (mission.contains("plannedHomePosition") ? describe(mission["plannedHomePosition"])
                                                         : std::string("nothing")) +
                ", expected [latitude, longitude, altitude] (the origin of the local frame)");
  } else {
    const json& h = mission["plannedHomePosition"];
    GeoPoint g;
    const bool lat_ok = r.latitude(h[0], "/mission/plannedHomePosition/0", g.lat_deg);
    const bool ok = r.longitude(h[1], "/mission/plannedHomePosition/1", g.lon_deg) && lat_ok;
    if (ok && std::abs(g.lat_deg) == 90.0)
      r.error("/mission/plannedHomePosition/0",
              "the origin cannot be a pole (east is undefined there)");
    else if (ok)
      home = g;
  }

  if (!mission.contains("items") || !mission["items"].is_array() || mission["items"].empty()) {
    r.error("/mission/items",
            "found " + (mission.contains("items") ? describe(mission["items"]) : "no items") +
                ", expected a non-empty list of mission items (waypoints, command 16)");
    return m;
  }
  const json& items = mission["items"];
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string at = "/mission/items/" + std::to_string(i);
    const json& it = items[i];
    if (!it.is_object()) {
      r.error(at, "found " + describe(it) + ", expected a mission item (an object)");
      continue;
    }
    const std::string type =
        it.contains("type") && it["type"].is_string() ? it["type"].get<std::string>() : "";
    if (type == "SimpleItem")
      r.simple_item(it, at);
    else if (type == "ComplexItem")
      r.complex_item(it, at);
    else
      r.unsupported().push_back(at + " (" + (type.empty() ? "an item without type" : shown(type)) +
                                ")");
  }
  if (!r.unsupported().empty()) {
    std::string list;
    for (const auto& u : r.unsupported()) list += (list.empty() ? "" : "; ") + u;
    r.error("/mission/items",
            std::to_string(r.unsupported().size()) +
                " unsupported mission item(s), none skipped: " + list +
                ". Supported: SimpleItem with command 16 (MAV_CMD_NAV_WAYPOINT, no hold time), "
                "178 (MAV_CMD_DO_CHANGE_SPEED, speed type 0 or 1), 177 (MAV_CMD_DO_JUMP), 4501 "
                "(MAV_CMD_CONDITION_GATE) and the camera's 203, 206, 214, 2000, 2001 (no effect "
                "on the path); ComplexItem survey and CorridorScan");
  }
  if (issues.size() != before || !home) return m;
  return detail::assemble_mission(r.commands(), *home, "/mission/plannedHomePosition",
                                  "/mission/items", file, issues);
}

Mission read_waypoint_csv(const std::string& text, const std::string& file, double default_radius,
                          std::vector<InputIssue>& issues) {
  Mission m;
  m.file = file;
  const std::size_t before = issues.size();
  const std::optional<std::string> plain = detail::line_text(text, file, "CSV", issues);
  if (!plain) return m;
  detail::TextLines text_lines(*plain);
  std::vector<std::string> header;
  int ix = -1, iy = -1, ir = -1, is = -1;
  bool geodetic = false;
  std::vector<GeoPoint> geo;
  std::vector<int> lines;
  std::vector<double> speed_at;  // speed from this waypoint's leg on (0: no change)
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(s);
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (!s.empty() && s.back() == ',') cells.emplace_back();
    return cells;
  };
  auto column_of = [&](const std::vector<std::string>& cells, std::size_t i) {
    int col = 1;
    for (std::size_t k = 0; k < i; ++k) col += static_cast<int>(cells[k].size()) + 1;
    return col;
  };
  while (text_lines.next()) {
    const std::string& line = text_lines.line();
    const int line_no = text_lines.number();
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      const std::size_t header_issues = issues.size();
      for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string& h = header[i];
        const int c = static_cast<int>(i);
        int* role = h == "x" || h == "lat"     ? &ix
                    : h == "y" || h == "lon"   ? &iy
                    : h == "acceptance_radius" ? &ir
                    : h == "speed"             ? &is
                                               : nullptr;
        if (!role) {
          issues.push_back({file, line_no, column_of(cells, i), "",
                            "unknown column '" + shown(h) +
                                "'; expected x,y or lat,lon, then optionally acceptance_radius "
                                "and speed"});
        } else if (*role >= 0) {
          const std::string& first = header[static_cast<std::size_t>(*role)];
          issues.push_back(
              {file, line_no, column_of(cells, i), "",
               (first == h ? "column '" + h + "' is given twice"
                           : "columns '" + first + "' and '" + h + "' give the same value") +
                   " (also column " + std::to_string(column_of(cells, *role)) +
                   "); expected each column once"});
        } else {
          *role = c;
        }
      }
      if (issues.size() != header_issues) return m;  // the header's own problems, nothing after
      geodetic = ix >= 0 && header[ix] == "lat";
      const bool pair_ok = ix >= 0 && iy >= 0 && ((header[ix] == "lat") == (header[iy] == "lon"));
      if (!pair_ok) {
        issues.push_back({file, line_no, 1, "",
                          "the header must name the columns x,y (north, east in metres) or "
                          "lat,lon (degrees)"});
        return m;
      }
      continue;
    }
    if (cells.size() != header.size()) {
      issues.push_back({file, line_no, 1, "",
                        "found " + std::to_string(cells.size()) + " values, expected " +
                            std::to_string(header.size()) + " (one per header column)"});
      continue;
    }
    auto num = [&](int i, const char* what, double& out) {
      const std::string& s = cells[i];
      char* end = nullptr;
      out = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(out)) {
        issues.push_back({file, line_no, column_of(cells, i), header[i],
                          "found '" + shown(s) + "', expected " + what});
        return false;
      }
      return true;
    };
    double a = 0, b = 0, radius = default_radius, speed = 0.0;
    bool ok = num(ix, geodetic ? "a latitude in degrees" : "a north position in metres", a);
    ok = num(iy, geodetic ? "a longitude in degrees" : "an east position in metres", b) && ok;
    if (ok && geodetic && !(std::abs(a) <= 90.0)) {
      issues.push_back({file, line_no, column_of(cells, ix), "lat",
                        "latitude " + fmt(a) + " deg is beyond +-90 deg"});
      ok = false;
    }
    if (ok && geodetic && !(b >= -180.0 && b <= 180.0)) {
      issues.push_back({file, line_no, column_of(cells, iy), "lon",
                        "longitude " + fmt(b) + " deg is beyond +-180 deg"});
      ok = false;
    }
    if (ir >= 0 && !cells[ir].empty()) {
      if (num(ir, "an acceptance radius in metres", radius) && !(radius > 0.0)) {
        issues.push_back({file, line_no, column_of(cells, ir), "acceptance_radius",
                          "found '" + shown(cells[ir]) + "', expected a radius > 0 m"});
        ok = false;
      }
    }
    if (is >= 0 && !cells[is].empty()) {
      if (num(is, "a speed in m/s", speed) && !(speed > 0.0)) {
        issues.push_back(
            {file, line_no, column_of(cells, is), "speed",
             "found '" + shown(cells[is]) + "', expected a speed > 0 m/s (empty: no change)"});
        ok = false;
      }
    }
    if (!ok) continue;
    if (geodetic) {
      geo.push_back({a, b});
      m.waypoints.push_back({0.0, 0.0});
    } else {
      m.waypoints.push_back({a, b});
    }
    m.acceptance_radius.push_back(radius);
    speed_at.push_back(speed);
    lines.push_back(line_no);
    m.source.push_back("line " + std::to_string(line_no));
    m.pass.push_back(1);
  }
  if (header.empty()) {
    issues.push_back({file, 0, 0, "", "the file holds no header and no waypoint"});
    return m;
  }
  if (issues.size() != before) return m;
  // Counted before the geodetic frame, which the first waypoint sets.
  if (m.waypoints.size() < 2) {
    issues.push_back(
        {file, 0, 0, "",
         "found " + std::to_string(m.waypoints.size()) + " waypoint(s), expected at least 2"});
    return m;
  }
  if (geodetic) {
    if (std::abs(geo.front().lat_deg) == 90.0) {
      issues.push_back(
          {file, lines.front(), 1, "lat", "the first waypoint, the origin, cannot be a pole"});
      return m;
    }
    m.frame.emplace(geo.front());
    for (std::size_t k = 0; k < geo.size(); ++k) {
      const NedPoint p = m.frame->to_ned(geo[k]);
      m.waypoints[k] = {p.x, p.y};
      const std::string why = detail::flat_earth_problem(*m.frame, geo[k], m.acceptance_radius[k]);
      if (!why.empty()) issues.push_back({file, lines[k], 1, "lat", why});
    }
    if (issues.size() != before) return m;
  }
  for (std::size_t k = 1; k < m.waypoints.size(); ++k)
    if (std::hypot(m.waypoints[k].x - m.waypoints[k - 1].x,
                   m.waypoints[k].y - m.waypoints[k - 1].y) < 1e-3)
      issues.push_back({file, lines[k], 1, "",
                        "repeats the waypoint before it (line " + std::to_string(lines[k - 1]) +
                            "): a leg of zero length"});
  m.leg_speed.assign(m.waypoints.size() - 1, 0.0);
  double current = 0.0;
  for (std::size_t k = 0; k + 1 < m.waypoints.size(); ++k) {
    if (speed_at[k] > 0.0) current = speed_at[k];
    m.leg_speed[k] = current;
  }
  return m;
}

}  // namespace coxswain
