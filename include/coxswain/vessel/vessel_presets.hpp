#pragma once
// Named vessels: the model, the actuator limits and what describes the craft (length, nominal
// speed). Sources, units and what each leaves out: docs/vessels.md.
#include <optional>
#include <string_view>
#include <vector>

#include "coxswain/environment/waves.hpp"
#include "coxswain/environment/wind.hpp"
#include "coxswain/vessel/maneuvering_model.hpp"
#include "coxswain/vessel/otter.hpp"

namespace coxswain {

/// A vessel preset (docs/vessels.md): its model, limits, length and nominal speed, with its source.
struct VesselPreset {
  std::string_view name;       ///< its name (`vessel.preset`)
  std::string_view source;     ///< where its numbers come from
  VesselParams params;         ///< diagonal inertia and linear damping (eq. 4)
  ManeuveringTerms terms;      ///< the general model's further terms (zero: diagonal vessel)
  ActuatorLimits limits;       ///< actuator limits, eq. (6)
  double length = 0.0;         ///< m, overall length; 0 = not published
  double nominal_speed = 0.0;  ///< m/s, the cruising speed the nominal model is built for
  /// A 6-DOF Otter (params, limits: its horizontal nominal model and the box around its
  /// propellers' achievable set).
  std::optional<OtterParams> otter;
  WindCoefficients wind;  ///< what it offers the wind (model none: not known)
  WaveHull hull;          ///< what its hull offers the waves' drift (zero: not known)
  /// Two fixed propellers driving a 3-DOF model (the WAM-V), with their allocation.
  std::optional<TwinThrusters> twin;
};

/// Shipped presets (docs/vessels.md gives sources and reasons).
const std::vector<VesselPreset>& vessel_presets();
std::optional<VesselPreset> find_vessel_preset(std::string_view name);

}  // namespace coxswain
