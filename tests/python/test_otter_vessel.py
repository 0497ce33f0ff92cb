"""The 6-DOF Otter stepped from Python (Vessel('otter'), OtterState): PVS's steady state at full
thrust, mirror symmetry, and a closed loop written in Python that repeats coxswain.run's Otter
loop (src/sim/closed_loop.cpp: measure the horizontal state, update, allocate, step, wrap psi)
bit for bit."""
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

import coxswain

ROOT = Path(__file__).resolve().parents[2]
# PVS vehicles/otter.py stepped to equilibrium at full thrust with its 25 kg payload
# (tests/test_otter.cpp, docs/vessels.md): u, z, theta.
PVS_FULL_THRUST = (3.219740139501597, 0.0518353217286415, -0.042178126796559204)


def settle(step, seconds=60.0, h=0.01):
    state = coxswain.OtterState()
    for _ in range(round(seconds / h)):
        state = step(state, h)
    return state


def test_full_thrust_settles_at_pvss_steady_state_by_propellers_and_by_allocation():
    vessel = coxswain.Vessel("otter")
    n_max = vessel.propeller_limits[1]
    by_n = settle(lambda s, h: vessel.step_propellers(s, (n_max, n_max), h))
    # Full surge force, no yaw moment: the allocation gives both propellers n_max.
    tau = (vessel.limits.tau_u_max, 0.0)
    assert vessel.allocate(tau) == pytest.approx((n_max, n_max), rel=1e-15)
    by_tau = settle(lambda s, h: vessel.step(s, tau, h))
    for s in (by_n, by_tau):
        assert (s.u, s.z, s.theta) == pytest.approx(PVS_FULL_THRUST, abs=1e-9)
        assert s.v == 0.0 and s.r == 0.0 and s.phi == 0.0  # symmetric thrust: no lateral motion
        assert s.n == pytest.approx((n_max, n_max), rel=1e-12)  # the shafts reached the command


def test_mirrored_commands_give_mirrored_motion():
    # (tau_u, tau_r) and (tau_u, -tau_r): y, phi, psi, v, p, r and the shafts' roles swap.
    vessel = coxswain.Vessel("otter")
    a = b = coxswain.OtterState(u=1.0)
    for _ in range(2000):
        a = vessel.step(a, (80.0, 15.0), 0.01)
        b = vessel.step(b, (80.0, -15.0), 0.01)
    assert abs(a.psi) > 1.0  # it turned
    for name in ("x", "z", "theta", "u", "w", "q"):
        assert getattr(b, name) == pytest.approx(getattr(a, name), abs=1e-9), name
    for name in ("y", "phi", "psi", "v", "p", "r"):
        assert getattr(b, name) == pytest.approx(-getattr(a, name), abs=1e-9), name
    assert (b.n1, b.n2) == pytest.approx((a.n2, a.n1), abs=1e-9)


def python_otter_loop(s):
    """coxswain.run's Otter loop in Python; the recorded rows (state, commands, Otter columns)."""
    controller = coxswain.make_controller(s)
    vessel = coxswain.Vessel.from_scenario(s)
    h = s["control_period"]
    n = round(s["duration"] / h)
    state = vessel.initial_state(s.initial_state)
    controller.reset(coxswain.measure(0.0, state.horizontal()))
    rows = []
    for k in range(n + 1):
        t = k * h
        tau = controller.update(coxswain.measure(t, state.horizontal()))
        n_cmd = vessel.allocate(tau)
        rows.append((t, *state.horizontal(), *tau, state.z, state.phi, state.theta, *n_cmd,
                     state.n1, state.n2))
        if k == n:
            break
        state = vessel.step(state, tau, h, t=t)
    return np.array(rows)


