extends: _common.yaml
name: hu2017_sampled_0p1s
description: >
  Hu & Niu 2017 with the controller sampled at the paper's "sampling time 0.1 s" (zero-order
  hold; plant, lag and observer still at 0.01 s): a sensitivity case. The proposed law
  chatters, against the continuous-time run.
variants:
  continuous: {}
  sampled: {integrator: {control_period: 0.1}}
figures:
  - {id: "Fig. 7 (0.1 s)", title: "Actual control torque, sampled controller", signal: torque, ylabel: "τ (N·m)"}
claims:
  - id: S1
    quote: "All computations and plots are performed ... with the sampling time set to 0.1 s (implied: the results of Case B hold)"
    metric: sampled.steady_omega
    paper: 0.001
    relation: less_than
    kind: known-mismatch
    reason: "with a 0.1 s zero-order hold the law chatters: steady ‖ω‖ ≈ 8e-3 rad/s and E(50) ≈ 90 (at h = 0.005 s: 5.8e-3 and 91)"
  - id: S1-guard
    quote: "(regression guard) sampling at 0.1 s costs far more energy than the continuous-time law"
    metric: sampled.energy / continuous.energy
    bound: 1.5
    relation: greater_than
    kind: check
    reason: "regression guard: the factor 1.5 is ours"
