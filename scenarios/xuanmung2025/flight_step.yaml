extends: _common.yaml
name: xuanmung2025_flight_step
description: >
  Xuan-Mung et al. 2025, §4.3, Figs. 5-6 and Table 3 (experiment row), re-created in
  simulation: from hover, the step to (25°, 25°, 30°) roll/pitch/yaw with the controller at
  400 Hz (zero-order hold) on a 2.5e-4 s plant step. The printed law cannot follow this step:
  the virtual rate asks for 180-470°/s against the 45°/s bound and the filter overflows
  within milliseconds. The "modified" variant, ours, caps the virtual rate
  at 0.95·c2 and floors χ3 at χ1 (the printed χ3 chatters into a limit cycle at 400 Hz); the
  other variants keep one or both printed pieces, so every claim on the "modified" variant is
  of kind `modified`. The paper's numbers are from real flight and serve as loose
  plausibility bands; its 0.8° steady band reflects flight noise and wind this simulation
  does not have, so it is not claimed here (the noise-free error is about 1e-6 rad).
reference:
  euler321_deg: [30, 25, 25]            # [yaw, pitch, roll] = x_d1 of Table 2
integrator: {method: rk4, step: 2.5e-4, duration: 3.0, control_period: 0.0025, record_every: 10}
controller: {rate_cap: 0.95, chi3_rule: floor_chi1}   # the modified scheme runs live; the panel switches back
display:
  controllers:
    main: {label: "Proposed law, modified (ours): rate cap 0.95·c₂, χ₃ floored at χ₁", description: "the backstepping (16)-(25) with our virtual-rate cap and χ3 floor, which let it follow the step at 400 Hz"}
variants:
  modified:
    display.controllers.main: {label: "Proposed law, modified (ours): rate cap 0.95·c₂, χ₃ floored at χ₁", description: "the backstepping (16)-(25) with our virtual-rate cap and χ3 floor, which let it follow the step at 400 Hz"}
  printed_chi3:
    controller: {rate_cap: 0.95, chi3_rule: printed}
    display.controllers.main: {label: "Proposed law, rate cap only (ours)", description: "the backstepping (16)-(25) with our virtual-rate cap and the printed χ3 (24)"}
  printed:
    controller: {rate_cap: 0.0, chi3_rule: printed}
    display.controllers.main: {label: "Proposed: constrained finite-time backstepping (16)-(25), as printed", description: "the printed law, which cannot follow this step (its filter overflows)"}
  pd_ours:                              # the baselines have no filter: no e_f signals or metrics
    controller: {kind: quadrotor_pd, kp: 36.0, kd: 12.0}
    display.controllers.main: {label: "Euler-angle PD baseline (ours)", description: "u = J(-kp (Θ - Θ_r) - kd ω): the paper implements no baseline"}
    record: &baseline_record [euler, euler_rate, euler_error, omega, torque, rotor_thrust, disturbance_hat]
    metrics: &baseline_metrics
      - {name: max_attitude, kind: max_abs, signal: euler}
      - {name: max_euler_rate, kind: max_abs, signal: euler_rate}
      - {name: settle_0p8deg, kind: settling_time, signal: euler_error, reduce: max_abs, threshold: 0.013962634015954637}
      - {name: crossing, kind: crossing, signal: euler_error}
  backstepping_ours:
    controller: {kind: quadrotor_backstepping, k1: 3.0, k2: 8.0}
    display.controllers.main: {label: "Classic backstepping baseline (ours)", description: "unconstrained backstepping on the Euler angles: the paper implements no baseline"}
    record: *baseline_record
    metrics: *baseline_metrics
