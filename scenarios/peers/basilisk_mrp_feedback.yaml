name: basilisk_mrp_feedback
description: >
  Physics cross-check against Basilisk: rigid spacecraft under Basilisk's mrpFeedback law
  (integral off), u = -1.0 σ - 6.0 ω held over each 0.01 s RK4 step, 50 s.
plant:
  kind: rigid_spacecraft
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]
  initial:
    # σ(0) = [0.1, -0.2, 0.3] as a quaternion: [(1-|σ|²), 2σ]/(1+|σ|²)
    q: [0.7543859649122807, 0.17543859649122806, -0.3508771929824561, 0.5263157894736842]
    omega: [0.01, -0.01, 0.005]
controller:
  kind: mrp_feedback
  K: 1.0
  P: 6.0
integrator:
  method: rk4
  step: 0.01
  duration: 50.0
  control_period: 0.01
record: [q, omega, torque, attitude_error_angle]
metrics:
  - {name: settling_time, kind: settling_time, signal: attitude_error_angle, threshold: 0.2}
  - {name: energy, kind: energy, signal: torque}
dispersions:
  - {path: plant.initial.q, distribution: rotation, std: 20.0}
  - {path: plant.initial.omega, distribution: normal, std: 0.01}
# How the lab names the law and its gains (the names above stay the API paths).
display:
  laws:
    mrp_feedback:
      label: "Basilisk mrpFeedback"
      description: "Basilisk's MRP feedback law without its integral term, u = -K σ - P ω, for a cross-check with Basilisk"
      gains:
        K: {symbol: "K", unit: "N·m", equation: "Basilisk mrpFeedback"}
        P: {symbol: "P", unit: "N·m·s/rad", equation: "Basilisk mrpFeedback"}
