#include "coxswain/environment/weather.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "coxswain/core/math.hpp"

namespace coxswain {

const std::vector<WeatherPreset>& weather_presets() {
  // Beaufort forces with the middle of each force's wind range at 10 m (WMO's Beaufort scale:
  // 0 calm < 0.3 m/s, 3 gentle breeze 3.4-5.4, 5 fresh breeze 8.0-10.7, 6 strong breeze
  // 10.8-13.8 m/s); the sea-state names are those of the WMO code for the H_s the fully
  // developed sea of that wind has (weather_for()).
  static const std::vector<WeatherPreset> presets = {
      {"calm", 0, 0.0, "calm (glassy)"},
      {"breeze", 3, 4.4, "smooth to slight"},
      {"fresh", 5, 9.35, "moderate"},
      {"rough", 6, 12.3, "rough"},
  };
  return presets;
}

std::optional<WeatherPreset> find_weather_preset(std::string_view name) {
  for (const auto& p : weather_presets())
    if (p.name == name) return p;
  return std::nullopt;
}

Weather weather_for(const WeatherPreset& p, double length, double height) {
  Weather w;
  w.scale = std::min(1.0, length / kWeatherReferenceLength);
  const double root = std::sqrt(w.scale);
  const double u10 = p.wind10 * root;  // Froude: speeds as the square root of lengths
  if (u10 <= 0.0) return w;
  const double z = height > 0.0 ? height : 10.0;
  w.wind.speed = u10 * std::pow(z / 10.0, 1.0 / 7.0);
  w.wind.gusts.std = 0.1 * w.wind.speed;
  w.wind.gusts.time_constant = 10.0 * root;
  const double u20 = u10 * std::pow(2.0, 1.0 / 7.0);
  w.waves.spectrum = "pierson-moskowitz";
  w.waves.hs = 0.21 * u20 * u20 / kWaveGravity;
  w.waves.tp = 2.0 * kPi / (0.877 * kWaveGravity / u20);
  return w;
}

BodyForce mean_weather_load_bound(const WindSpec& wind, const WindLoad& load, const WaveSpec& waves,
                                  const WaveHull& hull, double u) {
  BodyForce bound;
  if (!wind.active() && !waves.active()) return bound;
  const AirVelocity air = air_velocity(wind.speed, wind.direction);
  // Per wave component: a_i^2 T_i of each face at full incidence (the mean of Newman's F) and
  // the direction it travels towards.
  Sea sea;
  if (waves.active() && hull.known()) sea = make_sea(waves);
  const double half_rho_g = 0.5 * kSeaWaterDensity * kWaveGravity;
  std::array<double, Sea::kMaxComponents> tx{}, ty{};
  for (int i = 0; i < sea.count; ++i) {
    const WaveComponent& w = sea.c[static_cast<std::size_t>(i)];
    const double aa = w.amplitude * w.amplitude * half_rho_g * barrier_reflection(w.k * hull.draft);
    tx[static_cast<std::size_t>(i)] = aa * hull.waterline_beam;
    ty[static_cast<std::size_t>(i)] = aa * hull.waterline_length;
  }
  for (int deg = 0; deg < 360; ++deg) {
    const double psi = deg * kPi / 180.0, c = std::cos(psi), s = std::sin(psi);
    BodyForce f;
    if (wind.speed > 0.0) f = wind_load_on(load, air, u, 0.0, c, s);
    for (int i = 0; i < sea.count; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const double cb = std::cos(sea.c[j].towards - psi), sb = std::sin(sea.c[j].towards - psi);
      f.u += tx[j] * cb * std::abs(cb);
      f.v += ty[j] * sb * std::abs(sb);
    }
    bound.u = std::max(bound.u, std::abs(f.u));
    bound.v = std::max(bound.v, std::abs(f.v));
    bound.r = std::max(bound.r, std::abs(f.r));
  }
  return bound;
}

WeatherAtVessel::WeatherAtVessel(const WindSpec& wind, const WindLoad& load, const WaveSpec& waves,
                                 const WaveHull& hull, double h, const VesselState& s0)
    : wind_on_(wind.active()), waves_on_(waves.active()), h_(h), load_(load) {
  if (!wind_on_ && !waves_on_) return;
  // The refresh interval: at most 0.1 s, a twentieth of the shortest wave component's period
  // and of the gusts' correlation time.
  double interval = 0.1;
  Sea sea;
  if (waves_on_) {
    sea = make_sea(waves);
    double w_max = 0.0;
    for (int i = 0; i < sea.count; ++i)
      w_max = std::max(w_max, sea.c[static_cast<std::size_t>(i)].omega);
    if (w_max > 0.0) interval = std::min(interval, 2.0 * kPi / w_max / 20.0);
  }
  if (wind_on_ && wind.gusts.active())
    interval = std::min(interval, wind.gusts.time_constant / 20.0);
  stride_ = std::max(1, static_cast<int>(std::floor(interval / h + 1e-9)));
  const double step = stride_ * h;
  if (wind_on_) process_ = WindProcess(wind, step);
  if (waves_on_) sea_ = SeaAtVessel(sea, hull, step, s0.x, s0.y);
  refresh(0, s0);
}

void WeatherAtVessel::refresh(long j, const VesselState& s) {
  if (j > 0) {
    if (wind_on_) process_.advance();
    if (waves_on_) sea_.advance(j, s.x, s.y);
  }
  const double c = std::cos(s.psi), sn = std::sin(s.psi);
  if (wind_on_) wind_load_ = wind_load_on(load_, process_.air(), s.u, s.v, c, sn);
  if (waves_on_) {
    drift_ = sea_.drift(c, sn);
    const WaveMotion m = sea_.motion(c, sn);
    static_cast<WaveMotion&>(motion_) = m;
    motion_.vx_ned = m.vx;
    motion_.vy_ned = m.vy;
    motion_.vx = m.vx * c + m.vy * sn;  // body axes
    motion_.vy = -m.vx * sn + m.vy * c;
  }
}

}  // namespace coxswain
