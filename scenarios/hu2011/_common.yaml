# Hu, Zhang, Huo & Xiao (2011), Chinese Journal of Aeronautics 24: the model shared by every
# case. The extraction lost Table 1 and Eq. (28): the inertia, thruster geometry, initial
# attitude, disturbance values, gains, step and duration below are OURS, kept as named
# parameters; only θ = 5°, the 45° in-plane direction, the fault time 5 s, the stuck values
# ±0.5 / ±1.0 and the disturbance's form ("time varying plus constant parts", Sec. 4) are the
# paper's.
plant:
  kind: rigid_spacecraft
  inertia: [[20, 0, 0.9], [0, 17, 0], [0.9, 0, 15]]            # ours
  initial:
    q: [0.8832, 0.3, -0.2, -0.3]                               # ours (q0 = sqrt(1 - 0.22))
    omega: [0, 0, 0]
actuators:
  thrusters: {kind: square_canted, d: 1.0, c: 0.5, cant_deg: 5.0, pattern: alt}   # d, c, pattern ours
  allocation: transpose                                        # u = Dᵀ v, as reconstructed
disturbance:
  terms:
    - {kind: constant, value: [0.005, 0.005, 0.005]}           # constant part (value ours)
    - kind: sinusoid                                           # time-varying part (amplitude, frequencies ours)
      amplitude: [0.002, 0.002, 0.002]                         # 2e-3 [sin 0.1t, cos 0.1t, sin 0.2t] N·m
      frequency: [0.1, 0.1, 0.2]
      phase: [0.0, 1.5707963267948966, 0.0]
reference: {quaternion: [1, 0, 0, 0]}
controller:
  kind: adaptive_integral_sliding_mode
  KP: 0.3
  KI: 0.02
  K: 2000.0
  lam: 0.1
  gamma: [1.0, 1.0]
  eta: [0.1, 0.1]
  beta0: [1.0, 1.0]
  alpha0: [0.0, 0.0]
  eps: 0.01
controller_options:
  asmc: {kind: adaptive_integral_sliding_mode, KP: 0.3, KI: 0.0, K: 2000.0, lam: 0.1, eps: 0.01}
  pid: {kind: quaternion_pid, kp: 180.0, ki: 12.0, kd: 300.0}
variants:
  aismc: {}
  asmc:
    controller: {kind: adaptive_integral_sliding_mode, KI: 0.0}
    display.controllers.main: {label: "ASMC baseline (K_I = 0)", description: "the adaptive sliding mode on the conventional surface S = q̇ + K_P q"}
  pid:
    controller: {kind: quaternion_pid, kp: 180.0, ki: 12.0, kd: 300.0}           # form and gains ours
    display.controllers.main: {label: "PID baseline (ours)", description: "v = -(kp q_v + ki ∫q_v + kd ω): form and gains ours"}
    record: [q, omega, attitude_error_vector, actuator_output, command, torque]
    metrics:                                                   # the PID has no adaptive estimates
      - {name: steady_error, kind: steady_state_max, signal: attitude_error_vector, window: 20.0}
      - {name: iae, kind: effort, signal: attitude_error_vector}
      - {name: settle_1e2, kind: settling_time, signal: attitude_error_vector, threshold: 0.01}
      - {name: settle_1e3, kind: settling_time, signal: attitude_error_vector, threshold: 0.001}
      - {name: peak_force, kind: max, signal: actuator_output}
      - {name: fuel, kind: effort, signal: actuator_output}
  aismc_constant:                                              # Remark 5's condition: the constant part only
    disturbance: {terms: [{kind: constant, value: [0.005, 0.005, 0.005]}]}
