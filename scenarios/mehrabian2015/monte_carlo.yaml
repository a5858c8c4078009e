# Mehrabian & Khorasani (2015): the Monte Carlo study of Tables II-V. Run with members: 10
# (attlab verify does; `attlab run ... --members 10` likewise).
name: mehrabian2015_monte_carlo
description: 'Mehrabian & Khorasani 2015, Tables II-V: ten dispersed runs (δq̄ components uniform in [0, 0.5], δω in [-0.5,
  0.5] rad/s) of both gain sets with and without rate feedback, and a STAND-IN for the velocity-free baseline [13] at the
  Set #2 bounds; the five integral metrics P1-P5 (means over the runs). 1000 s instead of the paper''s 3000 s: the integrands
  have decayed by then.'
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
  baseline_standin:
    display.controllers.main: {label: "Abdessameud & Tayebi [13] velocity-free law: stand-in (ours)", description: "our reconstruction (B1), not the published law"}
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
- {id: II-P1, quote: 'Table II: P1 Set #1, rate feedback above Set #2, rate feedback (111.93 vs 90.49)', metric: set1_rate.P1
    / set2_rate.P1, aggregate: mean, paper: 1.2369, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: known-mismatch,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); our ratio is 0.981:
    Set #1 does not have the higher P1'}
- {id: II-P2, quote: 'Table II: P2 Set #1, rate feedback below Set #2, rate feedback (2.43 vs 4.82)', metric: set1_rate.P2
    / set2_rate.P2, aggregate: mean, paper: 0.5041, bound: 1.0, relation: less_than, tolerance: 0.1, kind: reproduces, reason: 'the
    direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: II-P3, quote: 'Table II: P3 Set #1, rate feedback below Set #2, rate feedback (6.45 vs 10.29)', metric: set1_rate.P3
    / set2_rate.P3, aggregate: mean, paper: 0.6268, bound: 1.0, relation: less_than, tolerance: 0.1, kind: reproduces, reason: 'the
    direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: II-P4, quote: 'Table II: P4 Set #1, rate feedback below Set #2, rate feedback (0.6 vs 3.31)', metric: set1_rate.P4
    / set2_rate.P4, aggregate: mean, paper: 0.1813, bound: 1.0, relation: less_than, tolerance: 0.1, kind: reproduces, reason: 'the
    direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: II-P5, quote: 'Table II: P5 Set #1, rate feedback above Set #2, rate feedback (770.36 vs 103.43)', metric: set1_rate.P5
    / set2_rate.P5, aggregate: mean, paper: 7.4481, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: III-P1, quote: 'Table III: P1 Set #1, velocity-free below Set #2, velocity-free (27.67 vs 165.88)', metric: set1_velocity_free.P1
    / set2_velocity_free.P1, aggregate: mean, paper: 0.1668, bound: 1.0, relation: less_than, tolerance: 0.1, kind: known-mismatch,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); our ratio is 0.9974
    against the paper''s 0.17: no difference between the sets'}
- {id: III-P2, quote: 'Table III: P2 Set #1, velocity-free above Set #2, velocity-free (161.81 vs 39.27)', metric: set1_velocity_free.P2
    / set2_velocity_free.P2, aggregate: mean, paper: 4.1204, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: III-P3, quote: 'Table III: P3 Set #1, velocity-free below Set #2, velocity-free (4.315 vs 29.32)', metric: set1_velocity_free.P3
    / set2_velocity_free.P3, aggregate: mean, paper: 0.1472, bound: 1.0, relation: less_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: III-P4, quote: 'Table III: P4 Set #1, velocity-free above Set #2, velocity-free (19.817 vs 16.67)', metric: set1_velocity_free.P4
    / set2_velocity_free.P4, aggregate: mean, paper: 1.1888, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: known-mismatch,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); our ratio is 0.601:
    Set #1 has the lower P4'}
- {id: III-P5, quote: 'Table III: P5 Set #1, velocity-free above Set #2, velocity-free (25312 vs 555.49)', metric: set1_velocity_free.P5
    / set2_velocity_free.P5, aggregate: mean, paper: 45.567, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: IV-P1, quote: 'Table IV: P1 Set #2, velocity-free above Set #2, rate feedback (165.88 vs 90.49)', metric: set2_velocity_free.P1
    / set2_rate.P1, aggregate: mean, paper: 1.8331, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: IV-P2, quote: 'Table IV: P2 Set #2, velocity-free above Set #2, rate feedback (39.27 vs 4.82)', metric: set2_velocity_free.P2
    / set2_rate.P2, aggregate: mean, paper: 8.1473, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: IV-P3, quote: 'Table IV: P3 Set #2, velocity-free above Set #2, rate feedback (29.32 vs 10.29)', metric: set2_velocity_free.P3
    / set2_rate.P3, aggregate: mean, paper: 2.8494, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: IV-P4, quote: 'Table IV: P4 Set #2, velocity-free above Set #2, rate feedback (16.67 vs 3.31)', metric: set2_velocity_free.P4
    / set2_rate.P4, aggregate: mean, paper: 5.0363, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: IV-P5, quote: 'Table IV: P5 Set #2, velocity-free above Set #2, rate feedback (555.49 vs 103.43)', metric: set2_velocity_free.P5
    / set2_rate.P5, aggregate: mean, paper: 5.3707, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: reproduces,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9)'}
