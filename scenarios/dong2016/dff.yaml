# Dong, Hu & Ma (2016), ISA Transactions: chaser-target relative pose with actuator faults.
name: dong2016_dff
description: >
  Dong, Hu & Ma 2016 (Figs. 2-9): the follower's relative pose to a leader on the Table 1
  orbit, in dual quaternions, under the DFF law (28)-(32) with loss-of-effectiveness faults on
  every force and torque channel from t = 0, 5 N / 1 N·m limits, the paper's disturbances and a
  true mass and inertia unknown to the law. The paper compares DFF with ADF (its Ref. [15]) and
  ADT (its Ref. [16]) and gives their gains but not their laws: the variants adf_standin and
  adt_standin are our stand-ins with the paper's gains (ADF: DFF's manifold and nominal part,
  fixed gains, no adaptation; ADT: an adaptive mass-inertia and disturbance law on a linear
  sliding variable), so the comparisons with them are not reproductions. Boundary layer
  Φ = 0.01 (not given in the paper).
plant:
  kind: relative_pose
  mass: 295.0                                   # true (the law uses 300)
  inertia: [82.0, 80.0, 85.0]                   # true (the law uses 85, 79, 87)
  leader: {kind: kepler, semi_major_axis: 7000000.0, eccentricity: 0.02, true_anomaly_deg: 10.0, mu: 3.986004e14}
  initial:
    q: [0.6245, 0.5, 0.5196, 0.3]               # Table 2 (norm 0.999992, normalised)
    p: [-20.0, -50.0, -10.0]                    # m, follower frame (minus signs lost in the text, restored)
    omega: [0, 0, 0]
    v: [0, 0, 0]
reference:
  quaternion: [1, 0, 0, 0]
  position: [0.0, -10.0, 0.0]                   # p_d (sign lost in the text, restored)
controller:
  kind: dual_quaternion_fault_tolerant
  alpha: 0.6666666666666666
  c: 0.01
  c_dual: 0.03
  beta: 3.0
  beta_dual: 3.0
  kappa: 2.0
  kappa_dual: 2.0
  k1: 0.5
  sigma: 0.001
  sigma_dual: 0.001
  boundary_layer: 0.01
  nominal_mass: 300.0
  nominal_inertia: [85.0, 79.0, 87.0]
controller_options:
  pose_pd: {kind: pose_pd, kp_position: 2.0, kd_position: 40.0, kp_attitude: 2.0, kd_attitude: 20.0}
variants:
  dff: {}
  adf_standin:                                  # ADF's gains (Sec. 5): α = 2/3, ĉ = 0.1 + ε0.1, k̂ = 2 + ε5; law ours
    controller: {kind: adf_standin, alpha: 0.6666666666666666, c: 0.1, c_dual: 0.1, k: 2.0, k_dual: 5.0,
                 boundary_layer: 0.01, nominal_mass: 300.0, nominal_inertia: [85.0, 79.0, 87.0]}
    record: [q, dual_part, p, position_error, attitude_error_vector, euler321, sliding_s, sliding_s_dual, force, torque]
  adt_standin:                                  # ADT's gains (Sec. 5); law and the reading of each gain ours
    controller: {kind: adt_standin, K_r: 0.05, K_q: 0.25, K_v: 15.0, K_omega: 15.0, K_i: [100, 100, 100, 100, 100, 100, 1],
                 K_f: 0.8, K_tau: 0.8, nominal_mass: 300.0, nominal_inertia: [85.0, 79.0, 87.0]}
    record: [q, dual_part, p, position_error, attitude_error_vector, euler321, sliding_s, sliding_s_dual, force, torque]
actuators:
  saturation: [5, 5, 5, 1, 1, 1]                # per axis: force N, torque N·m
