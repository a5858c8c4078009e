extends: _common.yaml
name: hu2017_noise
description: >
  Hu & Niu 2017, noise case (Figs. 15-18): the proposed scheme with a 0.05° attitude
  measurement noise, in the paper's literal eigenaxis-cone model (which vanishes at the target
  attitude) and in a multiplicative small-rotation model (ours), both resampled every 0.1 s,
  against the noise-free run. The paper adds the noise to "all control schemes": the PD-like
  law of Case B and the Ref. [23] stand-in of Case C run the same noise cases.
sensors:
  attitude_noise: {model: cone, half_angle_deg: 0.05, period: 0.1}
variants:
  noise_free: {sensors: {attitude_noise: null}}
  cone: {}
  rotation: {sensors: {attitude_noise: {model: rotation, half_angle_deg: 0.05, period: 0.1}}}
  # "the measurement noise is added to q for both observer and control law feedback of all
  # control schemes": the PD-like law of Case B and the Ref. [23] stand-in of Case C as well
  pd_like_noise_free: {controller: {kind: quaternion_pd, kp: 50.0, kd: 25.0}, sensors: {attitude_noise: null}}
  pd_like_cone: {controller: {kind: quaternion_pd, kp: 50.0, kd: 25.0}}
  pd_like_rotation:
    controller: {kind: quaternion_pd, kp: 50.0, kd: 25.0}
    sensors: {attitude_noise: {model: rotation, half_angle_deg: 0.05, period: 0.1}}
  ref23_noise_free:
    observer: {kind: ref23_standin_observer, theta: 10.0, k1: 0.2, k2: 0.15, sigma: 0.7, omega_hat0: [0.1, 0.1, 0.1]}
    controller: {kind: ref23_standin, k3: 0.1, k4: 0.1, p1: 0.6}
    sensors: {attitude_noise: null}
  ref23_cone:
    observer: {kind: ref23_standin_observer, theta: 10.0, k1: 0.2, k2: 0.15, sigma: 0.7, omega_hat0: [0.1, 0.1, 0.1]}
    controller: {kind: ref23_standin, k3: 0.1, k4: 0.1, p1: 0.6}
  ref23_rotation:
    observer: {kind: ref23_standin_observer, theta: 10.0, k1: 0.2, k2: 0.15, sigma: 0.7, omega_hat0: [0.1, 0.1, 0.1]}
    controller: {kind: ref23_standin, k3: 0.1, k4: 0.1, p1: 0.6}
    sensors: {attitude_noise: {model: rotation, half_angle_deg: 0.05, period: 0.1}}
figures:
  - {id: "Fig. 15", variants: [noise_free, cone, rotation], title: "Attitude quaternion (vector part)", signal: attitude_error_vector, ylabel: "q_v"}
  - {id: "Fig. 16", variants: [noise_free, cone, rotation], title: "Angular velocity estimation error", signal: omega_error, norm: true, log: true, ylabel: "‖ω̃‖ (rad/s)"}
  - {id: "Fig. 17", variants: [noise_free, cone, rotation], title: "Actual control torque", signal: torque, ylabel: "τ (N·m)"}
  - {id: "Fig. 18", variants: [noise_free, cone, rotation], title: "Estimated angular velocity", signal: omega_hat, ylabel: "ω̂ (rad/s)"}
