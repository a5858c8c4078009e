# Mehrabian & Khorasani (2015): the Monte Carlo study of Tables II-V. Run with members: 10
# (attlab verify does; `attlab run ... --members 10` likewise).
name: mehrabian2015_monte_carlo
description: 'Mehrabian & Khorasani 2015, Tables II-V: ten dispersed runs (δq̄ components uniform in [0, 0.5], δω in [-0.5,
  0.5] rad/s) of both gain sets with and without rate feedback, and a STAND-IN for the velocity-free baseline [13] at the
  Set #2 bounds; the five integral metrics P1-P5 (means over the runs). 1000 s instead of the paper''s 3000 s: the integrands
  have decayed by then (research §7.3).'
plant:
  kind: formation
  agents:
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [1.0, 0, 0, 0]
    omega: [0.0, 0, 0]
    slot: [10, 0, 0]
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [1.0, 0, 0, 0]
    omega: [0.0, 0, 0]
    slot: [0, 10, 0]
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [1.0, 0, 0, 0]
    omega: [0.0, 0, 0]
    slot: [-10, 0, 0]
  - kind: agent
    inertia: [20.0, 20.0, 30.0]
    q: [1.0, 0, 0, 0]
    omega: [0.0, 0, 0]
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
    controller: {kind: distributed_sync, alpha: 20.0, lam: 30.0, beta: 0.6, slope: 5.0, rate_feedback: true}
  set1_velocity_free:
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
    controller: {kind: distributed_sync, alpha: 2.0, lam: 3.0, beta: 0.6, slope: 5.0, rate_feedback: true}
  set2_velocity_free:
    controller:
      kind: distributed_sync
      alpha: 2.0
      lam: 3.0
      beta: 0.6
      slope: 5.0
      rate_feedback: false
      gamma: 20.0
      z0: [10.0, 10.0, 10.0]
  baseline_standin:
    controller: {kind: abdessameud_tayebi_standin, kp: 2.0, k: 2.0, kd: 2.0, Gamma: 2.0}