integrator: {method: rk4, step: 0.01, duration: 200.0, record_every: 10}
record: [q, omega, attitude_error_vector, actuator_output, command, torque, controller_alpha_hat]
metrics:
  - {name: steady_error, kind: steady_state_max, signal: attitude_error_vector, window: 20.0}
  - {name: settle_1e2, kind: settling_time, signal: attitude_error_vector, threshold: 0.01}
  - {name: settle_1e3, kind: settling_time, signal: attitude_error_vector, threshold: 0.001}
  - {name: peak_force, kind: max, signal: actuator_output}
  - {name: fuel, kind: effort, signal: actuator_output}
  - {name: faulty_force_final, kind: final, signal: actuator_output, component: 0}
  # integrated attitude error ∫‖q_v‖ dt over the whole run (transient and steady state)
  - {name: iae, kind: effort, signal: attitude_error_vector}
  # adaptive estimates α̂1, α̂2 (Eq. (17)): the final value and the mean over the last 100 s
  - {name: alpha1_final, kind: final, signal: controller_alpha_hat, component: 0}
  - {name: alpha1_late, kind: steady_state_error, signal: controller_alpha_hat, component: 0, window: 100.0}
  - {name: alpha2_final, kind: final, signal: controller_alpha_hat, component: 1}
  - {name: alpha2_late, kind: steady_state_error, signal: controller_alpha_hat, component: 1, window: 100.0}
figures:
  - {id: "attitude error", title: "Attitude error ‖q_v‖", signal: attitude_error_vector, norm: true, log: true, ylabel: "‖q_v‖"}
  - {id: "thruster forces", title: "Thruster forces (thruster 1 is the faulty one)", signal: actuator_output, t_max: 60.0, ylabel: "F (N)"}
  - {id: "adaptive gains", title: "Adaptive estimates α̂1, α̂2 (AISMC, ASMC)", signal: controller_alpha_hat, variants: [aismc, asmc], ylabel: "α̂"}
# How the lab names the laws, faults and gains (the names above stay the API paths).
display:
  laws:
    adaptive_integral_sliding_mode:
      label: "Proposed: adaptive integral sliding mode (11), (16)-(17)"
      description: "Hu et al.'s AISMC: integral sliding surface (11), control law (16) and adaptive law (17) (both reconstructed: missing from the text)"
      gains:
        KP: {symbol: "K_P", unit: "1/s", equation: "(11), (13); value ours (Table 1 missing)", description: "surface gain"}
        KI: {symbol: "K_I", unit: "1/s²", equation: "(11), (13); value ours; 0 gives the ASMC", description: "integral gain"}
        K: {symbol: "K", unit: "N·s", equation: "(16) (reconstructed); value ours", description: "feedback gain on S"}
        lam: {symbol: "λ", unit: "1/s", equation: "(15); value ours", description: "λ of the regressor Y1"}
        gamma: {symbol: "γᵢ", unit: "1", equation: "(17) (reconstructed); values ours", description: "adaptation rates"}
        eta: {symbol: "ηᵢ", unit: "1", equation: "(17) (reconstructed); values ours"}
        beta0: {symbol: "βᵢ(0)", unit: "1", equation: "(17) (reconstructed); values ours"}
        alpha0: {symbol: "α̂ᵢ(0)", unit: "1", equation: "(17); values ours", description: "initial adaptive estimates"}
        eps: {symbol: "ε", unit: "1/s", equation: "(26); value ours", description: "boundary layer of sat(S/ε)"}
    quaternion_pid:
      label: "PID baseline (ours)"
      description: "v = -(kp q_v + ki ∫q_v + kd ω) through the thrusters: the paper compares with a PID it does not write down; form and gains are ours"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "ours"}
        ki: {symbol: "k_i", unit: "N·m/s", equation: "ours"}
        kd: {symbol: "k_d", unit: "N·m·s/rad", equation: "ours"}
  controllers:
    main:
      label: "Proposed: AISMC (11), (16)-(17)"
      description: "adaptive integral sliding mode with K_I > 0 (the integral term removes the constant part of the disturbance)"
    asmc:
      label: "ASMC baseline (K_I = 0)"
      description: "the same adaptive sliding mode on the conventional surface S = q̇ + K_P q (Sec. 3.1: K_I = 0)"
  faults:
    thruster1_stuck:
      label: "Thruster 1 stuck"
      description: "thruster 1 stuck at a constant force from t = 5 s (the paper's stuck values ±0.5 / ±1.0; which thruster is ours)"
    thruster1_outage:
      label: "Thruster 1 out"
      description: "thruster 1 delivers nothing from t = 5 s (outage: stuck at zero)"
