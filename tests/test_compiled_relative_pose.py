"""The compiled loop of the chaser-target relative pose (:mod:`sim_core.loops.relative_pose`,
the Dong, Hu & Ma 2016 compositions) against the Python-stepped loop on the same kernels; and
the plant's and DFF's kernels against eq. (22) and eqs. (28)-(31) written out independently
here with numpy (the matrix forms of research §3.2 and §5).

Every comparison first proves that the run did something."""

import numpy as np
import pytest

from sim_core import catalog, compiled_loop
from sim_core.controllers.dual_quaternion_fault_tolerant import _dff
from sim_core.loops import relative_pose
from sim_core.math import cross, dcm_from_quat, quat_conjugate, quat_error, quat_normalize, quat_rotate, quat_to_rotvec
from sim_core.math.rotation import skew
from sim_core.plants.relative_pose import _natural_wrench
from sim_core.scenario import apply_overrides, read_document, variant_document
from sim_core.simulation import Simulation
from tests.helpers import assert_every_case_runs_in, assert_same_run, bundled_cases, compiled_and_python

TOL = 1e-9
POSE = [e for e in catalog.entries() if read_document(e.path).get("plant", {}).get("kind") == "relative_pose"]
SHORT = {"integrator.duration": 30.0}


def test_every_relative_pose_scenario_variant_and_controller_option_is_covered():
    assert_every_case_runs_in(POSE, relative_pose, 5)


@pytest.mark.parametrize("sid, variant", bundled_cases(POSE))
def test_relative_pose_variant_matches_python_loop(sid, variant):
    doc = apply_overrides(variant_document(read_document(catalog.resolve(sid)), variant), SHORT)
    doc["dispersions"] = [{"path": "plant.initial.p", "distribution": "normal", "std": 2.0}]
    sim, fast, slow = compiled_and_python(doc, members=3)
    assert fast.info["compiled"] is True and slow.info["compiled"] is False
    assert np.abs(fast.signals["p"][:, -1] - fast.signals["p"][:, 0]).max() > 1e-2  # the run did something
    assert_same_run(fast, slow, TOL)


def test_faults_switches_and_sampled_control_mid_run(scenario_doc):
    doc = apply_overrides(scenario_doc("demos/chaser_approach"), {
        **SHORT, "integrator.control_period": 0.3,
        "faults": [{"name": "force_loss", "kind": "loss_of_effectiveness", "channels": [0, 1, 2],
                    "value": [0.6, 0.8, 0.75], "onset": 5.0, "enabled": True},
                   {"name": "torque_bias", "kind": "bias", "channels": [4], "value": 0.05, "onset": 8.0, "end": 20.0}],
        "disturbance": {"terms": [{"kind": "step", "value": [0.1, 0, 0, 0, 0, 0.01], "time": 3.0}]},
        "events": [{"t": 10.0, "path": "faults.force_loss.enabled", "value": False},
                   {"t": 15.0, "path": "controller.kd_position", "value": 10.0}],
    })
    sim, fast, slow = compiled_and_python(doc, members=2)
    assert compiled_loop.not_covered(sim) is None and fast.info["compiled"] is True
    assert_same_run(fast, slow, TOL)
    out, before, t = fast.signals["actuator_output"], fast.signals["actuator_before_faults"], fast.t
    on = (t >= 8.0) & (t < 10.0)
    np.testing.assert_allclose(out[:, on, 4], before[:, on, 4] + 0.05, rtol=0, atol=1e-15)
    assert np.abs(out[:, on, 0] - 0.6 * before[:, on, 0]).max() < 1e-15 and np.abs(before[:, on, 0]).max() > 1e-3


def test_live_stepping_in_segments_matches(scenario_doc):
    doc = apply_overrides(scenario_doc("dong2016/dff"), SHORT)
    fast = Simulation.from_document(doc, compiled=True)
    slow = Simulation.from_document(doc, compiled=False)
    for n in (1, 16, 3, 100, 7):
        fast.step(n)
        slow.step(n)
    for s in (fast, slow):
        s.set_switch("controller", "pose_pd")
        s.set_switch("faults.torque_loss.enabled", False)
    fast.step(40)
    slow.step(40)
    assert fast.k == slow.k == 167
    np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=TOL)
    a, b = fast.signals_now(), slow.signals_now()
    for k in ("q", "p", "omega", "v", "force", "torque", "dual_part_error"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=TOL, err_msg=k)


# --------------------------------------------------------------- the kernels


def _hill(nu, a, e, mu):
    slr = a * (1.0 - e**2)
    r = slr / (1.0 + e * np.cos(nu))
    nud = np.sqrt(mu / slr**3) * (1.0 + e * np.cos(nu)) ** 2
    rd = np.sqrt(mu / slr) * e * np.sin(nu)
    nudd, rdd = -2.0 * rd * nud / r, r * nud**2 - mu / r**2
    z = np.zeros_like(r)
    return (np.stack([r, z, z], -1), np.stack([z, z, nud], -1), np.stack([z, z, nudd], -1),
            np.stack([rd, r * nud, z], -1), np.stack([rdd, rd * nud + r * nudd, z], -1))


