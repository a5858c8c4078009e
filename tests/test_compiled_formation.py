"""The compiled loop of a spacecraft formation (:mod:`sim_core.loops.spacecraft_formation`,
the Mehrabian & Khorasani 2015 compositions) against the Python-stepped loop on the same
kernels; and its laws' kernels against the equations written out independently here with
numpy (seed-003 eqs. (19)-(26), (37)-(41), research §2.6's stand-in B1, the consensus PD).

Every comparison first proves that the run did something (the attitudes turned, a switch
or fault changed the run)."""

import numpy as np
import pytest

from sim_core import catalog, compiled_loop
from sim_core.controllers.consensus_pd import _consensus_pd
from sim_core.controllers.distributed_sync import _distributed_sync
from sim_core.controllers.tayebi_standin import _abdessameud_tayebi
from sim_core.loops import spacecraft_formation
from sim_core.math import quat_conjugate, quat_error, quat_kinematics, quat_multiply, quat_normalize, quat_rotate
from sim_core.scenario import apply_overrides, read_document, variant_document
from sim_core.simulation import Simulation
from tests.helpers import assert_every_case_runs_in, assert_same_run, bundled_cases, compiled_and_python

TOL = 1e-9
FORMATIONS = [e for e in catalog.entries() if read_document(e.path).get("plant", {}).get("kind") == "formation"]
SHORT = {"integrator.duration": 12.0}


def test_every_formation_scenario_variant_and_controller_option_is_covered():
    assert_every_case_runs_in(FORMATIONS, spacecraft_formation, 13)


@pytest.mark.parametrize("sid, variant", bundled_cases(FORMATIONS))
def test_formation_variant_matches_python_loop(sid, variant):
    doc = apply_overrides(variant_document(read_document(catalog.resolve(sid)), variant), SHORT)
    members = 3
    disperse = bool(doc.get("dispersions"))
    fast_sim = Simulation.from_document(doc, members=members, seed=4, disperse=disperse)
    fast = fast_sim.run()
    slow = Simulation.from_document(doc, members=members, seed=4, disperse=disperse, compiled=False).run()
    assert fast.info["compiled"] is True and slow.info["compiled"] is False
    assert np.abs(fast.signals["q"][:, -1] - fast.signals["q"][:, 0]).max() > 1e-3  # the run did something
    assert_same_run(fast, slow, TOL)


def test_links_reference_access_faults_and_disturbance_mid_run(scenario_doc):
    doc = apply_overrides(scenario_doc("demos/formation_sync"), {
        **SHORT, "integrator.record_every": 3,
        "faults": [{"name": "sc2_weak", "kind": "loss_of_effectiveness", "agent": 1, "value": 0.3, "onset": 2.0},
                   {"name": "sc3_jam", "kind": "stuck", "agent": 2, "channels": [0], "value": 0.2, "onset": 4.0,
                    "end": 9.0}],
        "disturbance": {"terms": [{"kind": "sinusoid", "amplitude": [0.01, 0.02, 0.0], "frequency": 0.5},
                                  {"kind": "step", "value": [0.0, 0.0, 0.05], "time": 3.0}]},
        "events": [{"t": 3.0, "path": "graph.edge.0.1", "value": 0.0},
                   {"t": 5.0, "path": "graph.reference_access.2", "value": True},
                   {"t": 6.0, "path": "faults.sc2_weak.enabled", "value": False},
                   {"t": 7.0, "path": "controller.kp", "value": 4.0}],
    })
    sim, fast, slow = compiled_and_python(doc, members=2)
    assert compiled_loop.not_covered(sim) is None and fast.info["compiled"] is True
    assert_same_run(fast, slow, TOL)
    out, t = fast.signals["actuator_output"], fast.t
    during = (t >= 4.0) & (t < 9.0)
    np.testing.assert_array_equal(out[:, during, 2, 0], 0.2)  # agent 3's stuck channel
    assert np.abs(out[:, t >= 9.5, 2, 0] - 0.2).max() > 1e-6  # released at its end
    # the link cut changed the run
    plain = Simulation.from_document(apply_overrides(doc, {"events": []})).run()
    i = int(np.searchsorted(t, 4.5))
    assert np.abs(plain.signals["omega"][:, i] - fast.signals["omega"][:, i]).max() > 1e-6


def test_live_stepping_in_segments_matches(scenario_doc):
    doc = apply_overrides(variant_document(scenario_doc("mehrabian2015/formation"), "set1_velocity_free"), SHORT)
    fast = Simulation.from_document(doc, compiled=True)
    slow = Simulation.from_document(doc, compiled=False)
    for n in (1, 16, 3, 40, 7):
        fast.step(n)
        slow.step(n)
    for s in (fast, slow):
        s.set_switch("controller", "consensus_pd")
        s.set_switch("graph.edge.1.2", 0.0)
    fast.step(30)
    slow.step(30)
    assert fast.k == slow.k == 97
    np.testing.assert_allclose(fast.x, slow.x, rtol=0, atol=TOL)
    a, b = fast.signals_now(), slow.signals_now()
    for k in ("q", "omega", "torque", "command", "sync_attitude_error"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=TOL, err_msg=k)


# --------------------------------------------------------------- the laws' kernels


