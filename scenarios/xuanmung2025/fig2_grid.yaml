extends: _common.yaml
name: xuanmung2025_fig2_grid
description: >
  Xuan-Mung et al. 2025, §4.2, Fig. 2 and Table 3 (simulation row): regulation to zero from
  345 initial conditions, attitudes -35…35° (15 levels) × Euler rates -44…44°/s (23 levels),
  a grid that includes the corners of the paper's ±35°/±44°/s range, run as one batch. Member i starts at
  Θ = a·(1, -1, 1), Θ̇ = r·(1, 1, -1) with a = level i // 23, r = level i mod 23, so the three
  axes cover (a, r), (-a, r) and (a, -r); a single run (and the live lab) starts at the
  corner a = 35°, r = 44°/s. The observer takes η̇2 exactly (an ideal
  loop the paper does not describe, so every claim here is `modified`): with the delayed
  derivative, near-constraint starts fail. Step 1e-5 s, needed near the constraints (1e-4 violates them).
plant:   # the nominal (single, live) run is the hardest corner; the grid offsets reach the rest
  initial: {euler_deg: [35, -35, 35], euler_rate_deg: [44, 44, -44]}
observer: {derivative: exact}
integrator: {method: rk4, step: 1.0e-5, duration: 3.0, record_every: 100}
record: [euler, euler_rate, euler_error, omega, torque, filter_error]
verify_members: 345
dispersions:
  - {path: plant.initial.euler_deg, distribution: grid, low: -70, high: 0, count: 15, stride: 23, scale: [1, -1, 1]}
  - {path: plant.initial.euler_rate_deg, distribution: grid, low: -88, high: 0, count: 23, stride: 1, scale: [1, 1, -1]}
figures:
  - {id: "Fig. 2a", title: "Attitudes from the 345 initial conditions (±36° bounds)", signal: euler, all_members: true,
     scale: 57.29577951308232, bands: [36.0], ylabel: "Θ (deg)"}
  - {id: "Fig. 2b", title: "Euler rates from the 345 initial conditions (±45°/s bounds)", signal: euler_rate,
     all_members: true, scale: 57.29577951308232, bands: [45.0], ylabel: "Θ̇ (deg/s)"}
claims:
  - id: G1
    quote: "even though the initial values are set as ±35 degrees and ±44 deg/s ... the attitudes and angular rate do not exceed such limits"
    figure: "Fig. 2a"
    metric: max_attitude
    aggregate: max
    paper: 0.6283185307179586          # 36°, rad
    relation: less_than
    kind: modified
    reason: "every member, every sample; earlier runs peaked at 35.17°"
  - id: G2
    quote: "(the angular rates) do not exceed such limits"
    figure: "Fig. 2b"
    metric: max_euler_rate
    aggregate: max
    paper: 0.7853981633974483          # 45°/s on Θ̇, rad/s
    relation: less_than
    kind: modified
    reason: "the design constrains the Euler rates Θ̇ (the paper's Section 3, constraint (13) on Θ̇)"
  - id: G3
    quote: "(Remark 6) -c2 < ω < c2: the body rates stay inside 45 deg/s"
    figure: "Fig. 2b"
    metric: max_body_rate
    aggregate: max
    paper: 0.7853981633974483
    relation: less_than
    kind: known-mismatch
    reason: "only Θ̇ is constrained by construction; the body rate ω = W⁻¹Θ̇ exceeds 45°/s from the tilted corners (Remark 6 bounds ω only through Θ̇)"
  - id: G4
    quote: "the attitudes ... converge rapidly to zero, and the convergence time is bounded by the value of 1.7 s"
    figure: "Fig. 2a"
    metric: settle_1deg
    aggregate: max
    paper: 1.7
    tolerance: 0.1
    kind: modified
    reason: "read off a plot; 'converged' taken as within 1° on every axis (earlier runs: 1.63 s worst case)"
  - id: G5
    quote: "Table 3, Proposed (simulation): overshoot 0 deg"
    metric: crossing
    aggregate: max
    paper: 0.0
    relation: at_most
    tolerance: 0.00017453292519943296  # 0.01°
    kind: modified
    reason: "largest excursion past zero against the initial sign, every member and axis"
  - id: G6
    quote: "Table 3, Proposed (simulation): steady-state error 0 deg"
    metric: final_error
    aggregate: max
    paper: 0.0
    tolerance: 0.00017453292519943296  # 0.01°
    kind: modified
    reason: "largest |Θ_i| at the end of the 3 s run; a finite-time law, but the worst member only enters the 0.01° band at about 2.5 s (earlier runs: 2.54 s; over the last 0.5 s its largest error is 0.015°)"
