#include "coxswain/sensor/sensor_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coxswain {

bool SensorChannelConfig::perfect() const {
  return rate == 0.0 && latency == 0.0 && noise_sd == 0.0 && bias[0] == 0.0 && bias[1] == 0.0 &&
         bias_random_walk == 0.0 && dropout_probability == 0.0 && outage_count == 0;
}

bool SensorChannelConfig::add_outage(double start, double end) {
  if (outage_count == kMaxOutages) return false;
  outages[outage_count++] = {start, end};
  return true;
}

std::string sensor_delay_line_problem(const SensorChannelConfig& c, double h) {
  const double n = sensor_samples_in_flight(c, h);
  if (n <= kMaxSensorSamplesInFlight) return "";
  char b[320];
  std::snprintf(b, sizeof b,
                "a latency of %.4g s at control_period %.4g s keeps up to %.4g samples in flight; "
                "at most %.0f are supported (a delay line of 24 MB): a longer control_period, a "
                "lower rate or a shorter latency",
                c.latency, h, n, kMaxSensorSamplesInFlight);
  return b;
}

double sensor_samples_in_flight(const SensorChannelConfig& c, double h) {
  // latency / h that should be an integer may come out a few ulps above it: forgiven
  const double delay = std::max(0.0, std::ceil(c.latency / h - 1e-9));
  const double gap = c.rate > 0.0 ? std::floor(std::max(1.0, 1.0 / (c.rate * h))) : 1.0;
  return std::floor(delay / gap) + 2.0;
}

std::string sensor_channel_problem(const SensorChannelConfig& c, const std::string& name,
                                   double h) {
  const auto finite_nonnegative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!(h > 0.0) || !std::isfinite(h)) return "control_period must be a finite number > 0";
  if (!(c.rate == 0.0 || sensor_rate_allowed(c.rate, h)) || !std::isfinite(c.rate))
    return name + ".rate must be 0 (every control period) or in (0, 1/control_period] Hz";
  if (!finite_nonnegative(c.latency) || c.latency > kMaxSensorLatency)
    return name + ".latency must be in [0, 60] s";
  if (!(sensor_samples_in_flight(c, h) <= kMaxSensorSamplesInFlight))
    return name + ".latency: " + sensor_delay_line_problem(c, h);
  if (!finite_nonnegative(c.noise_sd)) return name + ".noise_sd must be a finite number >= 0";
  if (!std::isfinite(c.bias[0]) || !std::isfinite(c.bias[1])) return name + ".bias must be finite";
  if (!finite_nonnegative(c.bias_random_walk))
    return name + ".bias_random_walk must be a finite number >= 0";
  if (!(c.dropout_probability >= 0.0 && c.dropout_probability <= 1.0))
    return name + ".dropout_probability must be in [0, 1]";
  if (c.outage_count > SensorChannelConfig::kMaxOutages) return name + ".outages: too many";
  for (std::size_t i = 0; i < c.outage_count; ++i) {
    const SensorOutage& o = c.outages[i];
    if (!(std::isfinite(o.start) && std::isfinite(o.end) && o.start >= 0.0 && o.start < o.end))
      return name + ".outages." + std::to_string(i) + " must be [start, end] with 0 <= start < end";
  }
  return "";
}

std::string sensor_config_problem(const SensorConfig& c, double control_period) {
  for (const auto& [channel, name] :
       {std::pair{&c.gnss, "gnss"}, std::pair{&c.heading, "heading"},
        std::pair{&c.velocity, "velocity"}, std::pair{&c.yaw_rate, "yaw_rate"}}) {
    std::string p = sensor_channel_problem(*channel, name, control_period);
    if (!p.empty()) return p;
  }
  return "";
}

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

