extends: _common.yaml
name: hu2011_outage
description: >
  Hu et al. 2011: Thruster 1 out (stuck at zero) from t = 5 s, under AISMC, ASMC (K_I = 0) and a PID (ours). Constant disturbance
  only, so that the integral term's zero steady-state error is visible. Inertia, geometry,
  gains and initial attitude are ours (the paper's Table 1 is missing); which thruster fails is ours.
faults:
  - {name: thruster1_outage, kind: outage, channels: [0], onset: 5.0}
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
  - id: stuck-force
    quote: "(fault model) the ith thruster gets stuck at F_f,i from the fault time"
    metric: aismc.faulty_force_final
    paper: 0.0
    tolerance: 1.0e-12
    kind: check
    reason: "the delivered force of the faulty thruster equals the stuck value"
metrics:
  - {name: steady_error, kind: steady_state_max, signal: attitude_error_vector, window: 20.0}
  - {name: settle_1e2, kind: settling_time, signal: attitude_error_vector, threshold: 0.01}
  - {name: settle_1e3, kind: settling_time, signal: attitude_error_vector, threshold: 0.001}
  - {name: peak_force, kind: max, signal: actuator_output}
  - {name: fuel, kind: effort, signal: actuator_output}
  - {name: faulty_force_final, kind: final, signal: actuator_output, component: 0}