faults:                                         # Ê = diag(0.6, 0.8, 0.75) + ε diag(0.85, 0.5, 0.6)
  - {name: force_loss, kind: loss_of_effectiveness, channels: [0, 1, 2], value: [0.6, 0.8, 0.75], onset: 0.0}
  - {name: torque_loss, kind: loss_of_effectiveness, channels: [3, 4, 5], value: [0.85, 0.5, 0.6], onset: 0.0}
disturbance:
  terms:                                        # f_d = 1e-3 [5 sin .6t, sin .9t, 3 cos .5t] N; τ_d = 5e-3 [sin .8t, cos .5t, cos .3t] N·m
    - kind: sinusoid
      amplitude: [0.005, 0.001, 0.003, 0.005, 0.005, 0.005]
      frequency: [0.6, 0.9, 0.5, 0.8, 0.5, 0.3]
      phase: [0, 0, 1.5707963267948966, 0, 1.5707963267948966, 1.5707963267948966]
integrator: {method: rk4, step: 0.05, duration: 700.0, record_every: 2}
record: [q, dual_part, p, position_error, attitude_error_vector, euler321, sliding_s, sliding_s_dual, force, torque, controller_rho_hat]
metrics:
  - {name: attitude_settle, kind: settling_time, signal: attitude_error_vector, threshold: 0.003}
  - {name: position_settle, kind: settling_time, signal: position_error, threshold: 0.1}
  - {name: steady_attitude, kind: steady_state_max, signal: attitude_error_vector, window: 200.0}
  - {name: steady_position, kind: steady_state_max, signal: position_error, window: 200.0}
  - {name: steady_dual_error, kind: steady_state_max, signal: dual_part_error, window: 200.0}
  - {name: s_settle, kind: settling_time, signal: sliding_s, threshold: 0.0001}
  - {name: s_dual_settle, kind: settling_time, signal: sliding_s_dual, threshold: 0.0001}
  - {name: steady_s, kind: steady_state_max, signal: sliding_s, window: 200.0}
  - {name: steady_s_dual, kind: steady_state_max, signal: sliding_s_dual, window: 200.0}
  - {name: max_force, kind: max_abs, signal: force}
  - {name: max_torque, kind: max_abs, signal: torque}
  - {name: force_y_peak, kind: max, signal: force, component: 1}
  - {name: dual_settle, kind: settling_time, signal: dual_part_error, threshold: 0.001}
  - {name: position_crossing, kind: crossing, signal: position_error}
  - {name: path_length, kind: path_length, signal: p}
figures:
  - {id: "Fig. 2", title: "Attitude q_fl (real part)", signal: q, ylabel: "q_fl"}
  - {id: "Fig. 3", title: "Dual part ½ q_fl ∘ p", signal: dual_part, ylabel: "q'_fl"}
  - {id: "Fig. 4", title: "Relative position p (follower frame)", signal: p, ylabel: "p (m)"}
  - {id: "Fig. 5", title: "3-2-1 Euler-angle path", signal: q, path3d: true}
  - {id: "Fig. 6", title: "Relative position path of the follower (follower frame)", signal: p, path3d: true, ylabel: "m"}
  - {id: "Fig. 7", title: "Sliding variable s (real part)", signal: sliding_s, ylabel: "s"}
  - {id: "Fig. 7b", title: "Sliding variable s' (dual part)", signal: sliding_s_dual, ylabel: "s'"}
  - {id: "Fig. 8", title: "Applied torque (after faults)", signal: torque, ylabel: "τ (N·m)"}
  - {id: "Fig. 9", title: "Applied force (after faults)", signal: force, ylabel: "f (N)"}