/// A GNSS compass (two-antenna receiver giving position and heading) with a rate gyro: the sensor
/// set of a small survey USV. Sources and choices in docs/model.md ("Sensor presets").
SensorConfig gnss_compass() {
  SensorConfig c;
  c.enabled = true;
  c.gnss.rate = 5.0;
  c.gnss.latency = 0.1;
  c.gnss.noise_sd = 1.0;  // 2.5 m 95 % horizontal (autonomous) = 1.02 m per axis
  c.gnss.dropout_probability = 0.01;
  c.heading.rate = 10.0;
  c.heading.latency = 0.1;
  c.heading.noise_sd = 0.75 * kDegree;  // 0.75 deg rms
  c.velocity.rate = 5.0;
  c.velocity.latency = 0.1;
  c.velocity.noise_sd = 0.05;  // GNSS Doppler velocity
  c.velocity.dropout_probability = 0.01;
  c.yaw_rate.noise_sd = 0.005;  // rate-gyro white noise, sampled at least as fast as the loop
  return c;
}

/// The same with an RTK receiver: 2 cm per axis.
SensorConfig rtk_gnss_compass() {
  SensorConfig c = gnss_compass();
  c.gnss.noise_sd = 0.02;  // an RTK rover is typically within 2 cm of its base's frame
  return c;
}

/// An optical motion-capture system of a model basin (infrared cameras tracking reflective
/// markers on the hull): position and heading from the tracked rigid body, their rates from its
/// successive poses. Sources and choices in docs/model.md ("Sensor presets").
SensorConfig motion_capture() {
  SensorConfig c;
  c.enabled = true;
  for (SensorChannelConfig* ch : {&c.gnss, &c.heading, &c.velocity, &c.yaw_rate}) {
    ch->rate = 100.0;    // frames per second: our choice, a usual camera rate
    ch->latency = 0.01;  // one frame from exposure to the controller: our choice
  }
  c.gnss.noise_sd = 0.002;             // the dynamic error bound cited: 2 mm per axis
  c.heading.noise_sd = 0.2 * kDegree;  // sqrt(2) 2 mm over markers 0.8 m apart: 0.0035 rad
  c.velocity.noise_sd = 0.01;          // positions differenced over 0.3 s: sqrt(2) 2 mm / 0.3 s
  c.yaw_rate.noise_sd = 0.015;         // headings differenced over 0.3 s: sqrt(2) 0.0035 / 0.3
  return c;
}

/// The same with markers hidden from the cameras: 5 % of the frames lost on every channel.
SensorConfig motion_capture_dropouts() {
  SensorConfig c = motion_capture();
  for (SensorChannelConfig* ch : {&c.gnss, &c.heading, &c.velocity, &c.yaw_rate})
    ch->dropout_probability = 0.05;
  return c;
}

SensorConfig perfect_enabled() {
  SensorConfig c;
  c.enabled = true;
  return c;
}

}  // namespace

const std::vector<SensorPreset>& sensor_presets() {
  static const std::vector<SensorPreset> presets = {
      {"perfect", "every channel the truth at every control period (sensor columns recorded)",
       perfect_enabled()},
      {"gnss-compass",
       "GNSS compass at 5 Hz (1 m per axis, 0.1 s latency, 1 % dropouts), heading 0.75 deg rms "
       "at 10 Hz, Doppler velocity 0.05 m/s at 5 Hz, rate gyro 0.005 rad/s every control period",
       gnss_compass()},
      {"rtk-gnss-compass", "gnss-compass with an RTK position fix: 0.02 m per axis",
       rtk_gnss_compass()},
      {"motion-capture",
       "optical motion capture of a model basin at 100 Hz, 0.01 s latency: position 2 mm per "
       "axis, heading 0.2 deg, velocity 0.01 m/s, yaw rate 0.015 rad/s",
       motion_capture()},
      {"motion-capture-dropouts", "motion-capture with 5 % of the frames lost on every channel",
       motion_capture_dropouts()},
  };
  return presets;
}

std::optional<SensorPreset> find_sensor_preset(std::string_view name) {
  const auto& all = sensor_presets();
  auto it = std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.name == name; });
  if (it == all.end()) return std::nullopt;
  return *it;
}

}  // namespace coxswain
