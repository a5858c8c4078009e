# Hu, Zhang, Huo & Xiao (2011), Chinese Journal of Aeronautics 24: the model shared by every
# case. The extraction lost Table 1 and Eq. (28): the inertia, thruster geometry, initial
# attitude, disturbance values, gains, step and duration below are OURS (research notes
# seed-004.md §3), kept as named parameters; only θ = 5°, the 45° in-plane direction, the
# fault time 5 s and the stuck values ±0.5 / ±1.0 are the paper's.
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
    - {kind: constant, value: [0.005, 0.005, 0.005]}           # ours; constant part only (see description)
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
  asmc: {controller: {kind: adaptive_integral_sliding_mode, KI: 0.0}}
  pid:
    controller: {kind: quaternion_pid, kp: 180.0, ki: 12.0, kd: 300.0}           # form and gains ours
    record: [q, omega, attitude_error_vector, actuator_output, command, torque]
integrator: {method: rk4, step: 0.01, duration: 200.0, record_every: 10}
record: [q, omega, attitude_error_vector, actuator_output, command, torque, controller_alpha_hat]
metrics:
  - {name: steady_error, kind: steady_state_max, signal: attitude_error_vector, window: 20.0}
  - {name: settle_1e2, kind: settling_time, signal: attitude_error_vector, threshold: 0.01}
  - {name: settle_1e3, kind: settling_time, signal: attitude_error_vector, threshold: 0.001}
  - {name: peak_force, kind: max, signal: actuator_output}
  - {name: fuel, kind: effort, signal: actuator_output}
figures:
  - {id: "attitude error", title: "Attitude error ‖q_v‖", signal: attitude_error_vector, norm: true, log: true, ylabel: "‖q_v‖"}
  - {id: "thruster forces", title: "Thruster forces (thruster 1 is the faulty one)", signal: actuator_output, t_max: 60.0, ylabel: "F (N)"}
  - {id: "adaptive gains", title: "Adaptive estimates α̂1, α̂2 (AISMC, ASMC)", signal: controller_alpha_hat, variants: [aismc, asmc], ylabel: "α̂"}