figures:
  - {id: "Fig. 5a", title: "Attitude step (25°, 25°, 30°)", signal: euler, scale: 57.29577951308232, bands: [36.0],
     variants: [modified, printed_chi3, pd_ours, backstepping_ours], ylabel: "Θ (deg)"}
  - {id: "Fig. 5b", title: "Attitude tracking error", signal: euler_error, scale: 57.29577951308232,
     variants: [modified, printed_chi3], ylabel: "Θ - Θd (deg)"}
  - {id: "Fig. 5c", title: "Euler rates (±45°/s bounds)", signal: euler_rate, scale: 57.29577951308232, bands: [45.0],
     variants: [modified, printed_chi3, pd_ours, backstepping_ours], ylabel: "Θ̇ (deg/s)"}
  - {id: "Fig. 5d", title: "Control torques", signal: torque, variants: [modified, printed_chi3], ylabel: "u (N·m)"}
  - {id: "Fig. 6a", title: "Filter errors e_f", signal: filter_error, variants: [modified, printed_chi3], ylabel: "e_f"}
  - {id: "Fig. 6b", title: "Disturbance estimates d̂", signal: disturbance_hat, variants: [modified], ylabel: "d̂ (rad/s²)"}
claims:
  - id: F1
    quote: "the quadcopter takes 1.2 s to reach all the attitude setpoints"
    figure: "Fig. 5a"
    metric: modified.settle_0p8deg
    paper: 1.2
    relation: within_factor
    tolerance: 1.5
    kind: modified
    reason: "modified scheme (ours: rate cap, χ3 floor); 'reached' taken as within the paper's 0.8° error band; real flight, so a factor-1.5 band"
  - id: F3
    quote: "The attitude tracking errors converge to the origin without any overshoot"
    figure: "Fig. 5b"
    metric: modified.crossing
    paper: 0.0
    relation: at_most
    tolerance: 0.00017453292519943296   # 0.01°
    kind: known-mismatch
    reason: "'without any overshoot' read as no excursion past the set point beyond 0.01° (numerical zero): the modified scheme passes yaw's set point by about 0.09°"
  - id: F4
    quote: "During the transient time and settling time, all attitude values remain within their given limits"
    figure: "Fig. 5a"
    metric: modified.max_attitude
    paper: 0.6283185307179586
    relation: less_than
    kind: modified
    reason: "modified scheme (ours: rate cap, χ3 floor); the attitude limit c1 = 36°"
  - id: F5
    quote: "the angular rates strictly follow the given constraints"
    figure: "Fig. 5c"
    metric: modified.max_euler_rate
    paper: 0.7853981633974483
    relation: less_than
    kind: modified
    reason: "on Θ̇, which the design constrains"
  - id: F6
    quote: "the filter errors exhibit small initial transients but quickly converge to zero within approximately 1.2 s"
    figure: "Fig. 6a"
    metric: modified.filter_settle
    paper: 1.2
    relation: at_most
    tolerance: 0.2
    kind: modified
    reason: "'within approximately 1.2 s' read as a bound: |e_f| < 0.01 on every axis thereafter"
  - id: F7
    quote: "Table 3, Proposed (experiment): convergence time 1.2 s, steady-state error 0.8 deg (the printed law)"
    metric: printed.settle_0p8deg
    paper: 1.2
    relation: within_factor
    tolerance: 1.5
    kind: known-mismatch
    reason: "the printed law (no rate cap) overflows within milliseconds on this step (see the description): the paper must have used something it does not describe"
  - id: F8
    quote: "The attitude tracking errors converge to the origin without any overshoot (printed χ3 rule at 400 Hz)"
    figure: "Fig. 5b"
    metric: printed_chi3.crossing
    paper: 0.0
    relation: at_most
    tolerance: 0.0017453292519943296    # 0.1°
    kind: known-mismatch
    reason: "the printed χ3 term is a relay near zero; at 400 Hz the loop rings about the set point (0.5-1° past it, depending on the integration step; about ±2° with the filter updated at 400 Hz)"
  - id: F9
    quote: "After the transients, all the torques stabilize with small amplitudes"
    figure: "Fig. 5d"
    metric: printed_chi3.steady_torque_rms - modified.steady_torque_rms
    relation: less_than
    kind: known-mismatch
    reason: "the printed χ3 term acts as a relay of amplitude 1/τ; its torque chatter is far above the regularised law's (the paper's filter (22))"
