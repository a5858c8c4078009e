# Not a reproduction: a heterogeneous formation the paper's laws allow (ours).
name: mehrabian2015_heterogeneous
description: 'Our extension of Mehrabian & Khorasani 2015: the same ring of four and the velocity-free law (40)/(41) with
  Set #2 gains, but four different inertias (8 to 40 kg·m²), which the paper''s theory allows and its simulations never use.
  Cut a link or SC1''s access to the reference live to see synchronization degrade.'
plant:
  kind: formation
  agents:
  - kind: agent
    inertia:
    - [20, 1.2, 0.9]
    - [1.2, 17, 1.4]
    - [0.9, 1.4, 15]
    q: [0, 0, 0, 1]
    omega: [-0.5, 0.5, -0.45]
    slot: [10, 0, 0]
  - kind: agent
    inertia:
    - [15, 0, 0]
    - [0, 17, 0]
    - [0, 0, 20]
    q: [0, 1, 0, 0]
    omega: [0.5, -0.3, 0.1]
    slot: [0, 10, 0]
  - kind: agent
    inertia:
    - [35, 0.5, 0]
    - [0.5, 28, 0.3]
    - [0, 0.3, 40]
    q: [0, 0, 1, 0]
    omega: [0.1, 0.6, -0.1]
    slot: [-10, 0, 0]
  - kind: agent
    inertia:
    - [8, 0, 0.2]
    - [0, 9, 0]
    - [0.2, 0, 6]
    q: [0.70711, 0, 0, -0.70711]
    omega: [0.4, 0.4, -0.5]
    slot: [0, -10, 0]
  edges:
  - [0, 1]
  - [1, 2]
  - [2, 3]
  - [3, 0]
  reference_access: [0]
controller:
  kind: distributed_sync
  alpha: 2.0
  lam: 3.0
  beta: 0.6
  slope: 5.0
  rate_feedback: false
  gamma: 20.0
  z0: [10.0, 10.0, 10.0]
controller_options:
  with_rate_feedback: {kind: distributed_sync, alpha: 2.0, lam: 3.0, beta: 0.6, slope: 5.0, rate_feedback: true}
integrator: {method: rk4, step: 0.05, duration: 300.0, record_every: 4}
record: [q, omega, torque, attitude_error_vector, sync_attitude_error, sync_rate_error]
metrics:
- {name: leader_max_torque, kind: max_abs, signal: torque, agent: 0}
- name: follower_max_torque
  kind: max_abs
  signal: torque
  agent: [1, 2, 3]
- {name: final_station_error, kind: steady_state_max, signal: attitude_error_vector, window: 10.0}
- {name: final_sync_error, kind: steady_state_max, signal: sync_attitude_error, window: 10.0}
- {name: P1, kind: energy, signal: attitude_error_vector}
- {name: P2, kind: energy, signal: omega}
- {name: P3, kind: energy, signal: sync_attitude_error}
- {name: P4, kind: energy, signal: sync_rate_error}
- {name: P5, kind: energy, signal: torque}
