# Paper, Section 6.1.1, Table 1, Figure 4: Straight-line path following under weak interference (eq. 94)
# Every value the paper leaves open is marked "(choice)" and explained in docs/reproduction.md.
name: straight-weak
description: >-
  Straight-line path following under weak interference (eq. 94). Reproduces the paper's Section 6.1.1, Table 1, Figure 4 (Appl. Sci. 2022, 12(5), 2696).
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
  deviation:             # Remark 1: f_bar = (1 + k) f; "about 10 percent" (Sec. 6)
    k_u: 0.1
    k_v: 0.1
    k_r: 0.1
initial_state:           # (choice) not given by the paper: cruising at u_d, heading north,
  x: 0                   # m, north    5 m east of the path's start
  y: 5                   # m, east
  psi_deg: 0
  u: 1                   # m/s
  v: 0
  r: 0
path:                    # (choice) the paper does not give the straight line
  type: straight
  x0: 0
  y0: 0
  heading_deg: 45
environment:
  disturbance:
    preset: paper-weak
controller:
  type: aftc
  u_d: 1.0               # m/s
  aftc:                  # gains as Sec. 6 lists them
    profile: paper       # the published laws (docs/equations.md, "Profiles")
    k_beta: 6
    Delta: 10
    k_s: 10
    k_r: 10
    k_psi: 12
    c_r: 0.83
    sigma_r: 0.001
    k_zeta_r: 0.01
    k_zeta_r1: 1
    k_zeta_r0: 0.01
    k_u: 25
    c_u: 0.95
    sigma_u: 0.001
    k_zeta_u: 0.01
    k_zeta_u1: 1
    k_zeta_u0: 0.01
    gamma: 0.6
    fcdo_boundary_layer: 0.5   # N s (choice, errata): the paper's sign() chatters at the
                               # control rate in discrete time (docs/reproduction.md)
output:
  record_every: 10       # every 0.1 s in timeseries.csv; metrics use every period
