# The field battery: ordinary missions a user would try, generated from the grid of the `field`
# section below and run by `coxswain field` (docs/field.md: the grid, the starts, the durations,
# the feasibility check and the success criterion). The rest of the file is the scenario every
# case starts from; each case sets the vessel, the path, the start, the speed, the disturbance,
# the current, the weather and the duration as --set overrides, so `coxswain field --case N`
# reruns any case.
name: field-battery
description: >-
  The field battery of docs/field.md, every vessel preset on straight lines, the paper's sine,
  circles and corner missions, starting on and off the path at every heading, at rest and
  cruising, with and without disturbances, currents and weather, at half to twice the vessel's
  nominal speed.
duration: 100             # s; each case sets its own (docs/field.md, "Starts and durations")
control_period: 0.01      # s, as the paper's scenarios
integrator:
  method: rk4
  substeps: 1
vessel:
  preset: paper-usv       # each case sets its own (and the 3-DOF ones their deviation, below)
controller:
  type: aftc              # every gain at its default: the battery judges what a user gets
  los_pid:
    guidance: {law: ilos} # the integral LOS a user picks in a current (Borhaug et al. 2008)
output:
  record_every: 10
  lyapunov: false         # not judged; `--case N` runs faster without it

field:
  # One line per vessel preset: its name, the speed it is nominally commanded at (m/s) and, for
  # the 3-DOF models, Remark 1's deviation of the true plant from the nominal one (the paper's
  # "about 10 percent"); the Otter's is its 6 DOF, which the controllers do not model. Then the
  # sensor sets of the sensors axis (cycled): full-scale hulls with GNSS, the model-basin hulls
  # with optical motion capture, each with the navigation filter's default (ekf). Then the
  # weather of the weather axis (cycled): calm and the breeze preset (a gentle breeze and its
  # sea, scaled to the hull) for the hulls with wind and hull data; calm for the others
  # (paper-usv has no length to scale a weather to, the CyberShip II presets no wind areas or
  # hull data).
  vessels:
    - {preset: paper-usv, speed: 1.0, deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1},  # the paper's u_d
       sensors: [perfect, rtk-gnss-compass, gnss-compass], weather: [calm, calm]}
    # (choice) 0.2 m/s: a model-basin speed of the 1.255 m model ship, linear damping only
    - {preset: cybership2-diagonal, speed: 0.2, deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1},
       sensors: [perfect, motion-capture, motion-capture-dropouts], weather: [calm, calm]}
    # the full model at its preset's nominal speed (docs/vessels.md)
    - {preset: cybership2, speed: 0.3, deviation: {k_u: 0.1, k_v: 0.1, k_r: 0.1},
       sensors: [perfect, motion-capture, motion-capture-dropouts], weather: [calm, calm]}
    - {preset: otter, speed: 1.5,                 # its preset's nominal speed
       sensors: [perfect, rtk-gnss-compass, gnss-compass], weather: [calm, breeze]}
    - {preset: wam-v, speed: 1.5,                 # its preset's nominal speed
       sensors: [perfect, rtk-gnss-compass, gnss-compass], weather: [calm, breeze]}
  # Each path: a scenario path section (or a corner mission, generated), the distance sailed
  # along it (m), besides the way from the start to the path, before the judged tail, and the
  # path variable of the point the starts are placed from (start_theta, default 0).
  paths:
    - {name: straight, length: 100, path: {type: straight}}
    - {name: sine, length: 150, path: {type: sine, amplitude: 20, wavelength: 20},  # Sec. 6.1.2
       start_theta: 31.41592653589793}   # pi/2 lambda: starts placed from its first crest
    - {name: circle, length: 160, path: {type: circle, radius: 50}}
    - {name: corner-30, length: 200, corner: {turn_deg: 30, corner_radius: 20}}
    - {name: corner-60, length: 200, corner: {turn_deg: 60, corner_radius: 20}}
    - {name: corner-90, length: 200, corner: {turn_deg: 90, corner_radius: 20}}
    - {name: corner-120, length: 200, corner: {turn_deg: 120, corner_radius: 20}}
    - {name: corner-150, length: 200, corner: {turn_deg: 150, corner_radius: 20}}
  offsets: [0, 10, 50, 200]                              # m from the path's start
  headings_deg: [0, 45, 90, 135, 180, 225, 270, 315]     # from the path's tangent at its start
  # Written for paper-usv's limits (reference_limits) and scaled to each vessel's own.
  disturbances:
    - {name: none}
    - {name: paper-weak, preset: paper-weak}             # eq. (94)
    - {name: paper-strong, preset: paper-strong}         # eq. (95)
    - {name: bias, constant: {u: 20, v: 5, r: 10}}       # N, N, N m: 5 %, 1.25 %, 5 % of the limits
  reference_limits: {tau_u_max: 400, tau_r_max: 200}
  motions: [rest, cruising]                              # cycled over the grid
  speed_factors: [0.5, 1, 1.5, 2]                        # cycled over the grid
  # Cycled over the grid, as fractions of the vessel's nominal speed, across the path's tangent
  # at the start point: none, a constant one, a Gauss-Markov one (time constant, our choice).
  currents:
    - {name: none}
    - {name: constant, speed: 0.2}
    - {name: gauss-markov, speed: 0.15, speed_std: 0.05, direction_std_deg: 20, time_constant: 60}
  margin_time_constants: 2                               # duration margin, in m11 / d11
  feasibility: {thrust_fraction: 1.0}                    # the whole of each limit