def _wrench(q, p, w, v, nu, a, e, mu, m, J):
    """Eq. (22)'s natural wrench in matrix form (research §3.2)."""
    r_l, w_l, wd_l, v_l, vd_l = _hill(nu, a, e, mu)
    C = np.swapaxes(dcm_from_quat(q), -1, -2)
    mv = lambda M, x: np.einsum("bij,bj->bi", M, x)  # noqa: E731
    ww = mv(C, w_l)
    uu = mv(C, v_l) + cross(ww, p)
    wf, vf, wd_c = w + ww, v + uu, mv(C, wd_l)
    r_f = mv(C, r_l) + p
    rn = np.linalg.norm(r_f, axis=-1, keepdims=True)
    F = m[:, None] * (-cross(wf, vf) + cross(w, uu) + cross(v, ww) - (mv(C, vd_l) + cross(wd_c, p))) \
        - mu[:, None] * m[:, None] * r_f / rn**3
    T = -cross(wf, mv(J, wf)) + mv(J, cross(w, ww) - wd_c) + 3.0 * mu[:, None] / rn**5 * cross(r_f, mv(J, r_f))
    return F, T


def _case(rng, B=16):
    q = quat_normalize(rng.normal(size=(B, 4)))
    p, w, v = rng.normal(size=(B, 3)) * 30, rng.normal(size=(B, 3)) * 0.05, rng.normal(size=(B, 3)) * 0.5
    nu = rng.uniform(0, 6, B)
    a, e, mu = rng.uniform(6.8e6, 7.2e6, B), rng.uniform(0, 0.1, B), np.full(B, 3.986004e14)
    m = rng.uniform(50, 400, B)
    L = rng.normal(size=(B, 3, 3))
    J = np.einsum("bij,bkj->bik", L, L) + 20 * np.eye(3)
    return q, p, w, v, nu, a, e, mu, m, J


def test_natural_wrench_kernel_implements_eq_22():
    q, p, w, v, nu, a, e, mu, m, J = _case(np.random.default_rng(9))
    F, T = _natural_wrench(q, p, w, v, nu, a, e, mu, m, J)
    F_ref, T_ref = _wrench(q, p, w, v, nu, a, e, mu, m, J)
    # the gravity terms are ~1e3 N and cancel to the relative motion's: compare at their scale
    np.testing.assert_allclose(F, F_ref, rtol=0, atol=1e-9 * np.abs(m * 9.0).max())
    np.testing.assert_allclose(T, T_ref, rtol=1e-9, atol=1e-12)
    assert np.abs(F).max() > 1e-3 and np.abs(T).max() > 1e-6


def test_dff_kernel_implements_eqs_28_to_31():
    rng = np.random.default_rng(10)
    q, p, w, v, nu, a, e, mu, m, J = _case(rng)
    B = len(q)
    qr, pr = quat_normalize(rng.normal(size=(B, 4))), rng.normal(size=(B, 3)) * 5
    rho = rng.uniform(0, 1, (B, 6))
    alpha, c, cd, beta, betad, kap, kapd, k1, sig_, sigd, phi, dlt = 2 / 3, .01, .03, 3., 3., 2., 2., .5, 1e-3, 1e-3, .01, 1e-6
    g = np.tile([alpha, c, cd, beta, betad, kap, kapd, k1, sig_, sigd, phi, dlt, 300.0], (B, 1))
    J0 = np.tile(np.diag([85.0, 79.0, 87.0]), (B, 1, 1))
    out, s, s2, drho = _dff(q, p, w, v, nu, qr, pr, rho, g, J0, a, e, mu)
    eq = quat_error(q, qr)
    e_xi = quat_to_rotvec(eq)
    e_p = p - quat_rotate(quat_conjugate(eq), pr)
    sg = lambda x: np.abs(x) ** alpha * np.sign(x)  # noqa: E731
    s_ref, s2_ref = w + c * sg(e_xi), v + cd * sg(e_p)                                   # (28)
    n = np.linalg.norm(e_xi, axis=-1)
    k = (1.0 - 0.5 * n / np.tan(0.5 * n)) / n**2
    S = skew(e_xi)
    bortz = w + 0.5 * cross(e_xi, w) + k[:, None] * np.einsum("bij,bj->bi", S @ S, w)
    D = c * alpha * (np.abs(e_xi) + dlt) ** (alpha - 1) * bortz
    D2 = cd * alpha * (np.abs(e_p) + dlt) ** (alpha - 1) * (v - cross(w, e_p))
    F0, T0 = _wrench(q, p, w, v, nu, a, e, mu, np.full(B, 300.0), J0)
    Xi, Xi_t = F0 + 300.0 * D2, T0 + np.einsum("bij,bj->bi", J0, D)                      # (31)
    f = -Xi - (betad + rho[:, 3:]) * np.clip(s2_ref / phi, -1, 1) - kapd * s2_ref        # (29)
    tau = -Xi_t - (beta + rho[:, :3]) * np.clip(s_ref / phi, -1, 1) - kap * s_ref
    np.testing.assert_allclose(s, s_ref, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(s2, s2_ref, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(out[:, 3:], tau, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(out[:, :3], f, rtol=0, atol=1e-9 * 300 * 9.0)
    np.testing.assert_allclose(drho, np.concatenate([k1 * np.abs(s_ref) - sig_ * rho[:, :3],
                                                     k1 * np.abs(s2_ref) - sigd * rho[:, 3:]], -1), rtol=1e-12)  # (30)
