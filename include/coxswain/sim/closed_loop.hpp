#pragma once
// One closed-loop simulation: measurement -> controller -> saturation -> plant over h.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "coxswain/control/controller.hpp"
#include "coxswain/environment/weather.hpp"
#include "coxswain/metrics/metrics.hpp"
#include "coxswain/metrics/waypoint_progress.hpp"
#include "coxswain/navigation/navigation_filter.hpp"
#include "coxswain/path/flat_earth.hpp"
#include "coxswain/sensor/sensor_model.hpp"
#include "coxswain/sim/integrator.hpp"
#include "coxswain/sim/record_envelope.hpp"
#include "coxswain/sim/recorder.hpp"

namespace coxswain {

/// Limits beyond which a run counts as diverged (besides any non-finite state).
struct DivergenceBounds {
  double max_position = 1e6;   ///< |x|, |y| (m)
  double max_speed = 50.0;     ///< |u|, |v| (m/s)
  double max_yaw_rate = 20.0;  ///< |r| (rad/s)
};

/// The loop's settings: duration, period, integration, recording, bounds, metrics, sensors,
/// navigation filter.
struct LoopConfig {
  double duration = 200.0;                              ///< (s)
  double control_period = 0.01;                         ///< h (s)
  int substeps = 1;                                     ///< plant steps per control period
  IntegratorMethod integrator = IntegratorMethod::rk4;  ///< rk4 or euler
  int record_every = 1;                                 ///< record every k-th control period
  DivergenceBounds bounds;                              ///< where the run counts as diverged
  MetricsConfig metrics;                                ///< what the metrics are taken over
  SensorConfig sensors;  ///< off by default: the controller sees the truth
  /// The navigation filter between sensors and controller (off by default; on by default with
  /// sensors: docs/navigation.md). With it on the controller sees its estimate.
  NavigationSettings navigation;
  /// The geodetic origin of the NED frame (missions in latitude and longitude): the record gains
  /// the columns lat, lon of the true position.
  std::optional<FlatEarth> geodetic;
  /// Number of control periods, round(duration / h).
  long periods() const;
};

/// Optional observer of the run that sees truth and controller alike (e.g. the Lyapunov monitor
/// of docs/equations.md). Called once per control period after the controller update.
class RunMonitor {
 public:
  virtual ~RunMonitor() = default;
  /// The CSV column it records.
  virtual const char* column_name() const = 0;
  /// Its value for period t (s), from the truth, the controller and the plant.
  virtual double evaluate(double t, const VesselState& truth, const Controller& controller,
                          const PlantTruth& plant) = 0;
};

/// ok: ran to its duration (a path without an end: every path but a waypoint path with
/// path.end stop). mission_complete: a path that ends (path.end stop) whose vessel reached its
/// last waypoint, where the run ended. mission_incomplete: such a path whose vessel had not
/// reached it by the duration. faulted: the run ended, but the controller returned its safe
/// command (fault flag raised) in more than kFaultedShare of the periods, or in any period of the
/// last fifth of the run (kFaultedTail): it did not control the vessel (docs/reliability.md);
/// takes precedence over the mission's. diverged: stopped early (state or tracking error beyond
/// the bounds); takes precedence over all.
enum class RunStatus { ok, diverged, faulted, mission_complete, mission_incomplete };

/// "ok", "diverged", "faulted", "mission_complete", "mission_incomplete".
const char* run_status_name(RunStatus status);
/// Whether the run was controlled to its end: ok, mission_complete or mission_incomplete (the
/// runs whose metrics campaigns and the field battery take).
bool controlled(RunStatus status);

/// A run with more fault periods than this share of its periods is faulted.
inline constexpr double kFaultedShare = 0.01;
/// A run with a fault in the last kFaultedTail of its periods is faulted.
inline constexpr double kFaultedTail = 0.2;

/// A monitor's value over the run.
struct MonitorSummary {
  double initial = 0.0;        ///< at the first period
  double max = 0.0;            ///< largest over the run
  double final = 0.0;          ///< at the last period
  double max_last_half = 0.0;  ///< largest over the second half
  bool finite = true;          ///< whether every value was finite
};

/// What a run gives: how it ended, its metrics and its fault, sensor and navigation counts.
struct RunResult {
  RunStatus status = RunStatus::ok;  ///< ok, diverged or faulted
  std::string reason;                ///< why it diverged
  double t_end = 0.0;                ///< time of the last completed period (s)
  VesselState final_state;           ///< last state inside the bounds
  VesselState diverged_state;        ///< the first state outside them (when diverged)
  Metrics metrics;                   ///< the run's metrics
  long fault_periods = 0;            ///< periods in which the controller or the navigation filter
                                     ///< raised its fault flag
  long fault_periods_tail = 0;       ///< of those, periods in the last kFaultedTail of the run
  double first_fault_t = 0.0;        ///< time of the first (s); meaningful when fault_periods > 0
  long periods = 0;                  ///< control periods completed
  std::optional<MonitorSummary> monitor;      ///< the run monitor's summary, when there was one
  std::optional<SensorStats> sensors;         ///< when the sensor model was on
  std::vector<WaypointVisit> waypoints;       ///< waypoint paths: when each waypoint was reached
  std::optional<NavigationStats> navigation;  ///< when the navigation filter ran
  double navigation_nees_mean = 0.0;          ///< its NEES against the truth at its horizon, mean
  /// Waypoint paths: whether the last waypoint was reached.
  bool mission_complete = false;
  /// Waypoint paths: when the last waypoint was reached (s; NaN if not).
  double mission_time = std::numeric_limits<double>::quiet_NaN();
};

/// Columns recorded before the controller's own signals (docs/outputs.md).
const std::vector<std::string>& base_columns();

/// Builds the recorder columns for a controller (and monitor), with those of the parts `cfg`
/// enables (the sensor model's measured state; lat, lon), the active leg and u_d on a waypoint
/// path, with record_every > 1 the window envelope of the inputs and the controller's signals
/// (record_envelope.hpp), and the row capacity for a run. The loop records what the recorder
/// has columns for.
std::vector<std::string> record_columns(const Controller& c, const RunMonitor* monitor,
                                        const LoopConfig* cfg = nullptr,
                                        const PlantTruth* truth = nullptr);
/// Columns of a 6-DOF Otter (heave, roll, pitch, propeller commands and speeds).
const std::vector<std::string>& otter_columns();
/// Columns of an ocean current (its speed and direction over the period).
const std::vector<std::string>& current_columns();
/// Columns of a wind (its speed and its load over the period).
const std::vector<std::string>& wind_columns();
/// Columns of the waves (the elevation at the vessel, the drift loads over the period, the
/// first-order motion the sensors see on top of the state).
const std::vector<std::string>& wave_columns();
/// Columns of the navigation filter: the estimate, its error (estimate - truth, the heading's
/// wrapped) and the standard deviations of x, y and psi at the fusion horizon.
const std::vector<std::string>& navigation_columns();
std::size_t record_capacity(const LoopConfig& cfg);

/// The closed loop as a stepper, for callers that drive it period by period (benchmarks, a
/// visualiser, a hardware-in-the-loop shell). The recorder must have been built with
/// record_columns(controller, monitor, &cfg). Allocates nothing after construction. The last
/// recorded row's envelope is written into it when the next row is taken or by finish().
class ClosedLoop {
 public:
  /// A loop of `controller` on the plant `truth` from `initial`, recording into `recorder` (may be
  /// null) and calling `monitor` (may be null) each period.
  ClosedLoop(const LoopConfig& cfg, const PlantTruth& truth, const VesselState& initial,
             Controller& controller, Recorder* recorder = nullptr, RunMonitor* monitor = nullptr);
  /// One control period: measure, control, saturate, record, integrate. Returns false when the
  /// run is over (the last period done, or diverged).
  bool step();
  /// Flushes the recorder and returns the result; once, at the end (the result moves out).
  RunResult finish();
  /// The true state now.
  const VesselState& state() const { return state_; }
  /// The control periods completed.
  long period() const { return k_; }
  /// The navigation filter (LoopConfig::navigation on), or nullptr.
  const NavigationFilter* navigation() const { return navigation_ ? &*navigation_ : nullptr; }

