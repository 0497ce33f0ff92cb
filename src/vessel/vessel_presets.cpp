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

VesselPreset otter_preset() {
  const OtterModel m = make_otter_model(OtterParams{});
  return {"otter",
          "Otter USV of Maritime Robotics, 6 DOF from first principles as PVS otter.py builds it "
          "(Fossen 2021), 25 kg payload, two propellers with differential thrust",
          otter_nominal(m),
          ManeuveringTerms{},
          otter_thrusters(m).bounding_box(),
          m.length,
          1.5,
          OtterParams{}};
}

}  // namespace

const std::vector<VesselPreset>& vessel_presets() {
  // Sources, units, omissions and the reasons for each limit: docs/vessels.md.
  static const std::vector<VesselPreset> presets = {
      {"paper-usv",
       "diagonal 3-DOF USV of the size the disturbances of eqs. (94)-(95) fit (errata); "
       "limits chosen so that saturation is active in the initial transient",
       VesselParams{200.0, 250.0, 80.0, 70.0, 100.0, 50.0}, ManeuveringTerms{},
       ActuatorLimits{-400.0, 400.0, -200.0, 200.0}, 0.0, 1.0, std::nullopt},
      {"cybership2",
       "CyberShip II (Skjetne, Smogeli & Fossen 2004): the full nonlinear model, rigid body "
       "with x_g, added mass, linear, quadratic, cubic and cross damping",
       VesselParams{23.8 + 2.0, 23.8 + 10.0, 1.76 + 1.0, 0.72253, 0.88965, 1.900},
       cybership2_terms(), ActuatorLimits{-2.0, 2.0, -1.5, 1.5}, 1.255, 0.3, std::nullopt},
      {"cybership2-diagonal",
       "CyberShip II (Skjetne, Smogeli & Fossen 2004): rigid body plus added mass, linear "
       "damping terms only",
       VesselParams{25.8, 33.8, 2.76, 0.72, 0.89, 1.90}, ManeuveringTerms{},
       ActuatorLimits{-2.0, 2.0, -1.5, 1.5}, 1.255, 0.3, std::nullopt},
      otter_preset(),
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