def _formation(rng, B=5, N=4):
    q = quat_normalize(rng.normal(size=(B, N, 4)))
    w = rng.normal(size=(B, N, 3)) * 0.3
    qr = quat_normalize(rng.normal(size=(B, 4)))
    wr = rng.normal(size=(B, 3)) * 0.1
    A = rng.uniform(0, 1, (B, N, N)) * (rng.uniform(size=(B, N, N)) > 0.3)
    A = np.triu(A, 1)
    A = A + np.swapaxes(A, 1, 2)
    b = (rng.uniform(size=(B, N)) > 0.5).astype(float)
    b[:, 0] = 1.0
    return q, w, qr, wr, A, b


def _ebar_t(q, v):
    return q[..., :1] * v - np.cross(q[..., 1:], v)


@pytest.mark.parametrize("rate_feedback", [True, False])
@pytest.mark.parametrize("printed", [False, True])
def test_distributed_sync_kernel_implements_37_to_41(rate_feedback, printed):
    rng = np.random.default_rng(7)
    q, w, qr, wr, A, b = _formation(rng)
    B, N = b.shape
    J = np.einsum("bnij,bnkj->bnik", *(2 * [rng.normal(size=(B, N, 3, 3))])) + 3 * np.eye(3)
    z, zp = rng.normal(size=(B, N, 3)), rng.normal(size=(B, N, N, 3))
    alpha, lam, beta, slope, gamma = (rng.uniform(0.5, 3, B) for _ in range(5))
    dq = quat_multiply(quat_conjugate(qr)[:, None], q)                                     # (19)
    Om = quat_rotate(quat_conjugate(dq), np.broadcast_to(wr[:, None], (B, N, 3)))         # (20)
    q_jn = quat_multiply(quat_conjugate(q[:, None, :, :]), q[:, :, None, :])              # (25)
    w_jn = w[:, :, None] - quat_rotate(quat_conjugate(q_jn), np.broadcast_to(w[:, None], (B, N, N, 3)))  # (26)
    g = lambda x: x[:, None, None]  # noqa: E731
    zd, zdp = g(gamma) * (dq[..., 1:] - z), g(gamma)[..., None] * (q_jn[..., 1:] - zp)     # (41)
    if rate_feedback:
        arg = q_jn[..., 1:] + g(beta)[..., None] * ((w - Om)[:, :, None] + 0.5 * w_jn)      # (37)/(38)
    else:
        arg = q_jn[..., 1:] + g(beta)[..., None] * (_ebar_t(dq, zd)[:, :, None] + _ebar_t(q_jn, zdp))  # (40)
    coupling = np.sum(g(lam)[..., None] * A[..., None] * np.clip(g(slope)[..., None] * arg, -1, 1), axis=2)
    sign = np.where(b[..., None] > 0, -1.0, 1.0) if printed else 1.0
    ff = np.cross(Om, np.einsum("bnij,bnj->bni", J, Om))
    if printed:
        u = -g(alpha) * (b[..., None] * dq[..., 1:] + sign * coupling) + ff
    else:
        u = -g(alpha) * b[..., None] * dq[..., 1:] - sign * coupling + ff
    out, dz, dzp = _distributed_sync(q, w, qr, wr, A, b, z, zp, J, alpha, lam, beta, slope, gamma, float(rate_feedback),
                                     float(printed), float(printed))
    np.testing.assert_allclose(out, u, rtol=1e-12, atol=1e-12)
    if not rate_feedback:
        np.testing.assert_allclose(dz, zd, rtol=1e-14)
        np.testing.assert_allclose(dzp, zdp, rtol=1e-14)
    assert np.abs(coupling).max() > 0.5 and (np.abs(g(slope)[..., None] * arg) > 1).any()


def test_consensus_pd_and_the_auxiliary_quaternion_stand_in():
    rng = np.random.default_rng(8)
    q, w, qr, wr, A, b = _formation(rng)
    B = len(b)
    kp, kd, kw, k, Gamma = (rng.uniform(0.5, 3, B) for _ in range(5))
    g = lambda x: x[:, None, None]  # noqa: E731
    att = b[..., None] * quat_error(q, qr[:, None])[..., 1:] + np.einsum(
        "bij,bijk->bik", A, quat_error(q[:, :, None], q[:, None, :])[..., 1:])
    rel_w = A.sum(-1)[..., None] * w - np.einsum("bij,bjk->bik", A, w)
    np.testing.assert_allclose(_consensus_pd(q, w, qr, A, b, kp, kd, kw), -g(kp) * att - g(kd) * w - g(kw) * rel_w,
                               rtol=1e-12, atol=1e-14)
    Qp = rng.normal(size=q.shape)  # not unit: the law normalises it
    dq = quat_multiply(quat_conjugate(qr)[:, None], q)
    Qe = quat_multiply(quat_conjugate(quat_normalize(Qp)), dq)
    q_jn = quat_multiply(quat_conjugate(q[:, None, :, :]), q[:, :, None, :])
    u = -g(kp) * b[..., None] * dq[..., 1:] - g(k) * np.einsum("bjn,bjnk->bjk", A, q_jn[..., 1:]) - g(kd) * Qe[..., 1:]
    out, dQ = _abdessameud_tayebi(q, w, qr, Qp, A, b, kp, k, kd, Gamma)
    np.testing.assert_allclose(out, u, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(dQ, quat_kinematics(quat_normalize(Qp), g(Gamma) * Qe[..., 1:]), rtol=1e-12, atol=1e-15)
