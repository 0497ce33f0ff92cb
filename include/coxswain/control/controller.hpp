#pragma once
// The interface every path-following controller implements. A controller is built from what an
// onboard computer has: the path, the nominal model, its actuator limits and its control period.
// update() then sees only measurements: the disturbance and the model deviation are not
// reachable from here. With the sensor model off (the default) a measurement is the true state,
// so what a controller computes from it, e.g. the sideslip atan2(v, u), is the true value.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "coxswain/core/math.hpp"
#include "coxswain/core/types.hpp"
#include "coxswain/guidance/speed_profile.hpp"
#include "coxswain/path/path.hpp"
#include "coxswain/path/route.hpp"
#include "coxswain/vessel/maneuvering_model.hpp"
#include "coxswain/vessel/thrusters.hpp"
#include "coxswain/vessel/vessel_model.hpp"

namespace coxswain {

/// The noise of the measurements a controller receives, as its sensors' datasheets state it:
/// standard deviations per channel, 0 where a channel is exact (a simulation's truth). What the
/// robust profile's noise rules read (docs/equations.md, "Noise filter").
struct MeasurementNoise {
  double position = 0.0;  ///< m per axis (GNSS)
  double heading = 0.0;   ///< rad (compass)
  double velocity = 0.0;  ///< m/s per component
  double yaw_rate = 0.0;  ///< rad/s (gyro)
  /// True when any channel is noisy.
  bool any() const { return position > 0.0 || heading > 0.0 || velocity > 0.0 || yaw_rate > 0.0; }
};

/// Everything a controller may know besides the measurements.
struct ControllerContext {
  Path path = StraightLine{};  ///< The path to follow.
  Route route;                 ///< a waypoint path's acceptance radii and leg speeds (may be empty)
  VesselParams nominal;        ///< the nominal model M, C(v), D (not the deviated truth)
  /// The nominal model's coupled and nonlinear terms (the published model without Remark 1's
  /// deviation; all zero for a diagonal vessel). The control laws use the diagonal `nominal`;
  /// the robust profile's rules read these to size its gains (docs/equations.md).
  ManeuveringTerms nominal_terms;
  ActuatorLimits limits;         ///< its own actuators' limits (eq. 6)
  double control_period = 0.01;  ///< h (s): internal states are integrated once per period
  double u_d = 1.0;              ///< desired surge speed (m/s): on a waypoint path, of the legs
                                 ///< without a speed of their own (route.leg_speed)
  SpeedParams speed;             ///< corner slow-down and ramps along a waypoint path
                                 ///< (guidance/speed_profile.hpp); u_d constant elsewhere
  double vessel_length = 0.0;    ///< length overall (m), for gains derived from the vessel; 0 =
                                 ///< unknown (then 4 sqrt(m33 / m11), docs/equations.md)
  /// Twin propellers (the Otter): the achievable set replaces the box of `limits`, which is
  /// then the box around it (docs/vessels.md, "Actuators").
  std::optional<TwinThrusters> thrusters;
  /// The measurements' noise (all 0: exact measurements, the default).
  MeasurementNoise measurement_noise;
  /// The command brought into what the actuators can produce: eq. (6)'s clamp to the box, or
  /// the twin propellers' achievable set with the yaw moment kept first.
  Wrench achievable(const Wrench& cmd) const {
    return thrusters ? twin_achievable(*thrusters, cmd) : saturate(cmd, limits);
  }
};

/// The first field of `ctx` outside what a scenario may give it, as "context.<field> must be
/// ... (got ...)", or "": a finite control period in (0, 10) s, a finite u_d > 0, a nominal model
/// of finite positive masses and dampings, limits with finite min < max, a finite length >= 0.
std::string context_problem(const ControllerContext& ctx);

/// Throws std::invalid_argument with context_problem() when there is one.
void check_context(const ControllerContext& ctx);

/// Guidance quantities every controller reports, so that metrics compare like with like.
struct GuidanceOutput {
  double theta = 0.0;   ///< path variable
  double x_e = 0.0;     ///< along-track error (m), eq. (10)
  double y_e = 0.0;     ///< cross-track error (m), eq. (10)
  double psi_d = 0.0;   ///< desired heading (rad), wrapped to (-pi, pi]
  std::size_t leg = 0;  ///< active leg of a waypoint path (0 for other paths)
  double u_d = 0.0;     ///< desired surge speed this period (m/s)
};

/// The interface of every controller: reset() with the first measurement, then update() once per
/// control period; it sees only the measurement and its context, never the simulated truth.
class Controller {
 public:
  /// A controller for this context. Throws std::invalid_argument naming the field of a context
  /// that is not valid (context_problem()), before any gain is derived from it.
  explicit Controller(ControllerContext ctx) : ctx_(std::move(ctx)) { check_context(ctx_); }
  virtual ~Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// Type name as scenarios spell it ("aftc", "annc", "los-pid").
  virtual const char* type() const = 0;
  /// Sets every internal state from the first measurement (t = m.t).
  virtual void reset(const Measurement& m) = 0;
  /// One control period: the commanded (unsaturated) input for measurement m. The only virtual
  /// call of the closed loop. Implementations must not allocate.
  virtual Wrench update(const Measurement& m) = 0;

  /// The guidance's output of the last update (psi_d, path errors, path variable).
  const GuidanceOutput& guidance() const { return guidance_; }
  /// Names and current values of the controller's own signals (estimates, internal states),
  /// fixed after construction; recorded as CSV columns.
  const std::vector<std::string>& signal_names() const { return signal_names_; }
  /// The signals' values after the last update, in the order of signal_names().
  std::span<const double> signal_values() const { return signal_values_; }
  /// True when the last update saw a non-finite measurement and returned the safe command.
  bool fault() const { return fault_; }
  /// What the controller knows besides the measurements.
  const ControllerContext& context() const { return ctx_; }

 protected:
  /// Declares the controller's signals; returns the index of the first.
  void declare_signals(std::initializer_list<const char*> names) {
    for (const char* n : names) signal_names_.emplace_back(n);
    signal_values_.assign(signal_names_.size(), 0.0);
  }
  /// The signals' values, to be written by update().
  double* signals() { return signal_values_.data(); }
  /// Handles a non-finite measurement: raises the fault flag and returns true, in which case the
  /// caller returns safe_command() without touching its states.
  bool reject_nonfinite(const Measurement& m) {
    fault_ = !all_finite(m.x, m.y, m.psi, m.u, m.v, m.r, m.t);
    return fault_;
  }
  /// The documented safe command: zero thrust and zero yaw moment, clamped into the limits (for
  /// asymmetric limits that exclude 0, the limit nearest to 0).
  Wrench safe_command() const;

  ControllerContext ctx_;    ///< Its context.
  GuidanceOutput guidance_;  ///< The guidance's output of the last update.
  bool fault_ = false;       ///< Whether the last update faulted.

 private:
  std::vector<std::string> signal_names_;
  std::vector<double> signal_values_;
};

}  // namespace coxswain
