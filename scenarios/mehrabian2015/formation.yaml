# Mehrabian & Khorasani (2015): the formation of Figs. 4-7. Paper quaternions are scalar last and
# q* = [0,0,0,-1]; here q* is the identity [1,0,0,0] (the same rotation) and q_j(0) = δq_j(0) in
# scalar-first order, which leaves every error variable of the laws unchanged.
name: mehrabian2015_formation
description: 'Mehrabian & Khorasani 2015, four spacecraft on the ring 1-2-3-4-1 (Figs. 4-7), SC1 the only one that sees the
  reference: the distributed bounded laws with rate feedback and exchange (37)/(38) and without (40)/(41), both Table I gain
  sets, the paper''s initial conditions (three members start 180° away). Leader sign and additive form corrected (the printed
  leader law (37) diverges and its multiplied coupling breaks the Table I bounds); J_j = diag(20, 20, 30) as in the paper.'
plant:
  kind: formation
  agents:
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [0, 0, 0, 1]
    omega: [-0.5, 0.5, -0.45]
    slot: [10, 0, 0]
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [0, 1, 0, 0]
    omega: [0.5, -0.3, 0.1]
    slot: [0, 10, 0]
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [0, 0, 1, 0]
    omega: [0.1, 0.6, -0.1]
    slot: [-10, 0, 0]
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [0.70711, 0, 0, -0.70711]
    omega: [0.4, 0.4, -0.5]
    slot: [0, -10, 0]
  edges:
  - [0, 1]
  - [1, 2]
  - [2, 3]
  - [3, 0]
  reference_access: [0]
controller: {kind: distributed_sync, alpha: 2.0, lam: 3.0, beta: 0.6, slope: 5.0, rate_feedback: true}
controller_options:
  consensus_pd: {kind: consensus_pd, kp: 2.0, kd: 8.0, kw: 4.0}
variants:
  set1_rate:
    display.controllers.main: {label: "Proposed: bounded synchronization with rate feedback (37)/(38)", description: "measured rates and exchanged neighbour rates, through Sat (44)"}
    controller: {kind: distributed_sync, alpha: 20.0, lam: 30.0, beta: 0.6, slope: 5.0, rate_feedback: true}
  set1_velocity_free:
    display.controllers.main: {label: "Proposed: velocity-free bounded synchronization (40)/(41)", description: "no rate measurement or exchange: one filter per spacecraft and per neighbour pair"}
    controller:
      kind: distributed_sync
      alpha: 20.0
      lam: 30.0
      beta: 0.6
      slope: 5.0
      rate_feedback: false
      gamma: 20.0
      z0: [10.0, 10.0, 10.0]
  set2_rate:
    display.controllers.main: {label: "Proposed: bounded synchronization with rate feedback (37)/(38)", description: "measured rates and exchanged neighbour rates, through Sat (44)"}
    controller: {kind: distributed_sync, alpha: 2.0, lam: 3.0, beta: 0.6, slope: 5.0, rate_feedback: true}
  set2_velocity_free:
    display.controllers.main: {label: "Proposed: velocity-free bounded synchronization (40)/(41)", description: "no rate measurement or exchange: one filter per spacecraft and per neighbour pair"}
    controller:
      kind: distributed_sync
      alpha: 2.0
      lam: 3.0
      beta: 0.6
      slope: 5.0
      rate_feedback: false
      gamma: 20.0
      z0: [10.0, 10.0, 10.0]
integrator: {method: rk4, step: 0.05, duration: 400.0, record_every: 4}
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
figures:
- id: Fig. 4
  title: Attitudes, set1 rate
  signal: attitude_error_vector
  variants: [set1_rate]
  norm: false
  ylabel: δq̄_j
- id: Fig. 5
  title: Attitudes, set1 velocity free
  signal: attitude_error_vector
  variants: [set1_velocity_free]
  norm: false
  ylabel: δq̄_j
- id: Fig. 6
  title: Attitudes, set2 rate
  signal: attitude_error_vector
  variants: [set2_rate]
  norm: false
  ylabel: δq̄_j
- id: Fig. 7
  title: Attitudes, set2 velocity free
  signal: attitude_error_vector
  variants: [set2_velocity_free]
  norm: false
  ylabel: δq̄_j
claims:
- {id: set1_rate-leader-bound, quote: 'the bounds on the control efforts are ensured and respected (Table I: leader 80 N·m)',
  metric: set1_rate.leader_max_torque, paper: 80.0, relation: at_most, tolerance: 1.0e-09, kind: check, reason: hard
    per-axis bound α + 2λ of the corrected law}
- {id: set1_rate-follower-bound, quote: '(Table I: followers 60 N·m)', metric: set1_rate.follower_max_torque, paper: 60.0,
  relation: at_most, tolerance: 1.0e-09, kind: check, reason: hard per-axis bound 2λ}
