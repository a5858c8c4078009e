name: saturated_slew
description: >
  A 60° slew of a rigid spacecraft under the example package's saturated quaternion PD law
  (|u_i| <= 0.05 N·m), with a square-wave disturbance torque.
plant:
  kind: rigid_spacecraft
  inertia: [[2.0, 0, 0], [0, 2.5, 0], [0, 0, 3.0]]
  initial: {q: [1, 0, 0, 0], omega: [0, 0, 0]}
reference: {euler321_deg: [60, 0, 0]}
controller: {kind: saturated_pd, kp: 1.0, kd: 3.0, u_max: 0.05}
disturbance:
  terms:
    - {kind: square_wave, amplitude: [0.001, 0.0, 0.0], period: 20.0}
integrator: {step: 0.05, duration: 60.0}
record: [q, omega, torque, disturbance, attitude_error_angle]
metrics:
  - {name: settling_time, kind: settling_time, signal: attitude_error_angle, threshold: 0.02}
  - {name: peak_torque, kind: max_abs, signal: torque}
