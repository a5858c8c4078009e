name: quadrotor_step
description: >
  Quadrotor attitude (seed-001 Table 1 inertias, plus-configuration rotors) taking a
  20°/15°/30° roll/pitch/yaw step under an Euler-angle PD law at 400 Hz.
plant:
  kind: quadrotor_attitude
  inertia: [0.0119, 0.0131, 0.0232]
  rotors: {kind: plus, arm_length: 0.225, drag_ratio: 0.05}
  initial: {euler_deg: [0, 0, 0], omega_deg: [0, 0, 0]}
controller: {kind: quadrotor_pd, kp: 36.0, kd: 12.0}
faults:
  - {name: rotor1_weak, kind: loss_of_effectiveness, channels: [0], value: 0.7, onset: 1.0, enabled: false}
reference:
  euler321_deg: [30, 15, 20]   # [yaw, pitch, roll]
integrator: {step: 0.0025, duration: 3.0, control_period: 0.0025}
metrics:
  - {name: settling_time, kind: settling_time, signal: euler_error, threshold: 0.0175}
  - {name: overshoot, kind: overshoot, signal: euler_error}
dispersions:
  - {path: plant.initial.euler_deg, distribution: normal, std: 5.0}
# How the lab names the laws, faults and gains (the names above stay the API paths).
display:
  laws:
    quadrotor_pd:
      label: "Euler-angle PD (demo)"
      description: "u = J(-kp (Θ - Θ_r) - kd ω)"
      gains:
        kp: {symbol: "k_p", unit: "1/s²", equation: "demo value"}
        kd: {symbol: "k_d", unit: "1/s", equation: "demo value"}
  faults:
    rotor1_weak:
      label: "Rotor 1 at 70 %"
      description: "loss of effectiveness of rotor 1 from t = 1 s (off by default)"