- {id: set1_rate-set-point, quote: the attitude and angular velocity synchronization and set-point tracking have been achieved,
  metric: set1_rate.final_station_error, paper: 0.1, relation: less_than, kind: reproduces, reason: '‖δq̄‖ over all members
    below 0.1 in the last 10 s of 400 s (Set #2 with rate feedback is the slowest)'}
- {id: set1_rate-sync, quote: the attitude ... synchronization ... achieved, metric: set1_rate.final_sync_error, paper: 0.01,
  relation: less_than, kind: reproduces}
- {id: set1_velocity_free-leader-bound, quote: 'the bounds on the control efforts are ensured and respected (Table I: leader
    80 N·m)', metric: set1_velocity_free.leader_max_torque, paper: 80.0, relation: at_most, tolerance: 1.0e-09, kind: check,
  reason: hard per-axis bound α + 2λ of the corrected law}
- {id: set1_velocity_free-follower-bound, quote: '(Table I: followers 60 N·m)', metric: set1_velocity_free.follower_max_torque,
  paper: 60.0, relation: at_most, tolerance: 1.0e-09, kind: check, reason: hard per-axis bound 2λ}
- {id: set1_velocity_free-set-point, quote: the attitude and angular velocity synchronization and set-point tracking have
    been achieved, metric: set1_velocity_free.final_station_error, paper: 0.1, relation: less_than, kind: reproduces, reason: '‖δq̄‖
    over all members below 0.1 in the last 10 s of 400 s (Set #2 with rate feedback is the slowest)'}
- {id: set1_velocity_free-sync, quote: the attitude ... synchronization ... achieved, metric: set1_velocity_free.final_sync_error,
  paper: 0.01, relation: less_than, kind: reproduces}
- {id: set2_rate-leader-bound, quote: 'the bounds on the control efforts are ensured and respected (Table I: leader 8 N·m)',
  metric: set2_rate.leader_max_torque, paper: 8.0, relation: at_most, tolerance: 1.0e-09, kind: check, reason: hard
    per-axis bound α + 2λ of the corrected law}
- {id: set2_rate-follower-bound, quote: '(Table I: followers 6 N·m)', metric: set2_rate.follower_max_torque, paper: 6.0,
  relation: at_most, tolerance: 1.0e-09, kind: check, reason: hard per-axis bound 2λ}
- {id: set2_rate-set-point, quote: the attitude and angular velocity synchronization and set-point tracking have been achieved,
  metric: set2_rate.final_station_error, paper: 0.1, relation: less_than, kind: reproduces, reason: '‖δq̄‖ over all members
    below 0.1 in the last 10 s of 400 s (Set #2 with rate feedback is the slowest)'}
- {id: set2_rate-sync, quote: the attitude ... synchronization ... achieved, metric: set2_rate.final_sync_error, paper: 0.01,
  relation: less_than, kind: reproduces}
- {id: set2_velocity_free-leader-bound, quote: 'the bounds on the control efforts are ensured and respected (Table I: leader
    8 N·m)', metric: set2_velocity_free.leader_max_torque, paper: 8.0, relation: at_most, tolerance: 1.0e-09, kind: check,
  reason: hard per-axis bound α + 2λ of the corrected law}
- {id: set2_velocity_free-follower-bound, quote: '(Table I: followers 6 N·m)', metric: set2_velocity_free.follower_max_torque,
  paper: 6.0, relation: at_most, tolerance: 1.0e-09, kind: check, reason: hard per-axis bound 2λ}
- {id: set2_velocity_free-set-point, quote: the attitude and angular velocity synchronization and set-point tracking have
    been achieved, metric: set2_velocity_free.final_station_error, paper: 0.1, relation: less_than, kind: reproduces, reason: '‖δq̄‖
    over all members below 0.1 in the last 10 s of 400 s (Set #2 with rate feedback is the slowest)'}
- {id: set2_velocity_free-sync, quote: the attitude ... synchronization ... achieved, metric: set2_velocity_free.final_sync_error,
  paper: 0.01, relation: less_than, kind: reproduces}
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
    consensus_pd:
      label: "Consensus PD baseline (ours)"
      description: "a consensus PD over the communication graph, not one of the paper's laws"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "ours"}
        kd: {symbol: "k_d", unit: "N·m·s/rad", equation: "ours"}
        kw: {symbol: "k_w", unit: "N·m·s/rad", equation: "ours", description: "relative-rate gain"}
  controllers:
    main: {label: "Proposed: bounded synchronization with rate feedback (37)/(38)", description: "measured rates and exchanged neighbour rates, through Sat (44)"}
