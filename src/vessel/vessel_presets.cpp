#include <algorithm>

#include "coxswain/vessel/vessel_model.hpp"

namespace coxswain {

const std::vector<VesselPreset>& vessel_presets() {
  // Sources and the reasons for each limit: docs/model.md.
  static const std::vector<VesselPreset> presets = {
      {"paper-usv",
       "diagonal 3-DOF USV of the size the disturbances of eqs. (94)-(95) fit (errata); "
       "limits chosen so that saturation is active in the initial transient",
       VesselParams{200.0, 250.0, 80.0, 70.0, 100.0, 50.0},
       ActuatorLimits{-400.0, 400.0, -200.0, 200.0}},
      {"cybership2",
       "CyberShip II (Skjetne, Smogeli & Fossen 2004): rigid body plus added mass, linear damping "
       "terms only",
       VesselParams{25.8, 33.8, 2.76, 0.72, 0.89, 1.90}, ActuatorLimits{-2.0, 2.0, -1.5, 1.5}},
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
