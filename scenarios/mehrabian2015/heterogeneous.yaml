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
# How the lab names the laws and gains (the names above stay the API paths).
display:
  laws:
    distributed_sync:
      label: "Proposed: distributed bounded synchronization (37)/(38), (40)/(41)"
      description: "Mehrabian & Khorasani's leader-follower law through the saturation Sat (44): with rate feedback and rate exchange (37)/(38), or velocity-free with filters (40)/(41)"
      gains:
        alpha: {symbol: "α", unit: "N·m", equation: "(37)/(40), Table I (20 or 2)", description: "Δ_j = α I, the station-keeping bound"}
        lam: {symbol: "λ", unit: "N·m", equation: "(37)/(40), Table I (30 or 3)", description: "edge weight (formation-keeping bound)"}
        beta: {symbol: "β", unit: "N·m·s/rad", equation: "(38)/(41), Table I (0.6)", description: "damping β_jn"}
        slope: {symbol: "α_Sat", unit: "1", equation: "(44): 5", description: "slope of the saturation Sat"}
        gamma: {symbol: "γ", unit: "1/s", equation: "(40)-(41)", description: "filter gain (velocity-free form)"}
        z0: {symbol: "z(0)", unit: "1", equation: "(40)-(41)", description: "initial filter state"}
  controllers:
    main: {label: "Proposed: velocity-free bounded synchronization (40)/(41)", description: "no rate measurement or exchange: one filter per spacecraft and per neighbour pair"}
    with_rate_feedback: {label: "Proposed: bounded synchronization with rate feedback (37)/(38)", description: "measured rates and exchanged neighbour rates, through Sat (44)"}
