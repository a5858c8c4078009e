name: chaser_approach
description: >
  Chaser-target relative 6-DOF motion in dual quaternions (leader on a Keplerian orbit,
  gravity and gravity gradient): a dual-quaternion PD brings the chaser from 10 m and 20°
  off to the target's centre with 5 N / 1 N·m limits.
plant:
  kind: relative_pose
  mass: 100.0
  inertia: [[22, 0, 0], [0, 20, 0], [0, 0, 23]]
  leader: {kind: kepler, semi_major_axis: 6878000.0, eccentricity: 0.01, true_anomaly_deg: 10.0}
  initial:
    q: [0.984808, 0.173648, 0, 0]
    p: [10.0, -5.0, 3.0]
    omega: [0, 0, 0]
    v: [0, 0, 0]
controller: {kind: pose_pd, kp_position: 2.0, kd_position: 40.0, kp_attitude: 2.0, kd_attitude: 20.0}
actuators: {saturation: [5, 5, 5, 1, 1, 1]}
faults:
  - {name: force_loss, kind: loss_of_effectiveness, channels: [0, 1, 2], value: [0.6, 0.8, 0.75], onset: 20.0, enabled: false}
integrator: {step: 0.1, duration: 200.0}
metrics:
  - {name: position_settling, kind: settling_time, signal: p, threshold: 0.01}
  - {name: attitude_settling, kind: settling_time, signal: attitude_error_angle, threshold: 0.0175}
  - {name: fuel, kind: effort, signal: force}
dispersions:
  - {path: plant.initial.p, distribution: normal, std: 1.0}
# How the lab names the laws, faults and gains (the names above stay the API paths).
display:
  laws:
    pose_pd:
      label: "Dual-quaternion pose PD (demo)"
      description: "a PD on the chaser's position and attitude relative to the target"
      gains:
        kp_position: {symbol: "k_p", unit: "N/m", equation: "demo value"}
        kd_position: {symbol: "k_v", unit: "N·s/m", equation: "demo value"}
        kp_attitude: {symbol: "k_q", unit: "N·m/rad", equation: "demo value"}
        kd_attitude: {symbol: "k_ω", unit: "N·m·s/rad", equation: "demo value"}
  faults:
    force_loss:
      label: "Thruster force loss"
      description: "the force channels at 60 %, 80 % and 75 % from t = 20 s (off by default)"
