# Mehrabian & Khorasani (2015), IEEE TCST: one spacecraft. The paper writes quaternions scalar last;
# they are converted here to the project's scalar-first [w, x, y, z].
name: mehrabian2015_single_sc
description: 'Mehrabian & Khorasani 2015, one spacecraft (Figs. 1-3): the bounded law (29) with rate feedback, the velocity-free
  law (34), and a STAND-IN for the Tayebi 2008 baseline (its equations are not in the paper). J = diag(5, 5, 6), |u_r| <=
  1.'
plant:
  kind: rigid_spacecraft
  inertia: [5.0, 5.0, 6.0]
  initial:
    q: [0.9381, 0.2, 0.2, 0.2]
    omega: [-1.0, 1.0, 1.5]
controller: {kind: bounded_attitude, alpha: 0.5, beta: 1.0, slope: 5.0, rate_feedback: true}
controller_options:
  velocity_free:
    kind: bounded_attitude
    alpha: 0.5
    beta: 1.0
    slope: 5.0
    rate_feedback: false
    gamma: 20.0
    z0: [10.0, 10.0, 10.0]
  tayebi_standin: {kind: tayebi_standin, kp: 0.5, kd: 0.5, Gamma: 2.0}
variants:
  rate_feedback: {}
  velocity_free:
    display.controllers.main: {label: "Proposed: velocity-free bounded law (34)", description: "the filter ż = γ(δq̄ - z) in the place of the rates"}
    controller:
      kind: bounded_attitude
      rate_feedback: false
      gamma: 20.0
      z0: [10.0, 10.0, 10.0]
  tayebi_standin:
    controller: {kind: tayebi_standin, kp: 0.5, kd: 0.5, Gamma: 2.0}
    display.controllers.main: {label: "Tayebi 2008 [20] velocity-free law: stand-in (ours)", description: "our reconstruction, not the published law"}
integrator: {method: rk4, step: 0.01, duration: 100.0, record_every: 10}
record: [q, omega, torque, attitude_error_vector]
metrics:
- {name: max_axis_torque, kind: max_abs, signal: torque}
- {name: settle_1e2, kind: settling_time, signal: attitude_error_vector, threshold: 0.01}
- {name: final_error, kind: final, signal: attitude_error_vector}
- {name: energy, kind: energy, signal: torque}
figures:
- {id: Fig. 1, title: 'Control efforts, one spacecraft', signal: torque, ylabel: u (N·m)}
- {id: Fig. 2, title: Attitude errors, signal: attitude_error_vector, ylabel: δq̄}
- {id: Fig. 3, title: Angular velocity errors, signal: omega, ylabel: δω (rad/s)}
claims:
- {id: S1-bound-29, quote: the constraint on the maximum control effort is satisfied by all the three controllers, figure: Fig.
    1, metric: rate_feedback.max_axis_torque, paper: 1.0, relation: at_most, tolerance: 1.0e-09, kind: check, reason: 'per-axis
    |u_r| <= 1 (hard bound of (29) with α = 0.5, β = 1)'}
- {id: S1-bound-34, quote: the constraint on the maximum control effort is satisfied by all the three controllers, figure: Fig.
    1, metric: velocity_free.max_axis_torque, paper: 1.0, relation: at_most, tolerance: 1.0e-09, kind: reproduces, reason: (34)
    is not strictly bounded by 1 per axis (Ē'Sat can reach √3) but stays below it here}
- {id: S1-rest-29, quote: (29) brings the SC into rest, figure: Fig. 2, metric: rate_feedback.final_error, paper: 0.001, relation: less_than,
  kind: reproduces}
- {id: S1-rest-34, quote: (34) brings the SC into rest, figure: Fig. 2, metric: velocity_free.final_error, paper: 0.01, relation: less_than,
  kind: reproduces, reason: 'research: ‖δq̄‖(100 s) = 1.9e-3'}
- {id: S1-faster, quote: 'our proposed constrained controllers (29) and (34) ... bring the SC into rest considerably faster
    when compared to the controller proposed in [13], [20]', figure: Fig. 2, metric: tayebi_standin.settle_1e2 - velocity_free.settle_1e2,
  relation: greater_than, kind: modified, reason: 'holds against our stand-in of the baseline [13], [20] only (its equations
    are not in the paper): the comparison says nothing about Tayebi''s law'}
# How the lab names the laws and gains (the names above stay the API paths).
display:
  laws:
    bounded_attitude:
      label: "Proposed: bounded attitude law (29) / (34)"
      description: "Mehrabian & Khorasani's single-spacecraft law through the saturation Sat (44): with rate feedback (29), or velocity-free with the filter z (34)"
      gains:
        alpha: {symbol: "α", unit: "N·m", equation: "(29)/(34)", description: "Δ = α I"}
        beta: {symbol: "β", unit: "N·m·s/rad", equation: "(29)/(34)"}
        slope: {symbol: "α_Sat", unit: "1", equation: "(44): 5", description: "slope of the saturation Sat"}
        gamma: {symbol: "γ", unit: "1/s", equation: "(34)", description: "filter gain"}
        z0: {symbol: "z(0)", unit: "1", equation: "(34)", description: "initial filter state"}
    tayebi_standin:
      label: "Tayebi 2008 [20] velocity-free law: stand-in (ours)"
      description: "our reconstruction of the single-spacecraft baseline, whose equations the paper does not give; not the published law"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "ours (reconstruction)"}
        kd: {symbol: "k_d", unit: "N·m", equation: "ours (reconstruction)"}
        Gamma: {symbol: "Γ", unit: "1/s", equation: "the paper's 'β = 2'"}
  controllers:
    main: {label: "Proposed: bounded law with rate feedback (29)", description: "measured rates through Sat (44)"}
    velocity_free: {label: "Proposed: velocity-free bounded law (34)", description: "the filter ż = γ(δq̄ - z) in the place of the rates"}
