#include "coxswain/navigation/navigation_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace coxswain {
namespace {

constexpr double kLatencyTolerance = 1e-9;  // as the sensor channels round latency / h

/// Delay of a latency in control periods, as SensorChannel counts it: ceil(latency / h). A
/// double: absurd inputs may give more periods than a long holds.
double periods_of(double latency, double h) {
  return std::max(0.0, std::ceil(latency / h - kLatencyTolerance));
}

double or_auto(double user, double rule) {
  return is_auto(user) ? rule : user;
}

double largest_latency(const SensorConfig& s) {
  if (!s.enabled) return 0.0;
  return std::max({s.gnss.latency, s.heading.latency, s.velocity.latency, s.yaw_rate.latency});
}

}  // namespace

bool navigation_enabled(const NavigationParams& p, const SensorConfig& sensors) {
  if (p.filter == "ekf") return true;
  if (p.filter == "none") return false;
  return sensors.enabled;
}

NavigationSettings resolve_navigation(const NavigationParams& p, const SensorConfig& sensors,
                                      const VesselParams& nominal, const ActuatorLimits& limits,
                                      double h, bool command_is_force) {
  NavigationSettings s;
  s.enabled = navigation_enabled(p, sensors);
  const bool nominal_model = p.model != "kinematic";  // auto: nominal
  s.model = nominal_model ? NavigationModel::nominal : NavigationModel::kinematic;
  s.control_period = h;
  s.nominal = nominal;
  s.gate_probability = p.gate_probability;
  s.restart_time = p.restart_time;
  // A sensor model that is off is the truth: every channel perfect.
  const SensorConfig none;
  const SensorConfig& c = sensors.enabled ? sensors : none;

  const double latency = largest_latency(c);
  const double horizon = or_auto(p.horizon, latency);
  if (!(horizon >= 0.0 && horizon <= kMaxSensorLatency)) {
    char msg[120];
    std::snprintf(msg, sizeof msg, "horizon = %g s, expected a number in [0, %g] s", horizon,
                  kMaxSensorLatency);
    throw std::invalid_argument(msg);
  }
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("control_period must be a finite number > 0");
  const double periods = periods_of(horizon, h);
  if (!(periods <= kMaxNavigationHorizonPeriods)) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "horizon = %g s%s at control_period %.4g s is %.4g periods; at most %.0f are "
                  "supported (a history of %.0f MB): a longer control_period or a shorter horizon",
                  horizon, is_auto(p.horizon) ? " (auto: the largest sensor latency)" : "", h,
                  periods, kMaxNavigationHorizonPeriods,
                  kMaxNavigationHorizonPeriods * kNavigationBytesPerHorizonPeriod / 1e6);
    throw std::invalid_argument(msg);
  }
  if (periods < periods_of(latency, h)) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "horizon = %g s is shorter than the largest sensor latency, %g s: such samples "
                  "could not be fused at the time they were taken",
                  horizon, latency);
    throw std::invalid_argument(msg);
  }
  s.horizon_periods = static_cast<long>(periods);

  s.gnss_sd = or_auto(p.gnss_sd, std::max(c.gnss.noise_sd, kNavigationFloorPosition));
  s.heading_sd = or_auto(p.heading_sd, std::max(c.heading.noise_sd, kNavigationFloorHeading));
  s.velocity_sd = or_auto(p.velocity_sd, std::max(c.velocity.noise_sd, kNavigationFloorVelocity));
  s.yaw_rate_sd = or_auto(p.yaw_rate_sd, std::max(c.yaw_rate.noise_sd, kNavigationFloorYawRate));

  // Biases: the configured constant's size as the initial uncertainty (the filter knows how
  // large the error can be, not its value), the configured walk as the walk.
  s.gyro_bias_sd = or_auto(p.gyro_bias_sd, std::abs(c.yaw_rate.bias[0]));
  s.gyro_bias_random_walk = or_auto(p.gyro_bias_random_walk, c.yaw_rate.bias_random_walk);
  s.gyro_bias = s.gyro_bias_sd > 0.0 || s.gyro_bias_random_walk > 0.0;
  s.gnss_bias_sd =
      or_auto(p.gnss_bias_sd, std::max(std::abs(c.gnss.bias[0]), std::abs(c.gnss.bias[1])));
  s.gnss_bias_random_walk = or_auto(p.gnss_bias_random_walk, c.gnss.bias_random_walk);
  s.gnss_bias = s.gnss_bias_sd > 0.0 || s.gnss_bias_random_walk > 0.0;

  // Process noise (docs/navigation.md, "Process noise"): fractions of the largest accelerations
  // the actuators give.
  const double a_u = std::max(std::abs(limits.tau_u_min), std::abs(limits.tau_u_max)) / nominal.m11;
  const double a_r = std::max(std::abs(limits.tau_r_min), std::abs(limits.tau_r_max)) / nominal.m33;
  const bool model = s.model == NavigationModel::nominal;
  const double white = model ? kNavigationNominalNoise : kNavigationKinematicNoise;
  s.accel_noise = or_auto(p.accel_noise, white * a_u);
  // Thrusters with dynamics of their own: the force lags the command and goes with n |n|, so the
  // model's yaw acceleration is no better than the gyro; its white noise is the kinematic
  // model's, and the gyro carries r (docs/decisions/2026-12-25-otter-navigation-model.md).
  const double yaw_white = model && !command_is_force ? kNavigationThrusterYawNoise : white;
  s.yaw_accel_noise = or_auto(p.yaw_accel_noise, yaw_white * a_r);
  s.disturbance_walk = model ? or_auto(p.disturbance_walk, kNavigationWalk * a_u) : 0.0;
  s.yaw_disturbance_walk = model ? or_auto(p.yaw_disturbance_walk, kNavigationYawWalk * a_r) : 0.0;
  s.disturbance = s.disturbance_walk > 0.0 || s.yaw_disturbance_walk > 0.0;
  s.initial_disturbance_sd = or_auto(p.initial_disturbance_sd, kNavigationDisturbanceSd * a_u);
  s.initial_yaw_disturbance_sd =
      or_auto(p.initial_yaw_disturbance_sd, kNavigationDisturbanceSd * a_r);
  s.actuator_lag = model ? p.actuator_lag : 0.0;

  s.initial_position_sd = or_auto(p.initial_position_sd, s.gnss_sd);
  s.initial_heading_sd = or_auto(p.initial_heading_sd, s.heading_sd);
  s.initial_velocity_sd = or_auto(p.initial_velocity_sd, s.velocity_sd);
  s.initial_yaw_rate_sd = or_auto(p.initial_yaw_rate_sd, s.yaw_rate_sd);
  const std::string problem = navigation_settings_problem(s);
  if (!problem.empty()) throw std::invalid_argument(problem);
  return s;
}

