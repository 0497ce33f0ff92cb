#pragma once
// Wind (docs/model.md, "Wind"): a mean wind of given speed and direction with gusts, and the
// loads it puts on a vessel in surge, sway and yaw (Fossen 2021, Handbook of Marine Craft
// Hydrodynamics and Motion Control, 2nd ed., sec. 10.1):
//
//   u_rw = u - u_w,  v_rw = v - v_w,  V_rw = sqrt(u_rw^2 + v_rw^2)    (the vessel relative to the
//   air) [u_w, v_w] = R(psi)^T V_w [-cos beta_w, -sin beta_w]           (beta_w: where it blows
//   FROM) X = q A_F C_X(gamma),  Y = q A_L C_Y(gamma),  N = q A_L L C_N(gamma),  q = rho_a V_rw^2 /
//   2
//
// with cos gamma = u_rw / V_rw and sin gamma = -v_rw / V_rw (Fossen's gamma_rw = -atan2(v_rw,
// u_rw): 0 for a head wind, positive for a wind from port). Two coefficient models:
//   areas:        C_X = -c_x cos gamma, C_Y = c_y sin gamma, C_N = c_n sin 2 gamma (Fossen 2021,
//                 sec. 10.1.1), i.e. X = -rho_a c_x A_F V_rw u_rw / 2, Y = -rho_a c_y A_L V_rw
//                 v_rw / 2, N = -rho_a c_n A_L L u_rw v_rw: no angle is needed, only V_rw;
//   blendermann:  Blendermann (1994), Parameter identification of wind loads on ships, J. Wind
//                 Eng. Ind. Aerodyn. 51, 339-351, with his coefficients per ship type (the table
//                 Fossen 2021, sec. 10.1.2 reproduces).
// The gusts are a first-order Gauss-Markov deviation of the speed (docs/model.md says why).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coxswain/core/params.hpp"
#include "coxswain/core/random.hpp"
#include "coxswain/core/types.hpp"

