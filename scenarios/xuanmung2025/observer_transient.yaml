extends: _common.yaml
name: xuanmung2025_observer_transient
description: >
  Xuan-Mung et al. 2025, §3.1 Theorem 1 and Fig. 6b: the disturbance observer started off
  (η̂(0) = (0, 0.1) on every axis, ours: the paper gives no initial values, and with η̂(0) =
  η(0) there is no transient at all) under a constant external disturbance d_ω = (0.2, -0.2,
  0.1) rad/s² (ours; the paper reports none), regulating from 10° on every axis. "filtered"
  obtains η̇2 from a first-order derivative filter (T_f = 2 ms); "exact" takes it exactly, so
  that the estimation error follows eq. (13) alone.
plant:
  initial: {euler_deg: [10, 10, 10], omega_deg: [0, 0, 0]}
observer: {eta_hat0: [0.0, 0.1]}
disturbance:
  terms:
    - {kind: constant, value: [0.2, -0.2, 0.1]}
integrator: {method: rk4, step: 2.0e-4, duration: 4.0, record_every: 5}
metrics:
  - {name: estimate_settle, kind: settling_time, signal: disturbance_estimate_error, reduce: max_abs, threshold: 0.01}
  - {name: estimate_settle_1e7, kind: settling_time, signal: disturbance_estimate_error, reduce: max_abs, threshold: 1.0e-7}
  - {name: steady_estimate_error, kind: steady_state_max, signal: disturbance_estimate_error, reduce: max_abs, window: 1.0}
  - {name: settle_1deg, kind: settling_time, signal: euler_error, reduce: max_abs, threshold: 0.017453292519943295}
variants:
  filtered: {}
  exact:
    observer: {derivative: exact}
figures:
  - {id: "Fig. 6b", title: "Disturbance estimates d̂ against the lumped disturbance", signal: disturbance_hat, ylabel: "d̂ (rad/s²)"}
  - {id: "Fig. 6b (error)", title: "Estimation error d - d̂", signal: disturbance_estimate_error, ylabel: "d - d̂ (rad/s²)"}
claims:
  - id: O1
    quote: "the disturbance estimates also converge smoothly to steady ranges within a short time frame"
    figure: "Fig. 6b"
    metric: filtered.steady_estimate_error
    paper: 0.0
    tolerance: 0.01
    kind: modified
    reason: "|d - d̂| on every axis over the last second, rad/s²; d is the lumped disturbance of eq. (40) computed from the true state"
  - id: O2
    quote: "(Theorem 1) the estimation errors converge to zero in a finite time T_Ob"
    metric: exact.estimate_settle_1e7
    bound: 2.0
    relation: less_than
    kind: modified
    reason: "the bound T_Ob needs k_T, which the paper does not give; our bound: |d - d̂| < 1e-7 on every axis within 2 s, half the run (earlier runs: 1.2 s to |η_e| < 1e-6); on the ideal exact-derivative loop, ours"
  - id: O3
    quote: "(Remark 3) the convergence of the closed loop follows that of the observer, T_s = T_Ob + T_C"
    metric: filtered.settle_1deg
    paper: 1.7
    relation: at_most
    kind: modified
    reason: "with the observer starting off, the 10° regulation still settles within the Fig. 2 bound"