claims:
  - id: N1-cone
    quote: "The magnitude of the attitude quaternion, estimation of angular velocity and control torque are dictated by the magnitude of measurement noise, which are only minimized to a non-zero steady-state value"
    figure: "Fig. 17"
    metric: cone.steady_torque_rms / noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    kind: known-mismatch
    reason: "the literal cone noise scales with ‖q_v‖ and vanishes at the target: the steady torque is that of the noise-free run"
  - id: N1-rotation
    quote: "(same claim, multiplicative rotation noise)"
    figure: "Fig. 17"
    metric: rotation.steady_torque_rms / noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    kind: modified
    reason: "the rotation noise model is ours (the paper's is the cone): noise-dominated steady torque, at least twice the noise-free level"
  - id: N2-cone
    quote: "there is scarcely any influence of the estimation error of angular velocity caused by measurement noise"
    figure: "Fig. 16"
    metric: cone.steady_omega_error / noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    kind: reproduces
    reason: "with the literal cone model ‖ω̃‖'s floor stays within 2x of the noise-free one"
  - id: N2-rotation
    quote: "(same claim, multiplicative rotation noise)"
    figure: "Fig. 16"
    metric: rotation.steady_omega_error / noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    kind: known-mismatch
    reason: "with the rotation model ‖ω̃‖'s floor grows about 8x ; neither model gives both claims"
  - id: N1-pd_like-cone
    quote: "(all control schemes, the PD-like law of Case B (our gains (50, 25)), cone noise) the control torque is dictated by the magnitude of measurement noise, only minimized to a non-zero steady-state value"
    figure: "Fig. 17"
    metric: pd_like_cone.steady_torque_rms / pd_like_noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    kind: known-mismatch
    reason: "as N1-cone: the literal cone noise vanishes at the target, so the PD-like steady torque is the noise-free one"
  - id: N2-pd_like-cone
    quote: "(all control schemes, the PD-like law of Case B (our gains (50, 25)), cone noise) there is scarcely any influence of the estimation error of angular velocity caused by measurement noise"
    figure: "Fig. 16"
    metric: pd_like_cone.steady_omega_error / pd_like_noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    kind: modified
    reason: "the PD-like law and its gains are ours (the paper gives neither); with the literal cone noise ‖ω̃‖ keeps its noise-free floor"
  - id: N1-pd_like-rotation
    quote: "(all control schemes, the PD-like law of Case B (our gains (50, 25)), rotation noise) the control torque is dictated by the magnitude of measurement noise, only minimized to a non-zero steady-state value"
    figure: "Fig. 17"
    metric: pd_like_rotation.steady_torque_rms / pd_like_noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    kind: modified
    reason: "the PD-like law and the rotation noise model are ours: its steady torque is noise-dominated (just over twice the noise-free level)"
  - id: N2-pd_like-rotation
    quote: "(all control schemes, the PD-like law of Case B (our gains (50, 25)), rotation noise) there is scarcely any influence of the estimation error of angular velocity caused by measurement noise"
    figure: "Fig. 16"
    metric: pd_like_rotation.steady_omega_error / pd_like_noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    kind: known-mismatch
    reason: "as N2-rotation: under rotation noise the observer error floor grows about 10x"
  - id: N1-ref23-cone
    quote: "(all control schemes, the Ref. [23] stand-in of Case C, cone noise) the control torque is dictated by the magnitude of measurement noise, only minimized to a non-zero steady-state value"
    figure: "Fig. 17"
    metric: ref23_cone.steady_torque_rms / ref23_noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    kind: known-mismatch
    reason: "the cone noise vanishes at the target; and Ref. [23] is not given (stand-in)"
  - id: N2-ref23-cone
    quote: "(all control schemes, the Ref. [23] stand-in of Case C, cone noise) there is scarcely any influence of the estimation error of angular velocity caused by measurement noise"
    figure: "Fig. 16"
    metric: ref23_cone.steady_omega_error / ref23_noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    kind: known-mismatch
    reason: "our stand-in of Ref. [23] is not given by the paper: its observer error floor grows about 60x with the noise"
  - id: N1-ref23-rotation
    quote: "(all control schemes, the Ref. [23] stand-in of Case C, rotation noise) the control torque is dictated by the magnitude of measurement noise, only minimized to a non-zero steady-state value"
    figure: "Fig. 17"
    metric: ref23_rotation.steady_torque_rms / ref23_noise_free.steady_torque_rms
    paper: 2.0
    relation: greater_than
    kind: known-mismatch
    reason: "our stand-in of Ref. [23] never settles (case_c C5), so its steady torque is not noise-dominated; Ref. [23] is not given"
  - id: N2-ref23-rotation
    quote: "(all control schemes, the Ref. [23] stand-in of Case C, rotation noise) there is scarcely any influence of the estimation error of angular velocity caused by measurement noise"
    figure: "Fig. 16"
    metric: ref23_rotation.steady_omega_error / ref23_noise_free.steady_omega_error
    paper: 2.0
    relation: less_than
    kind: known-mismatch
    reason: "our stand-in of Ref. [23] is not given by the paper: its observer error floor grows about 200x with the noise"
