#pragma once
// Whether the vessel can follow the scenario's path at its desired speed (issue 10): warnings,
// not errors, for `coxswain validate` and before every run (docs/reliability.md, "Warnings").
#include <string>
#include <vector>

#include "coxswain/scenario/scenario.hpp"

namespace coxswain {

/// Warnings when the steady demand of following the path at the largest desired speed (u_d, or
/// the fastest leg of a mission) does not fit the true plant's limits: the steady surge force at
/// that speed on the path's tightest turn, plus the largest disturbance, above tau_u_max; the
/// yaw moment of that turn above the yaw limit; no steady turn, or one whose sideslip exceeds
/// 0.5 rad (the turning radius at u_d is larger than the path's). And for AFTC and LOS-PID, a
/// look-ahead Delta longer than the path's smallest radius. The steady states are those of the
/// diagonal model of eq. (4): for the general 3-DOF model and the Otter only the look-ahead is
/// checked. Empty when everything fits.
std::vector<std::string> path_fit_warnings(const Scenario& s,
                                           const std::string& controller_type = "");

}  // namespace coxswain
