extends: _common.yaml
name: hu2017_case_c
description: >
  Hu & Niu 2017, Case C (Figs. 9-14): the full proposed scheme (observer (19)-(20) + law
  (65), k1 = 1.0) against the Ref. [23] scheme. Ref. [23] is not in the paper: its variant is
  a STAND-IN observer and controller (research §5.2), so every comparison with it is marked
  known-mismatch whatever it shows.
variants:
  proposed: {}
  ref23_standin:
    observer: {kind: ref23_standin_observer, theta: 10.0, k1: 0.2, k2: 0.15, sigma: 0.7, omega_hat0: [0.1, 0.1, 0.1]}
    controller: {kind: ref23_standin, k3: 0.1, k4: 0.1, p1: 0.6}
figures:
  - {id: "Fig. 9", title: "Angular velocity estimation error", signal: omega_error, t_max: 3.0, ylabel: "ω̃ (rad/s)"}
  - {id: "Fig. 10", title: "Estimated angular velocity", signal: omega_hat, ylabel: "ω̂ (rad/s)"}
  - {id: "Fig. 11", title: "Actual control torque", signal: torque, ylabel: "τ (N·m)"}
  - {id: "Fig. 12", title: "Energy consumption", signal: torque, cumulative_energy: true, ylabel: "E (N²·m²·s)"}
  - {id: "Fig. 13", title: "3-D Euler-angle trajectory (3-2-1)", signal: q, path3d: true}
  - {id: "Fig. 14", title: "Angular velocity estimation error ‖ω̃‖", signal: omega_error, norm: true, log: true, ylabel: "‖ω̃‖ (rad/s)"}
claims:
  - id: C1
    quote: "fast convergence within 0.2 s is achieved for estimation of the angular velocity using the proposed observer"
    figure: "Fig. 9"
    metric: proposed.observer_5pct
    paper: 0.2
    tolerance: 0.1
    status: known-mismatch
    reason: "as A1: with θ = 6 the observer needs about 0.8 s to reach 5 % of its initial error"
  - id: C2
    quote: "the angular velocity estimation derived from the observer in Ref. [23] converges after 0.3 s but with severe oscillations"
    figure: "Fig. 9"
    metric: ref23_standin.observer_5pct
    paper: 0.3
    tolerance: 0.1
    status: known-mismatch
    reason: "Ref. [23] is not in the paper (stand-in); the paper also says 0.5 s for the same observer in Case A"
  - id: C3
    quote: "the energy consumption of proposed scheme is less than that of scheme in Ref. [23] during each period"
    figure: "Fig. 12"
    metric: ref23_standin.energy - proposed.energy
    relation: greater_than
    status: known-mismatch
    reason: "not testable: Ref. [23] is unknown; the stand-in's result agrees or not by chance"
  - id: C4
    quote: "with proposed scheme, the Euler angle of the three-dimensional trajectory path is shorter"
    figure: "Fig. 13"
    metric: ref23_standin.euler_path - proposed.euler_path
    relation: greater_than
    status: known-mismatch
    reason: "not testable: Ref. [23] is unknown (stand-in); 3-2-1 Euler angles assumed"
  - id: C5
    quote: "(proposed scheme) the attitude reaches stability (as Case B)"
    figure: "Fig. 10"
    metric: proposed.qv_settle
    paper: 17.0
    tolerance: 3.0
    status: reproduces
    reason: "‖q_v‖ < 1e-3 thereafter; research measured 17.5 s"
