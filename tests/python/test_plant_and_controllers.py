"""The plant and the controllers on their own, against analytic values and the closed loop."""
import math

import numpy as np
import pytest

import coxswain


def test_free_surge_decay_is_exponential():
    # No input, no disturbance, v = r = 0, psi = 0: u' = -(d11/m11) u, x' = u (eqs. 3-4), so
    # u = u0 exp(-a t) and x = u0 (1 - exp(-a t)) / a. RK4's local error on y' = -a y is
    # (a h)^5 / 120 per step; over n steps at most n (a h)^5 / 120 (relative): 4.4e-13 here.
    vessel = coxswain.Vessel("paper-usv")
    a = vessel.params.d11 / vessel.params.m11
    h, n, u0 = 0.01, 100, 1.0
    bound = n * (a * h) ** 5 / 120 + n * 1e-16 * 4  # truncation plus rounding per step
    s = coxswain.VesselState(u=u0)
    for k in range(n):
        s = vessel.step(s, (0.0, 0.0), h, t=k * h)
    t = n * h
    assert abs(s.u - u0 * math.exp(-a * t)) <= bound * u0
    # x' = u: the x row of RK4's local error is u (a h)^5 / (120 a), so the bound over a.
    bound_x = n * (a * h) ** 5 / (120 * a) + n * 1e-16 * 4
    assert abs(s.x - u0 * (1 - math.exp(-a * t)) / a) <= bound_x * u0
    assert (s.y, s.psi, s.v, s.r) == (0.0, 0.0, 0.0, 0.0)


def test_step_saturates_the_command():
    vessel = coxswain.Vessel("paper-usv")
    lim = vessel.limits
    assert vessel.saturate((1e6, -1e6)) == (lim.tau_u_max, lim.tau_r_min)
    s = coxswain.VesselState(u=1.0, r=0.1)
    assert vessel.step(s, (1e6, -1e6), 0.01) == vessel.step(s, (lim.tau_u_max, lim.tau_r_min), 0.01)


def test_derivative_is_eq_4():
    s = coxswain.load("paper/straight-weak")
    vessel = coxswain.Vessel.from_scenario(s)
    p, k = vessel.params, vessel.deviation
    x = coxswain.VesselState(1.0, 2.0, 0.3, 1.2, -0.1, 0.05)
    tau, d = (50.0, -8.0), (3.0, -2.0, 1.5)
    ds = vessel.derivative(x, tau, d)
    f_u = (p.m22 * x.v * x.r - p.d11 * x.u) / p.m11
    f_v = (-p.m11 * x.u * x.r - p.d22 * x.v) / p.m22
    f_r = ((p.m11 - p.m22) * x.u * x.v - p.d33 * x.r) / p.m33  # errata: / m33
    assert math.isclose(ds.u, (1 + k.k_u) * f_u + (tau[0] + d[0]) / p.m11, rel_tol=1e-15)
    assert math.isclose(ds.v, (1 + k.k_v) * f_v + d[1] / p.m22, rel_tol=1e-15)
    assert math.isclose(ds.r, (1 + k.k_r) * f_r + (tau[1] + d[2]) / p.m33, rel_tol=1e-15)
    assert math.isclose(ds.x, x.u * math.cos(x.psi) - x.v * math.sin(x.psi), rel_tol=1e-15)
    assert ds.psi == x.r


def test_the_vessel_carries_the_scenarios_disturbance():
    s = coxswain.load("paper/curve-strong")
    r = coxswain.run(s)
    vessel = coxswain.Vessel.from_scenario(s)
    for k in (0, 11, 1500):
        assert vessel.disturbance(r["t"][k]) == (r["d_u"][k], r["d_v"][k], r["d_r"][k])


