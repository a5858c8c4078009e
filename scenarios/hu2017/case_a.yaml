extends: _common.yaml
name: hu2017_case_a
description: >
  Hu & Niu 2017, Case A (Figs. 1-4): the proposed observer (19)-(20) against the Ref. [23]
  observer, both under the same PD-like law. Ref. [23]'s equations are not in the paper:
  its variant runs a STAND-IN (a guess at its structure from the paper's Section 5.1), so its
  numbers say nothing about Zou's scheme: a comparison with it that holds is `modified`, one
  that does not a known mismatch.
controller: {kind: quaternion_pd, kp: 50.0, kd: 25.0}
variants:
  proposed_observer: {}
  ref23_standin_observer:
    observer: {kind: ref23_standin_observer, theta: 10.0, k1: 0.2, k2: 0.15, sigma: 0.7, omega_hat0: [0.1, 0.1, 0.1]}
figures:
  - {id: "Fig. 1", title: "Angular velocity estimation error", signal: omega_error, t_max: 3.0, ylabel: "ω̃ (rad/s)"}
  - {id: "Fig. 2", title: "Estimated angular velocity", signal: omega_hat, ylabel: "ω̂ (rad/s)"}
  - {id: "Fig. 3", title: "Attitude quaternion", signal: q, ylabel: "q"}
  - {id: "Fig. 4", title: "Actual control torque", signal: torque, ylabel: "τ (N·m)"}
claims:
  - id: A1
    quote: "the estimation errors of angular velocity for the observer in (19) and (20) converge to the neighborhood of the equilibrium after roughly 0.2 s"
    figure: "Fig. 1"
    metric: proposed_observer.observer_5pct
    paper: 0.2
    tolerance: 0.1
    kind: known-mismatch
    reason: >
      With the Table 2 gains (θ = 6) the error poles are -2.81 and -7.69 (slow time constant
      0.36 s): ‖ω̃‖ falls to 5 % of its initial value at about 0.8 s; 0.2 s would take θ ≈ 24.
  - id: A1-bound
    quote: "the estimation errors of angular velocity ... converge to the neighborhood of the equilibrium after roughly 0.2 s (our bound: ‖ω̃‖ < 1e-3 within 1.5 s)"
    figure: "Fig. 1"
    metric: proposed_observer.observer_1e3
    paper: 0.2
    bound: 1.5
    relation: less_than
    kind: check
    reason: "regression guard on the reconstructed observer: the 1.5 s is ours, the paper says 0.2 s (A1)"
  - id: A2
    quote: "whereas the observer in Ref. [23] takes around 0.5 s"
    figure: "Fig. 1"
    metric: ref23_standin_observer.observer_5pct
    paper: 0.5
    tolerance: 0.1
    kind: known-mismatch
    reason: "Ref. [23]'s observer is not in the paper; the stand-in is a guess at its structure"
  - id: A3
    quote: "the plots of control torques of different schemes are similar due to the same controller"
    figure: "Fig. 4"
    metric: ref23_standin_observer.energy / proposed_observer.energy
    paper: 1.0
    tolerance: 0.05
    kind: modified
    reason: "tested as equal energy within 5 %, against our stand-in of the Ref. [23] observer (not Ref. [23] itself)"
