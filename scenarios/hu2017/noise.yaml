extends: _common.yaml
name: hu2017_noise
description: >
  Hu & Niu 2017, noise case (Figs. 15-18): the proposed scheme with a 0.05° attitude
  measurement noise, in the paper's literal eigenaxis-cone model (which vanishes at the target
  attitude) and in a multiplicative small-rotation model, both resampled every 0.1 s, against
  the noise-free run.
sensors:
  attitude_noise: {model: cone, half_angle_deg: 0.05, period: 0.1}
variants:
  noise_free: {sensors: {attitude_noise: null}}
  cone: {}
  rotation: {sensors: {attitude_noise: {model: rotation, half_angle_deg: 0.05, period: 0.1}}}
figures:
  - {id: "Fig. 15", title: "Attitude quaternion (vector part)", signal: attitude_error_vector, ylabel: "q_v"}
  - {id: "Fig. 16", title: "Angular velocity estimation error", signal: omega_error, norm: true, log: true, ylabel: "‖ω̃‖ (rad/s)"}
  - {id: "Fig. 17", title: "Actual control torque", signal: torque, ylabel: "τ (N·m)"}
  - {id: "Fig. 18", title: "Estimated angular velocity", signal: omega_hat, ylabel: "ω̂ (rad/s)"}
claims:
  - id: N1-cone
    quote: "The magnitude of the attitude quaternion, estimation of angular velocity and control torque are dictated by the magnitude of measurement noise, which are only minimized to a non-zero steady-state value"
    figure: "Fig. 17"
    metric: cone.steady_torque_rms / noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    status: known-mismatch
    reason: "the literal cone noise scales with ‖q_v‖ and vanishes at the target: the steady torque is that of the noise-free run"
  - id: N1-rotation
    quote: "(same claim, multiplicative rotation noise)"
    figure: "Fig. 17"
    metric: rotation.steady_torque_rms / noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    status: reproduces
    reason: "noise-dominated steady torque, at least twice the noise-free level"
  - id: N2-cone
    quote: "there is scarcely any influence of the estimation error of angular velocity caused by measurement noise"
    figure: "Fig. 16"
    metric: cone.steady_omega_error / noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    status: reproduces
    reason: "with the literal cone model ‖ω̃‖'s floor stays within 2x of the noise-free one"
  - id: N2-rotation
    quote: "(same claim, multiplicative rotation noise)"
    figure: "Fig. 16"
    metric: rotation.steady_omega_error / noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    status: known-mismatch
    reason: "with the rotation model ‖ω̃‖'s floor grows about 8x (research §10.3); neither model gives both claims"