integrator: {method: rk4, step: 0.05, duration: 1000.0, record_every: 2}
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
figures: []
verify_members: 10
seed: 1
claims:
- {id: II-P1, quote: 'Table II: P1 set1_rate above set2_rate (111.93 vs 90.49)', metric: set1_rate.P1 / set2_rate.P1, aggregate: mean,
  paper: 1.0, relation: greater_than, status: known-mismatch, reason: 'research: our Set #1 has the lower P1 (35 vs 43); the
    paper''s is higher'}
- {id: II-P2, quote: 'Table II: P2 set1_rate below set2_rate (2.43 vs 4.82)', metric: set1_rate.P2 / set2_rate.P2, aggregate: mean,
  paper: 1.0, relation: less_than, status: reproduces}
- {id: II-P3, quote: 'Table II: P3 set1_rate below set2_rate (6.45 vs 10.29)', metric: set1_rate.P3 / set2_rate.P3, aggregate: mean,
  paper: 1.0, relation: less_than, status: reproduces}
- {id: II-P4, quote: 'Table II: P4 set1_rate below set2_rate (0.6 vs 3.31)', metric: set1_rate.P4 / set2_rate.P4, aggregate: mean,
  paper: 1.0, relation: less_than, status: reproduces}
- {id: II-P5, quote: 'Table II: P5 set1_rate above set2_rate (770.36 vs 103.43)', metric: set1_rate.P5 / set2_rate.P5, aggregate: mean,
  paper: 1.0, relation: greater_than, status: reproduces}
- {id: III-P1, quote: 'Table III: P1 set1_velocity_free below set2_velocity_free (27.67 vs 165.88)', metric: set1_velocity_free.P1
    / set2_velocity_free.P1, aggregate: mean, paper: 1.0, relation: less_than, status: reproduces}
- {id: III-P2, quote: 'Table III: P2 set1_velocity_free above set2_velocity_free (161.81 vs 39.27)', metric: set1_velocity_free.P2
    / set2_velocity_free.P2, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: III-P3, quote: 'Table III: P3 set1_velocity_free below set2_velocity_free (4.315 vs 29.32)', metric: set1_velocity_free.P3
    / set2_velocity_free.P3, aggregate: mean, paper: 1.0, relation: less_than, status: reproduces}
- {id: III-P4, quote: 'Table III: P4 set1_velocity_free above set2_velocity_free (19.817 vs 16.67)', metric: set1_velocity_free.P4
    / set2_velocity_free.P4, aggregate: mean, paper: 1.0, relation: greater_than, status: known-mismatch, reason: 'research:
    our Set #1 has the lower P4; the paper''s is higher (19.8 vs 16.7)'}
- {id: III-P5, quote: 'Table III: P5 set1_velocity_free above set2_velocity_free (25312 vs 555.49)', metric: set1_velocity_free.P5
    / set2_velocity_free.P5, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: IV-P1, quote: 'Table IV (velocity-free worse on every metric): P1 set2_velocity_free above set2_rate (165.88 vs 90.49)',
  metric: set2_velocity_free.P1 / set2_rate.P1, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: IV-P2, quote: 'Table IV (velocity-free worse on every metric): P2 set2_velocity_free above set2_rate (39.27 vs 4.82)',
  metric: set2_velocity_free.P2 / set2_rate.P2, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: IV-P3, quote: 'Table IV (velocity-free worse on every metric): P3 set2_velocity_free above set2_rate (29.32 vs 10.29)',
  metric: set2_velocity_free.P3 / set2_rate.P3, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: IV-P4, quote: 'Table IV (velocity-free worse on every metric): P4 set2_velocity_free above set2_rate (16.67 vs 3.31)',
  metric: set2_velocity_free.P4 / set2_rate.P4, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: IV-P5, quote: 'Table IV (velocity-free worse on every metric): P5 set2_velocity_free above set2_rate (555.49 vs 103.43)',
  metric: set2_velocity_free.P5 / set2_rate.P5, aggregate: mean, paper: 1.0, relation: greater_than, status: reproduces}
- {id: V-P1, quote: 'Table V (baseline vs our velocity-free law): P1 baseline_standin above set2_velocity_free (423.55 vs
    165.88)', metric: baseline_standin.P1 / set2_velocity_free.P1, aggregate: mean, paper: 1.0, relation: greater_than, status: known-mismatch,
  reason: 'the baseline [13] is a stand-in (its equations are not in the paper)'}
- {id: V-P2, quote: 'Table V (baseline vs our velocity-free law): P2 baseline_standin below set2_velocity_free (32.62 vs 39.27)',
  metric: baseline_standin.P2 / set2_velocity_free.P2, aggregate: mean, paper: 1.0, relation: less_than, status: known-mismatch,
  reason: 'the baseline [13] is a stand-in (its equations are not in the paper)'}
- {id: V-P3, quote: 'Table V (baseline vs our velocity-free law): P3 baseline_standin above set2_velocity_free (123.22 vs
    29.32)', metric: baseline_standin.P3 / set2_velocity_free.P3, aggregate: mean, paper: 1.0, relation: greater_than, status: known-mismatch,
  reason: 'the baseline [13] is a stand-in (its equations are not in the paper)'}
- {id: V-P4, quote: 'Table V (baseline vs our velocity-free law): P4 baseline_standin above set2_velocity_free (34 vs 16.67)',
  metric: baseline_standin.P4 / set2_velocity_free.P4, aggregate: mean, paper: 1.0, relation: greater_than, status: known-mismatch,
  reason: 'the baseline [13] is a stand-in (its equations are not in the paper)'}
- {id: V-P5, quote: 'Table V (baseline vs our velocity-free law): P5 baseline_standin above set2_velocity_free (707.32 vs
    555.49)', metric: baseline_standin.P5 / set2_velocity_free.P5, aggregate: mean, paper: 1.0, relation: greater_than, status: known-mismatch,
  reason: 'the baseline [13] is a stand-in (its equations are not in the paper)'}
