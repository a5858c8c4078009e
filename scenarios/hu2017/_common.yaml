# Hu & Niu (2017), ISA Transactions: the plant, actuator, disturbance and initial conditions
# shared by every case (the paper's Section 5, Tables 1-2).
plant:
  kind: rigid_spacecraft
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]        # kg·m², from the paper's Ref. [23]
  wheels:
    kind: reaction_wheels                                          # three body-axis wheels
    inertia: [0.0063, 0.0063, 0.0063]                              # Table 1
    friction: {kind: stribeck, viscous: 0.0000318, coulomb: 0.004, stribeck: 0.005, stribeck_speed: 2.5}
    initial_speed: [0, 0, 0]                                       # not given: ours
  initial:
    q: [0.663, -0.6, 0.4, -0.2]                                    # Table 2 (norm 0.99978, normalised)
    omega: [0, 0, 0]
actuators:
  saturation: 1.0                                                  # |τ_i| <= 1 N·m
  lag_time_constant: 0.05                                          # T_n not given: ours
disturbance:
  terms:                                                           # d = 0.01 [sin t, cos t, sin 2t] N·m
    - {kind: sinusoid, amplitude: [0.01, 0.01, 0.01], frequency: [1, 1, 2], phase: [0, 1.5707963267948966, 0]}
reference: {quaternion: [1, 0, 0, 0]}
observer: {kind: finite_time_velocity, gamma1: 1.5, gamma2: 1.2, gamma3: 1.5, theta: 6.0, alpha: 0.95, omega_hat0: [0.1, 0.1, 0.1]}
controller: {kind: finite_time_output_feedback, k1: 1.0, k2: 15.0, kappa: 0.8666666666666667}
controller_options:
  pd_like: {kind: quaternion_pd, kp: 50.0, kd: 25.0}
  ref23_standin: {kind: ref23_standin, k3: 0.1, k4: 0.1, p1: 0.6}
# Continuous-time plant and algorithms, RK4 at 0.01 s (converged for h <= 0.01;
# the paper's "sampling time 0.1 s" is run separately in sampled_0p1s.yaml).
integrator: {method: rk4, step: 0.01, duration: 50.0, record_every: 1}
record: [q, omega, omega_hat, omega_error, wheel_speed, torque, command, attitude_error_vector, euler321]
metrics:
  - {name: observer_5pct, kind: settling_time, signal: omega_error, threshold: 0.00866}   # 5 % of ‖ω̃(0)‖ = 0.173
  - {name: observer_1e3, kind: settling_time, signal: omega_error, threshold: 0.001}
  - {name: omega_settle, kind: settling_time, signal: omega, threshold: 0.001}           # "reaches stability"
  - {name: qv_settle, kind: settling_time, signal: attitude_error_vector, threshold: 0.001}
  - {name: steady_qv, kind: steady_state_max, signal: attitude_error_vector, window: 10.0}
  - {name: steady_omega, kind: steady_state_max, signal: omega, window: 10.0}
  - {name: steady_omega_error, kind: steady_state_max, signal: omega_error, window: 10.0}
  - {name: steady_torque_rms, kind: rmse, signal: torque, window: 10.0}
  - {name: energy, kind: energy, signal: torque}                  # E = ∫‖τ‖² dt, τ delivered
  - {name: energy_10s, kind: energy, signal: torque, until: 10.0}
  - {name: effort, kind: effort, signal: torque}
  - {name: euler_path, kind: euler_path_length, signal: q}
# How the lab names the laws, observers and gains (the names above stay the API paths).
display:
  laws:
    finite_time_output_feedback:
      label: "Proposed: finite-time output-feedback law (65)"
      description: "Hu & Niu's adding-a-power-integrator law u = J[-k2 sig^(2κ-1)(η) - h] on the observer's ω̂, with k1 = 1.0 (the printed 10 does not converge under |τ| <= 1 N·m)"
      gains:
        k1: {symbol: "k₁", unit: "1/s", equation: "(52), (65); Table 2 prints 10", description: "virtual-control gain"}
        k2: {symbol: "k₂", unit: "1/s", equation: "(65), Table 2", description: "feedback gain on η"}
        kappa: {symbol: "κ", unit: "1", equation: "(52), Table 2 (13/15)", description: "power κ1/κ2 in (1/2, 1)"}
    quaternion_pd:
      label: "PD-like baseline (ours)"
      description: "u = -kp q_v - kd ω̂ on the observer's rates: the paper names a PD-like law but gives neither its equation nor its gains"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "ours", description: "attitude gain"}
        kd: {symbol: "k_d", unit: "N·m·s/rad", equation: "ours", description: "rate gain"}
    ref23_standin:
      label: "Ref. [23] controller: stand-in (ours)"
      description: "a homogeneous finite-time MRP PD in the place of Zou's Ref. [23] law, whose equations the paper does not give; only the gains are Table 2's"
      gains:
        k3: {symbol: "k₃", unit: "1/s²", equation: "Table 2 (Ref. [23])", description: "attitude term of the stand-in"}
        k4: {symbol: "k₄", unit: "1/s", equation: "Table 2 (Ref. [23])", description: "rate term of the stand-in"}
        p1: {symbol: "p₁", unit: "1", equation: "Table 2 (Ref. [23])", description: "power of the attitude term"}
  observers:
    finite_time_velocity:
      label: "Proposed: finite-time velocity observer (19)-(20)"
      description: "Hu & Niu's high-gain-type observer of ω from the measured attitude (reconstructed from the garbled text, verified against (23))"
      gains:
        gamma1: {symbol: "γ₁", unit: "1", equation: "(19)-(20), Table 2"}
        gamma2: {symbol: "γ₂", unit: "1", equation: "(19)-(20), Table 2"}
        gamma3: {symbol: "γ₃", unit: "1", equation: "(19)-(20), Table 2"}
        theta: {symbol: "θ", unit: "1/s", equation: "(19)-(20), Table 2", description: "observer bandwidth"}
        alpha: {symbol: "α", unit: "1", equation: "(19)-(20), Table 2", description: "power in (1/2, 1)"}
        omega_hat0: {symbol: "ω̂(0)", unit: "rad/s", equation: "Table 2"}
    ref23_standin_observer:
      label: "Ref. [23] observer: stand-in (ours)"
      description: "our guess at the structure of Zou's Ref. [23] observer, which the paper does not give; not Zou's law"
      gains:
        theta: {symbol: "θ", unit: "1/s", equation: "Table 2 (Ref. [23])"}
        k1: {symbol: "k₁", unit: "1", equation: "Table 2 (Ref. [23])"}
        k2: {symbol: "k₂", unit: "1", equation: "Table 2 (Ref. [23])"}
        sigma: {symbol: "σ", unit: "1", equation: "Table 2 (Ref. [23])"}
        omega_hat0: {symbol: "ω̂(0)", unit: "rad/s", equation: "ours"}
