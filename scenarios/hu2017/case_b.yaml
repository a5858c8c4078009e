extends: _common.yaml
name: hu2017_case_b
description: >
  Hu & Niu 2017, Case B (Figs. 5-8): the proposed finite-time controller (65) against the
  PD-like law, both on the proposed observer (19)-(20). k1 = 1.0, not the printed 10 (see
  literal_gains.yaml); PD gains (50, 25) are ours (the paper gives none). k1 and the PD gains
  were chosen for the paper's 17 s and 30 s (calibrated claims); B1-k1 and B2-pd-B4-pd show
  how much the figures move with another plausible value.
variants:
  proposed: {}
  pd_like: {controller: {kind: quaternion_pd, kp: 50.0, kd: 25.0}}
  proposed_k1_2: {controller: {k1: 2.0}}                                   # sensitivity of B1
  pd_like_50_50: {controller: {kind: quaternion_pd, kp: 50.0, kd: 50.0}}   # sensitivity of B2-B4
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
    kind: calibrated
    reason: >
      'Reaches stability' read as ‖ω‖ < 1e-3 rad/s thereafter. k1 = 1.0 was chosen to give the
      17 s (the printed k1 = 10 never converges under the 1 N·m limit, literal_gains.yaml);
      the figure is sensitive to it: k1 = 2.0 gives 33 s (B1-k1), k1 = 0.5 about 20 s.
  - id: B2
    quote: "but the PD-like controller takes nearly 30s yet"
    figure: "Fig. 5"
    metric: pd_like.omega_settle
    paper: 30.0
    tolerance: 4.0
    kind: calibrated
    reason: >
      The paper gives no PD-like law or gains: the form and gains (50, 25) are ours, chosen to
      give the paper's 30 s; with (50, 50) the PD-like law settles in about 19 s (B2-pd).
  - id: B3
    quote: "the fuel consumed by the finite time control system is less than that of the PD control"
    figure: "Fig. 8"
    metric: pd_like.energy - proposed.energy
    relation: greater_than
    kind: calibrated
    reason: "holds for the PD-like gains (50, 25) chosen for B2; see B3-pd for (50, 50)"
  - id: B4
    quote: "the finite time controller scheme provides faster response as well as higher accuracy control performance"
    figure: "Fig. 6"
    metric: pd_like.steady_qv - proposed.steady_qv
    relation: greater_than
    kind: calibrated
    reason: "accuracy as max ‖q_v‖ over the last 10 s; holds for the PD-like gains (50, 25) chosen for B2; see B4-pd"
  - id: B1-k1
    quote: "(sensitivity of B1, k1 = 2.0 instead of our 1.0) the angular velocity reaches stability in 17s"
    figure: "Fig. 5"
    metric: proposed_k1_2.omega_settle
    paper: 17.0
    tolerance: 3.0
    kind: known-mismatch
    reason: "the 17 s is a property of the k1 we chose, not of the scheme: doubling k1 slows the saturated loop to about 33 s"
  - id: B2-pd
    quote: "(sensitivity of B2, PD-like gains (50, 50)) the PD-like controller takes nearly 30s yet"
    figure: "Fig. 5"
    metric: pd_like_50_50.omega_settle
    paper: 30.0
    tolerance: 4.0
    kind: known-mismatch
    reason: "with another plausible damping the PD-like law settles in about 19 s: the 30 s is set by our gains"
  - id: B3-pd
    quote: "(sensitivity of B3, PD-like gains (50, 50)) the fuel consumed by the finite time control system is less than that of the PD control"
    figure: "Fig. 8"
    metric: pd_like_50_50.energy - proposed.energy
    relation: greater_than
    kind: known-mismatch
    reason: "with PD-like gains (50, 50) the PD-like law uses less energy than the proposed one: B3's ordering is set by our gains (50, 25)"
  - id: B4-pd
    quote: "(sensitivity of B4, PD-like gains (50, 50)) higher accuracy control performance"
    figure: "Fig. 6"
    metric: pd_like_50_50.steady_qv - proposed.steady_qv
    relation: greater_than
    kind: calibrated
    reason: "sensitivity row: the PD-like gains are ours (another plausible value); the accuracy ordering holds for both"