- {id: band-set1_rate-P1, quote: 'Tables II/III: P1 = 111.93 (set1_rate)', metric: set1_rate.P1, aggregate: mean, paper: 111.93,
  relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude (within 10x); the initial conditions
    and seed are not in the paper}
- {id: band-set1_rate-P5, quote: 'Tables II/III: P5 = 770.36 (set1_rate)', metric: set1_rate.P5, aggregate: mean, paper: 770.36,
  relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude (within 10x); the initial conditions
    and seed are not in the paper}
- {id: band-set2_rate-P1, quote: 'Tables II/III: P1 = 90.49 (set2_rate)', metric: set2_rate.P1, aggregate: mean, paper: 90.49,
  relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude (within 10x); the initial conditions
    and seed are not in the paper}
- {id: band-set2_rate-P5, quote: 'Tables II/III: P5 = 103.43 (set2_rate)', metric: set2_rate.P5, aggregate: mean, paper: 103.43,
  relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude (within 10x); the initial conditions
    and seed are not in the paper}
- {id: band-set1_velocity_free-P1, quote: 'Tables II/III: P1 = 27.67 (set1_velocity_free)', metric: set1_velocity_free.P1,
  aggregate: mean, paper: 27.67, relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude
    (within 10x); the initial conditions and seed are not in the paper}
- {id: band-set1_velocity_free-P5, quote: 'Tables II/III: P5 = 25312 (set1_velocity_free)', metric: set1_velocity_free.P5,
  aggregate: mean, paper: 25312, relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude
    (within 10x); the initial conditions and seed are not in the paper}
- {id: band-set2_velocity_free-P1, quote: 'Tables II/III: P1 = 165.88 (set2_velocity_free)', metric: set2_velocity_free.P1,
  aggregate: mean, paper: 165.88, relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude
    (within 10x); the initial conditions and seed are not in the paper}
- {id: band-set2_velocity_free-P5, quote: 'Tables II/III: P5 = 555.49 (set2_velocity_free)', metric: set2_velocity_free.P5,
  aggregate: mean, paper: 555.49, relation: within_factor, tolerance: 10.0, status: reproduces, reason: order of magnitude
    (within 10x); the initial conditions and seed are not in the paper}
- {id: band-set1-vfree-P2, quote: 'Table III: P2 = 161.81 (Set #1, velocity-free)', metric: set1_velocity_free.P2, aggregate: mean,
  paper: 161.81, relation: within_factor, tolerance: 10.0, status: known-mismatch, reason: 'research: the paper''s rate and
    synchronization errors (P2-P4) are 5-40x larger than any reading we found; this one is 38x'}
- {id: V-437, quote: 'our proposed velocity-free controller consumes much less energy, 437% less than the controller proposed
    in [13], [20]', metric: baseline_standin.P5 / set2_velocity_free.P5, aggregate: mean, paper: 5.37, tolerance: 0.5, status: known-mismatch,
  reason: 'the paper contradicts itself: its Table V gives +27.33% for P5 (a ratio of 1.27); 437% is Table IV''s figure. And
    the baseline is a stand-in'}
dispersions:
- {path: plant.agents.0.q, distribution: quaternion_vector_uniform, low: 0.0, high: 0.5}
- {path: plant.agents.1.q, distribution: quaternion_vector_uniform, low: 0.0, high: 0.5}
- {path: plant.agents.2.q, distribution: quaternion_vector_uniform, low: 0.0, high: 0.5}
- {path: plant.agents.3.q, distribution: quaternion_vector_uniform, low: 0.0, high: 0.5}
- {path: plant.agents.0.omega, distribution: uniform, low: -0.5, high: 0.5}
- {path: plant.agents.1.omega, distribution: uniform, low: -0.5, high: 0.5}
- {path: plant.agents.2.omega, distribution: uniform, low: -0.5, high: 0.5}
- {path: plant.agents.3.omega, distribution: uniform, low: -0.5, high: 0.5}