- {id: V-P1, quote: 'Table V: P1 baseline [13] above Set #2, velocity-free (423.55 vs 165.88)', metric: baseline_standin.P1
    / set2_velocity_free.P1, aggregate: mean, paper: 2.5534, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: modified,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); holds (2.64) against
    our stand-in of the baseline [13] only: its equations are not in the paper'}
- {id: V-P2, quote: 'Table V: P2 baseline [13] below Set #2, velocity-free (32.62 vs 39.27)', metric: baseline_standin.P2
    / set2_velocity_free.P2, aggregate: mean, paper: 0.8307, bound: 1.0, relation: less_than, tolerance: 0.1, kind: known-mismatch,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); our ratio is 7.11:
    the stand-in baseline has the larger P2; and it is a stand-in'}
- {id: V-P3, quote: 'Table V: P3 baseline [13] above Set #2, velocity-free (123.22 vs 29.32)', metric: baseline_standin.P3
    / set2_velocity_free.P3, aggregate: mean, paper: 4.2026, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: modified,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); holds (27.1) against
    our stand-in of the baseline [13] only: its equations are not in the paper'}
- {id: V-P4, quote: 'Table V: P4 baseline [13] above Set #2, velocity-free (34 vs 16.67)', metric: baseline_standin.P4 / set2_velocity_free.P4,
  aggregate: mean, paper: 2.0396, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: modified, reason: 'the direction
    of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); holds (8.44) against our stand-in of the
    baseline [13] only: its equations are not in the paper'}
