name: spacecraft_slew
description: >
  Rigid spacecraft with three reaction wheels (Stribeck friction, 1 N·m limit, 0.05 s lag)
  slewing 97° to the reference under a quaternion PD law, with a small sinusoidal disturbance.
plant:
  kind: rigid_spacecraft
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]
  wheels:
    kind: reaction_wheels
    inertia: [0.0063, 0.0063, 0.0063]
    friction: {kind: stribeck}
  initial:
    q: [0.663, -0.6, 0.4, -0.2]
    omega: [0, 0, 0]
controller: {kind: quaternion_pd, kp: 10.0, kd: 15.0}
controller_options:
  basilisk_mrp: {kind: mrp_feedback, K: 5.0, P: 15.0}
actuators: {saturation: 1.0, lag_time_constant: 0.05}
faults:
  - {name: wheel_x_weak, kind: loss_of_effectiveness, channels: [0], value: 0.5, onset: 0.0, enabled: false}
sensors:
  attitude_noise: {model: rotation, half_angle_deg: 0.05, period: 0.1, enabled: false}
disturbance:
  terms:
    - {kind: sinusoid, amplitude: [0.01, 0.01, 0.01], frequency: [1, 1, 2], phase: [0, 1.5707963267948966, 0]}
integrator: {step: 0.01, duration: 60.0}
metrics:
  - {name: settling_time, kind: settling_time, signal: attitude_error_angle, threshold: 0.0175}
  - {name: energy, kind: energy, signal: torque}
  - {name: final_error, kind: steady_state_error, signal: attitude_error_angle, window: 5.0}
dispersions:
  - {path: plant.initial.q, distribution: rotation, std: 10.0}
# How the lab names the laws, faults and gains (the names above stay the API paths).
display:
  laws:
    quaternion_pd:
      label: "Quaternion PD (demo)"
      description: "u = -kp q_e,v - kd (ω - ω_r) through three reaction wheels"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "demo value"}
        kd: {symbol: "k_d", unit: "N·m·s/rad", equation: "demo value"}
    mrp_feedback:
      label: "Basilisk mrpFeedback"
      description: "Basilisk's MRP feedback law without its integral term, u = -K σ - P ω"
      gains:
        K: {symbol: "K", unit: "N·m", equation: "Basilisk mrpFeedback"}
        P: {symbol: "P", unit: "N·m·s/rad", equation: "Basilisk mrpFeedback"}
  faults:
    wheel_x_weak:
      label: "Wheel x at 50 %"
      description: "loss of effectiveness of the x-axis wheel (off by default)"