@pytest.mark.parametrize("controller", ["los-pid", "aftc"])
def test_python_loop_equals_run_on_the_otter(controller):
    # The waypoint route in a constant 0.3 m/s current, 30 s, every period recorded.
    s = coxswain.load(ROOT / "examples/tune/otter-waypoints.yaml",
                      set={"duration": 30, "output.record_every": 1,
                           "controller.type": controller})
    reference = coxswain.run(s)
    rows = python_otter_loop(s)
    columns = ["t", "x", "y", "psi", "u", "v", "r", "tau_u_cmd", "tau_r_cmd", "z", "phi",
               "theta_pitch", "n1_cmd", "n2_cmd", "n1", "n2"]
    expected = np.column_stack([reference[c] for c in columns])
    assert rows.shape == expected.shape
    # n_cmd is recorded after the update of the same period: the row's allocation.
    assert np.array_equal(rows.view(np.uint64), expected.view(np.uint64))
    assert np.ptp(rows[:, 2]) > 5.0  # it moved across the route


def test_otter_state_fields_tuples_and_pickling():
    s = coxswain.OtterState(1, 2, 3, 0.1, 0.2, 0.3, 4, 5, 6, 0.4, 0.5, 0.6, 70, 80)
    assert s.eta == (1, 2, 3, 0.1, 0.2, 0.3) and s.nu == (4, 5, 6, 0.4, 0.5, 0.6)
    assert s.n == (70, 80) and len(s) == 14 and tuple(s) == (*s.eta, *s.nu, *s.n)
    assert s.horizontal() == coxswain.VesselState(1, 2, 0.3, 4, 5, 0.6)
    assert pickle.loads(pickle.dumps(s)) == s
    assert eval(repr(s), {"OtterState": coxswain.OtterState}) == s
    s.theta = -0.05
    assert s.eta[4] == -0.05


def test_initial_state_floats_in_its_trim_with_the_shafts_holding_the_run():
    vessel = coxswain.Vessel("otter")
    o = vessel.initial_state(coxswain.VesselState(x=1, y=2, psi=7.0, u=1.5, v=0.1, r=0.02))
    assert (o.x, o.y, o.u, o.v, o.r) == (1, 2, 1.5, 0.1, 0.02)
    assert o.psi == pytest.approx(7.0 - 2 * math.pi, abs=1e-15)
    assert o.n1 == o.n2
    k_pos = 0.02216 / 2
    for u in (0.0, 1.5, -0.5):
        o = vessel.initial_state(coxswain.VesselState(u=u))
        assert o.z > 0.03 and o.theta < -0.02  # sunk and trimmed (bow down) by the payload
        # An equilibrium: under the thrust of its own shaft speeds nothing but x changes.
        thrust = sum((k_pos if n >= 0 else 0.006445) * n * abs(n) for n in (o.n1, o.n2))
        rates = vessel.derivative(o, (thrust, 0.0))
        assert max(abs(x) for x in (*rates.eta[1:], *rates.nu)) < 1e-9
    # As PVS starts (vessel.otter.start: waterline): upright at the waterline, D11 u = T1 + T2
    # (D11 = 24.4 g / 6 knots).
    pvs = coxswain.Vessel.from_scenario(
        coxswain.load("paper/straight-weak",
                      set={"vessel": "{preset: otter, otter: {start: waterline}}"}))
    o = pvs.initial_state(coxswain.VesselState(u=1.5))
    assert (o.z, o.theta) == (0, 0)
    d11 = 24.4 * 9.81 / (6 * 0.5144)
    assert 2 * k_pos * o.n1 * abs(o.n1) == pytest.approx(d11 * 1.5, rel=1e-12)


def test_three_dof_and_six_dof_calls_do_not_mix():
    otter, usv = coxswain.Vessel("otter"), coxswain.Vessel("paper-usv")
    assert otter.six_dof and not usv.six_dof and usv.propeller_limits is None
    with pytest.raises(ValueError, match="6-DOF otter: step\\(\\) takes an OtterState"):
        otter.step(coxswain.VesselState(), (0, 0), 0.01)
    with pytest.raises(ValueError, match="'paper-usv' is a 3-DOF model"):
        usv.step(coxswain.OtterState(), (0, 0), 0.01)
    with pytest.raises(ValueError, match="rk4 only"):
        otter.step(coxswain.OtterState(), (0, 0), 0.01, integrator="euler")
    with pytest.raises(ValueError, match="cannot be set"):
        otter.params = coxswain.VesselParams()
    with pytest.raises(ValueError, match="3-DOF model: allocate"):
        usv.allocate((1, 0))
