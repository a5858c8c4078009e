extends: _common.yaml
name: hu2011_normal
description: >
  Hu et al. 2011: Normal operation (no fault), under AISMC, ASMC (K_I = 0) and a PID (ours). Constant disturbance
  only, so that the integral term's zero steady-state error is visible. Inertia, geometry,
  gains and initial attitude are ours (the paper's Table 1 is missing); which thruster fails is ours.
claims:
  - id: zero-error
    quote: "high precise attitude control with zero steady-error is successfully achieved using various scenarios of stuck failures in actuators"
    metric: aismc.steady_error
    paper: 0.0001
    relation: less_than
    kind: reproduces
    reason: "max ‖q_v‖ over the last 20 s below 1e-4 (the research runs: 5e-8 to 9e-5 with these placeholders)"
  - id: aismc-vs-asmc
    quote: "the performance of the proposed design is better than the other two controllers"
    metric: asmc.steady_error / aismc.steady_error
    paper: 10.0
    relation: greater_than
    kind: reproduces
    reason: "ASMC has no integral term: a steady offset against the constant torque"
  - id: pid-vs-aismc
    quote: "for PID case, it exhibits poor performance in maneuvering"
    metric: pid.steady_error / aismc.steady_error
    paper: 1.0
    relation: greater_than
    kind: reproduces
    reason: "PID form and gains are ours"