def test_a_controller_built_from_context_and_gains_is_the_scenarios():
    s = coxswain.load("paper/curve-weak", set={"controller.aftc.k_psi": 9.5})
    for kind, cls in [("aftc", coxswain.AftcController), ("annc", coxswain.AnncController),
                      ("los-pid", coxswain.LosPidController)]:
        reference = coxswain.make_controller(s, kind)
        assert type(reference) is cls and reference.type == kind
        params = getattr(reference, "params", None)
        mine = cls(coxswain.ControllerContext.from_scenario(s), params)
        if kind == "aftc":
            assert mine.params["k_psi"] == 9.5
        m = coxswain.measure(0.0, s.initial_state)
        reference.reset(m)
        mine.reset(m)
        for k in range(50):
            m = coxswain.Measurement(k * 0.01, 0.01 * k, 5.0 - 0.02 * k, 0.01 * k, 1.0, 0.0, 0.01)
            assert mine.update(m) == reference.update(m)
        assert mine.guidance == reference.guidance


def test_a_context_from_keys():
    ctx = coxswain.ControllerContext(path={"type": "waypoints", "points": [[0, 0], [50, 0], [50, 50]],
                                           "corner_radius": 5},
                                     nominal=coxswain.VesselParams(m11=210), control_period=0.02)
    assert ctx.path_type == "waypoints" and ctx.nominal.m11 == 210 and ctx.control_period == 0.02
    assert ctx.path_point(0.0) == (0.0, 0.0)
    c = coxswain.AftcController(ctx)
    c.reset(coxswain.Measurement(0, 0, 3, 0, 1, 0, 0))
    tau = c.update(coxswain.Measurement(0, 0, 3, 0, 1, 0, 0))
    assert all(np.isfinite(tau)) and not c.fault
    assert c.guidance["y_e"] != 0.0


def test_the_nominal_terms_set_the_robust_rules():
    # The full CyberShip II's context from its scenario carries its published terms; a context
    # built by hand gets them by assignment (validated as vessel keys), and robust AFTC then
    # resolves the wrong-way-course rules (docs/equations.md) exactly as from the scenario.
    s = coxswain.load_text("vessel: {preset: cybership2}\ncontroller: {type: aftc, u_d: 0.3}\n")
    ref = coxswain.ControllerContext.from_scenario(s)
    assert ref.nominal_terms["d23"] == 7.25 and ref.nominal_terms["d22_v"] == 36.47287
    ctx = coxswain.ControllerContext(nominal=ref.nominal, limits=ref.limits, u_d=0.3)
    assert all(v == 0.0 for v in ctx.nominal_terms.values())
    assert coxswain.AftcController(ctx).params["sideslip_compensation"] == "on"
    ctx.nominal_terms = ref.nominal_terms
    assert ctx.nominal_terms == ref.nominal_terms
    mine = coxswain.AftcController(ctx).params
    assert mine["sideslip_compensation"] == "model"
    assert mine["Delta"] == coxswain.AftcController(ref).params["Delta"]
    with pytest.raises(coxswain.ScenarioError, match="d22_v"):
        ctx.nominal_terms = {"d22_v": -1.0}


def test_a_non_finite_measurement_raises_the_fault_flag():
    c = coxswain.make_controller(coxswain.load("paper/straight-weak"))
    c.reset(coxswain.Measurement(0, 0, 5, 0, 1, 0, 0))
    assert c.update(coxswain.Measurement(0.01, math.nan, 5, 0, 1, 0, 0)) == (0.0, 0.0)
    assert c.fault


def test_values_unpack_compare_and_pickle():
    import pickle
    s = coxswain.VesselState(1, 2, psi=0.5)
    assert tuple(s) == (1.0, 2.0, 0.5, 0.0, 0.0, 0.0) and len(s) == 6
    assert pickle.loads(pickle.dumps(s)) == s
    assert repr(s) == "VesselState(x=1.0, y=2.0, psi=0.5, u=0.0, v=0.0, r=0.0)"
    assert coxswain.measure(2.0, s) == coxswain.Measurement(2.0, *s)
