extends: _common.yaml
name: hu2011_stuck_case_i
description: >
  Hu et al. 2011: Stuck case I: thruster 1 stuck at +0.5 N from t = 5 s, under AISMC, ASMC (K_I = 0) and a PID (ours). The disturbance
  has the paper's "time varying plus constant parts" (Sec. 4); its values are in the paper's
  missing Table 1, so the constant 5e-3 N·m per axis and the time-varying part 2e-3 [sin 0.1t,
  cos 0.1t, sin 0.2t] N·m are ours. The variant aismc_constant keeps the constant part only,
  Remark 5's condition for zero steady-state error. Inertia, geometry, gains and initial
  attitude are ours (Table 1 is missing); which thruster fails is ours. The variants aismc_outage and asmc_outage rerun the case with thruster 1 out instead, for the paper's stuck-versus-outage comparison.
faults:
  - {name: thruster1_stuck, kind: stuck, channels: [0], value: 0.5, onset: 5.0}
variants:                                      # the same fault case with thruster 1 out instead
  aismc_outage:
    faults: [{name: thruster1_outage, kind: outage, channels: [0], onset: 5.0}]
  asmc_outage:
    controller: {kind: adaptive_integral_sliding_mode, KI: 0.0}
    display.controllers.main: {label: "ASMC baseline (K_I = 0)", description: "the adaptive sliding mode on the conventional surface S = q̇ + K_P q"}
    faults: [{name: thruster1_outage, kind: outage, channels: [0], onset: 5.0}]
claims:
  - id: zero-error
    quote: "high precise attitude control with zero steady-error is successfully achieved using various scenarios of stuck failures in actuators"
    metric: aismc.steady_error
    paper: 0.0
    bound: 0.0001
    relation: less_than
    kind: known-mismatch
    reason: "'zero' read as max ‖q_v‖ over the last 20 s below 1e-4 (our bound). With the time-varying part of the disturbance (ours) the AISMC keeps a residual of 4.5e-04: the integral term rejects the constant part only, the sinusoids leave a forced response through the boundary layer."
  - id: zero-error-constant
    quote: "an integral feedback is involved, which will achieve zero steady-error in the presence of constant disturbance torques or stuck failures (Remark 5)"
    metric: aismc_constant.steady_error
    paper: 0.0
    bound: 0.0001
    relation: less_than
    kind: reproduces
    reason: "Remark 5's condition: the same run with the constant part of the disturbance only; 'zero' read as max ‖q_v‖ over the last 20 s below 1e-4 (our bound). Measured 2.6e-05."
  - id: aismc-vs-asmc
    quote: "the performance of the proposed design is better than the other two controllers"
    metric: asmc.steady_error / aismc.steady_error
    bound: 10.0
    relation: greater_than
    kind: reproduces
    reason: "steady error (max ‖q_v‖, last 20 s) of the ASMC, which has no integral term, over the AISMC's; 10x is our bound. Measured 33.2."
  - id: pid-vs-aismc
    quote: "for PID case, it exhibits poor performance in maneuvering"
    metric: pid.iae / aismc.iae
    bound: 1.1
    relation: greater_than
    kind: reproduces
    reason: "a transient test: the integrated attitude error ∫‖q_v‖ dt over the run, PID over AISMC, above 1.1 (our 10 % margin); PID form and gains are ours. Measured 3.63."
  - id: asmc-0.01
    quote: "for the ASMC, severe oscillations can be observed and also with large steady-state error in the range of 0.01 in value"
    metric: asmc.steady_error
    paper: 0.01
    relation: within_factor
    tolerance: 2.0
    kind: reproduces
    reason: "read as within a factor 2 of 0.01 (5e-3 to 2e-2; our reading) of max ‖q_v‖ over the last 20 s. Measured 0.0148."
  - id: settle-100s
    quote: "more settling time (about 100 s) is required due to the constant-like disturbance for the proposed controller"
    metric: aismc.settle_1e2
    paper: 100.0
    tolerance: 30.0
    kind: known-mismatch
    reason: "timing depends on the missing gains; with our K = 2000 the AISMC reaches ‖q_v‖ < 1e-2 for good after 36.4 s."
  - id: pid-worst
    quote: "better performances of the proposed AISMC scheme over ASMC and PID have been achieved (read: PID the worst)"
    metric: pid.steady_error - asmc.steady_error
    relation: greater_than
    kind: known-mismatch
    reason: "with our PID gains the PID ends more accurate than the ASMC (steady error, max ‖q_v‖ last 20 s); the paper's PID is unknown. Measured PID minus ASMC: -0.0083."
  - id: alpha1-bounded
    quote: "ensures that the parameters α̂i (i=1, 2) are bounded (Remark 2); Fig. 9 also presents the adaptive parameter estimates when the abrupt stuck occurs at t=5 s"
    figure: "Fig. 9"
    metric: aismc.alpha1_final / aismc.alpha1_late
    bound: 1.05
    relation: less_than
    kind: known-mismatch
    reason: "'bounded' read over our 200 s run as levelled off: α̂1 at the end within 5 % of its mean over the last 100 s (our bound). Measured 1.12: α̂1 is still rising at 200 s; in the reconstructed law (17) the leakage β_i² α̂_i dies out with β_i = β_i(0) e^(-η_i t), and ‖S‖ inside the boundary layer keeps feeding it."
  - id: alpha2-bounded
    quote: "ensures that the parameters α̂i (i=1, 2) are bounded (Remark 2); Fig. 9 also presents the adaptive parameter estimates when the abrupt stuck occurs at t=5 s"
    figure: "Fig. 9"
    metric: aismc.alpha2_final / aismc.alpha2_late
    bound: 1.05
    relation: less_than
    kind: known-mismatch
    reason: "'bounded' read over our 200 s run as levelled off: α̂2 at the end within 5 % of its mean over the last 100 s (our bound). Measured 1.33: α̂2 is still rising at 200 s; in the reconstructed law (17) the leakage β_i² α̂_i dies out with β_i = β_i(0) e^(-η_i t), and ‖S‖ inside the boundary layer keeps feeding it."
  - id: stuck-vs-outage-aismc
    quote: "stuck failures are even more difficulty to be handled compared with the outage failure case since their adverse effects add constant disturbances to the system"
    metric: aismc.iae / aismc_outage.iae
    bound: 1.1
    relation: greater_than
    kind: known-mismatch
    reason: "the AISMC's integrated error ∫‖q_v‖ dt under this stuck fault over the same run with thruster 1 out from 5 s, above 1.1 (our 10 % margin). Measured 0.961: the AISMC's integrated error is no larger under the stuck fault than under the outage (its integral term absorbs the stuck force as a constant torque)."
  - id: stuck-vs-outage-asmc
    quote: "stuck failures are even more difficulty to be handled compared with the outage failure case since their adverse effects add constant disturbances to the system"
    metric: asmc.steady_error / asmc_outage.steady_error
    bound: 1.1
    relation: greater_than
    kind: reproduces
    reason: "the ASMC's steady error (max ‖q_v‖, last 20 s) under this stuck fault over the same run with thruster 1 out from 5 s, above 1.1 (our 10 % margin): the stuck force acts as a constant torque the ASMC cannot integrate away. Measured 10.5."
  - id: stuck-force
    quote: "(fault model) the ith thruster gets stuck at F_f,i from the fault time"
    metric: aismc.faulty_force_final
    paper: 0.5
    tolerance: 1e-12
    kind: check
    reason: "the delivered force of the faulty thruster equals the stuck value"