 private:
  const LoopConfig& cfg_;
  const PlantTruth& truth_;
  Controller& controller_;
  Recorder* recorder_;
  RunMonitor* monitor_;
  MetricsAccumulator metrics_;
  // The speed the path asks for (the metrics' mean_u_d_tail), from the controller's context,
  // whatever the controller itself commands: u_d, or a waypoint path's speed profile.
  std::optional<SpeedProfile> path_speed_;
  SensorModel sensors_;  // truth -> what the controller sees
  std::size_t sensor_column_;
  std::optional<NavigationFilter> navigation_;  // sensors -> estimate -> controller
  std::size_t navigation_column_;
  Wrench last_input_{};  // the last command as the actuators can produce it (the filter's input)
  double est_sq_position_ = 0.0, est_sq_heading_ = 0.0;  // sums of squared estimation errors
  std::vector<VesselState> truth_ring_;  // the truth of the last horizon + 1 periods (NEES)
  double nees_sum_ = 0.0;
  long nees_count_ = 0;
  Measurement navigate(const Measurement& measured);
  std::size_t leg_column_, geo_column_;  // Recorder::npos when absent
  std::optional<WaypointProgress> progress_;
  bool stop_at_end_ = false;               // path.end stop: the run ends at the last waypoint
  double distance_ = 0.0, energy_ = 0.0;   // distance sailed (m), propulsive energy (J)
  double last_x_ = 0.0, last_y_ = 0.0;     // the position of the period before
  std::vector<unsigned char> fault_ring_;  // path.end stop: fault flags of the last fifth
  double power(const VesselState& s, const Wrench& applied, const double* thrust) const;
  std::size_t envelope_column_;  // first window-envelope column (decimated records)
  WindowEnvelope envelope_;
  VesselState state_;
  RunResult result_;
  MonitorSummary mon_;
  DisturbancePhasors phasors_;  // the disturbance on the integration grid, without trig calls
  BodyForce d_next_;            // its value at the next period's start
  // The 6-DOF Otter (truth.otter): its full state and the allocation's shaft-speed commands.
  OtterState otter_;
  TwinThrusters thrusters_;
  double n_cmd_[2] = {0.0, 0.0};
  std::size_t otter_column_;
  CurrentProcess current_;  // the truth's current, one value per period
  std::size_t current_column_;
  // Wind and waves (truth.wind, truth.waves): evaluated once per period, held over it.
  WeatherAtVessel weather_;
  bool weather_on_ = false;
  // Set once at construction, one test each a period: what the controller measures may differ
  // from the truth (sensors, or the waves' motion); the energy is each propeller's (the Otter, a
  // vessel with fixed propellers).
  bool measured_apart_ = false, propeller_power_ = false;
  BodyForce wind_now_, drift_now_, env_;  // this period's wind load, drift, their sum
  WaveMotion wave_now_;                   // this period's first-order wave motion
  std::size_t wind_column_, wave_column_;
  // The weather's parts of a period, each behind one test of weather_on_ in step(), so that a
  // period without weather costs what it costs without them: what the sensors measure (this
  // period's loads, and the slow state plus the first-order wave motion), and the plant's step
  // driven by the disturbance plus this period's wind and wave loads. The plant's step is cold:
  // the compiler's inlining budget of the unit goes to the period without weather (its plant
  // derivative inlined into the integrator), not to this second integrator (docs/performance.md,
  // "What makes it fast").
  Measurement measure_in_weather(double t);
  [[gnu::cold]] bool step_plant_in_weather(const Wrench& applied);
  // The disturbance from the phasors in the order integrate_plant_with() asks for it: kind 0 the
  // period's start (once), then per step kind 1 (its middle) and 2 (its end).
  BodyForce disturbance_sample(int kind);
  // The Otter's RK4 steps over the period, driven by `force(kind)` (kinds as above).
  template <class Force>
  bool step_otter(Force&& force);
  /// Takes `next` as the state, or ends the run as diverged for the reason `why` (non-null).
  bool advance(const VesselState& next, const char* why);
  long k_ = 0, n_ = 0;
  bool done_ = false;
};

/// Runs the loop from `initial` at t = 0 to the end (ClosedLoop stepped until done).
RunResult simulate(const LoopConfig& cfg, const PlantTruth& truth, const VesselState& initial,
                   Controller& controller, Recorder* recorder, RunMonitor* monitor = nullptr);

}  // namespace coxswain
