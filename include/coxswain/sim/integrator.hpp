#pragma once
// Fixed-step integration of the plant with the applied input held over the step (zero-order hold,
// as a digital controller drives its actuators).
#include <cmath>
#include <optional>

#include "coxswain/core/math.hpp"
#include "coxswain/core/types.hpp"
#include "coxswain/environment/current.hpp"
#include "coxswain/environment/disturbance.hpp"
#include "coxswain/environment/waves.hpp"
#include "coxswain/environment/wind.hpp"
#include "coxswain/vessel/maneuvering_model.hpp"
#include "coxswain/vessel/otter.hpp"
#include "coxswain/vessel/vessel_presets.hpp"

namespace coxswain {

enum class IntegratorMethod { rk4, euler };

/// The truth side of a simulation: what the controller never sees.
struct PlantTruth {
  VesselParams params;       ///< true diagonal inertia and linear damping (eq. 4)
  ManeuveringTerms terms;    ///< the general model's further terms (zero: the paper's eq. 4)
  ModelDeviation deviation;  ///< f_bar = (1 + k) f, Remark 1
  ActuatorLimits limits;     ///< true actuator limits, eq. (6)
  Disturbance disturbance;   ///< b(t), eqs. (94)-(95)
  /// The 6-DOF Otter instead of the 3-DOF model (docs/vessels.md): then `params` is the
  /// horizontal nominal model, `limits` the box around the propellers' achievable set.
  std::optional<OtterModel> otter;
  CurrentSpec current;  ///< ocean current, constant or slowly varying (environment/current.hpp)
  WindSpec wind;        ///< the wind (environment/wind.hpp); zero: none
  WindLoad wind_load;   ///< the vessel's wind load model (make_wind_load()), when there is wind
  WaveSpec waves;       ///< the sea state (environment/waves.hpp); hs 0: none
  WaveHull hull;        ///< what the hull offers the waves' drift
  /// A 3-DOF vessel driven by two fixed propellers (the WAM-V): the applied input is the command
  /// brought into their achievable set (thrusters.hpp) instead of eq. (6)'s box.
  std::optional<TwinThrusters> twin;
};

inline VesselState axpy(const VesselState& s, double a, const VesselState& d) {
  return {s.x + a * d.x, s.y + a * d.y, s.psi + a * d.psi,
          s.u + a * d.u, s.v + a * d.v, s.r + a * d.r};
}

/// The RK4 update s + dt/6 (k1 + 2 k2 + 2 k3 + k4).
inline VesselState rk4_combine(const VesselState& s, const VesselState& k1, const VesselState& k2,
                               const VesselState& k3, const VesselState& k4, double dt) {
  const double w = dt / 6.0;
  return {s.x + w * (k1.x + 2.0 * (k2.x + k3.x) + k4.x),
          s.y + w * (k1.y + 2.0 * (k2.y + k3.y) + k4.y),
          s.psi + w * (k1.psi + 2.0 * (k2.psi + k3.psi) + k4.psi),
          s.u + w * (k1.u + 2.0 * (k2.u + k3.u) + k4.u),
          s.v + w * (k1.v + 2.0 * (k2.v + k3.v) + k4.v),
          s.r + w * (k1.r + 2.0 * (k2.r + k3.r) + k4.r)};
}

/// Generic classical RK4 step of size dt for a right-hand side f(t, s).
template <class F>
inline VesselState rk4_step(F&& f, double t, const VesselState& s, double dt) {
  const VesselState k1 = f(t, s);
  const VesselState k2 = f(t + 0.5 * dt, axpy(s, 0.5 * dt, k1));
  const VesselState k3 = f(t + 0.5 * dt, axpy(s, 0.5 * dt, k2));
  const VesselState k4 = f(t + dt, axpy(s, dt, k3));
  return rk4_combine(s, k1, k2, k3, k4, dt);
}

namespace detail {

/// integrate_plant_with()'s steps for the derivative f(s, cos psi, sin psi, d).
template <class Source, class F>
inline VesselState integrate_steps(IntegratorMethod method, int substeps, const VesselState& s0,
                                   double dt, Source& source, F&& f) {
  VesselState s = s0;
  BodyForce d_start = source(0);
  for (int i = 0; i < substeps; ++i) {
    const double c1 = std::cos(s.psi), s1 = std::sin(s.psi);
    if (method == IntegratorMethod::rk4) {
      const BodyForce d_mid = source(1);
      const BodyForce d_end = source(2);
      double c, sn;
      const VesselState k1 = f(s, c1, s1, d_start);
      const VesselState x2 = axpy(s, 0.5 * dt, k1);
      cos_sin_shifted(c1, s1, 0.5 * dt * k1.psi, x2.psi, c, sn);
      const VesselState k2 = f(x2, c, sn, d_mid);
      const VesselState x3 = axpy(s, 0.5 * dt, k2);
      cos_sin_shifted(c1, s1, 0.5 * dt * k2.psi, x3.psi, c, sn);
      const VesselState k3 = f(x3, c, sn, d_mid);
      const VesselState x4 = axpy(s, dt, k3);
      cos_sin_shifted(c1, s1, dt * k3.psi, x4.psi, c, sn);
      const VesselState k4 = f(x4, c, sn, d_end);
      s = rk4_combine(s, k1, k2, k3, k4, dt);
      d_start = d_end;
    } else {
      s = axpy(s, dt, f(s, c1, s1, d_start));
      // Euler uses only the start value, but walks the source through the step all the same: a
      // stateful source (the closed loop's phasors) advances only when asked.
      source(1);
      d_start = source(2);
    }
  }
  return s;
}

}  // namespace detail

/// Advances the plant over h in `substeps` equal steps holding the applied input `tau`. The
/// disturbance comes from `source(kind)`: kind 0 asks for the value at the first step's start
/// (once), then every step, whatever the method, asks for kind 1 (the value dt/2 after the step's
/// start) and kind 2 (the value at its end), in time order, so that a source which keeps its own
/// clock (the closed loop's DisturbancePhasors) stays in step with simulated time. RK4 stages 2
/// and 3 share t + dt/2 and a step's end is the next step's start, so the disturbance is
/// evaluated twice per step, not four times; Euler uses only the values at the steps' starts.
/// The current `current` holds over h (zero speed: the model without current, bit for bit).
/// The model is chosen once for all the stages: the diagonal vessel of eq. (4) by its own
/// derivative (equal to the general model's bit for bit), the general model with its extra
/// damping tested once, and the current's NED components only when it moves.
template <class Source>
inline VesselState integrate_plant_with(const PlantTruth& truth, IntegratorMethod method,
                                        int substeps, const VesselState& s0, const Wrench& tau,
                                        double h, Source&& source, const CurrentVelocity& current) {
  const double dt = h / substeps;
  const VesselParams& p = truth.params;
  const ManeuveringTerms& t = truth.terms;
  const ModelDeviation& dev = truth.deviation;
  const bool extra = t.extra_damping();
  if (current.speed == 0.0) {
    if (!extra && t.m23 == 0.0)
      return detail::integrate_steps(
          method, substeps, s0, dt, source,
          [&](const VesselState& s, double c, double sn, const BodyForce& d) {
            return state_derivative_cs(p, dev, s, c, sn, tau, d);
          });
    return detail::integrate_steps(
        method, substeps, s0, dt, source,
        [&](const VesselState& s, double c, double sn, const BodyForce& d) {
          return maneuvering_derivative_cs(p, t, dev, s, c, sn, tau, d, extra);
        });
  }
  const double cn = current.speed * std::cos(current.direction);
  const double ce = current.speed * std::sin(current.direction);
  return detail::integrate_steps(
      method, substeps, s0, dt, source,
      [&](const VesselState& s, double c, double sn, const BodyForce& d) {
        return maneuvering_derivative_current_cs(p, t, dev, s, c, sn, tau, d, cn, ce, extra);
      });
}

/// The same in the truth's mean current.
template <class Source>
inline VesselState integrate_plant_with(const PlantTruth& truth, IntegratorMethod method,
                                        int substeps, const VesselState& s0, const Wrench& tau,
                                        double h, Source&& source) {
  return integrate_plant_with(truth, method, substeps, s0, tau, h, source, truth.current.mean);
}

/// integrate_plant_with the disturbance evaluated exactly from t.
inline VesselState integrate_plant(const PlantTruth& truth, IntegratorMethod method, int substeps,
                                   double t, const VesselState& s0, const Wrench& tau, double h) {
  const double dt = h / substeps;
  int step = 0;
  auto exact = [&](int kind) {
    double tt = t;
    if (kind == 1) tt = t + (step + 0.5) * dt;
    if (kind == 2) tt = t + (++step) * dt;
    return truth.disturbance(tt);
  };
  return integrate_plant_with(truth, method, substeps, s0, tau, h, exact);
}

}  // namespace coxswain
