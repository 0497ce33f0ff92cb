// ArduPilot / Mission Planner waypoint files (docs/paths.md): the plain-text mission format of
// MAVLink's file-format page, "QGC WPL 110" on the first line, then one item per line of 12
// tab-separated fields
//
//   INDEX CURRENT_WP COORD_FRAME COMMAND PARAM1 PARAM2 PARAM3 PARAM4 PARAM5/X/LAT PARAM6/Y/LON
//   PARAM7/Z/ALT AUTOCONTINUE
//
// Index 0 is home (ArduPilot's mission item 0, which Mission Planner and QGroundControl write
// there); the items that follow are numbered 1, 2, ... and DO_JUMP's param 1 names that number.
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "coxswain/scenario/diagnostics.hpp"
#include "coxswain/scenario/mission_file.hpp"
#include "mission_items.hpp"

namespace coxswain {
namespace {

/// Reads the whole of `cell` as a number ("nan" allowed where `nan_ok`), else false.
bool parse_number(const std::string& cell, bool nan_ok, double& out) {
  if (cell.empty()) return false;
  char* end = nullptr;
  out = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size()) return false;
  if (std::isnan(out)) return nan_ok;
  return std::isfinite(out);
}

bool parse_integer(const std::string& cell, long& out) {
  double x = 0.0;
  if (!parse_number(cell, false, x) || x != std::floor(x) || std::abs(x) > 1e9) return false;
  out = static_cast<long>(x);
  return true;
}

constexpr const char* kFieldNames[12] = {"INDEX",      "CURRENT_WP", "COORD_FRAME", "COMMAND",
                                         "PARAM1",     "PARAM2",     "PARAM3",      "PARAM4",
                                         "PARAM5/LAT", "PARAM6/LON", "PARAM7/ALT",  "AUTOCONTINUE"};

}  // namespace

