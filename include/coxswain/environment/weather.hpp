#pragma once
// The weather a vessel meets (docs/model.md, "Weather"): the wind and the waves together, as
// the closed loop evaluates them once per control period, and the named weather presets
// (`environment.weather`), Beaufort forces with the fully developed Pierson-Moskowitz sea of
// their wind, scaled to the vessel's length by Froude similarity.
#include <optional>
#include <string_view>
#include <vector>

#include "coxswain/core/types.hpp"
#include "coxswain/environment/waves.hpp"
#include "coxswain/environment/wind.hpp"

namespace coxswain {

/// A named weather: a Beaufort force's mean wind at 10 m and the sea it raises.
struct WeatherPreset {
  std::string_view name;       ///< `environment.weather`
  int beaufort = 0;            ///< Beaufort force
  double wind10 = 0.0;         ///< mean wind at 10 m (m/s): the middle of the force's range
  std::string_view sea_state;  ///< WMO sea-state name of the raised sea
};
const std::vector<WeatherPreset>& weather_presets();
std::optional<WeatherPreset> find_weather_preset(std::string_view name);

/// The length from which a vessel meets a preset's weather at full scale (m); a shorter one
/// meets it Froude-scaled by s = L / kWeatherReferenceLength (docs/model.md, "Weather").
inline constexpr double kWeatherReferenceLength = 5.0;

/// A preset's wind and sea for a vessel of overall length `length` (m, > 0) whose above-water
/// area's centroid stands `height` m above the waterline (0: taken at 10 m):
///   s = min(1, L / 5 m); U10' = sqrt(s) U10; the speed at the vessel U = U10' (z / 10)^(1/7)
///   (the 1/7 power law); gusts sigma = 0.1 U, T = 10 s sqrt(s); the fully developed
///   Pierson-Moskowitz sea of U10' (Hs = 0.21 U20^2 / g, w_p = 0.877 g / U20, U20 = U10'
///   (2)^(1/7): Pierson & Moskowitz 1964 as MSS's waveSpectrum.m states it), from the wind's
///   direction. Froude similarity keeps T_p / sqrt(H_s) (4.99) as it is.
struct Weather {
  WindSpec wind;       ///< the wind at the vessel
  WaveSpec waves;      ///< the sea (spectrum pierson-moskowitz)
  double scale = 1.0;  ///< s
};
Weather weather_for(const WeatherPreset& p, double length, double height);

/// The largest mean load on each axis (|X|, |Y|, |N|: N, N, N m) that the mean wind (its gusts
/// left out) and the sea's mean drift put on a vessel going ahead at u over ground (m/s, v = r
/// = 0), over every heading psi (one-degree steps): the wind's load at the relative velocity of
/// (u, 0) in the air of the wind's speed and direction (wind_load_on()), plus the time mean of
/// Newman's drift of the sea's realization (make_sea(), seeded), per face
/// sum_{cos b_i > 0} a_i^2 T_i cos^2 b_i - sum_{cos b_i < 0} ... (sin and L_wl in sway), b_i =
/// chi_i - psi. Zero without wind and waves; `load` must describe the vessel when the wind is
/// active, `hull` when the waves are (docs/field.md, "Feasibility").
BodyForce mean_weather_load_bound(const WindSpec& wind, const WindLoad& load, const WaveSpec& waves,
                                  const WaveHull& hull, double u);

/// The wind and waves of one run at the vessel. Refreshed every `stride()` control periods
/// (a refresh interval of at most 0.1 s, a twentieth of the sea's shortest component period and
/// of the gusts' correlation time: at least one period): the gusts and the sea are advanced by
/// their exact discretizations over the interval, the wind's load and the waves' drift
/// evaluated from the state then and held until the next refresh, and the first-order motion
/// carried between refreshes by its rates. Inactive (and free) when there is neither.
class WeatherAtVessel {
 public:
  WeatherAtVessel() = default;
  /// `load` must describe the vessel when the wind is active, `hull` when the waves are; h is
  /// the control period, s0 the state at t = 0.
  WeatherAtVessel(const WindSpec& wind, const WindLoad& load, const WaveSpec& waves,
                  const WaveHull& hull, double h, const VesselState& s0);
  /// Wind or waves (a default-constructed one has neither).
  bool active() const { return wind_on_ || waves_on_; }
  /// The wind is on.
  bool wind() const { return wind_on_; }
  /// The waves are on.
  bool waves() const { return waves_on_; }
  /// Control periods per refresh.
  int stride() const { return stride_; }
  /// At the start of control period k (k = 0, 1, 2, ..., each once, in turn) with the vessel's
  /// slow state s: refreshes what is held when k is a multiple of stride() (period 0's at
  /// construction).
  void update(long k, const VesselState& s) {
    (void)k;  // counted here: no division per period
    if (count_ == stride_) {
      count_ = 0;
      refresh(++refreshes_, s);
    }
    since_ = static_cast<double>(count_++) * h_;
  }
  /// The wind's load held over this period.
  const BodyForce& wind_load() const { return wind_load_; }
  /// The waves' slowly varying drift held over this period.
  const BodyForce& drift() const { return drift_; }
  /// The first-order wave motion now, its velocity in body axes (u, v as vx, vy).
  WaveMotion motion() const {
    WaveMotion m = motion_;
    m.x += since_ * motion_.vx_ned;
    m.y += since_ * motion_.vy_ned;
    m.psi += since_ * motion_.r;
    return m;
  }
  /// The wind speed over this period.
  double wind_speed() const { return process_.speed(); }

 private:
  struct HeldMotion : WaveMotion {
    double vx_ned = 0.0, vy_ned = 0.0;  // the NED rates the position is carried by
  };
  void refresh(long j, const VesselState& s);
  bool wind_on_ = false, waves_on_ = false;
  int stride_ = 1, count_ = 0;  // periods per refresh; periods since the last refresh
  long refreshes_ = 0;
  double h_ = 0.0, since_ = 0.0;
  WindLoad load_;
  WindProcess process_;
  SeaAtVessel sea_;
  BodyForce wind_load_, drift_;
  HeldMotion motion_;
};

}  // namespace coxswain
