"""Xuan-Mung et al. (2025): the constraint transform, the fast filter, the disturbance
observer's error dynamics, the law at the research notes' check point, and the claims of the
flight step, the observer transient and (a reduced) Fig. 2 grid. The full 345-member grid at
1e-5 s is `attlab verify xuanmung2025/fig2_grid`, too long for the test run."""

import numpy as np
import pytest

from sim_core.controllers.fast_finite_time_filter import chi3_exponent, filter_rate
from sim_core.math import sig
from sim_core.math.constraint_transform import constraint_transform
from sim_core.observers.finite_time_disturbance import exponents, rho
from sim_core.plants.quadrotor_attitude import euler_rate_matrix, euler_rate_matrix_dot, euler_rate_matrix_inverse
from sim_core.scenario import apply_overrides, variant_document
from sim_core.simulation import Simulation
from tests.helpers import verify_rows as run_verify

DEG = np.pi / 180
rng = np.random.default_rng(11)


@pytest.fixture(scope="module")
def verify_rows():
    return run_verify("xuanmung2025/flight_step", "xuanmung2025/observer_transient")


def test_transform_derivative_by_finite_differences_and_blowup():
    c = np.array([36 * DEG, 45 * DEG, 1.0])
    x = rng.uniform(-0.95, 0.95, (200, 3)) * c
    eps, mu, sigma = constraint_transform(x, c)
    h = 1e-7 * c
    fd = (constraint_transform(x + h, c)[0] - constraint_transform(x - h, c)[0]) / (2 * h)
    np.testing.assert_allclose(mu, fd, rtol=1e-6)
    np.testing.assert_allclose(sigma, c**2 - x**2)
    # ε runs off to infinity at the bound (Remark 4)
    assert np.all(np.abs(constraint_transform(c * (1 - 1e-9), c)[0]) > 1e8)
    # research §5 derived constants
    e35, mu35, s35 = constraint_transform(35 * DEG, 36 * DEG)
    assert s35 == pytest.approx(0.021628, abs=1e-6) and e35 == pytest.approx(28.2444, abs=1e-3)
    assert mu35 == pytest.approx(1641.73, rel=1e-5)
    assert constraint_transform(25 * DEG, 36 * DEG)[0] == pytest.approx(2.134716, abs=1e-6)


def test_euler_rate_matrix_derivative_by_finite_differences():
    th = rng.uniform(-0.6, 0.6, (50, 3))
    thd = rng.uniform(-1, 1, (50, 3))
    h = 1e-6
    fd = (euler_rate_matrix(th + h * thd) - euler_rate_matrix(th - h * thd)) / (2 * h)
    np.testing.assert_allclose(euler_rate_matrix_dot(th, thd), fd, atol=1e-8)