namespace coxswain {

/// Density of air (kg/m^3): the ISA sea-level value at 15 degrees C.
inline constexpr double kAirDensity = 1.225;

/// The gusts: a first-order Gauss-Markov deviation g' = -g / T + w of the wind speed with
/// stationary standard deviation `std` (docs/model.md, "Wind").
struct WindGusts {
  double std = 0.0;            ///< stationary standard deviation of the speed (m/s); 0: none
  double time_constant = 0.0;  ///< correlation time T (s); needed when std > 0
  std::uint64_t seed = 1;      ///< seed of the gusts' noise
  /// Whether there are gusts.
  bool active() const { return std > 0.0; }
};

/// The scenario keys of the gusts (environment.wind.gusts.<key>).
template <class V>
void visit_params(V& v, WindGusts& g) {
  v.number("std", g.std, Range::nonnegative(), "m/s",
           "stationary standard deviation of the wind speed (0: no gusts)");
  v.number("time_constant", g.time_constant, Range::nonnegative(), "s",
           "correlation time T of the first-order Gauss-Markov gust (> 0 when std > 0)");
  v.unsigned64("seed", g.seed, "seed of the gusts' noise");
}

/// A wind: its mean speed at the vessel, the direction it blows from and its gusts.
struct WindSpec {
  double speed = 0.0;      ///< mean speed (m/s) at the height of the vessel's above-water area
  double direction = 0.0;  ///< direction it blows FROM (rad, from north, clockwise: meteorology)
  WindGusts gusts;         ///< the gusts
  /// Whether there is any wind.
  bool active() const { return speed > 0.0 || gusts.active(); }
};

/// The scenario keys of the mean wind (environment.wind.<key>; the gusts under `gusts`).
template <class V>
void visit_params(V& v, WindSpec& w) {
  v.number("speed", w.speed, Range::nonnegative(), "m/s",
           "mean wind speed at the height of the vessel's above-water area (vessel.wind.height)");
  v.degrees("direction_deg", w.direction, Range::any(),
            "direction the wind blows FROM, from north, clockwise (meteorology: 0 a north wind)");
}

/// Blendermann's coefficients of one ship type (Blendermann 1994; Fossen 2021, sec. 10.1.2):
/// the transverse coefficient CD_t (C_Y at 90 degrees), the longitudinal coefficient on the
/// frontal area CD_l,AF with the wind from ahead and from astern, the cross-force parameter delta
/// and the rolling-moment factor kappa (kept for completeness: the plant has no roll from wind).
struct BlendermannShip {
  std::string_view name;  ///< the ship type (`vessel.wind.ship_type`)
  double cd_t;            ///< CD_t
  double cd_l_bow;        ///< CD_l,AF(0): wind from ahead
  double cd_l_stern;      ///< CD_l,AF(pi): wind from astern
  double delta;           ///< cross-force parameter
  double kappa;           ///< rolling-moment factor
};

/// The 17 ship types of Blendermann's table.
const std::vector<BlendermannShip>& blendermann_ships();
std::optional<BlendermannShip> find_blendermann_ship(std::string_view name);

/// What a vessel offers the wind (the preset's, or `vessel.wind.*`): the model and its data.
struct WindCoefficients {
  std::string model = "none";  ///< none (no data: wind is refused) | areas | blendermann
  double frontal_area = 0.0;   ///< A_F, projected frontal area above the waterline (m^2)
  double lateral_area = 0.0;   ///< A_L, projected lateral area above the waterline (m^2)
  double cx = 0.0;             ///< areas: c_x (C_X at a head wind is -c_x)
  double cy = 0.0;             ///< areas: c_y (C_Y at a beam wind is +-c_y)
  double cn = 0.0;        ///< areas: c_n (C_N peaks at +-c_n at 45 degrees; > 0: bow falls off)
  std::string ship_type;  ///< blendermann: the ship type (blendermann_ships())
  double lateral_centroid = 0.0;  ///< blendermann: s_L, the centroid of A_L forward of midships (m)
  /// Height of the above-water area's centroid over the waterline (m): where the wind speed of
  /// `environment.wind.speed` is meant; the weather presets bring their 10 m winds down to it.
  double height = 0.0;
  /// Whether the vessel has wind data.
  bool known() const { return model != "none"; }
};

/// The scenario keys of a vessel's wind data (vessel.wind.<key>).
template <class V>
void visit_params(V& v, WindCoefficients& c) {
  v.choice("model", c.model, {"none", "areas", "blendermann"},
           "wind load model: none (no data: wind is refused), areas (projected areas with "
           "constant coefficients) or blendermann (Blendermann 1994, by ship type)");
  v.number("frontal_area", c.frontal_area, Range::nonnegative(), "m^2",
           "A_F: projected frontal area above the waterline");
  v.number("lateral_area", c.lateral_area, Range::nonnegative(), "m^2",
           "A_L: projected lateral area above the waterline");
  v.number("cx", c.cx, Range::nonnegative(), "-", "areas: C_X = -cx cos(gamma)");
  v.number("cy", c.cy, Range::nonnegative(), "-", "areas: C_Y = cy sin(gamma)");
  v.number("cn", c.cn, Range::any(), "-", "areas: C_N = cn sin(2 gamma)");
  v.text("ship_type", c.ship_type, "blendermann: the ship type of Blendermann's table");
  v.number("lateral_centroid", c.lateral_centroid, Range::any(), "m",
           "blendermann: s_L, centroid of A_L forward of midships");
  v.number("height", c.height, Range::nonnegative(), "m",
           "height of the above-water area's centroid (the weather presets' wind is taken there)");
}

/// The wind load model ready to evaluate: constants folded once (make_wind_load()).
struct WindLoad {
  bool blendermann = false;  ///< false: the areas model
  double kx = 0.0;           ///< areas: X = -kx V u
  double ky = 0.0;           ///< areas: Y = -ky V v
  double kn = 0.0;           ///< areas: N = -kn u v
  double qx = 0.0;           ///< blendermann: rho_a A_F / 2
  double qy = 0.0;           ///< blendermann: rho_a A_L / 2
  double qn = 0.0;           ///< blendermann: rho_a A_L L / 2
  double cd_t = 0.0;         ///< blendermann: CD_t
  double cd_l_bow = 0.0;     ///< blendermann: CD_l,AF(0), the wind from ahead
  double cd_l_stern = 0.0;   ///< blendermann: CD_l,AF(pi), the wind from astern
  double delta = 0.0;        ///< blendermann: delta, the cross-force parameter
  double sl_over_l = 0.0;    ///< blendermann: s_L / L
  double af_over_al = 0.0;   ///< blendermann: A_F / A_L
};

/// The load model of coefficients `c` on a vessel of overall length `length` (m); throws
/// std::invalid_argument naming the missing or wrong datum.
WindLoad make_wind_load(const WindCoefficients& c, double length);

/// The coefficients (C_X, C_Y, C_N) at the relative wind angle gamma (rad, Fossen's gamma_rw:
/// 0 head wind, positive from port), for tests and docs.
struct WindCoefficientValues {
  double cx;  ///< C_X
  double cy;  ///< C_Y
  double cn;  ///< C_N
};
WindCoefficientValues wind_coefficients_at(const WindLoad& w, double gamma);

/// The wind's load (X, Y, N) on a vessel moving at (u_rw, v_rw) relative to the air (body axes,
/// m/s). No allocation; one square root (and an atan2 for blendermann).
inline BodyForce wind_load(const WindLoad& w, double u_rw, double v_rw) {
  const double vv = u_rw * u_rw + v_rw * v_rw;
  if (vv == 0.0) return {};
  const double V = std::sqrt(vv);
  if (!w.blendermann) return {-w.kx * V * u_rw, -w.ky * V * v_rw, -w.kn * u_rw * v_rw};
  // Blendermann (1994) for gamma in [0, pi] (the wind's side mirrored: C_X is even in gamma,
  // C_Y and C_N odd), cos gamma = u_rw / V, |sin gamma| = |v_rw| / V.
  const double c = u_rw / V, s = std::abs(v_rw) / V;
  const double cd_l_af = c >= 0.0 ? w.cd_l_bow : w.cd_l_stern;
  const double cd_l = cd_l_af * w.af_over_al;
  const double s2g = 2.0 * s * c;
  const double den = 1.0 - 0.5 * w.delta * (1.0 - cd_l / w.cd_t) * s2g * s2g;
  const double cx = -cd_l_af * c / den;
  const double cy = w.cd_t * s / den;
  const double gamma = std::atan2(s, c);
  const double cn = (w.sl_over_l - 0.18 * (gamma - 1.5707963267948966)) * cy;
  const double side = v_rw > 0.0 ? -1.0 : 1.0;  // wind from starboard (v_rw > 0) pushes to port
  return {w.qx * vv * cx, side * w.qy * vv * cy, side * w.qn * vv * cn};
}

/// The air's velocity over ground (NED, m/s) of a wind of speed V blowing from `from` (rad).
struct AirVelocity {
  double north = 0.0;  ///< m/s
  double east = 0.0;   ///< m/s
};
inline AirVelocity air_velocity(double speed, double from) {
  return {-speed * std::cos(from), -speed * std::sin(from)};
}

/// The load on a vessel at heading (c, s) = (cos psi, sin psi) with body velocity (u, v) over
/// ground in the air velocity `air`.
inline BodyForce wind_load_on(const WindLoad& w, const AirVelocity& air, double u, double v,
                              double c, double s) {
  const double u_w = air.north * c + air.east * s;
  const double v_w = -air.north * s + air.east * c;
  return wind_load(w, u - u_w, v - v_w);
}

/// The wind sampled once per period h: the mean speed plus the gusts advanced by their exact
/// discretization g_{k+1} = a g_k + std sqrt(1 - a^2) n_k, a = exp(-h / T), n_k standard normal
/// (seeded, portable samples); g_0 is drawn from the stationary distribution, so the statistics
/// hold from t = 0. The speed is kept >= 0 (a gust cannot turn the wind around). Fixed size,
/// allocation-free.
class WindProcess {
 public:
  WindProcess() : rng_(1) {}
  /// The wind's process for control period h.
  WindProcess(const WindSpec& spec, double h);
  /// The speed over the period now starting (m/s).
  double speed() const { return speed_; }
  /// The air's velocity over ground over the period now starting.
  const AirVelocity& air() const { return air_; }
  /// To the next period.
  void advance();

 private:
  void update_air();
  WindSpec spec_;
  double a_ = 1.0, gain_ = 0.0, gust_ = 0.0, speed_ = 0.0;
  double cos_from_ = 1.0, sin_from_ = 0.0;
  AirVelocity air_;
  Rng rng_;
};

}  // namespace coxswain
