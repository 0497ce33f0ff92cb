#pragma once
// MAVLink mission items as both mission files hold them (a QGroundControl .plan's SimpleItems and
// the generated items of its surveys and corridor scans, an ArduPilot / Mission Planner .waypoints
// file's lines): what each supported command means for a vessel following a path, and the
// assembly of the items into a Mission, DO_JUMP blocks unrolled as the autopilot flies them
// (docs/paths.md). The two readers differ only in how they locate a problem, which they pass in.
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "coxswain/path/mission.hpp"
#include "coxswain/scenario/diagnostics.hpp"

namespace coxswain::detail {

/// One mission item as the file gives it.
struct RawMissionItem {
  int command = 0;
  int frame = 0;
  double param[7] = {};  ///< param1..param7 (NaN where the file has null / nan)
  long seq = 0;          ///< its sequence number (the .plan's doJumpId, the .waypoints index)
  std::string source;    ///< "/mission/items/3", "line 5": where a message points
};

/// Where a field of an item is, for a message: -3 the item, -1 its command, -2 its frame, 0..6 a
/// parameter.
using ItemLocator = std::function<InputIssue(int field, const std::string& message)>;

/// One command of the mission in file order, as the vehicle executes it.
struct MissionCommand {
  enum class Kind { waypoint, speed, jump, payload };
  Kind kind = Kind::waypoint;
  long seq = 0;
  std::string source;
  GeoPoint geo;          ///< waypoint
  double radius = 0.0;   ///< waypoint: acceptance radius (m)
  double speed = 0.0;    ///< speed change (m/s)
  long target = 0;       ///< jump: the sequence number it jumps to
  int repeat = 0;        ///< jump: how many times the block is flown again
  InputIssue where;      ///< the item, for a message
  InputIssue target_at;  ///< jump: its target parameter, for a message
  std::string what;      ///< payload: "command 206, MAV_CMD_DO_SET_CAM_TRIGG_DIST"
};

/// Reads one item into `out` (nothing for a speed change of -1, "no change"). An item of a
/// command or kind not supported gets a line in `unsupported` ("<source> (<what>)"); a bad value
/// an issue from `at`. `radius_for_zero`: the acceptance radius of a waypoint with radius 0
/// (MAVLink's "the vehicle's default") and of a gate.
void read_mission_item(const RawMissionItem& item, const ItemLocator& at,
                       std::optional<double> radius_for_zero, std::vector<MissionCommand>& out,
                       std::vector<std::string>& unsupported, std::vector<InputIssue>& issues);

/// The mission of `commands` from `home` (the origin and, unless the first waypoint is home
/// itself, the first waypoint): DO_JUMP blocks unrolled (their target must exist, their count be
/// finite), speeds per leg, payload listed. `home_source` names home in messages and in
/// Mission::source; `whole_key` locates what concerns the whole list ("/mission/items"). Appends
/// issues (located at the commands' sources) when the route is not one.
Mission assemble_mission(const std::vector<MissionCommand>& commands, const GeoPoint& home,
                         const std::string& home_source, const std::string& whole_key,
                         const std::string& file, std::vector<InputIssue>& issues);

/// The flat-earth frame holds near its origin: "" where `f` places `p` within `radius` (the
/// waypoint's acceptance radius: the plan's own tolerance) of its exact position, else why not.
std::string flat_earth_problem(const FlatEarth& f, const GeoPoint& p, double radius);

/// "MAV_CMD_..." for the commands a mission commonly holds, or nullptr.
const char* mav_command_name(int command);

/// The text of a line-based mission file (CSV, .waypoints) for TextLines: a UTF-8 byte-order mark
/// (an editor's, a spreadsheet's) dropped; nullopt, with an issue located where it is, for a NUL
/// byte (`expected` names the format in the message).
std::optional<std::string> line_text(const std::string& text, const std::string& file,
                                     const char* expected, std::vector<InputIssue>& issues);

/// The lines of a text file, numbered from 1, a Windows line end's '\r' taken off.
class TextLines {
 public:
  explicit TextLines(const std::string& text) : in_(text) {}
  /// The next line into line(); false at the end.
  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++number_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    return true;
  }
  const std::string& line() const { return line_; }
  int number() const { return number_; }

 private:
  std::istringstream in_;
  std::string line_;
  int number_ = 0;
};

/// Largest number of waypoints a mission may unroll to (DO_JUMP blocks included).
inline constexpr std::size_t kMaxMissionWaypoints = 100000;
/// Largest distance of a waypoint from home (m): beyond it the flat-earth frame errs by metres.
inline constexpr double kMaxMissionRange = 100000.0;

}  // namespace coxswain::detail
