#include "coxswain/environment/wind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coxswain {

const std::vector<BlendermannShip>& blendermann_ships() {
  // Blendermann (1994), as Fossen (2021, sec. 10.1.2) tabulates it: CD_t, CD_l,AF(0),
  // CD_l,AF(pi), delta, kappa. The drilling vessel's coefficients are given there as ranges;
  // their midpoints are used.
  static const std::vector<BlendermannShip> ships = {
      {"car-carrier", 0.95, 0.55, 0.60, 0.80, 1.2},
      {"cargo-vessel-loaded", 0.85, 0.65, 0.55, 0.40, 1.7},
      {"cargo-vessel-container-on-deck", 0.85, 0.55, 0.50, 0.40, 1.4},
      {"container-ship-loaded", 0.90, 0.55, 0.55, 0.40, 1.4},
      {"destroyer", 0.85, 0.60, 0.65, 0.65, 1.1},
      {"diving-support-vessel", 0.90, 0.60, 0.80, 0.55, 1.7},
      {"drilling-vessel", 1.00, 0.85, 0.925, 0.10, 1.7},
      {"ferry", 0.90, 0.45, 0.50, 0.80, 1.1},
      {"fishing-vessel", 0.95, 0.70, 0.70, 0.40, 1.1},
      {"lng-tanker", 0.70, 0.60, 0.65, 0.50, 1.1},
      {"offshore-supply-vessel", 0.90, 0.55, 0.80, 0.55, 1.2},
      {"passenger-liner", 0.90, 0.40, 0.40, 0.80, 1.2},
      {"research-vessel", 0.85, 0.55, 0.65, 0.60, 1.4},
      {"speed-boat", 0.90, 0.55, 0.60, 0.60, 1.1},
      {"tanker-loaded", 0.70, 0.90, 0.55, 0.40, 3.1},
      {"tanker-in-ballast", 0.70, 0.75, 0.55, 0.40, 2.2},
      {"tender", 0.85, 0.55, 0.55, 0.65, 1.1},
  };
  return ships;
}

std::optional<BlendermannShip> find_blendermann_ship(std::string_view name) {
  for (const auto& s : blendermann_ships())
    if (s.name == name) return s;
  return std::nullopt;
}

WindLoad make_wind_load(const WindCoefficients& c, double length) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(c.known(), "the vessel has no wind data (vessel.wind.model is none)");
  need(c.frontal_area > 0.0 && std::isfinite(c.frontal_area),
       "vessel.wind.frontal_area must be a number > 0 (m^2)");
  need(c.lateral_area > 0.0 && std::isfinite(c.lateral_area),
       "vessel.wind.lateral_area must be a number > 0 (m^2)");
  need(length > 0.0 && std::isfinite(length),
       "the wind's yaw moment needs the vessel's overall length (vessel.length > 0)");
  WindLoad w;
  const double half_rho = 0.5 * kAirDensity;
  w.qx = half_rho * c.frontal_area;
  w.qy = half_rho * c.lateral_area;
  w.qn = half_rho * c.lateral_area * length;
  if (c.model == "areas") {
    w.kx = w.qx * c.cx;        // X = q A_F (-c_x cos gamma) = -rho c_x A_F V u_rw / 2
    w.ky = w.qy * c.cy;        // Y = q A_L c_y sin gamma = -rho c_y A_L V v_rw / 2
    w.kn = 2.0 * w.qn * c.cn;  // N = q A_L L c_n sin 2 gamma = -rho c_n A_L L u_rw v_rw
    return w;
  }
  const auto ship = find_blendermann_ship(c.ship_type);
  need(c.model == "blendermann", "vessel.wind.model must be none, areas or blendermann");
  need(ship.has_value(), "vessel.wind.ship_type '" + c.ship_type + "' is not a Blendermann type");
  w.blendermann = true;
  w.cd_t = ship->cd_t;
  w.cd_l_bow = ship->cd_l_bow;
  w.cd_l_stern = ship->cd_l_stern;
  w.delta = ship->delta;
  w.sl_over_l = c.lateral_centroid / length;
  w.af_over_al = c.frontal_area / c.lateral_area;
  return w;
}

WindCoefficientValues wind_coefficients_at(const WindLoad& w, double gamma) {
  // A unit relative wind at gamma: u_rw = cos gamma, v_rw = -sin gamma (gamma_rw = -atan2(v, u)).
  const BodyForce f = wind_load(w, std::cos(gamma), -std::sin(gamma));
  return {f.u / w.qx, f.v / w.qy, f.r / w.qn};
}

WindProcess::WindProcess(const WindSpec& spec, double h)
    : spec_(spec),
      speed_(spec.speed),
      cos_from_(std::cos(spec.direction)),
      sin_from_(std::sin(spec.direction)),
      rng_(splitmix64_mix(spec.gusts.seed) ^ fnv1a64("wind gusts")) {
  if (spec.gusts.active()) {
    a_ = std::exp(-h / spec.gusts.time_constant);
    gain_ = spec.gusts.std * std::sqrt(1.0 - a_ * a_);  // keeps the stationary variance std^2
    gust_ = sample_normal(rng_, 0.0, spec.gusts.std);   // a stationary start
  }
  update_air();
}

void WindProcess::update_air() {
  speed_ = std::max(0.0, spec_.speed + gust_);
  air_ = {-speed_ * cos_from_, -speed_ * sin_from_};
}

void WindProcess::advance() {
  if (!spec_.gusts.active()) return;
  gust_ = a_ * gust_ + gain_ * sample_normal(rng_, 0.0, 1.0);
  update_air();
}

}  // namespace coxswain
