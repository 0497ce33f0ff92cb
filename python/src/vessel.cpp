// The plant on its own: coxswain.Vessel(preset).step(state, tau, h), for a user's own loop.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "coxswain/core/math.hpp"
#include "coxswain/sim/integrator.hpp"

namespace coxswain::python {
namespace {

/// The truth side of a simulation: model, deviation, limits, disturbance, and the preset's name.
struct Vessel {
  std::string preset;
  PlantTruth truth;
};

IntegratorMethod integrator_from(const std::string& name) {
  if (name == "rk4") return IntegratorMethod::rk4;
  if (name == "euler") return IntegratorMethod::euler;
  throw py::value_error("integrator: found '" + name + "', expected rk4 or euler");
}

Vessel vessel_from_preset(const std::string& name) {
  if (auto p = find_vessel_preset(name)) {
    if (p->otter)
      throw py::value_error("vessel preset '" + name +
                            "' is a 6-DOF model: Vessel steps the 3-DOF models only; run it "
                            "through coxswain.run (docs/vessels.md)");
    Vessel v;
    v.preset = name;
    v.truth.params = p->params;
    v.truth.terms = p->terms;
    v.truth.limits = p->limits;
    return v;
  }
  std::vector<std::string> names;
  for (const auto& p : vessel_presets()) names.emplace_back(p.name);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  std::string msg = "no vessel preset '" + name + "' (presets: " + list + ")";
  const std::string near = closest_match(name, names);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  throw py::value_error(msg);
}

}  // namespace

void bind_vessel(py::module_& m) {
  py::class_<Vessel>(
      m, "Vessel",
      "The plant of eqs. (3)-(6): a 3-DOF vessel with its true model, model deviation, actuator "
      "limits and disturbance. Vessel(preset) has no deviation and no disturbance; "
      "Vessel.from_scenario(s) is the scenario's truth side. step() integrates it over h "
      "holding the input, as the closed loop does.")
      .def(py::init(&vessel_from_preset), py::arg("preset") = "paper-usv",
           "The named preset's model and limits (vessel_presets() lists them).")
      .def_static(
          "from_scenario",
          [](const ScenarioHandle& s) {
            if (s.scenario->truth.otter)
              throw py::value_error(
                  "the scenario's vessel is the 6-DOF otter: Vessel steps the "
                  "3-DOF models only; run it through coxswain.run");
            return Vessel{s.scenario->vessel_preset, s.scenario->truth};
          },
          py::arg("scenario"),
          "The scenario's plant: its true model, deviation, limits and disturbance.")
      .def_readonly("preset", &Vessel::preset, "the preset it started from ('' if none)")
      .def_property(
          "params", [](const Vessel& v) { return v.truth.params; },
          [](Vessel& v, const VesselParams& p) { v.truth.params = p; },
          "true diagonal inertia and linear damping (VesselParams); the coupled and nonlinear "
          "terms of a preset such as cybership2 stay as the preset has them")
      .def_property(
          "limits", [](const Vessel& v) { return v.truth.limits; },
          [](Vessel& v, const ActuatorLimits& l) { v.truth.limits = l; },
          "actuator limits (ActuatorLimits)")
      .def_property(
          "deviation", [](const Vessel& v) { return v.truth.deviation; },
          [](Vessel& v, const ModelDeviation& d) { v.truth.deviation = d; },
          "model deviation (ModelDeviation)")
      .def(
          "disturbance",
          [](const Vessel& v, double t) {
            const BodyForce d = v.truth.disturbance(t);
            return py::make_tuple(d.u, d.v, d.r);
          },
          py::arg("t"), "The disturbance (b_u, b_v, b_r) at time t (N, N, N m), eqs. (94)-(95).")
      .def(
          "saturate",
          [](const Vessel& v, std::pair<double, double> tau) {
            const Wrench w = saturate({tau.first, tau.second}, v.truth.limits);
            return py::make_tuple(w.tau_u, w.tau_r);
          },
          py::arg("tau"), "(tau_u, tau_r) clamped to the limits, eq. (6).")
      .def(
          "derivative",
          [](const Vessel& v, const VesselState& s, std::pair<double, double> tau,
             std::array<double, 3> d) {
            return maneuvering_derivative(v.truth.params, v.truth.terms, v.truth.deviation, s,
                                          {tau.first, tau.second}, {d[0], d[1], d[2]});
          },
          py::arg("state"), py::arg("tau"), py::arg("disturbance") = std::array<double, 3>{},
          "d/dt of the state (eqs. 3-4, or the general model of docs/vessels.md), for the applied "
          "tau and a disturbance (b_u, b_v, b_r).")
      .def(
          "step",
          [](const Vessel& v, const VesselState& s, std::pair<double, double> tau, double h,
             double t, int substeps, const std::string& integrator, const py::object& disturbance) {
            if (!(h > 0.0)) throw py::value_error("h must be > 0");
            if (substeps < 1) throw py::value_error("substeps must be >= 1");
            const Wrench applied = saturate({tau.first, tau.second}, v.truth.limits);  // eq. (6)
            const IntegratorMethod method = integrator_from(integrator);
            VesselState next;
            if (disturbance.is_none()) {
              next = integrate_plant(v.truth, method, substeps, t, s, applied, h);
            } else {
              const auto d = disturbance.cast<std::array<double, 3>>();
              const BodyForce held{d[0], d[1], d[2]};
              next = integrate_plant_with(v.truth, method, substeps, s, applied, h,
                                          [&](int) { return held; });
            }
            next.psi = wrap_to_pi(next.psi);
            return next;
          },
          py::arg("state"), py::arg("tau"), py::arg("h"), py::arg("t") = 0.0,
          py::arg("substeps") = 1, py::arg("integrator") = "rk4",
          py::arg("disturbance") = py::none(),
          "The state after h seconds from `state` at time t, with the command tau = (tau_u, "
          "tau_r) saturated to the limits (eq. 6) and held over the step; `substeps` equal RK4 "
          "(or Euler) steps. The disturbance is the vessel's own, evaluated exactly at each "
          "stage time, or the constant (b_u, b_v, b_r) given. psi is returned wrapped to "
          "(-pi, pi], as the closed loop wraps it.")
      .def("__repr__", [](const Vessel& v) {
        return "<coxswain.Vessel " + (v.preset.empty() ? std::string("(custom)") : v.preset) + ">";
      });
  m.def(
      "vessel_presets",
      [] {
        std::vector<std::string> names;
        for (const auto& p : vessel_presets()) names.emplace_back(p.name);
        return names;
      },
      "Names of the vessel presets.");
}

}  // namespace coxswain::python