- {id: V-P5, quote: 'Table V: P5 baseline [13] above Set #2, velocity-free (707.32 vs 555.49)', metric: baseline_standin.P5
    / set2_velocity_free.P5, aggregate: mean, paper: 1.2733, bound: 1.0, relation: greater_than, tolerance: 0.1, kind: known-mismatch,
  reason: 'the direction of the paper''s ratio, by a margin of 10 % (our ratio beyond 1.1 or below 0.9); our ratio is 1.089,
    inside the 10 % margin; and the baseline is a stand-in'}
- {id: band-set1_rate-P1, quote: 'Tables II/III: P1 = 111.93 (Set #1, rate feedback)', metric: set1_rate.P1, aggregate: mean,
  paper: 111.93, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the paper (mean of
    our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set1_rate-P2, quote: 'Tables II/III: P2 = 2.43 (Set #1, rate feedback)', metric: set1_rate.P2, aggregate: mean,
  paper: 2.43, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4 of the paper (mean
    of our 10 runs); the initial conditions and seed are not in the paper; ours is 0.354, 0.146 times the paper''s (the rate
    and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set1_rate-P3, quote: 'Tables II/III: P3 = 6.45 (Set #1, rate feedback)', metric: set1_rate.P3, aggregate: mean,
  paper: 6.45, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4 of the paper (mean
    of our 10 runs); the initial conditions and seed are not in the paper; ours is 0.403, 0.0625 times the paper''s (the rate
    and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set1_rate-P4, quote: 'Tables II/III: P4 = 0.6 (Set #1, rate feedback)', metric: set1_rate.P4, aggregate: mean,
  paper: 0.6, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the paper (mean of our
    10 runs); the initial conditions and seed are not in the paper}
- {id: band-set1_rate-P5, quote: 'Tables II/III: P5 = 770.36 (Set #1, rate feedback)', metric: set1_rate.P5, aggregate: mean,
  paper: 770.36, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the paper (mean of
    our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set2_rate-P1, quote: 'Tables II/III: P1 = 90.49 (Set #2, rate feedback)', metric: set2_rate.P1, aggregate: mean,
  paper: 90.49, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the paper (mean of
    our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set2_rate-P2, quote: 'Tables II/III: P2 = 4.82 (Set #2, rate feedback)', metric: set2_rate.P2, aggregate: mean,
  paper: 4.82, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4 of the paper (mean
    of our 10 runs); the initial conditions and seed are not in the paper; ours is 1.1, 0.228 times the paper''s (the rate
    and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set2_rate-P3, quote: 'Tables II/III: P3 = 10.29 (Set #2, rate feedback)', metric: set2_rate.P3, aggregate: mean,
  paper: 10.29, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4 of the paper (mean
    of our 10 runs); the initial conditions and seed are not in the paper; ours is 1.04, 0.101 times the paper''s (the rate
    and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set2_rate-P4, quote: 'Tables II/III: P4 = 3.31 (Set #2, rate feedback)', metric: set2_rate.P4, aggregate: mean,
  paper: 3.31, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the paper (mean of
    our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set2_rate-P5, quote: 'Tables II/III: P5 = 103.43 (Set #2, rate feedback)', metric: set2_rate.P5, aggregate: mean,
  paper: 103.43, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the paper (mean of
    our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set1_velocity_free-P1, quote: 'Tables II/III: P1 = 27.67 (Set #1, velocity-free)', metric: set1_velocity_free.P1,
  aggregate: mean, paper: 27.67, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the
    paper (mean of our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set1_velocity_free-P2, quote: 'Tables II/III: P2 = 161.81 (Set #1, velocity-free)', metric: set1_velocity_free.P2,
  aggregate: mean, paper: 161.81, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor
    4 of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 3.93, 0.0243 times
    the paper''s (the rate and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set1_velocity_free-P3, quote: 'Tables II/III: P3 = 4.315 (Set #1, velocity-free)', metric: set1_velocity_free.P3,
  aggregate: mean, paper: 4.315, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4
    of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 0.453, 0.105 times the
    paper''s (the rate and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set1_velocity_free-P4, quote: 'Tables II/III: P4 = 19.817 (Set #1, velocity-free)', metric: set1_velocity_free.P4,
  aggregate: mean, paper: 19.817, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor
    4 of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 1.64, 0.0827 times
    the paper''s (the rate and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set1_velocity_free-P5, quote: 'Tables II/III: P5 = 25312 (Set #1, velocity-free)', metric: set1_velocity_free.P5,
  aggregate: mean, paper: 25312, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of the
    paper (mean of our 10 runs); the initial conditions and seed are not in the paper}
- {id: band-set2_velocity_free-P1, quote: 'Tables II/III: P1 = 165.88 (Set #2, velocity-free)', metric: set2_velocity_free.P1,
  aggregate: mean, paper: 165.88, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor
    4 of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 38.2, 0.231 times
    the paper''s'}
- {id: band-set2_velocity_free-P2, quote: 'Tables II/III: P2 = 39.27 (Set #2, velocity-free)', metric: set2_velocity_free.P2,
  aggregate: mean, paper: 39.27, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4
    of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 2.28, 0.058 times the
    paper''s (the rate and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set2_velocity_free-P3, quote: 'Tables II/III: P3 = 29.32 (Set #2, velocity-free)', metric: set2_velocity_free.P3,
  aggregate: mean, paper: 29.32, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4
    of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 1.63, 0.0555 times the
    paper''s (the rate and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set2_velocity_free-P4, quote: 'Tables II/III: P4 = 16.67 (Set #2, velocity-free)', metric: set2_velocity_free.P4,
  aggregate: mean, paper: 16.67, relation: within_factor, tolerance: 4.0, kind: known-mismatch, reason: 'within a factor 4
    of the paper (mean of our 10 runs); the initial conditions and seed are not in the paper; ours is 2.73, 0.164 times the
    paper''s (the rate and synchronization errors P2-P4 are 5-40x smaller than the paper''s under every reading we tried)'}
- {id: band-set2_velocity_free-P5, quote: 'Tables II/III: P5 = 555.49 (Set #2, velocity-free)', metric: set2_velocity_free.P5,
  aggregate: mean, paper: 555.49, relation: within_factor, tolerance: 4.0, kind: reproduces, reason: within a factor 4 of
    the paper (mean of our 10 runs); the initial conditions and seed are not in the paper}
- {id: V-437, quote: 'our proposed velocity-free controller consumes much less energy, 437% less than the controller proposed
    in [13], [20]', metric: baseline_standin.P5 / set2_velocity_free.P5, aggregate: mean, paper: 5.37, tolerance: 0.5, kind: known-mismatch,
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
    abdessameud_tayebi_standin:
      label: "Abdessameud & Tayebi [13] velocity-free law: stand-in (ours)"
      description: "our reconstruction (B1) of the baseline of Table V, whose equations the paper does not give; not the published law"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "ours (reconstruction B1)"}
        k: {symbol: "k_jn", unit: "N·m", equation: "ours (reconstruction B1)", description: "edge gain"}
        kd: {symbol: "k_d", unit: "N·m", equation: "ours (reconstruction B1)"}
        Gamma: {symbol: "Γ", unit: "1/s", equation: "ours (reconstruction B1)"}
  controllers:
    main: {label: "Proposed: bounded synchronization with rate feedback (37)/(38)", description: "measured rates and exchanged neighbour rates, through Sat (44)"}
