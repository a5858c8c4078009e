extends: _common.yaml
name: hu2011_stuck_case_i
description: >
  Hu et al. 2011: Stuck case I: thruster 1 stuck at +0.5 N from t = 5 s, under AISMC, ASMC (K_I = 0) and a PID (ours). Constant disturbance
  only, so that the integral term's zero steady-state error is visible. Inertia, geometry,
  gains and initial attitude are ours (the paper's Table 1 is missing); which thruster fails is ours.
faults:
  - {name: thruster1_stuck, kind: stuck, channels: [0], value: 0.5, onset: 5.0}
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
  - id: asmc-0.01
    quote: "for the ASMC, severe oscillations can be observed and also with large steady-state error in the range of 0.01 in value"
    metric: asmc.steady_error
    paper: 0.0265
    tolerance: 0.0235
    kind: reproduces
    reason: "'in the range of 0.01' read as 3e-3 to 5e-2 (max ‖q_v‖, last 20 s)"
  - id: settle-100s
    quote: "more settling time (about 100 s) is required due to the constant-like disturbance for the proposed controller"
    metric: aismc.settle_1e2
    paper: 100.0
    tolerance: 30.0
    kind: known-mismatch
    reason: "timing depends on the missing gains; with our K = 2000 the AISMC reaches ‖q_v‖ < 1e-2 in about 35 s"
  - id: pid-worst
    quote: "better performances of the proposed AISMC scheme over ASMC and PID have been achieved (read: PID the worst)"
    metric: pid.steady_error - asmc.steady_error
    relation: greater_than
    kind: known-mismatch
    reason: "with our PID gains the PID ends more accurate than the ASMC; the paper's PID is unknown"
  - id: stuck-force
    quote: "(fault model) the ith thruster gets stuck at F_f,i from the fault time"
    metric: aismc.faulty_force_final
    paper: 0.5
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
