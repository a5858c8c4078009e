extends: _common.yaml
name: hu2017_case_b
description: >
  Hu & Niu 2017, Case B (Figs. 5-8): the proposed finite-time controller (65) against the
  PD-like law, both on the proposed observer (19)-(20). k1 = 1.0, not the printed 10 (see
  literal_gains.yaml); PD gains (50, 25) are ours (the paper gives none).
variants:
  proposed: {}
  pd_like: {controller: {kind: quaternion_pd, kp: 50.0, kd: 25.0}}
figures:
  - {id: "Fig. 5", title: "Estimated angular velocity", signal: omega_hat, ylabel: "ω̂ (rad/s)"}
  - {id: "Fig. 6", title: "Attitude quaternion", signal: q, ylabel: "q"}
  - {id: "Fig. 7", title: "Actual control torque", signal: torque, ylabel: "τ (N·m)"}
  - {id: "Fig. 8", title: "Energy consumption", signal: torque, cumulative_energy: true, ylabel: "E (N²·m²·s)"}
claims:
  - id: B1
    quote: "the finite time controller guarantees that the angular velocity reaches stability in 17s"
    figure: "Fig. 5"
    metric: proposed.omega_settle
    paper: 17.0
    tolerance: 3.0
    status: reproduces
    reason: "'Reaches stability' read as ‖ω‖ < 1e-3 rad/s thereafter; with k1 = 1.0 (research: 18.3 s)"
  - id: B2
    quote: "but the PD-like controller takes nearly 30s yet"
    figure: "Fig. 5"
    metric: pd_like.omega_settle
    paper: 30.0
    tolerance: 4.0
    status: reproduces
    reason: "PD form and gains (50, 25) are ours, calibrated in research §5.1 (28.7 s)"
  - id: B3
    quote: "the fuel consumed by the finite time control system is less than that of the PD control"
    figure: "Fig. 8"
    metric: pd_like.energy - proposed.energy
    relation: greater_than
    status: reproduces
  - id: B4
    quote: "the finite time controller scheme provides faster response as well as higher accuracy control performance"
    figure: "Fig. 6"
    metric: pd_like.steady_qv - proposed.steady_qv
    relation: greater_than
    status: reproduces
    reason: "accuracy as max ‖q_v‖ over the last 10 s"
