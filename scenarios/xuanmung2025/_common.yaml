# Xuan-Mung et al. (2025), Mathematics 13(11) 1810: the quadrotor, observer and law shared by
# every case (the paper's Section 4, Tables 1-2). Table 1 inertias
# and arm length; the plus-configuration mixer (41) with our signs; Table 2 gains with the
# equations' naming (k11, k12 on e1; k21, k22 on e2). What the paper leaves out (step,
# duration, observer and filter start, the derivative the observer needs) is ours and named.
plant:
  kind: quadrotor_attitude
  inertia: [0.0119, 0.0131, 0.0232]                   # kg·m², Table 1
  rotors: {kind: plus, arm_length: 0.225, drag_ratio: 0.05}
  initial: {euler_deg: [0, 0, 0], omega_deg: [0, 0, 0]}
observer:
  kind: finite_time_disturbance
  alpha: 0.7
  lam: 5.0
  lam_p: 1.0
  lam_pp: 2.0
  gamma1: 0.1
  gamma2: 0.01
  derivative: filtered                                # ours: the paper does not say how η̇2 is obtained
  derivative_time_constant: 0.002
controller:
  kind: constrained_backstepping
  c1_deg: [36, 36, 36]                                # π/5
  c2_deg: [45, 45, 45]                                # π/4 rad/s, on Θ̇
  chi1: 0.7
  chi2: 1.5
  k11: 1.0
  k12: 2.0
  k21: 10.0
  k22: 30.0
  tau: 0.01
  chi3_rule: printed
  rate_cap: 0.0                                       # the printed law
controller_options:
  pd: {kind: quadrotor_pd, kp: 36.0, kd: 12.0}                 # ours (the paper has no baseline)
  backstepping: {kind: quadrotor_backstepping, k1: 3.0, k2: 8.0}   # ours
faults:
  - {name: rotor1_weak, kind: loss_of_effectiveness, channels: [0], value: 0.7, onset: 0.5, enabled: false}
  - {name: rotor2_stuck, kind: stuck, channels: [1], value: 0.0, onset: 0.5, enabled: false}
record: [euler, euler_rate, euler_error, omega, torque, rotor_thrust, filter_error, virtual_rate,
         disturbance_hat, lumped_disturbance, disturbance_estimate_error]
metrics:
  - {name: max_attitude, kind: max_abs, signal: euler}
  - {name: max_euler_rate, kind: max_abs, signal: euler_rate}
  - {name: max_body_rate, kind: max_abs, signal: omega}
  - {name: settle_1deg, kind: settling_time, signal: euler_error, reduce: max_abs, threshold: 0.017453292519943295}
  - {name: settle_0p8deg, kind: settling_time, signal: euler_error, reduce: max_abs, threshold: 0.013962634015954637}
  - {name: crossing, kind: crossing, signal: euler_error}
  - {name: steady_error, kind: steady_state_max, signal: euler_error, reduce: max_abs, window: 0.5}
  - {name: final_error, kind: final, signal: euler_error, reduce: max_abs}
  - {name: steady_torque_rms, kind: rmse, signal: torque, window: 1.0}
  - {name: filter_settle, kind: settling_time, signal: filter_error, reduce: max_abs, threshold: 0.01}
# How the lab names the laws, observer, faults and gains (the names above stay the API paths).
display:
  laws:
    constrained_backstepping:
      label: "Proposed: constrained finite-time backstepping with fast filter (16)-(25)"
      description: "Xuan-Mung et al.'s backstepping on the transformed errors ε = x/(c² - x²) (16)-(19), virtual control (21), fast finite-time filter (23)-(24) and control law (25)"
      gains:
        c1_deg: {symbol: "c₁", unit: "deg", equation: "(2), Table 2 (π/5)", description: "attitude bound"}
        c2_deg: {symbol: "c₂", unit: "deg/s", equation: "(2), Table 2 (π/4)", description: "Euler-rate bound"}
        chi1: {symbol: "χ₁", unit: "1", equation: "(21), (25), Table 2", description: "power in (0, 1)"}
        chi2: {symbol: "χ₂", unit: "1", equation: "(21), (25), Table 2", description: "power above 1"}
        k11: {symbol: "k₁₁", unit: "1/s", equation: "(21), Table 2", description: "e1, sig^χ1 term"}
        k12: {symbol: "k₁₂", unit: "1/s", equation: "(21), Table 2", description: "e1, sig^χ2 term"}
        k21: {symbol: "k₂₁", unit: "1/s", equation: "(25), Table 2", description: "e2, sig^χ1 term"}
        k22: {symbol: "k₂₂", unit: "1/s", equation: "(25), Table 2", description: "e2, sig^χ2 term"}
        tau: {symbol: "τ", unit: "s", equation: "(23), Table 2", description: "filter constant"}
        rate_cap: {symbol: "ν̄₁/c₂", unit: "1", equation: "ours (0 = the printed law)", description: "cap on the virtual rate"}
    quadrotor_pd:
      label: "Euler-angle PD baseline (ours)"
      description: "u = J(-kp (Θ - Θ_r) - kd ω): the paper implements no baseline, this one is ours"
      gains:
        kp: {symbol: "k_p", unit: "1/s²", equation: "ours"}
        kd: {symbol: "k_d", unit: "1/s", equation: "ours"}
    quadrotor_backstepping:
      label: "Classic backstepping baseline (ours)"
      description: "unconstrained backstepping on the Euler angles: the paper implements no baseline, this one is ours"
      gains:
        k1: {symbol: "k₁", unit: "1/s", equation: "ours", description: "outer loop"}
        k2: {symbol: "k₂", unit: "1/s", equation: "ours", description: "inner loop"}
  observers:
    finite_time_disturbance:
      label: "Proposed: finite-time disturbance observer (6)-(12)"
      description: "Xuan-Mung et al.'s unknown-input observer of the lumped disturbance, per axis"
      gains:
        alpha: {symbol: "α", unit: "1", equation: "(10), Table 2"}
        lam: {symbol: "λᵢ", unit: "1", equation: "(10), Table 2 (mapping ours)", description: "sig^αi gain"}
        lam_p: {symbol: "λᵢ′", unit: "1", equation: "(10), Table 2 (mapping ours)", description: "sig^αi′ gain"}
        lam_pp: {symbol: "λᵢ″", unit: "1", equation: "(10), Table 2 (mapping ours)", description: "linear gain"}
        gamma1: {symbol: "γ₁", unit: "1/s", equation: "(6)-(7), Table 2"}
        gamma2: {symbol: "γ₂", unit: "1", equation: "(8), Table 2", description: "cancels out of (9)-(11)"}
        derivative_time_constant: {symbol: "T_f", unit: "s", equation: "ours", description: "filtered derivative of η2"}
        eta_hat0: {symbol: "η̂(0)", unit: "rad, rad/s", equation: "ours"}
  faults:
    rotor1_weak:
      label: "Rotor 1 at 70 % (ours)"
      description: "loss of effectiveness of rotor 1 from t = 0.5 s; off by default: the paper has no faults"
    rotor2_stuck:
      label: "Rotor 2 stuck (ours)"
      description: "rotor 2 stuck at zero thrust from t = 0.5 s; off by default: the paper has no faults"