claims:
  - {id: R1, quote: "converges to [1,0,0,0] within 400 s", figure: "Fig. 2", metric: dff.attitude_settle, paper: 400.0,
     relation: less_than, kind: reproduces, reason: "‖q_v‖ < 3e-3 thereafter (research: 268 s)"}
  - {id: R1-ss, quote: "the steady-state error is less than 3e-3", figure: "Fig. 2", metric: dff.steady_attitude, paper: 0.003,
     relation: less_than, kind: reproduces, reason: "max ‖q_v‖ over the last 200 s"}
  - {id: R2-ss, quote: "it converges to [0,0,-5,0] within 400 s, and the steady-state error is less than 5e-5", figure: "Fig. 3",
     metric: dff.steady_dual_error, paper: 0.00005, relation: less_than, kind: known-mismatch,
     reason: "the residual is set by the unknown boundary layer Φ; with Φ = 0.01 attitude jitter on the 10 m arm leaves ~1e-4"}
  - {id: R3, quote: "p converge to [0, -10, 0] within 400 s", figure: "Fig. 4", metric: dff.position_settle, paper: 400.0,
     relation: less_than, kind: reproduces, reason: "‖p - p_d‖ < 0.1 m thereafter (research: 309 s)"}
  - {id: R3-ss, quote: "the steady-state error is less than 2e-4 m", figure: "Fig. 4", metric: dff.steady_position, paper: 0.0002,
     relation: less_than, kind: known-mismatch, reason: "with Φ = 0.01 a ±7e-4 m oscillation remains; Φ is not in the paper"}
  - {id: R4-s, quote: "both the real and dual part of s rapidly tend to the zero within 200 s", figure: "Fig. 7", metric: dff.s_settle,
     paper: 200.0, relation: less_than, kind: reproduces}
  - {id: R4-s-dual, quote: "both the real and dual part of s rapidly tend to the zero within 200 s", figure: "Fig. 7", metric: dff.s_dual_settle,
     paper: 200.0, relation: less_than, kind: known-mismatch, reason: "‖s'‖ < 1e-4 only after ~290 s with Table 2's c' = 0.03"}
  - {id: R4-ss, quote: "the steady error is less than 1e-4", figure: "Fig. 7", metric: dff.steady_s_dual, paper: 0.0001,
     relation: less_than, kind: reproduces}
  - {id: R6-force, quote: "the maximum output force is limited as 5 N", figure: "Fig. 9", metric: dff.max_force, paper: 5.0,
     relation: at_most, kind: check, reason: "reads back the 5 N saturation of the actuator model"}
  - {id: R6-torque, quote: "the maximum output torque is limited as 1 N m", figure: "Fig. 8", metric: dff.max_torque, paper: 1.0,
     relation: at_most, kind: check, reason: "reads back the 1 N m saturation of the actuator model"}
  - {id: R5, quote: "due to fault of actuators, the amplitudes of the outputs decrease", figure: "Fig. 9", metric: dff.force_y_peak,
     paper: 4.0, tolerance: 0.01, kind: check, reason: "by construction: the y force saturates at 5 N x 0.8 effectiveness = 4 N (Fig. 9's top)"}
  - {id: R2, quote: "it converges to [0,0,-5,0] within 400 s", figure: "Fig. 3", metric: dff.dual_settle, paper: 400.0,
     relation: less_than, kind: reproduces, reason: "‖q' - q'_d‖ < 1e-3 thereafter (our band; the paper's 5e-5 steady error is R2-ss)"}
  - {id: R7-rapidity-adf, quote: "under the influence of actuator faults, DFF has a much better performance with respect to rapidity and stability compared with ADF and ADT",
     figure: "Fig. 4", metric: adf_standin.position_settle / dff.position_settle, bound: 1.1, relation: greater_than, kind: known-mismatch,
     reason: "position settling (‖p - p_d‖ < 0.1 m) of our ADF stand-in over DFF's, above 1.1 (our 10 % margin). Measured 0.45: our ADF stand-in settles in 140 s against DFF's 309 s; the paper's ADF law is not given and may be slower"}
  - {id: R7-rapidity-adt, quote: "under the influence of actuator faults, DFF has a much better performance with respect to rapidity and stability compared with ADF and ADT",
     figure: "Fig. 4", metric: adt_standin.position_settle / dff.position_settle, bound: 1.1, relation: greater_than, kind: modified,
     reason: "position settling (‖p - p_d‖ < 0.1 m) of our ADT stand-in over DFF's, above 1.1 (our 10 % margin). Measured 1.24 (385 s against 309 s)"}
  - {id: R7-oscillation-adf, quote: "compared with ADF and ADT, DFF avoids oscillation and has shorter trajectories",
     figure: "Fig. 6", metric: adf_standin.position_crossing - dff.position_crossing, bound: 0.01, relation: greater_than, kind: modified,
     reason: "largest excursion of p - p_d past zero (m, worst axis), our ADF stand-in minus DFF, above 1 cm (our margin). Measured 0.75 m"}
  - {id: R7-oscillation-adt, quote: "compared with ADF and ADT, DFF avoids oscillation and has shorter trajectories",
     figure: "Fig. 6", metric: adt_standin.position_crossing - dff.position_crossing, bound: 0.01, relation: greater_than, kind: modified,
     reason: "largest excursion of p - p_d past zero (m, worst axis), our ADT stand-in minus DFF, above 1 cm (our margin). Measured 2.8 m"}
  - {id: R7-path-adf, quote: "compared with ADF and ADT, DFF avoids oscillation and has shorter trajectories",
     figure: "Fig. 6", metric: adf_standin.path_length / dff.path_length, bound: 1.1, relation: greater_than, kind: modified,
     reason: "length of the relative-position path (Fig. 6), our ADF stand-in over DFF, above 1.1 (our 10 % margin). Measured 1.69"}
  - {id: R7-path-adt, quote: "compared with ADF and ADT, DFF avoids oscillation and has shorter trajectories",
     figure: "Fig. 6", metric: adt_standin.path_length / dff.path_length, bound: 1.1, relation: greater_than, kind: modified,
     reason: "length of the relative-position path (Fig. 6), our ADT stand-in over DFF, above 1.1 (our 10 % margin). Measured 2.00"}
