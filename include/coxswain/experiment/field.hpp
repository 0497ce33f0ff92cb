#pragma once
// The field battery (docs/field.md): a grid of ordinary missions generated from a scenario's
// `field` section (every vessel preset, straight lines, the paper's sine, circles and corner
// missions, starts on and off the path at every heading, disturbances, at rest and cruising, speeds
// around the vessel's nominal one), each case checked feasible in steady state first, run under
// several controllers on the engine of evaluate_variants() and judged by one success criterion.
//
// A case is the battery's scenario loaded with the case's values as --set overrides (then the
// user's), so the loader validates every case exactly as it validates a file. Everything about a
// case is a function of (battery, overrides, case index): `--case N` reruns it alone, and the rows
// are bit-identical for any number of threads and ranks. The library never prints and never reads
// the clock; progress is a callback.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "coxswain/core/types.hpp"
#include "coxswain/experiment/evaluate.hpp"
#include "coxswain/scenario/scenario.hpp"
#include "coxswain/vessel/steady_state.hpp"

namespace coxswain {

/// The shipped battery: what `coxswain field` runs without a BATTERY argument.
inline constexpr const char* kDefaultFieldBattery = "field/battery";

/// A vessel of the battery: a preset, and the speed it is nominally commanded at.
struct FieldVessel {
  std::string preset;          ///< a vessel preset's name
  double nominal_speed = 1.0;  ///< m/s; the battery's speed factors multiply it
  /// Remark 1's deviation of the true plant from the nominal model, for the 3-DOF presets
  /// (vessel.deviation of each case); none for the Otter, whose unmodelled part is its 6 DOF.
  std::optional<ModelDeviation> deviation;
  /// The sensor sets it is measured with, one per value of the sensors axis: "perfect" (the
  /// truth, no sensors section) or a sensor preset, each with the navigation filter's default.
  std::vector<std::string> sensors = {"perfect"};
  /// The weather it meets, one per value of the weather axis: a weather preset
  /// (`environment.weather`, scaled to the vessel's length); "calm" for a vessel without the
  /// length, wind or hull data the other presets need.
  std::vector<std::string> weather = {"calm"};
  /// Factor on every length of the battery's missions for this vessel: the paths' geometry, the
  /// distances sailed, the start offsets (a model-basin hull sails a basin-sized mission).
  double path_scale = 1.0;
  /// Each path's section (FieldSpec::paths, same order) at this vessel's path_scale.
  std::vector<std::string> path_sections;
};

/// A current of the battery, scaled to each vessel's nominal speed U: none, a constant one of
/// speed_fraction U, or a Gauss-Markov one around speed_fraction U (speed_std_fraction U, a
/// direction spread of direction_std_deg, time constant T); it flows across the path's tangent
/// at the start point, towards its starboard side (docs/field.md).
struct FieldCurrent {
  std::string name;                 ///< its name in the reports
  double speed_fraction = 0.0;      ///< mean speed over the vessel's nominal speed; 0: none
  double speed_std_fraction = 0.0;  ///< Gauss-Markov: stationary sigma of the speed over U
  double direction_std_deg = 0.0;   ///< Gauss-Markov: stationary sigma of the direction
  double time_constant = 0.0;       ///< s; > 0: Gauss-Markov (a varying current)
};

/// A path of the battery: a scenario `path` section, and the distance sailed along it (besides
/// the way from the start to the path) before the judged tail begins.
struct FieldPath {
  std::string name;          ///< its name in the reports
  std::string type;          ///< straight, sine, circle or waypoints (the section's type)
  std::string section;       ///< the path section as one line of YAML (the override path=...)
  double length = 100.0;     ///< m
  double start_theta = 0.0;  ///< path variable of the point the starts are placed from
  double turn_deg = 0.0;     ///< a corner mission's course change at its corner; 0 for other paths
};

/// A disturbance of the battery, written for the reference limits and scaled to each vessel: the
/// forces by tau_u_max / reference_tau_u_max, the moment by tau_r_max / reference_tau_r_max.
struct FieldDisturbance {
  std::string name;             ///< its name in the reports
  std::string preset = "none";  ///< a disturbance preset (none, paper-weak, paper-strong)
  BodyForce constant;           ///< added to it (N, N, N m) at the reference limits
};

/// The axes of the grid, in the order of FieldCase::at. The first five form the full factorial
/// (the last of them varies fastest); motion, speed, sensors, current and weather are cycled over
/// it (docs/field.md).
enum class FieldAxis : std::size_t {
  vessel,
  path,
  offset,
  heading,
  disturbance,
  motion,
  speed,
  sensors,
  current,
  weather
};
inline constexpr std::size_t kFieldAxes = 10;
inline constexpr std::size_t kFieldFactorialAxes = 5;

/// "vessel", "path", "offset", "heading", "disturbance", "motion", "speed", "sensors",
/// "current", "weather".
const char* field_axis_name(FieldAxis axis);

/// A battery, read and validated (read_field_spec()).
struct FieldSpec {
  std::string battery;  ///< the BATTERY argument as given
  std::string source;   ///< the name messages give it ("field/battery.yaml (shipped)")
  std::string text;     ///< its YAML text
  std::string name;     ///< the scenario's name
  std::vector<std::string> overrides;  ///< --set, applied after each case's own values
  std::vector<FieldVessel> vessels;    ///< the vessel axis
  std::vector<FieldPath> paths;        ///< the path axis
  std::vector<double> offsets;  ///< m from the path's start point, on its normal (docs/field.md)
  std::vector<double> headings_deg;  ///< relative to the path's tangent at its start point
  std::vector<FieldDisturbance> disturbances;  ///< the disturbance axis
  std::vector<std::string> motions;    ///< "rest" (u = 0) and "cruising" (u = the case's speed)
  std::vector<double> speed_factors;   ///< times the vessel's nominal speed
  std::vector<FieldCurrent> currents;  ///< the current axis
  double reference_tau_u_max = 400.0;  ///< the surge limit the disturbances are written for (N)
  double reference_tau_r_max = 200.0;  ///< the yaw limit the disturbances are written for (N m)
  double margin_time_constants = 5.0;  ///< duration margin, in surge time constants m11 / d11
  /// The feasibility check's thresholds: the whole of each limit, no bound on the sideslip.
  FeasibilityThresholds feasibility{1.0, std::numeric_limits<double>::infinity()};