def test_euler_rate_matrix_is_eq_38():
    """W(Θ) of eq. (38) from numpy's own sine, cosine and tangent, and W⁻¹ its inverse: the
    kernels take tan θ and the 1/cos θ ratios from the shared trig scratch
    (``euler_trig_ratios_into``), so a ratio in the wrong slot shows here."""
    th = rng.uniform(-1.2, 1.2, (50, 3))
    sp, cp, tt, ct = np.sin(th[:, 0]), np.cos(th[:, 0]), np.tan(th[:, 1]), np.cos(th[:, 1])
    one, zero = np.ones(50), np.zeros(50)
    W = np.stack([np.stack([one, sp * tt, cp * tt], -1), np.stack([zero, cp, -sp], -1),
                  np.stack([zero, sp / ct, cp / ct], -1)], -2)
    np.testing.assert_allclose(euler_rate_matrix(th), W, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(euler_rate_matrix_inverse(th) @ W, np.broadcast_to(np.eye(3), W.shape), atol=1e-13)


def test_euler_torque_gives_the_asked_euler_acceleration():
    """The torque mapping (research §4.3): the torque for Θ̈ = a, applied to eq. (37), gives
    Θ̈ = a, measured by central differences of Θ̇ = W(Θ) ω along the motion (W of eq. 38 from
    numpy): with the kinematics inverted, a + d̃ with the exact observer's error d̃ (and the
    true d_ω cancelled), and ω̇ = a in the plain case, which takes Θ̈ ≈ ω̇."""
    from sim_core.controllers._euler_torque import euler_torque

    class Plant:
        Jd = np.array([0.0119, 0.0131, 0.0232])

    def W(th):
        sp, cp, tt, ct = np.sin(th[:, 0]), np.cos(th[:, 0]), np.tan(th[:, 1]), np.cos(th[:, 1])
        one, zero = np.ones(len(th)), np.zeros(len(th))
        return np.stack([np.stack([one, sp * tt, cp * tt], -1), np.stack([zero, cp, -sp], -1),
                         np.stack([zero, sp / ct, cp / ct], -1)], -2)

    n = 40
    th, w, a = rng.uniform(-0.6, 0.6, (n, 3)), rng.uniform(-1, 1, (n, 3)), rng.uniform(-5, 5, (n, 3))
    d_err, d_true = rng.uniform(-1, 1, (n, 3)), rng.uniform(-1, 1, (n, 3))
    J = Plant.Jd
    g = np.stack([(J[1] - J[2]) / J[0] * w[:, 1] * w[:, 2], (J[2] - J[0]) / J[1] * w[:, 2] * w[:, 0],
                  (J[0] - J[1]) / J[2] * w[:, 0] * w[:, 1]], -1)

    def euler_accel(u, d):
        wdot = g + u / J + d
        thd = np.einsum("bij,bj->bi", W(th), w)
        h = 1e-6
        up = np.einsum("bij,bj->bi", W(th + h * thd), w + h * wdot)
        down = np.einsum("bij,bj->bi", W(th - h * thd), w - h * wdot)
        return (up - down) / (2 * h)

    meas = {"euler": th, "omega": w}
    inverted = euler_torque(Plant, meas, a, invert_kinematics=True)
    np.testing.assert_allclose(euler_accel(inverted, 0.0), a, rtol=1e-6, atol=1e-6)
    exact = euler_torque(Plant, {**meas, "disturbance_error": d_err, "disturbance_true": d_true}, a)
    np.testing.assert_allclose(euler_accel(exact, d_true), a + d_err, rtol=1e-6, atol=1e-6)
    plain = euler_torque(Plant, meas, a)
    np.testing.assert_allclose(g + plain / J, a, rtol=1e-12, atol=1e-12)
    assert not np.allclose(inverted, plain)  # the inversion did something


def test_filter_chi3_rule_and_its_relay():
    e = np.array([-3.0, -1.2, -0.5, -1e-3, 0.0, 1e-3, 0.5, 1.2, 3.0])
    np.testing.assert_allclose(chi3_exponent(e, 0.7, 1.5), [3.0, 1.5, 0.5, 1e-3, 0.0, 1e-3, 0.5, 1.5, 3.0])
    np.testing.assert_allclose(chi3_exponent(e, 0.7, 1.5, "floor_chi1"), [3.0, 1.5, 0.7, 0.7, 0.7, 0.7, 0.7, 1.5, 3.0])
    tau = 0.01
    # printed rule: near zero the χ3 term tends to sgn(e_f)/τ, a relay of amplitude 100 s⁻¹
    small = np.array([1e-6, -1e-6])
    relay = filter_rate(small, 0.7, 1.5, tau) - filter_rate(small, 0.7, 1.5, tau, "none")
    np.testing.assert_allclose(relay, [-1 / tau, 1 / tau], rtol=1e-4)
    assert filter_rate(np.array([0.0]), 0.7, 1.5, tau)[0] == 0.0  # sig^0(0) = 0, not 1
    # regularised: continuous at zero
    assert np.all(np.abs(filter_rate(small, 0.7, 1.5, tau, "floor_chi1")) < 0.1)
    # Remark 2: above 1 the printed exponent grows with the error
    np.testing.assert_allclose(filter_rate(np.array([3.0]), 0.7, 1.5, tau, "printed")[0],
                               -(sig(3.0, 0.7) + sig(3.0, 1.5) + 3.0**3) / tau)


def test_observer_exponents_and_error_dynamics_converge_in_finite_time():
    np.testing.assert_allclose(exponents(0.7), [0.538462, 0.7, 1.461538, 1.1875], atol=1e-6)
    # eq. (13): ė1 = e2, ė2 = -ρ(e), RK4 at 1e-4; research §2 item 4 (1e-5 s): 1.20 s from (0, 0.1),
    # 2.48 s from (0, 1), 4.12 s from (1, 0) to max|e| < 1e-6
    e = np.array([[0.0, 0.1], [0.0, 1.0], [1.0, 0.0]])
    f = lambda e: np.stack([e[:, 1], -rho(e[:, 0], e[:, 1], 0.7, 5.0, 1.0, 2.0)], -1)  # noqa: E731
    h, t, reached = 1e-4, 0.0, np.full(3, np.nan)
    while t < 5.0 and np.isnan(reached).any():
        k1 = f(e)
        k2 = f(e + 0.5 * h * k1)
        k3 = f(e + 0.5 * h * k2)
        k4 = f(e + h * k3)
        e = e + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
        newly = np.isnan(reached) & (np.abs(e).max(axis=1) < 1e-6)
        reached[newly] = t
    np.testing.assert_allclose(reached, [1.20, 2.48, 4.12], atol=0.03)


def test_law_at_the_research_check_point():
    # research §5: x1 = 0.3 rad, x2 = -0.2 rad/s, x_d = 0, d̂ = 0, e_f = 0 → u_roll = -0.152080 N·m
    doc = {"name": "point", "plant": {"kind": "quadrotor_attitude",
                                      "initial": {"euler_deg": [0.3 / DEG, 0, 0], "euler_rate_deg": [-0.2 / DEG, 0, 0]}},
           "controller": {"kind": "constrained_backstepping"}, "integrator": {"step": 1e-4, "duration": 1e-4}}
    s = Simulation.from_document(doc).signals_now()
    assert s["torque"][0, 0] == pytest.approx(-0.152080, abs=1e-6)
    assert s["filter_error"][0, 0] == 0.0
    assert s["virtual_rate"][0, 0] == pytest.approx(-0.563756, abs=1e-6)


def test_euler_rate_initial_condition_sets_body_rate(scenario_doc):
    doc = apply_overrides(scenario_doc("xuanmung2025/fig2_grid"), {"plant.initial.euler_deg": [30, -20, 10],
                                                                   "plant.initial.euler_rate_deg": [10, -20, 40]})
    s = Simulation.from_document(doc).signals_now()
    np.testing.assert_allclose(s["euler_rate"][0], np.array([10, -20, 40]) * DEG, atol=1e-12)


def test_flight_step_and_observer_claims(verify_rows):
    by = {r["claim"]: r for r in verify_rows}
    assert {"F1", "F3", "F4", "F5", "F6", "F7", "F8", "F9", "O1", "O2", "O3"} <= set(by)
    assert "F2" not in by  # the 0.8° flight band is not claimed for a noise-free simulation
    assert [(r["claim"], r["measured"], r["status"]) for r in verify_rows if not r["ok"]] == []
    # every claim runs the rate-capped, χ3-floored law or an observer loop of ours
    assert "reproduces" not in {r["kind"] for r in verify_rows}
    # "without any overshoot": the modified law passes yaw's set point by about 0.09°
    assert by["F3"]["kind"] == "known-mismatch" and 0.0005 < by["F3"]["measured"] < 0.0025
    # O2's bound is ours and shorter than the run, so it can fail
    assert by["O2"]["bound"] == 2.0
    # the printed law cannot follow the paper's own step: it diverges
    assert by["F7"]["kind"] == "known-mismatch" and by["F7"]["measured_text"] == "never"
    # the printed χ3 rule chatters: its torque RMS is far above the regularised law's
    assert by["F9"]["measured"] > 0.5
    # the exact-derivative observer converges in finite time like eq. (13) (1.2 s from (0, 0.1))
    assert by["O2"]["measured"] == pytest.approx(1.20, abs=0.02)


def test_filtered_observer_tracks_the_analytic_lumped_disturbance(scenario_doc):
    """d of eq. (40) computed from the true state (kinematic coupling + d_ω) against d̂, with a
    time-varying external disturbance the observer was not built for."""
    doc = variant_document(scenario_doc("xuanmung2025/observer_transient"), "filtered")
    doc = apply_overrides(doc, {"disturbance.terms": [{"kind": "sinusoid", "amplitude": [0.5, 0.5, 0.2],
                                                        "frequency": [2, 2, 1], "phase": [0, 1.5707963, 0]}],
                                "observer.eta_hat0": [0.0, 0.0], "integrator.duration": 2.5})
    res = Simulation.from_document(doc).run()
    err = res.signals["disturbance_estimate_error"][0]
    d = res.signals["lumped_disturbance"][0]
    late = res.t > 2.0
    assert np.abs(d[late]).max() > 0.15  # something to track
    # after the start-up transient (the coupling R(Θ)J⁻¹u of the first torque burst is part of d)
    # the error is the derivative filter's lag, about ω T_f |d| = 2 rad/s x 2 ms x 0.5 rad/s²
    assert np.abs(err[late]).max() < 0.005
    assert np.abs(err[res.t < 0.1]).max() > 1.0  # and the transient was real


@pytest.fixture(scope="module")
def corners():
    """The grid's extreme starts (±35°, ±44°/s and ±35° at rest) over the first 0.26 s at
    the verify step 1e-5 s: when the constraints are closest."""
    from sim_core.scenario import read_document
    from tests.conftest import SCENARIOS

    doc = read_document(SCENARIOS / "xuanmung2025/fig2_grid.yaml")
    doc = apply_overrides(doc, {"plant.initial.euler_deg": [0, 0, 0], "plant.initial.euler_rate_deg": [0, 0, 0],
                                "dispersions.0.low": -35, "dispersions.0.high": 35, "dispersions.0.count": 2,
                                "dispersions.0.stride": 3, "dispersions.1.low": -44, "dispersions.1.high": 44,
                                "dispersions.1.count": 3, "integrator.duration": 0.26})
    return Simulation.from_document(doc, members=6).run()


def test_grid_corners_stay_inside_the_constraints(corners):
    e, r = corners.signals["euler"], corners.signals["euler_rate"]
    assert np.abs(e).max() < 36 * DEG and np.abs(r).max() < 45 * DEG
    # (35°, +44°/s toward the bound): it peaks just above 35° (research §10: 35.17°)
    assert np.abs(e).max() == pytest.approx(35.17 * DEG, abs=0.03 * DEG)
    # the body rate is not constrained by the design and exceeds 45°/s (Remark 6 vs research §4.6)
    assert np.abs(corners.signals["omega"]).max() > 45 * DEG
    # trajectory from (35°, 0): research §10 table, x1(0.25 s) = 25.34°
    m = 4  # a = +35, r = 0 (levels: member // 3, member % 3)
    i = np.argmin(np.abs(corners.t - 0.25))
    np.testing.assert_allclose(np.abs(e[m, i]) / DEG, 25.34, atol=0.05)


def test_moderate_grid_converges_without_overshoot(scenario_doc):
    """A 3 x 3 grid (±25°, ±30°/s) at 1e-4 s, which the research notes found fine away from
    the bounds: every member inside 1° by 1.7 s and never past zero by more than 0.01°."""
    doc = apply_overrides(scenario_doc("xuanmung2025/fig2_grid"), {
        "plant.initial.euler_deg": [0, 0, 0], "plant.initial.euler_rate_deg": [0, 0, 0],
        "dispersions.0.low": -25, "dispersions.0.high": 25, "dispersions.0.count": 3, "dispersions.0.stride": 3,
        "dispersions.1.low": -30, "dispersions.1.high": 30, "dispersions.1.count": 3,
        "integrator.step": 1e-4, "integrator.duration": 2.0, "integrator.record_every": 10})
    res = Simulation.from_document(doc, members=9).run()
    assert res.metrics["settle_1deg"].max() <= 1.7
    assert res.metrics["crossing"].max() <= 0.01 * DEG
    assert res.metrics["max_euler_rate"].max() < 45 * DEG
    # research §3.3: once settled, the printed χ3 term is a relay ±1/τ in ν̂̇1, i.e. a torque
    # square wave of amplitude J_i c2²/τ (0.73, 0.81, 1.43 N·m): its RMS, per axis
    # (member 4 starts exactly at rest at zero, where e_f stays exactly 0 and sig^0(0) = 0)
    late = res.t > 1.8
    moving = np.arange(9) != 4
    rms = np.sqrt(np.mean(res.signals["torque"][moving][:, late] ** 2, axis=1))
    predicted = np.array([0.0119, 0.0131, 0.0232]) * (45 * DEG) ** 2 / 0.01
    np.testing.assert_allclose(rms, np.broadcast_to(predicted, rms.shape), rtol=0.05)
    assert np.all(res.signals["torque"][4] == 0.0)


def test_fig2_draws_every_member_with_the_bounds(corners, tmp_path):
    from PIL import Image

    from attlab.report import _draw
    from sim_core.scenario import read_document, validate
    from tests.conftest import SCENARIOS

    sc = validate(read_document(SCENARIOS / "xuanmung2025/fig2_grid.yaml"))
    spec = next(f for f in sc.figures if f.id == "Fig. 2a")
    _draw(spec, {"run": corners}, tmp_path / "fig2a.png")
    img = np.asarray(Image.open(tmp_path / "fig2a.png").convert("L"), dtype=float)
    # three axes panels, each with six member curves and two dashed bounds: far from blank
    assert img.shape[0] > 400 and img.std() > 20