Mission read_ardupilot_waypoints(const std::string& text, const std::string& file,
                                 std::optional<double> radius_for_zero,
                                 std::vector<InputIssue>& issues) {
  Mission m;
  m.file = file;
  const std::size_t before = issues.size();
  const std::optional<std::string> plain = detail::line_text(text, file, "'QGC WPL 110'", issues);
  if (!plain) return m;
  detail::TextLines lines(*plain);
  bool header = false;
  long expected_index = 0;
  std::optional<GeoPoint> home;
  std::string home_source;
  int home_line = 0;
  std::vector<detail::MissionCommand> commands;
  std::vector<std::string> unsupported;
  while (lines.next()) {
    const std::string& line = lines.line();
    const int line_no = lines.number();
    if (!header) {
      std::string h = line;
      while (!h.empty() && (h.back() == ' ' || h.back() == '\t')) h.pop_back();
      if (h != "QGC WPL 110") {
        issues.push_back({file, line_no, 1, "",
                          "found '" + shown(h) +
                              "', expected the header 'QGC WPL 110' of an ArduPilot / Mission "
                              "Planner waypoint file"});
        return m;
      }
      header = true;
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::vector<int> column;
    for (std::size_t b = 0;;) {
      const std::size_t e = std::min(line.find('\t', b), line.size());
      cells.push_back(line.substr(b, e - b));
      column.push_back(static_cast<int>(b) + 1);
      if (e == line.size()) break;
      b = e + 1;
    }
    if (cells.size() != 12) {
      issues.push_back(
          {file, line_no, cells.size() > 12 ? column[12] : 1, "",
           "found " + std::to_string(cells.size()) +
               " tab-separated field(s), expected 12: INDEX CURRENT_WP COORD_FRAME COMMAND "
               "PARAM1..PARAM7 AUTOCONTINUE" +
               (cells.size() == 1 && line.find(' ') != std::string::npos
                    ? " (the fields are separated by tabs, not spaces)"
                    : "")});
      continue;
    }
    const std::string source = "line " + std::to_string(line_no);
    auto bad = [&](int field, const std::string& message) {
      issues.push_back(
          {file, line_no, column[static_cast<std::size_t>(field)], kFieldNames[field], message});
    };
    long index = 0, frame = 0, command = 0;
    bool ok = true;
    if (!parse_integer(cells[0], index)) {
      bad(0, "found '" + shown(cells[0]) + "', expected the item's index (an integer)");
      ok = false;
    } else if (index != expected_index) {
      bad(0, "found index " + shown(cells[0]) + ", expected " + std::to_string(expected_index) +
                 " (items are numbered in order from 0, home)");
      ok = false;
    }
    if (!parse_integer(cells[2], frame)) {
      bad(2, "found '" + shown(cells[2]) + "', expected a MAVLink frame (an integer)");
      ok = false;
    }
    if (!parse_integer(cells[3], command)) {
      bad(3, "found '" + shown(cells[3]) + "', expected a MAVLink command (an integer)");
      ok = false;
    }
    detail::RawMissionItem raw;
    for (int k = 0; k < 7; ++k) {
      const std::string& cell = cells[static_cast<std::size_t>(4 + k)];
      if (!parse_number(cell, true, raw.param[k])) {
        bad(4 + k, "found '" + shown(cell) + "', expected a number");
        ok = false;
      }
    }
    ++expected_index;
    if (!ok) continue;
    raw.command = static_cast<int>(command);
    raw.frame = static_cast<int>(frame);
    raw.seq = index;
    raw.source = source;
    const auto locate = [&](int field, const std::string& message) {
      if (field == -3) return InputIssue{file, line_no, 1, "", message};
      const int f = field == -1 ? 3 : field == -2 ? 2 : 4 + field;
      return InputIssue{file, line_no, column[static_cast<std::size_t>(f)], kFieldNames[f],
                        message};
    };
    if (index == 0) {  // home: a waypoint whose position is the origin
      std::vector<detail::MissionCommand> h;
      std::vector<std::string> hu;
      if (command != 16) {
        bad(3, "found command " + shown(cells[3]) +
                   ", expected 16 on line 0's item, home (a waypoint)");
        continue;
      }
      raw.param[0] = 0.0;  // home's hold time and radius say nothing about the route
      raw.param[1] = 1.0;
      detail::read_mission_item(raw, locate, std::nullopt, h, hu, issues);
      if (h.size() == 1 && std::abs(h.front().geo.lat_deg) == 90.0) {
        bad(8, "home, the origin of the local frame, cannot be a pole");
      } else if (h.size() == 1) {
        home = h.front().geo;
        home_source = source;
        home_line = line_no;
      }
      continue;
    }
    std::vector<std::string> u;
    detail::read_mission_item(raw, locate, radius_for_zero, commands, u, issues);
    for (const auto& what : u)  // each located by its line and the command's column
      issues.push_back({file, line_no, column[3], kFieldNames[3],
                        "unsupported mission item: " + what.substr(source.size() + 1) +
                            "; supported: 16 (MAV_CMD_NAV_WAYPOINT, no hold time), 178 "
                            "(MAV_CMD_DO_CHANGE_SPEED, speed type 0 or 1), 177 (MAV_CMD_DO_JUMP) "
                            "and the camera's 203, 206, 214, 2000, 2001 (no effect on the path)"});
  }
  if (!header) {
    issues.push_back({file, 0, 0, "", "the file is empty: expected 'QGC WPL 110' and the items"});
    return m;
  }
  if (issues.size() != before) return m;
  if (!home) {
    issues.push_back({file, 0, 0, "", "the file holds no item 0, home (the origin of the frame)"});
    return m;
  }
  if (home->lat_deg == 0.0 && home->lon_deg == 0.0)
    issues.push_back(
        {file, home_line, 1, "",
         "home is at latitude 0, longitude 0, as Mission Planner writes it when no home was set: "
         "set the home position (it is the origin of the mission's frame)"});
  if (issues.size() != before) return m;
  return detail::assemble_mission(commands, *home, home_source, "", file, issues);
}

}  // namespace coxswain