std::string navigation_settings_problem(const NavigationSettings& s) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  const auto nonnegative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!positive(s.control_period)) return "control_period must be a finite number > 0";
  if (!(s.gate_probability > 0.0 && s.gate_probability < 1.0))
    return "gate_probability must be in (0, 1)";
  if (!(s.restart_time > 0.0) || !std::isfinite(s.restart_time))
    return "restart_time must be a finite number > 0";
  if (!(s.actuator_lag >= 0.0) || !std::isfinite(s.actuator_lag))
    return "actuator_lag must be a finite number >= 0";
  if (s.horizon_periods < 0 ||
      static_cast<double>(s.horizon_periods) * s.control_period > kMaxSensorLatency + 1e-9)
    return "horizon must be in [0, 60] s";
  if (static_cast<double>(s.horizon_periods) > kMaxNavigationHorizonPeriods)
    return "horizon must be at most 1e6 control periods";
  const std::pair<const char*, double> sds[] = {
      {"gnss_sd", s.gnss_sd},
      {"heading_sd", s.heading_sd},
      {"velocity_sd", s.velocity_sd},
      {"yaw_rate_sd", s.yaw_rate_sd},
      {"accel_noise", s.accel_noise},
      {"yaw_accel_noise", s.yaw_accel_noise},
      {"initial_position_sd", s.initial_position_sd},
      {"initial_heading_sd", s.initial_heading_sd},
      {"initial_velocity_sd", s.initial_velocity_sd},
      {"initial_yaw_rate_sd", s.initial_yaw_rate_sd},
      {"initial_disturbance_sd", s.initial_disturbance_sd},
      {"initial_yaw_disturbance_sd", s.initial_yaw_disturbance_sd}};
  for (const auto& [key, v] : sds)
    if (!positive(v))
      return std::string(key) +
             " must be a finite number > 0 (a noise, or the initial covariance, which must be "
             "positive definite)";
  const std::pair<const char*, double> biases[] = {
      {"gyro_bias_sd", s.gyro_bias_sd},         {"gyro_bias_random_walk", s.gyro_bias_random_walk},
      {"gnss_bias_sd", s.gnss_bias_sd},         {"gnss_bias_random_walk", s.gnss_bias_random_walk},
      {"disturbance_walk", s.disturbance_walk}, {"yaw_disturbance_walk", s.yaw_disturbance_walk}};
  for (const auto& [key, v] : biases)
    if (!nonnegative(v)) return std::string(key) + " must be a finite number >= 0";
  if (s.model == NavigationModel::nominal) {
    const VesselParams& n = s.nominal;
    for (double x : {n.m11, n.m22, n.m33, n.d11, n.d22, n.d33})
      if (!positive(x)) return "model: nominal needs a nominal model with positive terms";
  }
  return "";
}

}  // namespace coxswain
