# Paper, Section 6.2.2, Table 4, Figure 7: Curve path following under strong interference (eq. 95)
# Every value the paper leaves open is marked "(choice)" and explained in docs/reproduction.md.
name: curve-strong
description: >-
  Curve path following under strong interference (eq. 95). Reproduces the paper's Section 6.2.2, Table 4, Figure 7 (Appl. Sci. 2022, 12(5), 2696).
duration: 200            # s (choice: the paper does not state its horizon)
control_period: 0.01     # s (choice)
integrator:
  method: rk4
  substeps: 1
vessel:
  preset: paper-usv      # (choice) paper's ref. [39] unidentified; errata's diagonal set
  limits:                # (choice) tight enough that saturation acts in the initial transient
    tau_u_min: -200      # N
    tau_u_max: 200
    tau_r_min: -100      # N m
    tau_r_max: 100
  deviation:             # Remark 1: f_bar = (1 + k) f; "about 20 %" (Sec. 6)
    k_u: 0.2
    k_v: 0.2
    k_r: 0.2
initial_state:           # (choice) not given by the paper: cruising at u_d, heading north,
  x: 0                   # m, north    5 m east of the path's start
  y: 5                   # m, east
  psi_deg: 0
  u: 1                   # m/s
  v: 0
  r: 0
path:                    # Sec. 6.1.2: p_d(theta) = [20 sin(theta/20) + theta, theta]
  type: sine
  amplitude: 20
  wavelength: 20
environment:
  disturbance:
    preset: paper-strong
controller:
  type: aftc
  u_d: 1.0               # m/s
  aftc:                  # gains as Sec. 6 lists them
    profile: paper       # the published laws (docs/equations.md, "Profiles")
    k_beta: 6
    Delta: 10
    k_s: 10
    k_r: 12
    k_psi: 12
    c_r: 7.6
    sigma_r: 0.001
    k_zeta_r: 0.01
    k_zeta_r1: 1
    k_zeta_r0: 0.01
    k_u: 10.01           # as printed in Sec. 6.2.1, whose list is cut off after it
    c_u: 1.8
    sigma_u: 0.001
    k_zeta_u: 0.01
    k_zeta_u1: 1
    k_zeta_u0: 0.01
    gamma: 0.6
    fcdo_boundary_layer: 0.5   # N s (choice, errata): the paper's sign() chatters at the
                               # control rate in discrete time (docs/reproduction.md)
output:
  record_every: 10       # every 0.1 s in timeseries.csv; metrics use every period
