extends: _common.yaml
name: hu2017_literal_gains
description: >
  Hu & Niu 2017 with the Table 2 controller gains as printed (k1 = 10, k2 = 15, κ = 13/15)
  under the 1 N·m limit: the law falls into a ±1 N·m bang-bang limit cycle and never
  converges (Section 5, Table 2). A documented mismatch, kept as a regression guard.
controller: {kind: finite_time_output_feedback, k1: 10.0, k2: 15.0, kappa: 0.8666666666666667}
figures:
  - {id: "Fig. 5 (k1 = 10)", title: "Angular velocity with the printed gains", signal: omega, ylabel: "ω (rad/s)"}
  - {id: "Fig. 7 (k1 = 10)", title: "Actual control torque with the printed gains", signal: torque, ylabel: "τ (N·m)"}
claims:
  - id: L1
    quote: "the finite time controller guarantees that the angular velocity reaches stability in 17s (Table 2: k1 = 10)"
    metric: omega_settle
    paper: 17.0
    tolerance: 3.0
    kind: known-mismatch
    reason: "with k1 = 10 the command is ~1.4e3 N·m against a 1 N·m limit: a sustained ±1 N·m limit cycle, no convergence in 50 s"
  - id: L1-guard
    quote: "(regression guard) the printed gains do not converge: ‖q_v‖ stays above 0.1 in the last 10 s"
    metric: steady_qv
    bound: 0.1
    relation: greater_than
    kind: check
    reason: "regression guard: the 0.1 is ours"
