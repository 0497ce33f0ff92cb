#include "mission_items.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "coxswain/core/text.hpp"

namespace coxswain::detail {
namespace {

// MAVLink (common.xml) command numbers this reader knows.
constexpr int kNavWaypoint = 16;      // MAV_CMD_NAV_WAYPOINT
constexpr int kDoJump = 177;          // MAV_CMD_DO_JUMP
constexpr int kDoChangeSpeed = 178;   // MAV_CMD_DO_CHANGE_SPEED
constexpr int kConditionGate = 4501;  // MAV_CMD_CONDITION_GATE (PX4 surveys with a camera)

/// Frames whose x, y are WGS-84 latitude and longitude (they differ only in the altitude's
/// reference, which a surface vessel ignores).
bool wgs84_frame(int frame) {
  switch (frame) {
    case 0:   // MAV_FRAME_GLOBAL
    case 3:   // MAV_FRAME_GLOBAL_RELATIVE_ALT
    case 5:   // MAV_FRAME_GLOBAL_INT
    case 6:   // MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
    case 10:  // MAV_FRAME_GLOBAL_TERRAIN_ALT
    case 11:  // MAV_FRAME_GLOBAL_TERRAIN_ALT_INT
      return true;
    default:
      return false;
  }
}

struct Named {
  int number;
  const char* name;
};

const char* lookup(const Named* table, std::size_t n, int number) {
  for (std::size_t i = 0; i < n; ++i)
    if (table[i].number == number) return table[i].name;
  return nullptr;
}

/// MAVLink frames that are not latitude/longitude, for the message refusing them.
const char* frame_name(int frame) {
  static constexpr Named kFrames[] = {
      {1, "MAV_FRAME_LOCAL_NED"}, {2, "MAV_FRAME_MISSION"},
      {4, "MAV_FRAME_LOCAL_ENU"}, {7, "MAV_FRAME_LOCAL_OFFSET_NED"},
      {8, "MAV_FRAME_BODY_NED"},  {9, "MAV_FRAME_BODY_OFFSET_NED"},
      {12, "MAV_FRAME_BODY_FRD"},
  };
  const char* name = lookup(kFrames, std::size(kFrames), frame);
  return name ? name : "a frame that is not WGS-84 latitude/longitude";
}

/// Camera commands: they trigger a payload and do not move the vessel.
bool payload_command(int c) {
  return c == 203 || c == 206 || c == 214 || c == 2000 || c == 2001;
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

bool integral(double x) {
  return std::isfinite(x) && x == std::floor(x) && std::abs(x) <= 1e9;
}

}  // namespace

std::optional<std::string> line_text(const std::string& text, const std::string& file,
                                     const char* expected, std::vector<InputIssue>& issues) {
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto [line, col] = line_column(text, nul);
    issues.push_back(
        {file, line, col, "",
         std::string("a NUL byte: this is not a text file (expected ") + expected + ")"});
    return std::nullopt;
  }
  const bool bom = text.rfind("\xEF\xBB\xBF", 0) == 0;
  return bom ? text.substr(3) : text;
}

std::string flat_earth_problem(const FlatEarth& f, const GeoPoint& p, double radius) {
  const double error = f.map_error(p);
  if (error <= radius) return "";
  return "the flat-earth frame (origin " + fmt(f.origin().lat_deg) + ", " +
         fmt(f.origin().lon_deg) + " deg) misplaces this waypoint by " + short_number(error) +
         " m, more than its acceptance radius (" + short_number(radius) + " m): it is " +
         short_number(f.distance(p) / 1e3) +
         " km from the origin, and the frame's error grows with the square of that distance and "
         "with tan(latitude) (13.7 m at 10 km east of an origin at 60 deg N); split the mission "
         "into local ones, or give it in x, y";
}

const char* mav_command_name(int c) {
  static constexpr Named kCommands[] = {
      {16, "MAV_CMD_NAV_WAYPOINT"},
      {17, "MAV_CMD_NAV_LOITER_UNLIM"},
      {18, "MAV_CMD_NAV_LOITER_TURNS"},
      {19, "MAV_CMD_NAV_LOITER_TIME"},
      {20, "MAV_CMD_NAV_RETURN_TO_LAUNCH"},
      {21, "MAV_CMD_NAV_LAND"},
      {22, "MAV_CMD_NAV_TAKEOFF"},
      {82, "MAV_CMD_NAV_SPLINE_WAYPOINT"},
      {93, "MAV_CMD_NAV_DELAY"},
      {112, "MAV_CMD_CONDITION_DELAY"},
      {177, "MAV_CMD_DO_JUMP"},
      {178, "MAV_CMD_DO_CHANGE_SPEED"},
      {183, "MAV_CMD_DO_SET_SERVO"},
      {189, "MAV_CMD_DO_LAND_START"},
      {201, "MAV_CMD_DO_SET_ROI"},
      {203, "MAV_CMD_DO_DIGICAM_CONTROL"},
      {205, "MAV_CMD_DO_MOUNT_CONTROL"},
      {206, "MAV_CMD_DO_SET_CAM_TRIGG_DIST"},
      {214, "MAV_CMD_DO_SET_CAM_TRIGG_INTERVAL"},
      {2000, "MAV_CMD_IMAGE_START_CAPTURE"},
      {2001, "MAV_CMD_IMAGE_STOP_CAPTURE"},
      {4501, "MAV_CMD_CONDITION_GATE"},
  };
  return lookup(kCommands, std::size(kCommands), c);
}

void read_mission_item(const RawMissionItem& it, const ItemLocator& at,
                       std::optional<double> radius_for_zero, std::vector<MissionCommand>& out,
                       std::vector<std::string>& unsupported, std::vector<InputIssue>& issues) {
  const double* p = it.param;
  MissionCommand c;
  c.seq = it.seq;
  c.source = it.source;
  c.where = at(-3, "");
  const int command = it.command;
  if (command == kNavWaypoint || command == kConditionGate) {
    // NAV_WAYPOINT: param 1 hold time (s), 2 acceptance radius (m), 3 pass radius, 4 yaw,
    // 5 latitude, 6 longitude, 7 altitude. CONDITION_GATE: param 1 the gate's orientation,
    // 2 whether altitude counts, 5, 6, 7 the point the gate passes through.
    if (!wgs84_frame(it.frame)) {
      issues.push_back(at(-2, "frame " + std::to_string(it.frame) + " (" + frame_name(it.frame) +
                                  ") is not WGS-84 latitude/longitude; expected 0, 3, 5, 6, 10 "
                                  "or 11 (MAV_FRAME_GLOBAL...)"));
      return;
    }
    bool ok = true;
    if (!std::isfinite(p[4]) || !(std::abs(p[4]) <= 90.0)) {
      issues.push_back(at(4, std::isfinite(p[4])
                                 ? "latitude " + fmt(p[4]) + " deg is beyond +-90 deg"
                                 : std::string("found no number, expected a latitude in degrees")));
      ok = false;
    }
    if (!std::isfinite(p[5]) || !(p[5] >= -180.0 && p[5] <= 180.0)) {
      issues.push_back(at(5, std::isfinite(p[5])
                                 ? "longitude " + fmt(p[5]) + " deg is beyond +-180 deg"
                                 : std::string("found no number, expected a longitude in "
                                               "degrees")));
      ok = false;
    }
    if (command == kNavWaypoint) {
      const double hold = std::isfinite(p[0]) ? p[0] : 0.0;
      if (hold != 0.0) {
        unsupported.push_back(it.source + " (waypoint with a hold time of " + fmt(hold) +
                              " s, param 1: a path-following vessel does not stop)");
        return;
      }
      c.radius = p[1];
      if (!std::isfinite(c.radius)) {
        issues.push_back(at(1, "found no number, expected an acceptance radius in metres"));
        return;
      }
      if (c.radius == 0.0 && radius_for_zero) {
        c.radius = *radius_for_zero;  // MAVLink: 0 = the vehicle's default
      } else if (!(c.radius > 0.0)) {
        issues.push_back(
            at(1, "acceptance radius " + fmt(c.radius) +
                      " m: expected a radius > 0 m (0 means the vehicle's default in MAVLink: set "
                      "path.acceptance_radius in the scenario to give it)"));
        return;
      }
    } else if (radius_for_zero) {
      c.radius = *radius_for_zero;  // a gate is passed, not reached: the vehicle's radius
    } else {
      issues.push_back(at(-1,
                          "a gate (command 4501, MAV_CMD_CONDITION_GATE) has no acceptance radius: "
                          "set path.acceptance_radius in the scenario to give it"));
      return;
    }
    if (!ok) return;
    c.kind = MissionCommand::Kind::waypoint;
    c.geo = {p[4], p[5]};
    out.push_back(c);
    return;
  }
  if (command == kDoChangeSpeed) {
    // param 1 speed type (0 airspeed, 1 ground speed: both the vessel's speed here; 2, 3 climb
    // and descent), param 2 speed (m/s, -1: no change), 3 throttle, 4 relative (0: absolute).
    if (!integral(p[0])) {
      issues.push_back(at(0, "found no integer, expected a speed type (0 or 1)"));
      return;
    }
    if (!std::isfinite(p[1])) {
      issues.push_back(at(1, "found no number, expected a speed in m/s (-1: no change)"));
      return;
    }
    const int speed_type = static_cast<int>(p[0]);
    if (speed_type != 0 && speed_type != 1) {
      unsupported.push_back(it.source + " (command 178 with speed type " +
                            std::to_string(speed_type) +
                            ": only 0, airspeed, and 1, ground speed, set the vessel's speed)");
      return;
    }
    if (std::isfinite(p[3]) && p[3] != 0.0) {
      unsupported.push_back(it.source +
                            " (command 178 with a relative speed, param 4 = " + fmt(p[3]) + ")");
      return;
    }
    if (p[1] == -1.0) return;  // MAVLink: no change of speed
    if (!(p[1] > 0.0)) {
      issues.push_back(
          at(1, "found " + fmt(p[1]) + ", expected a speed > 0 m/s (or -1: no change)"));
      return;
    }
    c.kind = MissionCommand::Kind::speed;
    c.speed = p[1];
    out.push_back(c);
    return;
  }
  if (command == kDoJump) {
    // param 1 the sequence number to jump to, param 2 the repeat count (-1: forever). The
    // autopilot (ArduPilot's AP_Mission, PX4's navigator) takes the jump that many times, so the
    // block from the target to the jump is flown repeat + 1 times; 0 skips the jump.
    bool ok = true;
    if (!integral(p[0]) || p[0] < 1.0) {
      issues.push_back(at(0, "found " +
                                 (std::isfinite(p[0]) ? fmt(p[0]) : std::string("no number")) +
                                 ", expected the sequence number of the item to jump to (an "
                                 "integer >= 1)"));
      ok = false;
    }
    if (integral(p[1]) && p[1] == -1.0) {
      issues.push_back(at(1,
                          "a DO_JUMP repeated forever (-1) never lets the mission end: give the "
                          "number of repetitions (an integer >= 0)"));
      ok = false;
    } else if (!integral(p[1]) || p[1] < 0.0) {
      issues.push_back(at(1, "found " +
                                 (std::isfinite(p[1]) ? fmt(p[1]) : std::string("no number")) +
                                 ", expected the number of repetitions (an integer >= 0)"));
      ok = false;
    }
    if (!ok) return;
    c.kind = MissionCommand::Kind::jump;
    c.target = static_cast<long>(p[0]);
    c.repeat = static_cast<int>(p[1]);
    c.target_at = at(0, "");
    out.push_back(c);
    return;
  }
  if (payload_command(command)) {
    c.kind = MissionCommand::Kind::payload;
    c.what = "command " + std::to_string(command) + ", " + mav_command_name(command);
    out.push_back(c);
    return;
  }
  const char* name = mav_command_name(command);
  unsupported.push_back(it.source + " (command " + std::to_string(command) +
                        (name ? std::string(", ") + name : std::string()) + ")");
}

Mission assemble_mission(const std::vector<MissionCommand>& cmds, const GeoPoint& home,
                         const std::string& home_source, const std::string& whole_key,
                         const std::string& file, std::vector<InputIssue>& issues) {
  using Kind = MissionCommand::Kind;
  Mission m;
  m.file = file;
  const std::size_t before = issues.size();
  auto whole = [&](const std::string& message) {
    issues.push_back({file, 0, 0, whole_key, message});
  };
  // Jump targets: the first item of that sequence number; one that is not there, or that several
  // items carry, is refused.
  const std::size_t n = cmds.size();
  std::vector<std::size_t> target(n, 0);
  std::multimap<long, std::size_t> by_seq;
  for (std::size_t i = 0; i < n; ++i) by_seq.emplace(cmds[i].seq, i);
  for (std::size_t i = 0; i < n; ++i) {
    if (cmds[i].kind != Kind::jump) continue;
    ++m.jumps;
    const auto [lo, hi] = by_seq.equal_range(cmds[i].target);
    InputIssue e = cmds[i].target_at;
    if (lo == hi) {
      e.message = "jumps to item " + std::to_string(cmds[i].target) +
                  ", which the mission does not hold (its items are numbered " +
                  std::to_string(n ? cmds.front().seq : 0) + " to " +
                  std::to_string(n ? cmds.back().seq : 0) + ")";
      issues.push_back(e);
    } else if (std::next(lo) != hi) {
      e.message = "jumps to item " + std::to_string(cmds[i].target) + ", a number " +
                  std::to_string(std::distance(lo, hi)) + " items carry";
      issues.push_back(e);
    } else {
      target[i] = lo->second;
    }
  }
  if (issues.size() != before) return m;

  // Unrolled: each jump taken `repeat` times (its counter is never reset, as in ArduPilot's
  // AP_Mission and PX4's navigator, so nested blocks multiply only through the outer jump's own
  // count). A jump taken too often for kMaxMissionWaypoints is refused.
  struct Planned {
    GeoPoint geo;
    double radius;
    std::size_t command;
    int pass;
  };
  std::vector<Planned> wps;
  std::vector<std::pair<std::size_t, std::size_t>> speeds;  // (waypoints before it, command)
  std::vector<int> runs(n, 0), passes(n, 0);
  const std::size_t max_steps = 4 * kMaxMissionWaypoints + n;
  std::size_t steps = 0;
  for (std::size_t i = 0; i < n; ++steps) {
    const MissionCommand& c = cmds[i];
    if (steps > max_steps || wps.size() > kMaxMissionWaypoints) {
      whole("the DO_JUMP blocks unroll to more than " + std::to_string(kMaxMissionWaypoints) +
            " waypoints (or jump without a waypoint between); give fewer repetitions");
      return m;
    }
    if (c.kind == Kind::jump) {
      if (runs[i] < c.repeat) {
        ++runs[i];
        i = target[i];
      } else {
        ++i;
      }
      continue;
    }
    ++passes[i];
    if (c.kind == Kind::waypoint) wps.push_back({c.geo, c.radius, i, passes[i]});
    if (c.kind == Kind::speed) speeds.emplace_back(wps.size(), i);
    if (c.kind == Kind::payload && passes[i] == 1)
      m.payload.push_back(c.source + " (" + c.what + ")");
    ++i;
  }
  if (wps.empty()) {
    whole("the mission holds no waypoint (command 16)");
    return m;
  }
  // A speed change that leaves no leg in any pass (after the last waypoint) does nothing.
  std::vector<bool> changes_a_leg(n, false);
  for (const auto& [after, i] : speeds) changes_a_leg[i] = changes_a_leg[i] || after < wps.size();
  auto at = [&](std::size_t i, const std::string& message) {
    InputIssue e = cmds[i].where;
    e.message = message;
    issues.push_back(e);
  };
  for (const auto& [after, i] : speeds)
    if (!changes_a_leg[i]) {
      at(i, "a speed change (command 178) after the last waypoint changes no leg");
      changes_a_leg[i] = true;  // once
    }
  if (issues.size() != before) return m;

  // The local frame: home is its origin and the path's first waypoint, unless the first waypoint
  // is home itself.
  m.frame.emplace(home);
  auto pass_note = [](int pass) {
    return pass > 1 ? " (on pass " + std::to_string(pass) + " of its DO_JUMP block)"
                    : std::string();
  };
  m.waypoints.push_back({0.0, 0.0});
  m.acceptance_radius.push_back(wps.front().radius);
  m.source.push_back(home_source);
  m.pass.push_back(1);
  for (const Planned& w : wps) {
    const NedPoint p = m.frame->to_ned(w.geo);
    const double range = std::hypot(p.x, p.y);
    if (!(range <= kMaxMissionRange)) {
      at(w.command, "lies " + fmt(range / 1000.0) +
                        " km from home, the origin of the mission's flat-earth frame: expected "
                        "within " +
                        fmt(kMaxMissionRange / 1000.0) +
                        " km (beyond, the frame errs by metres; docs/paths.md)");
      continue;
    }
    if (const std::string why = flat_earth_problem(*m.frame, w.geo, w.radius); !why.empty()) {
      at(w.command, why);
      continue;
    }
    const auto& prev = m.waypoints.back();
    if (std::hypot(p.x - prev.x, p.y - prev.y) < 1e-3) {
      if (m.waypoints.size() == 1 && &w == &wps.front()) {  // the first waypoint is home
        m.acceptance_radius.back() = w.radius;
        m.source.back() = cmds[w.command].source;
        continue;
      }
      at(w.command, "repeats the waypoint before it (" + m.source.back() + ")" + pass_note(w.pass) +
                        ": a leg of zero length");
      continue;
    }
    m.waypoints.push_back({p.x, p.y});
    m.acceptance_radius.push_back(w.radius);
    m.source.push_back(cmds[w.command].source);
    m.pass.push_back(w.pass);
  }
  if (issues.size() != before) return m;
  if (m.waypoints.size() < 2) {
    whole("the mission's only waypoint is home: a path needs two waypoints");
    return m;
  }
  // Speeds: a change after the j-th planned waypoint applies from the leg leaving it on (a
  // change before the first waypoint, from the first leg, leaving home).
  m.leg_speed.assign(m.waypoints.size() - 1, 0.0);
  const std::size_t offset = m.waypoints.size() - wps.size();  // 1 when home is its own waypoint
  for (const auto& [after, i] : speeds) {
    if (after >= wps.size()) continue;
    const std::size_t leg = after == 0 ? 0 : after - 1 + offset;
    for (std::size_t k = leg; k < m.leg_speed.size(); ++k) m.leg_speed[k] = cmds[i].speed;
  }
  return m;
}

}  // namespace coxswain::detail
