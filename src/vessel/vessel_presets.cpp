#include "coxswain/vessel/vessel_presets.hpp"

#include <algorithm>

namespace coxswain {
namespace {

/// CyberShip II, Skjetne, Smogeli & Fossen (2004), their table of identified parameters:
/// m = 23.8 kg, I_z = 1.76 kg m^2, x_g = 0.046 m, X_udot = -2.0 kg, Y_vdot = -10.0 kg,
/// Y_rdot = N_vdot = 0, N_rdot = -1.0 kg m^2; the damping derivatives below with their names.
ManeuveringTerms cybership2_terms() {
  ManeuveringTerms t;
  t.m23 = 23.8 * 0.046;  // m x_g - Y_rdot
  t.d23 = 7.250;         // -Y_r
  t.d32 = -0.03130;      // -N_v
  t.d11_u = 1.32742;     // -X_|u|u
  t.d11_uu = 5.86643;    // -X_uuu
  t.d22_v = 36.47287;    // -Y_|v|v
  t.d22_r = 0.805;       // -Y_|r|v
  t.d23_v = 0.845;       // -Y_|v|r
  t.d23_r = 3.450;       // -Y_|r|r
  t.d32_v = -3.95645;    // -N_|v|v
  t.d32_r = -0.130;      // -N_|r|v
  t.d33_v = -0.080;      // -N_|v|r
  t.d33_r = 0.750;       // -N_|r|r
  return t;
}

/// The Otter's wind data: Blendermann's (1994) speed-boat coefficients on the areas of a solid
/// 0.4 m above the waterline over its published 2.00 m x 1.08 m (our estimate: docs/vessels.md).
WindCoefficients otter_wind() {
  WindCoefficients w;
  w.model = "blendermann";
  w.ship_type = "speed-boat";
  w.frontal_area = 1.08 * 0.4;
  w.lateral_area = 2.0 * 0.4;
  w.lateral_centroid = 0.0;
  w.height = 0.2;
  return w;
}

VesselPreset otter_preset() {
  const OtterModel m = make_otter_model(OtterParams{});
  VesselPreset p{"otter",
                 "Otter USV of Maritime Robotics, 6 DOF from first principles as PVS otter.py "
                 "builds it (Fossen 2021), 25 kg payload, two propellers with differential thrust",
                 otter_nominal(m),
                 ManeuveringTerms{},
                 otter_thrusters(m).bounding_box(),
                 m.length,
                 1.5,
                 OtterParams{},
                 WindCoefficients{},
                 WaveHull{},
                 std::nullopt};
  p.wind = otter_wind();
  // Two pontoons of PVS's 0.25 m beam over the 2 m length, at the model's draft.
  p.hull = WaveHull{m.length, 2.0 * 0.25, m.draft};
  return p;
}

/// The WAM-V 16 of VRX (Gazebo classic, its wamv_gazebo and wamv_description xacro files):
/// mass 180 kg, I_z 446 kg m^2, no added mass (VRX sets xDotU = yDotV = nDotR = 0), damping
/// X_u = 51.3, X_|u|u = 72.4, Y_v = 40, N_r = 400 (Y_|v|v = N_|r|r = 0), two fixed stern
/// propellers at y = +-1.027135 m, each 242.67 N ahead (VRX's GLF thrust curve at full command)
/// and 100 N astern (its maxForceRev).
VesselPreset wamv_preset() {
  TwinThrusters t;
  t.lever = 1.027135;
  t.k_pos = 242.67;  // T = k n |n| on the normalized command n in [-1, 1]: the GLF's range
  t.k_neg = 100.0;
  t.n_min = -1.0;
  t.n_max = 1.0;
  ManeuveringTerms terms;
  terms.d11_u = 72.4;  // -X_|u|u (VRX xUU)
  VesselPreset p{"wam-v",
                 "WAM-V 16 catamaran as VRX models it (Gazebo classic): 180 kg, I_z 446 kg m^2, "
                 "linear and quadratic damping of its dynamics plugin, two stern propellers with "
                 "its thrust curve's range",
                 VesselParams{180.0, 180.0, 446.0, 51.3, 40.0, 400.0},
                 terms,
                 t.bounding_box(),
                 4.9,
                 1.5,
                 std::nullopt,
                 WindCoefficients{},
                 WaveHull{},
                 std::nullopt};
  // VRX's wind coefficients (0.5, 0.5, 0.33) N s^2/m^2 (its worlds' wind_obj coeff_vector) as
  // areas with unit coefficients: A = 0.5 / (rho_a / 2), c_n = 0.66 / (rho_a A L).
  p.wind.model = "areas";
  p.wind.frontal_area = p.wind.lateral_area = 0.5 / (0.5 * kAirDensity);
  p.wind.cx = p.wind.cy = 1.0;
  p.wind.cn = 0.66 / (kAirDensity * p.wind.lateral_area * 4.9);
  p.wind.height = 0.65;
  // VRX's cylinder hulls (radius 0.213 m, 4.9 m) floating 180 kg: each immersed to 0.078 m,
  // 0.330 m wide at the waterline (docs/vessels.md).
  p.hull = WaveHull{4.9, 2.0 * 0.3297, 0.0781};
  p.twin = t;
  return p;
}

}  // namespace

const std::vector<VesselPreset>& vessel_presets() {
  // Sources, units, omissions and the reasons for each limit: docs/vessels.md.
  static const std::vector<VesselPreset> presets = {
      {"paper-usv",
       "diagonal 3-DOF USV of the size the disturbances of eqs. (94)-(95) fit (errata); "
       "limits chosen so that saturation is active in the initial transient",
       VesselParams{200.0, 250.0, 80.0, 70.0, 100.0, 50.0}, ManeuveringTerms{},
       ActuatorLimits{-400.0, 400.0, -200.0, 200.0}, 0.0, 1.0, std::nullopt, WindCoefficients{},
       WaveHull{}, std::nullopt},
      {"cybership2",
       "CyberShip II (Skjetne, Smogeli & Fossen 2004): the full nonlinear model, rigid body "
       "with x_g, added mass, linear, quadratic, cubic and cross damping",
       VesselParams{23.8 + 2.0, 23.8 + 10.0, 1.76 + 1.0, 0.72253, 0.88965, 1.900},
       cybership2_terms(), ActuatorLimits{-2.0, 2.0, -1.5, 1.5}, 1.255, 0.3, std::nullopt,
       WindCoefficients{}, WaveHull{}, std::nullopt},
      {"cybership2-diagonal",
       "CyberShip II (Skjetne, Smogeli & Fossen 2004): rigid body plus added mass, linear "
       "damping terms only",
       VesselParams{25.8, 33.8, 2.76, 0.72, 0.89, 1.90}, ManeuveringTerms{},
       ActuatorLimits{-2.0, 2.0, -1.5, 1.5}, 1.255, 0.3, std::nullopt, WindCoefficients{},
       WaveHull{}, std::nullopt},
      otter_preset(),
      wamv_preset(),
  };
  return presets;
}

std::optional<VesselPreset> find_vessel_preset(std::string_view name) {
  const auto& all = vessel_presets();
  auto it = std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.name == name; });
  if (it == all.end()) return std::nullopt;
  return *it;
}

}  // namespace coxswain
