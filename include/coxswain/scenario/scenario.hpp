#pragma once
// A scenario: everything one simulation needs, as plain validated structs. Loaded from YAML
// (docs/scenarios.md, key by key) with --set overrides, or built in code.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coxswain/control/aftc.hpp"
#include "coxswain/control/annc.hpp"
#include "coxswain/control/los_pid.hpp"
#include "coxswain/control/open_loop.hpp"
#include "coxswain/core/params.hpp"
#include "coxswain/path/mission.hpp"
#include "coxswain/path/path.hpp"
#include "coxswain/scenario/diagnostics.hpp"
#include "coxswain/sim/closed_loop.hpp"

namespace coxswain {

/// The `controller` section of a scenario.
struct ControllerSpec {
  std::string type = "aftc";  ///< aftc | annc | los-pid | open-loop
  double u_d = 1.0;           ///< desired surge speed (m/s); of the legs without their own speed
  SpeedParams speed;          ///< controller.speed: corner slow-down, ramps (docs/paths.md)
  AftcParams aftc;            ///< controller.aftc
  AnncParams annc;            ///< controller.annc
  LosPidParams los_pid;       ///< controller.los_pid
  OpenLoopParams open_loop;   ///< controller.open_loop: the scheduled input (control/open_loop.hpp)
};

/// The `output` section of a scenario.
struct OutputSpec {
  bool stream = false;  ///< write timeseries.csv while running (memory flat in duration)
  std::size_t stream_chunk_rows = 4096;  ///< rows held in memory between writes when streaming
  /// AFTC runs: evaluate the Lyapunov monitor (column lyapunov_V). Off by default: it costs about
  /// a tenth of a control period (docs/performance.md); `coxswain reproduce` turns it on.
  bool lyapunov = false;
  /// Also write run.mcap, the record for Foxglove (docs/outputs.md, "run.mcap").
  bool mcap = false;
  /// output.export: the planned route and the sailed track in latitude and longitude, one file
  /// per format ("geojson": track.geojson, RFC 7946; "gpx": track.gpx, GPX 1.1; docs/outputs.md).
  std::vector<std::string> exports;
  /// output.origin: the geodetic point of the NED origin, for a scenario without a mission in
  /// latitude and longitude (its record then gains lat, lon and it can be exported).
  std::optional<GeoPoint> origin;
};

/// One key of a loaded scenario and the value it took: from the file, a --set override or the
/// default. The loader records every scalar key it reads (list-valued keys such as path.points
/// are not listed), so that callers (the Python module's Scenario[key]) can inspect a scenario by
/// the same dotted names as the YAML without a table of their own.
struct ScenarioKey {
  /// The kind of value the key takes.
  enum class Kind { number, integer, flag, choice, text };
  std::string key;           ///< dotted key path, e.g. "vessel.m11", "initial_state.psi_deg"
  Kind kind = Kind::number;  ///< what it takes
  double number = 0.0;  ///< number and integer (in the key's unit: degrees for *_deg); flag: 0 or 1
  std::string text;     ///< choice and text; "auto" for a number left to its rule (number NaN)
  Range range;          ///< number: the values the loader accepts (integer: [lo, hi]); else any
};

/// What describes the craft beyond its model (a preset's, or the scenario's own).
struct VesselInfo {
  double length = 0.0;  ///< m, overall length; 0 = not published (gains derived from the vessel
                        ///< then use 4 sqrt(m33 / m11), docs/equations.md)
  double nominal_speed = 1.0;  ///< m/s: the controllers' nominal surge damping is taken here
  WindCoefficients wind;       ///< what it offers the wind (vessel.wind; the preset's)
};

/// A scenario loaded and checked: everything a run needs (docs/scenarios.md).
struct Scenario {
  std::string file;           ///< where it was loaded from ("<built-in>" for the default)
  std::string name;           ///< its name (`name`)
  std::string description;    ///< its description (`description`)
  LoopConfig loop;            ///< duration, control period, integrator, recording, bounds, metrics
  std::string vessel_preset;  ///< name of the preset the vessel started from ("" if none)
  PlantTruth truth;           ///< the vessel's model, deviation, limits, disturbance
  VesselInfo vessel;          ///< length, nominal speed
  std::string disturbance_preset;  ///< name of the disturbance preset ("" if none)
  std::string weather_preset;      ///< name of the weather preset ("" if none)
  VesselState initial;             ///< the initial state
  Path path = StraightLine{};      ///< the path to follow
  Route route;                     ///< acceptance radii (and leg speeds) of a waypoint path
  std::optional<Mission> mission;  ///< path type mission: the file's waypoints, sources, origin
  ControllerSpec controller;       ///< the controller section
  NavigationParams navigation;  ///< as written; resolved into loop.navigation (docs/navigation.md)
  OutputSpec output;            ///< the output section
  /// duration: auto: loop.duration is the cap (duration_cap, or 3 times the route's planned time
  /// plus 60 s); the run ends when the vessel reaches the end of the path (path.end stop).
  bool duration_auto = false;
  std::vector<ScenarioKey> keys;  ///< every scalar key the loader resolved, in reading order
};

/// Every controller type a scenario may name.
const std::vector<std::string>& controller_types();

/// Loads and validates a scenario file; `overrides` are "dotted.key=value" (--set). Throws
/// ScenarioError listing every problem.
Scenario load_scenario_file(const std::string& path,
                            const std::vector<std::string>& overrides = {});
/// Same from YAML text; `source` names it in messages.
Scenario load_scenario_text(const std::string& yaml, const std::string& source,
                            const std::vector<std::string>& overrides = {});

/// Loads a SCENARIO argument: an existing file, or the name of a shipped scenario such as
/// "paper/straight-weak" (compiled into the library, so it works from any install). Throws
/// ScenarioError if it is neither.
Scenario load_scenario(const std::string& name_or_file,
                       const std::vector<std::string>& overrides = {});
/// The built-in defaults (the scenario `{}`, named "defaults"), with --set overrides: what
/// `coxswain run --defaults` runs. An empty file is refused instead (docs/scenarios.md).
Scenario default_scenario(const std::vector<std::string>& overrides = {});
/// The YAML text of a scenario with `overrides` ("dotted.key=value", as --set applies them) written
/// into it, e.g. tuned gains: what `coxswain run` of the text loads equals the scenario loaded
/// with the overrides. Comments are not kept. Throws ScenarioError.
std::string scenario_text_with(const std::string& yaml, const std::string& source,
                               const std::vector<std::string>& overrides);
/// Names of the shipped scenarios ("paper/straight-weak", ...).
std::vector<std::string> shipped_scenarios();
/// Text of a shipped data file beside the scenarios (a mission, "missions/harbour.plan"), or
/// nullptr.
const char* shipped_file_text(const std::string& relative_path);
/// YAML text of a shipped scenario, or nullptr.
const char* shipped_scenario_text(const std::string& name);

/// What a vessel's computer knows, for its controller: the path, the nominal model (the
/// diagonal linear model of nominal_diagonal(), at the vessel's nominal speed), the actuator
/// limits, the control period and the desired speed. Never the truth.
ControllerContext controller_context(const Scenario& s);

/// Builds the scenario's controller (or `type_override` if not empty) from what a vessel's
/// computer knows: the path, the nominal model, its limits, its period. Never the truth.
/// Throws ScenarioError (the file, key path controller.<type>, the controller's reason) when the
/// controller refuses its parameters, e.g. gains that do not fit the control period.
std::unique_ptr<Controller> make_controller(const Scenario& s,
                                            const std::string& type_override = "");

}  // namespace coxswain
