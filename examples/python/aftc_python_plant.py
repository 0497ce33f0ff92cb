#!/usr/bin/python3
"""AFTC from coxswain steering a plant written in Python.

The plant here is not coxswain's: the paper's 3-DOF model plus quadratic damping and actuators
that answer with a first-order lag, integrated by a Python RK4. The controller knows only its
nominal model (the paper's linear one), its limits and the path, and sees only the measurements;
the quadratic damping and the lag are model deviation it was not told about. Measured over 150 s:
the cross-track error falls from 6 m to an RMS of 0.10 m over the last 20 %; with a lag of 0.3 s
the yaw loop starts to oscillate (RMS 0.52 m, +-0.7 m): the backstepping design assumes the yaw
moment acts at once. Replace `plant_rhs` with your own simulator (or a gym environment's step)
and keep the loop.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/aftc_python_plant.py --out out/plant
"""
import argparse
import math
import os
import time

import numpy as np

import coxswain

NOMINAL = coxswain.VesselParams(m11=200, m22=250, m33=80, d11=70, d22=100, d33=50)
LIMITS = coxswain.ActuatorLimits(tau_u_min=-200, tau_u_max=200, tau_r_min=-100, tau_r_max=100)
QUADRATIC = (40.0, 120.0, 30.0)  # |u|u, |v|v, |r|r damping (kg/m, kg/m, kg m^2): not in NOMINAL
LAG = 0.2  # actuator time constant (s): not known to the controller either


def plant_rhs(z, tau_cmd):
    """State z = [x, y, psi, u, v, r, tau_u, tau_r]: eqs. (3)-(4) of the paper, plus quadratic
    damping and first-order actuators driven by the saturated command."""
    x, y, psi, u, v, r, tu, tr = z
    p, (qu, qv, qr) = NOMINAL, QUADRATIC
    return np.array([
        u * math.cos(psi) - v * math.sin(psi),
        u * math.sin(psi) + v * math.cos(psi),
        r,
        (p.m22 * v * r - p.d11 * u - qu * abs(u) * u + tu) / p.m11,
        (-p.m11 * u * r - p.d22 * v - qv * abs(v) * v) / p.m22,
        ((p.m11 - p.m22) * u * v - p.d33 * r - qr * abs(r) * r + tr) / p.m33,
        (tau_cmd[0] - tu) / LAG,
        (tau_cmd[1] - tr) / LAG,
    ])


def rk4(z, tau, h):
    k1 = plant_rhs(z, tau)
    k2 = plant_rhs(z + 0.5 * h * k1, tau)
    k3 = plant_rhs(z + 0.5 * h * k2, tau)
    k4 = plant_rhs(z + h * k3, tau)
    return z + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=150.0)
    ap.add_argument("--out", default="out/aftc_python_plant")
    args = ap.parse_args()
    h = 0.01
    path = {"type": "waypoints", "points": [[0, 0], [60, 0], [60, 60], [120, 60]],
            "corner_radius": 8}
    ctx = coxswain.ControllerContext(path=path, nominal=NOMINAL, limits=LIMITS, control_period=h,
                                     u_d=1.0)
    # The paper profile and gains, as the shipped scenarios give them, with the FCDO boundary layer.
    gains = coxswain.load("paper/straight-weak")
    aftc = coxswain.AftcController(ctx, {k: gains[f"controller.aftc.{k}"]
                                         for k in ("profile", "k_psi", "k_r", "k_u", "gamma",
                                                   "fcdo_boundary_layer")})
    z = np.array([0.0, 6.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0])  # 6 m off the first leg
    aftc.reset(coxswain.Measurement(0.0, *z[:6]))
    n = round(args.duration / h)
    log = np.empty((n, 5))
    spent = 0.0
    for k in range(n):
        t = k * h
        m = coxswain.Measurement(t, *z[:6])
        t0 = time.perf_counter()
        tau = aftc.update(m)
        spent += time.perf_counter() - t0
        sat = (min(max(tau[0], LIMITS.tau_u_min), LIMITS.tau_u_max),
               min(max(tau[1], LIMITS.tau_r_min), LIMITS.tau_r_max))
        g = aftc.guidance
        log[k] = (t, z[0], z[1], g["y_e"], sat[1])
        z = rk4(z, sat, h)
    tail = log[int(0.8 * n):, 3]
    print(f"cross-track error: start {log[0, 3]:.2f} m, last 20 %: RMS {np.sqrt(np.mean(tail**2)):.3f} m,"
          f" max {np.max(np.abs(tail)):.3f} m")
    print(f"AFTC update from Python: {spent / n * 1e6:.2f} us per call (incl. the Measurement)")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    os.makedirs(args.out, exist_ok=True)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    pts = np.array([ctx.path_point(s) for s in np.linspace(0, 200, 400)])
    a.plot(pts[:, 1], pts[:, 0], "k--", lw=1, label="path")
    a.plot(log[:, 2], log[:, 1], "tab:red", label="Python plant under AFTC")
    a.set_xlabel("East y (m)")
    a.set_ylabel("North x (m)")
    a.set_aspect("equal", adjustable="datalim")
    a.legend()
    b.plot(log[:, 0], log[:, 3], "tab:red")
    b.set_xlabel("t (s)")
    b.set_ylabel("cross-track error y_e (m)")
    fig.tight_layout()
    out = os.path.join(args.out, "aftc_python_plant.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
