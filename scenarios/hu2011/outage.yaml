extends: _common.yaml
name: hu2011_outage
description: >
  Hu et al. 2011: Thruster 1 out (stuck at zero) from t = 5 s, under AISMC, ASMC (K_I = 0) and a PID (ours). The disturbance
  has the paper's "time varying plus constant parts" (Sec. 4); its values are in the paper's
  missing Table 1, so the constant 5e-3 N·m per axis and the time-varying part 2e-3 [sin 0.1t,
  cos 0.1t, sin 0.2t] N·m are ours. The variant aismc_constant keeps the constant part only,
  Remark 5's condition for zero steady-state error. Inertia, geometry, gains and initial
  attitude are ours (Table 1 is missing); which thruster fails is ours.
faults:
  - {name: thruster1_outage, kind: outage, channels: [0], onset: 5.0}
claims:
  - id: zero-error
    quote: "high precise attitude control with zero steady-error is successfully achieved using various scenarios of stuck failures in actuators"
    metric: aismc.steady_error
    paper: 0.0
    bound: 0.0001
    relation: less_than
    kind: known-mismatch
    reason: "'zero' read as max ‖q_v‖ over the last 20 s below 1e-4 (our bound). With the time-varying part of the disturbance (ours) the AISMC keeps a residual of 4.8e-04: the integral term rejects the constant part only, the sinusoids leave a forced response through the boundary layer."
  - id: zero-error-constant
    quote: "an integral feedback is involved, which will achieve zero steady-error in the presence of constant disturbance torques or stuck failures (Remark 5)"
    metric: aismc_constant.steady_error
    paper: 0.0
    bound: 0.0001
    relation: less_than
    kind: reproduces
    reason: "Remark 5's condition: the same run with the constant part of the disturbance only; 'zero' read as max ‖q_v‖ over the last 20 s below 1e-4 (our bound). Measured 1.6e-07."
  - id: aismc-vs-asmc
    quote: "the performance of the proposed design is better than the other two controllers"
    metric: asmc.steady_error / aismc.steady_error
    bound: 10.0
    relation: greater_than
    kind: known-mismatch
    reason: "steady error (max ‖q_v‖, last 20 s) of the ASMC, which has no integral term, over the AISMC's; 10x is our bound. Measured 2.93: the AISMC is more accurate, but by less than our 10x once the time-varying part (ours) sets both residuals."
  - id: pid-vs-aismc
    quote: "for PID case, it exhibits poor performance in maneuvering"
    metric: pid.iae / aismc.iae
    bound: 1.1
    relation: greater_than
    kind: reproduces
    reason: "a transient test: the integrated attitude error ∫‖q_v‖ dt over the run, PID over AISMC, above 1.1 (our 10 % margin); PID form and gains are ours. Measured 3.82."
  - id: stuck-force
    quote: "(fault model) the ith thruster gets stuck at F_f,i from the fault time"
    metric: aismc.faulty_force_final
    paper: 0.0
    tolerance: 1e-12
    kind: check
    reason: "the delivered force of the faulty thruster equals the stuck value"
