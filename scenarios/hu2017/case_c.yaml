extends: _common.yaml
name: hu2017_case_c
description: >
  Hu & Niu 2017, Case C (Figs. 9-14): the full proposed scheme (observer (19)-(20) + law
  (65), k1 = 1.0) against the Ref. [23] scheme. Ref. [23] is not in the paper: its variant is
  a STAND-IN observer and controller (our guess at its structure), so no comparison with it
  reproduces the paper: one that holds is `modified` (it holds against our stand-in), one that
  does not is a known mismatch.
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
    kind: known-mismatch
    reason: "as A1: with θ = 6 the observer needs about 0.8 s to reach 5 % of its initial error"
  - id: C2
    quote: "the angular velocity estimation derived from the observer in Ref. [23] converges after 0.3 s but with severe oscillations"
    figure: "Fig. 9"
    metric: ref23_standin.observer_5pct
    paper: 0.3
    tolerance: 0.1
    kind: modified
    reason: "holds for our stand-in of the Ref. [23] observer only (not given by the paper; the paper also says 0.5 s for the same observer in Case A); the 'severe oscillations' are not tested"
  - id: C3
    quote: "the energy consumption of proposed scheme is less than that of scheme in Ref. [23] during each period"
    figure: "Fig. 12"
    metric: ref23_standin.energy - proposed.energy
    relation: greater_than
    kind: modified
    reason: "holds against our stand-in of Ref. [23] only: Ref. [23] is not given, so this says nothing about Zou's scheme"
  - id: C4
    quote: "with proposed scheme, the Euler angle of the three-dimensional trajectory path is shorter"
    figure: "Fig. 13"
    metric: ref23_standin.euler_path - proposed.euler_path
    relation: greater_than
    kind: modified
    reason: "holds against our stand-in of Ref. [23] only (Ref. [23] is not given); 3-2-1 Euler angles assumed"
  - id: C5
    quote: "Figs. 10 and 11 show the time responses for the two schemes, and it can be obviously descried that the proposed scheme has the faster transient response with higher accuracy"
    figure: "Fig. 10"
    metric: ref23_standin.qv_settle - proposed.qv_settle
    relation: greater_than
    kind: modified
    reason: "attitude settling (‖q_v‖ < 1e-3 thereafter) against our stand-in of Ref. [23] only"
  - id: C5-settle
    quote: "(no number for Case C) the proposed scheme's attitude settles (our bound: ‖q_v‖ < 1e-3 within 20 s, near Case B's 17 s)"
    figure: "Fig. 10"
    metric: proposed.qv_settle
    bound: 20.0
    relation: less_than
    kind: check
    reason: "regression guard: the paper gives no settling time for Case C; 20 s is ours"