# How the lab names the laws, faults and gains (the names above stay the API paths).
display:
  laws:
    dual_quaternion_fault_tolerant:
      label: "Proposed: DFF dual-quaternion fault-tolerant law (28)-(32)"
      description: "Dong, Hu & Ma's terminal sliding mode in dual numbers, ŝ = ê_ω + ĉ⊙sig^α(2 ln ê_q) (28), with a robust, a linear and an adaptive part (29)-(30) on the nominal model (31)"
      gains:
        alpha: {symbol: "α", unit: "1", equation: "(28), Table 2 (2/3)", description: "power of sig^α"}
        c: {symbol: "c", unit: "1/s", equation: "(28), Table 2", description: "real part of ĉ (attitude)"}
        c_dual: {symbol: "c′", unit: "1/s", equation: "(28), Table 2", description: "dual part of ĉ (position)"}
        beta: {symbol: "β", unit: "N", equation: "(29), Table 2", description: "robust gain, real part (force)"}
        beta_dual: {symbol: "β′", unit: "N·m", equation: "(29), Table 2", description: "robust gain, dual part (torque)"}
        kappa: {symbol: "κ", unit: "N·s/m", equation: "(29), Table 2", description: "linear gain, real part"}
        kappa_dual: {symbol: "κ′", unit: "N·m·s", equation: "(29), Table 2", description: "linear gain, dual part"}
        k1: {symbol: "k₁", unit: "1", equation: "(30), Table 2", description: "adaptation rate of ρ̂"}
        sigma: {symbol: "σ", unit: "1/s", equation: "(30), Table 2", description: "leakage, real part"}
        sigma_dual: {symbol: "σ′", unit: "1/s", equation: "(30), Table 2", description: "leakage, dual part"}
        boundary_layer: {symbol: "Φ", unit: "1", equation: "ours (sat(s/Φ) in the place of sgn)"}
        singularity_delta: {symbol: "δ", unit: "1", equation: "ours", description: "(|e| + δ)^(α-1) near e = 0"}
        nominal_mass: {symbol: "m_f0", unit: "kg", equation: "(31), Sec. 5"}
        nominal_inertia: {symbol: "J_f0", unit: "kg·m²", equation: "(31), Sec. 5"}
    adf_standin:
      label: "ADF baseline [15]: stand-in (ours)"
      description: "the paper's ADF comparison (Wang et al. 2012) rebuilt from DFF's manifold and nominal part with fixed gains and no adaptation; not Wang's law"
      gains:
        alpha: {symbol: "α", unit: "1", equation: "paper: 2/3"}
        c: {symbol: "c", unit: "1/s", equation: "paper: 0.1", description: "real part of ĉ"}
        c_dual: {symbol: "c′", unit: "1/s", equation: "paper: 0.1", description: "dual part of ĉ"}
        k: {symbol: "k", unit: "N·m", equation: "paper: 2", description: "torque gain"}
        k_dual: {symbol: "k′", unit: "N", equation: "paper: 5", description: "force gain"}
        boundary_layer: {symbol: "Φ", unit: "1", equation: "ours"}
        singularity_delta: {symbol: "δ", unit: "1", equation: "ours"}
        nominal_mass: {symbol: "m_f0", unit: "kg", equation: "Sec. 5"}
        nominal_inertia: {symbol: "J_f0", unit: "kg·m²", equation: "Sec. 5"}
    adt_standin:
      label: "ADT baseline [16]: stand-in (ours)"
      description: "the paper's ADT comparison (Filipe & Tsiotras 2015) rebuilt with adaptive mass-inertia and disturbance estimates; not the published law"
      gains:
        K_r: {symbol: "K_r", unit: "1/s", equation: "paper: 0.05", description: "position slope of s_p"}
        K_q: {symbol: "K_q", unit: "1/s", equation: "paper: 0.25", description: "attitude slope of s_a"}
        K_v: {symbol: "K_v", unit: "N·s/m", equation: "paper: 15"}
        K_omega: {symbol: "K_ω", unit: "N·m·s", equation: "paper: 15"}
        K_i: {symbol: "K_i", unit: "1", equation: "paper's values", description: "adaptation gains of (J11, J22, J33, J12, J13, J23, m)"}
        K_f: {symbol: "K_f", unit: "1", equation: "paper: 0.8", description: "force-disturbance adaptation"}
        K_tau: {symbol: "K_τ", unit: "1", equation: "paper: 0.8", description: "torque-disturbance adaptation"}
        disturbance_bound: {symbol: "d̄", unit: "N, N·m", equation: "ours", description: "projection bound of d̂"}
        nominal_mass: {symbol: "m̂(0)", unit: "kg", equation: "Sec. 5"}
        nominal_inertia: {symbol: "Ĵ(0)", unit: "kg·m²", equation: "Sec. 5"}
    pose_pd:
      label: "Dual-quaternion PD baseline (ours)"
      description: "a PD on relative position and attitude, not one of the paper's laws"
      gains:
        kp_position: {symbol: "k_p", unit: "N/m", equation: "ours"}
        kd_position: {symbol: "k_v", unit: "N·s/m", equation: "ours"}
        kp_attitude: {symbol: "k_q", unit: "N·m/rad", equation: "ours"}
        kd_attitude: {symbol: "k_ω", unit: "N·m·s/rad", equation: "ours"}
  faults:
    force_loss:
      label: "Thruster force loss E = diag(0.6, 0.8, 0.75)"
      description: "constant loss of effectiveness of the three force channels (Sec. 5)"
    torque_loss:
      label: "Torque loss E′ = diag(0.85, 0.5, 0.6)"
      description: "constant loss of effectiveness of the three torque channels (Sec. 5)"
