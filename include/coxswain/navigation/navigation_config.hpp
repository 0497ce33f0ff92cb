#pragma once
// Settings of the navigation filter (docs/navigation.md): what a user writes in the scenario's
// `navigation` section (NavigationParams, where `auto` leaves a value to its rule) and what the
// filter runs with (NavigationSettings, every value resolved). The rules read the `sensors`
// section (the simulation knows what it simulates) and the vessel's nominal model and limits; on
// a real vessel the user states the noise figures from the datasheets instead.
#include <string>

#include "coxswain/core/params.hpp"
#include "coxswain/sensor/sensor_config.hpp"
#include "coxswain/vessel/vessel_model.hpp"

namespace coxswain {

/// The scenario's `navigation` section. Every number may be `auto` (kAuto) unless its range
/// says otherwise.
struct NavigationParams {
  std::string filter = "auto";  ///< auto (ekf with a sensors section, none without) | none | ekf
  /// What predicts u, v, r: nominal (the nominal model and the input, with unmodelled
  /// accelerations) | kinematic (constant velocity driven by noise) | auto (nominal).
  std::string model = "auto";
  double horizon = kAuto;           ///< s behind now at which samples are fused; auto: the largest
                                    ///< latency of the sensor channels
  double gate_probability = 0.999;  ///< innovation gate: chi-squared probability
  double restart_time = 5.0;        ///< s of a channel's samples all rejected after which its
                                    ///< states restart from its next sample
  double actuator_lag = 0.0;        ///< s, first-order lag from command to force (model nominal)
  // Measurement noise, standard deviation per component (auto: the channel's noise_sd, with a
  // floor for a perfect channel).
  double gnss_sd = kAuto;      ///< m
  double heading_sd = kAuto;   ///< rad
  double velocity_sd = kAuto;  ///< m/s
  double yaw_rate_sd = kAuto;  ///< rad/s
  // Sensor biases the filter estimates (auto: from the channel's bias and random walk; a bias
  // state is on when either is non-zero).
  double gyro_bias_sd = kAuto;           ///< rad/s, initial standard deviation
  double gyro_bias_random_walk = kAuto;  ///< rad/s/sqrt(s)
  double gnss_bias_sd = kAuto;           ///< m, initial, per axis
  double gnss_bias_random_walk = kAuto;  ///< m/sqrt(s), per axis
  // Process noise (auto: docs/navigation.md, "Process noise"): the square root of the spectral
  // density of the white acceleration that drives the velocity states, and (model nominal) the
  // random-walk intensity of the unmodelled accelerations d and their initial uncertainty.
  double accel_noise = kAuto;                 ///< m/s^2/sqrt(Hz), surge and sway
  double yaw_accel_noise = kAuto;             ///< rad/s^2/sqrt(Hz)
  double disturbance_walk = kAuto;            ///< m/s^2/sqrt(s), surge and sway; 0: no d states
  double yaw_disturbance_walk = kAuto;        ///< rad/s^2/sqrt(s)
  double initial_disturbance_sd = kAuto;      ///< m/s^2
  double initial_yaw_disturbance_sd = kAuto;  ///< rad/s^2
  // Initial standard deviations (auto: the initial fix's measurement noise). All > 0: the
  // initial covariance must be positive definite.
  double initial_position_sd = kAuto;  ///< m
  double initial_heading_sd = kAuto;   ///< rad
  double initial_velocity_sd = kAuto;  ///< m/s
  double initial_yaw_rate_sd = kAuto;  ///< rad/s
};

template <class V>
void visit_params(V& v, NavigationParams& p) {
  const Range sd = Range::positive().or_auto(), nonneg = Range::nonnegative().or_auto();
  v.choice("filter", p.filter, {"auto", "none", "ekf"},
           "the estimator between sensors and controller (auto: ekf with sensors, none without)");
  v.choice("model", p.model, {"auto", "nominal", "kinematic"},
           "what predicts u, v, r: the nominal model and the input, or constant velocity (auto: "
           "nominal)");
  v.number("horizon", p.horizon, Range::closed(0.0, kMaxSensorLatency).or_auto(), "s",
           "fusion horizon behind now (auto: the largest sensor latency)");
  v.number("gate_probability", p.gate_probability, Range::open(0.0, 1.0), "-",
           "innovation gate: chi-squared probability of a good sample");
  v.number("restart_time", p.restart_time, Range::positive(), "s",
           "a channel rejected without a break this long restarts its states from its sample");
  v.number("actuator_lag", p.actuator_lag, Range::nonnegative(), "s",
           "model nominal: first-order lag from command to force");
  v.number("gnss_sd", p.gnss_sd, sd, "m", "GNSS position noise per axis");
  v.number("heading_sd", p.heading_sd, sd, "rad", "compass noise");
  v.number("velocity_sd", p.velocity_sd, sd, "m/s", "velocity noise per component");
  v.number("yaw_rate_sd", p.yaw_rate_sd, sd, "rad/s", "gyro noise");
  v.number("gyro_bias_sd", p.gyro_bias_sd, nonneg, "rad/s", "initial gyro bias uncertainty");
  v.number("gyro_bias_random_walk", p.gyro_bias_random_walk, nonneg, "rad/s/sqrt(s)",
           "gyro bias random walk");
  v.number("gnss_bias_sd", p.gnss_bias_sd, nonneg, "m", "initial GNSS bias uncertainty per axis");
  v.number("gnss_bias_random_walk", p.gnss_bias_random_walk, nonneg, "m/sqrt(s)",
           "GNSS bias random walk per axis");
  v.number("accel_noise", p.accel_noise, sd, "m/s^2/sqrt(Hz)",
           "white acceleration driving u and v");
  v.number("yaw_accel_noise", p.yaw_accel_noise, sd, "rad/s^2/sqrt(Hz)",
           "white angular acceleration driving r");
  v.number("disturbance_walk", p.disturbance_walk, nonneg, "m/s^2/sqrt(s)",
           "model nominal: random walk of the unmodelled surge and sway accelerations");
  v.number("yaw_disturbance_walk", p.yaw_disturbance_walk, nonneg, "rad/s^2/sqrt(s)",
           "model nominal: random walk of the unmodelled yaw acceleration");
  v.number("initial_disturbance_sd", p.initial_disturbance_sd, sd, "m/s^2",
           "model nominal: initial uncertainty of the unmodelled surge and sway accelerations");
  v.number("initial_yaw_disturbance_sd", p.initial_yaw_disturbance_sd, sd, "rad/s^2",
           "model nominal: initial uncertainty of the unmodelled yaw acceleration");
  v.number("initial_position_sd", p.initial_position_sd, sd, "m", "initial position uncertainty");
  v.number("initial_heading_sd", p.initial_heading_sd, sd, "rad", "initial heading uncertainty");
  v.number("initial_velocity_sd", p.initial_velocity_sd, sd, "m/s", "initial velocity uncertainty");
  v.number("initial_yaw_rate_sd", p.initial_yaw_rate_sd, sd, "rad/s",
           "initial yaw-rate uncertainty");
}

/// What predicts the velocity states between measurements.
enum class NavigationModel {
  kinematic,  // u, v, r constant over a period, driven by white acceleration noise
  nominal,    // the nominal model's accelerations (eq. 5) and the commanded input, plus noise
};

/// The filter's resolved settings: every value a number.
struct NavigationSettings {
  bool enabled = false;                                ///< whether the filter runs
  NavigationModel model = NavigationModel::kinematic;  ///< what predicts the velocity states
  double control_period = 0.01;                        ///< h (s): one prediction per period
  long horizon_periods = 0;                            ///< fusion horizon, in control periods
  double gate_probability = 0.999;  ///< probability the innovation gate keeps a consistent sample
  double restart_time = 5.0;  ///< rejections of a channel for this long (s) restart its states
  double actuator_lag =
      0.0;  ///< time constant of the actuators' lag the nominal model takes the input through (s)
  double gnss_sd = 0.0;                ///< GNSS position noise per axis (m)
  double heading_sd = 0.0;             ///< heading noise (rad)
  double velocity_sd = 0.0;            ///< velocity noise per component (m/s)
  double yaw_rate_sd = 0.0;            ///< yaw-rate noise (rad/s)
  bool gyro_bias = false;              ///< the gyro bias state on
  bool gnss_bias = false;              ///< the GNSS bias states on
  double gyro_bias_sd = 0.0;           ///< initial gyro bias uncertainty (rad/s)
  double gyro_bias_random_walk = 0.0;  ///< gyro bias random walk (rad/s/sqrt(s))
  double gnss_bias_sd = 0.0;           ///< initial GNSS bias uncertainty (m)
  double gnss_bias_random_walk = 0.0;  ///< GNSS bias random walk (m/sqrt(s))
  double accel_noise = 0.0;            ///< surge and sway acceleration noise (m/s^2/sqrt(Hz))
  double yaw_accel_noise = 0.0;        ///< yaw acceleration noise (rad/s^2/sqrt(Hz))
  bool disturbance = false;            ///< the d states on (model nominal, a walk > 0)
  double disturbance_walk = 0.0;  ///< random walk of the unmodelled surge and sway accelerations
  double yaw_disturbance_walk = 0.0;  ///< random walk of the unmodelled yaw acceleration
  double initial_disturbance_sd =
      0.0;  ///< initial uncertainty of the unmodelled surge and sway accelerations (m/s^2)
  double initial_yaw_disturbance_sd =
      0.0;  ///< initial uncertainty of the unmodelled yaw acceleration (rad/s^2)
  double initial_position_sd = 0.0;  ///< initial position uncertainty (m)
  double initial_heading_sd = 0.0;   ///< initial heading uncertainty (rad)
  double initial_velocity_sd = 0.0;  ///< initial velocity uncertainty (m/s)
  double initial_yaw_rate_sd = 0.0;  ///< initial yaw-rate uncertainty (rad/s)
  VesselParams nominal;              ///< for NavigationModel::nominal
};

/// The smallest measurement noise the filter assumes for a channel that is perfect (noise 0):
/// m, rad, m/s, rad/s. A Kalman gain of exactly 1 would make the covariance singular.
inline constexpr double kNavigationFloorPosition = 1e-3;
inline constexpr double kNavigationFloorHeading = 1e-4;
inline constexpr double kNavigationFloorVelocity = 1e-3;
inline constexpr double kNavigationFloorYawRate = 1e-4;

/// The `auto` process noise (docs/navigation.md, "Process noise"), as fractions of the largest
/// acceleration the actuators give, a = max |tau| / m (surge: m11, yaw: m33): the white
/// acceleration per sqrt(Hz) of each model, the random walk of the unmodelled accelerations per
/// sqrt(s) (surge and sway; yaw) and their initial uncertainty.
inline constexpr double kNavigationKinematicNoise = 0.1;
/// The nominal model's white yaw acceleration for thrusters with dynamics of their own (the
/// Otter's propellers), as a fraction of a: the kinematic model's, the gyro carrying r.
inline constexpr double kNavigationThrusterYawNoise = kNavigationKinematicNoise;
inline constexpr double kNavigationNominalNoise = 0.002;
inline constexpr double kNavigationWalk = 0.01;
inline constexpr double kNavigationYawWalk = 0.04;
inline constexpr double kNavigationDisturbanceSd = 0.1;

/// Largest fusion horizon in control periods: for every period of it the filter keeps the
/// samples waiting in its four channels, the input and the output state
/// (kNavigationBytesPerHorizonPeriod, 208 MB in all), allocated when it is built. A 60 s horizon
/// needs control_period >= 6e-5 s.
inline constexpr double kMaxNavigationHorizonPeriods = 1e6;
/// Bytes the filter allocates per period of its horizon (checked where it allocates them).
inline constexpr double kNavigationBytesPerHorizonPeriod = 208;

/// True when the filter runs: `filter: ekf`, or `auto` with the sensor model on.
bool navigation_enabled(const NavigationParams& p, const SensorConfig& sensors);

/// Resolves every `auto` of `p` (docs/navigation.md): noise from `sensors`, process noise from
/// the nominal model and its limits, the horizon from the largest latency, the yaw process
/// noise from whether the force the actuators produce is the command (`command_is_force`: false
/// for thrusters with dynamics of their own, whose force lags the command). Throws
/// std::invalid_argument naming the key when a resolved value is out of its range (a horizon
/// shorter than the largest latency, or one of more than kMaxNavigationHorizonPeriods).
NavigationSettings resolve_navigation(const NavigationParams& p, const SensorConfig& sensors,
                                      const VesselParams& nominal, const ActuatorLimits& limits,
                                      double control_period, bool command_is_force = true);

/// "" or the first problem of resolved settings (a value out of range), naming its key.
std::string navigation_settings_problem(const NavigationSettings& s);

}  // namespace coxswain