  /// The number of values on an axis.
  std::size_t axis_size(FieldAxis axis) const;
  /// The text of value `i` of an axis, as the reports' axis lists show it (the sensors and
  /// weather axes: their values over the vessels, "rtk-gnss-compass/motion-capture").
  std::string axis_value(FieldAxis axis, std::size_t i) const;
  /// The value of a case on an axis, as runs.csv shows it (the sensors and weather axes: the
  /// vessel's own).
  std::string case_value(FieldAxis axis, const std::array<std::size_t, kFieldAxes>& at) const;
};

/// Reads the battery (a file or a shipped name) and its `field` section, and checks the scenario
/// with `overrides` and every vessel and path. Throws ScenarioError listing every problem, each
/// located (file:line:col, key path such as field.vessels.1.preset, what was expected).
/// `stop`: RunStopped once set (each path is checked by loading the battery with it).
FieldSpec read_field_spec(const std::string& battery, const std::vector<std::string>& overrides,
                          const std::atomic<bool>* stop = nullptr);

/// Cases of the full grid: the product of the sizes of the five factorial axes.
std::uint64_t field_grid_size(const FieldSpec& spec);

/// The value index on every axis of case `index` (< field_grid_size()): the factorial axes in
/// mixed radix, the last varying fastest; motion and speed together cycle with the sum s of the
/// factorial indices, k = s mod (motions x speeds), motion = k / speeds, speed = k % speeds; the
/// sensors with s mod sensors, the current with the weighted sum sum_a (a + 1) i_a mod currents,
/// the weather with sum_a (a + 1)^2 i_a mod weathers (a = 0 for the vessel).
std::array<std::size_t, kFieldAxes> field_axis_indices(const FieldSpec& spec, std::uint64_t index);

/// The cases of `--stride K`, in increasing order: every case whose hash h(i) (SplitMix64 of
/// i + 1) is divisible by K, then, for each value of each axis that none of them has, the case
/// with that value of least hash. K = 1: every case. Throws ScenarioError when stride < 1.
std::vector<std::uint64_t> field_selection(const FieldSpec& spec, std::uint64_t stride);

/// One case: its values, its scenario (as overrides) and its steady-state feasibility.
struct FieldCase {
  std::uint64_t index = 0;  ///< the case's index in the grid (mixed radix of its axis values)
  std::array<std::size_t, kFieldAxes> at{};  ///< value index on each axis
  double speed = 0.0;                        ///< commanded surge speed u_d (m/s)
  double duration = 0.0;                     ///< s
  VesselState start;                         ///< the initial state
  double kappa_max = 0.0;                    ///< largest |curvature| of the path sailed (1/m)
  double water_speed = 0.0;  ///< speed through the water of the steady state: u_d + largest V_c
  /// The largest mean load of the case's weather on each axis (N, N, N m; zero in calm weather):
  /// its mean wind and the sea's mean drift at water_speed, over every heading
  /// (mean_weather_load_bound()).
  BodyForce weather_load;
  std::vector<std::string> overrides;  ///< the case's keys, then spec.overrides
  /// Steady inputs at water_speed, turning at kappa_max u_d, with the disturbance's bound and
  /// weather_load (feasibility).
  SteadyDemand demand;
  std::vector<std::string> infeasible;  ///< why the case is not run; empty: feasible
  /// Whether the case passed the feasibility check (and so is run).
  bool feasible() const { return infeasible.empty(); }
};

/// Case `index` of the grid, its scenario loaded and checked. Throws ScenarioError when the index
/// is beyond the grid or its scenario is invalid (e.g. a --set the scenario refuses).
FieldCase field_case(const FieldSpec& spec, std::uint64_t index);

/// The scenario of a case, as every run of it loads it.
Scenario field_case_scenario(const FieldSpec& spec, const FieldCase& c);

/// The success criterion of a run (docs/field.md, "Success").
struct FieldCriteria {
  double max_rms_ye_tail = 0.1;         ///< m: truth RMS of y_e over the last 20 %
  double max_rms_ye_tail_coarse = 0.3;  ///< m: the same with the coarse_sensors
  std::vector<std::string> coarse_sensors = {"gnss-compass"};  ///< metre-level position fixes
  double max_chatter = 0.01;                                   ///< chatter_tau_u and chatter_tau_r
  double max_saturated_fraction = 0.05;                        ///< of each input over the last 20 %
  double max_speed_error = 0.15;  ///< |mean_u_tail / mean_u_d_tail - 1| (progress)
  double max_activity = 0.1;      ///< 1/s: activity_tau_u and activity_tau_r
  /// The bound on rms_ye_tail of a run measured with `sensors`.
  double rms_bound(const std::string& sensors) const;
};

/// The criteria names of field_failures(), in its order.
const std::vector<std::string>& field_criteria_names();

/// The criteria a run fails, in a fixed order: "status" (it did not end ok), "faults" (the
/// controller or the navigation filter faulted in some period), "rms_ye_tail" (below the bound
/// of `sensors`), "chatter_tau_u", "chatter_tau_r", "saturated_fraction_tail_tau_u",
/// "saturated_fraction_tail_tau_r", "progress" (the tail's mean surge speed within
/// max_speed_error of the path's), "activity_tau_u", "activity_tau_r" (each bound is strict; a
/// missing value fails). Empty: the run succeeded.
std::vector<std::string> field_failures(const EvaluationRow& row, const FieldCriteria& c = {},
                                        const std::string& sensors = "perfect");

/// What `coxswain field` runs.
struct FieldOptions {
  std::string battery = kDefaultFieldBattery;  ///< a file or a shipped name
  std::vector<std::string> controllers = {"aftc", "annc",
                                          "los-pid"};  ///< the controller types to run
  std::vector<std::string> overrides;                  ///< --set, for every case
  std::uint64_t stride = 1;  ///< keep about one case in `stride` (field_selection())
  int threads = 0;           ///< 0: one per core
  std::string out_dir;       ///< field.md, field.json, runs.csv; "" = none
  bool force = false;        ///< overwrite earlier results in out_dir
  FieldCriteria criteria;    ///< the success criterion
  const std::atomic<bool>* cancel = nullptr;  ///< set: no new run starts; nothing is written
  /// called after each batch of runs (on the calling thread)
  std::function<void(const EvaluationProgress&)> progress;
  CampaignTransport* transport = nullptr;  ///< spreads the runs over ranks; rank 0 writes
};

/// One run: a case under a controller.
struct FieldRun {
  std::uint64_t case_index = 0;       ///< the case's index in the grid
  std::size_t controller = 0;         ///< into FieldResult::controllers
  EvaluationRow row;                  ///< status not_run for an infeasible case
  std::vector<std::string> failures;  ///< field_failures(); {"infeasible"} for an infeasible case
  /// Whether the run succeeded (no criterion failed).
  bool success() const { return failures.empty(); }
};

/// What `coxswain field` gives back: the cases, every run and the three reports.
struct FieldResult {
  FieldSpec spec;                        ///< the battery as read
  std::uint64_t stride = 1;              ///< the stride it ran with
  FieldCriteria criteria;                ///< the success criterion it judged with
  std::vector<FieldCase> cases;          ///< the selected cases, in index order
  std::vector<std::string> controllers;  ///< as run
  std::vector<std::string> labels;       ///< per controller: its type and profile ("aftc robust")
  std::vector<FieldRun> runs;            ///< cases x controllers, case-major
  bool complete = false;                 ///< every feasible run has a row (false when cancelled)
  std::string markdown;                  ///< field.md
  std::string json;                      ///< field.json
  std::string csv;                       ///< runs.csv
};

/// The controllers of a --controllers list, checked. Throws ScenarioError naming an unknown one.
std::vector<std::string> field_controllers(const std::vector<std::string>& names);

/// Plans the battery (read_field_spec, field_selection, field_case for each selected case: every
/// input problem is found before any run or file), runs every feasible case under every
/// controller and judges it. With out_dir, writes runs.csv, field.md and field.json there
/// (field.json last), refusing earlier results without `force`; when cancelled, writes nothing.
/// Throws ScenarioError for invalid input and OutputError when a file cannot be written.
FieldResult run_field(const FieldOptions& options);

/// The one-line command that reruns a case under one controller (`coxswain field ... --case N`).
std::string field_rerun_command(const FieldSpec& spec, std::uint64_t case_index,
                                const std::string& controller);

}  // namespace coxswain
