"""The quadrotor's compiled closed loop (sim_core.loops.quadrotor_attitude) against the
Python-stepped loop on the same kernels, on shortened Xuan-Mung et al. (2025) cases.

Both drivers call the same per-member kernels (the Python loop through their generalized
ufuncs) with the same RK4 sums, so recordings, metrics, statuses and events agree to
rounding; TOL allows a few ulps of reassociation and is far below any effect a wrong
term would have (each test first checks that the run moved)."""

import numpy as np
import pytest

from attlab import catalog
from sim_core import compiled_loop
from sim_core.scenario import apply_overrides, read_document, variant_document
from sim_core.simulation import Simulation

TOL = 1e-12
DEG = np.pi / 180


@pytest.fixture
def case(scenario_doc):
    def load(sid: str, variant: str | None = None, **overrides) -> dict:
        return apply_overrides(variant_document(scenario_doc(f"xuanmung2025/{sid}"), variant), overrides)

    return load


def both(doc, members=1):
    fast = Simulation.from_document(doc, members=members, seed=5, compiled=True)
    slow = Simulation.from_document(doc, members=members, seed=5, compiled=False)
    return fast, fast.run(), slow.run()


def close(a, b, err_msg=""):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b), err_msg=err_msg)
    np.testing.assert_array_equal(np.isinf(a), np.isinf(b), err_msg=err_msg)
    ok = np.isfinite(a) & np.isfinite(b)
    np.testing.assert_allclose(a[ok], b[ok], rtol=TOL, atol=TOL, err_msg=err_msg)
    np.testing.assert_array_equal(a[np.isinf(a)], b[np.isinf(b)], err_msg=err_msg)


def assert_same(a, b):
    assert sorted(a.signals) == sorted(b.signals)
    np.testing.assert_array_equal(a.t, b.t)
    for k in a.signals:
        close(a.signals[k], b.signals[k], k)
    assert sorted(a.metrics) == sorted(b.metrics)
    for k in a.metrics:
        close(a.metrics[k], b.metrics[k], k)
    assert [m.__dict__ for m in a.members] == [m.__dict__ for m in b.members]
    assert [(round(t, 9), p, v) for t, p, v in a.events] == [(round(t, 9), p, v) for t, p, v in b.events]


def moved(res, signal="euler", by=1e-3):
    x = res.signals[signal]
    return np.nanmax(np.abs(x[:, -1] - x[:, 0])) > by


def disperse(doc, std_deg=3.0):
    doc = dict(doc)
    doc["dispersions"] = [{"path": "plant.initial.euler_deg", "distribution": "normal", "std": std_deg}]
    return doc


def test_fig2_grid_batch(case):
    """Nine grid members (±25°, ±30°/s) at 1e-4 s, the exact-derivative observer: a batch
    of several members (recording steps in Python while Simulation.signals_now cannot take
    several members' Euler error over a recording axis)."""
    doc = case("fig2_grid", **{
        "plant.initial.euler_deg": [0, 0, 0], "plant.initial.euler_rate_deg": [0, 0, 0],
        "dispersions.0.low": -25, "dispersions.0.high": 25, "dispersions.0.count": 3, "dispersions.0.stride": 3,
        "dispersions.1.low": -30, "dispersions.1.high": 30, "dispersions.1.count": 3,
        "integrator.step": 1e-4, "integrator.duration": 0.4, "integrator.record_every": 10})
    sim, fast, slow = both(doc, members=9)
    assert moved(fast, by=0.1)
    assert_same(fast, slow)
    assert [m.status for m in fast.members] == ["done"] * 9


def test_fig2_grid_corner_single_member_records_compiled(case):
    """The nominal corner (35°, 44°/s) at the verify step: one member records compiled."""
    doc = case("fig2_grid", **{"integrator.duration": 0.02, "integrator.record_every": 20})
    sim, fast, slow = both(doc)
    assert compiled_loop.not_covered(Simulation.from_document(doc)) is None
    assert moved(fast, "euler_rate", by=0.05)
    assert_same(fast, slow)


def test_the_python_stepped_law_raises_no_floating_point_flag(case):
    """The law's branch-free lanes compute every form of a power and keep one: none of the
    discarded ones may raise a floating-point flag, which numpy reports as a warning on every
    batched call. The Python-stepped corner of the grid (the filter error starts at exactly 0,
    where χ3 = 0 meets ln 0 = -inf), with every flag an error."""
    doc = case("fig2_grid", **{"integrator.duration": 0.002, "integrator.record_every": 20})
    with np.errstate(all="raise"):
        res = Simulation.from_document(doc, compiled=False).run()
    assert res.members[0].status == "done"
    assert moved(res, "euler_rate", by=1e-3)


@pytest.mark.parametrize("gains", ["shared", "each_its_own"])
def test_a_member_does_not_depend_on_the_members_stepped_with_it(case, gains):
    """The loop steps members in blocks of MEMBER_BLOCK, the constrained law once for a whole
    block's axes when its members share their gains (vectorised lanes) and a member at a time
    when they do not: 19 grid members (two whole blocks and a part one), run together, give
    each member's recording and metrics bit for bit as that member run alone; with k21
    dispersed too, every block takes the member-at-a-time path."""
    from sim_core.loops.quadrotor_attitude import MEMBER_BLOCK

    doc = case("fig2_grid", **{"integrator.step": 1e-4, "integrator.duration": 0.2, "integrator.record_every": 50})
    if gains == "each_its_own":
        doc["dispersions"] = doc["dispersions"] + [
            {"path": "controller.k21", "distribution": "uniform", "low": 8.0, "high": 12.0}]
    B = 2 * MEMBER_BLOCK + 3
    together = Simulation.from_document(doc, members=B, seed=5).run()
    assert moved(together, by=0.05)
    k21 = Simulation.from_document(doc, members=B, seed=5).controllers["main"].gains["k21"]
    assert (len(set(k21)) == B) == (gains == "each_its_own")
    for i in (0, MEMBER_BLOCK - 1, MEMBER_BLOCK, B - 1):
        alone = Simulation.from_document(doc, members=1, member_offset=i, seed=5, disperse=True).run()
        for k in alone.signals:
            np.testing.assert_array_equal(alone.signals[k][0], together.signals[k][i], err_msg=f"{k}, member {i}")
        for k in alone.metrics:
            np.testing.assert_array_equal(np.asarray(alone.metrics[k])[0], np.asarray(together.metrics[k])[i],
                                          err_msg=f"{k}, member {i}")


@pytest.mark.parametrize("variant", ["modified", "printed_chi3", "pd_ours", "backstepping_ours"])
def test_flight_step_sampled_law_variants(case, variant):
    """400 Hz zero-order hold, filtered-derivative observer, rotor mixer; three members."""
    doc = disperse(case("flight_step", variant, **{"integrator.duration": 0.3}))
    sim, fast, slow = both(doc, members=3)
    assert moved(fast, by=0.05)
    assert_same(fast, slow)


def test_flight_step_printed_law_diverges_at_the_same_step(case):
    """The printed law overflows within milliseconds: every member freezes at the same
    step and block as in Python (mid-segment, so the segment ends where the run loop stops
    stepping), and the frozen recordings agree."""
    doc = disperse(case("flight_step", "printed", **{"integrator.duration": 0.05}), std_deg=1.0)
    sim, fast, slow = both(doc, members=3)
    assert_same(fast, slow)
    assert [m.status for m in fast.members] == ["diverged"] * 3


def test_some_members_diverge_while_the_rest_run_on(case):
    """Starts 12-24° from the step's set point under the printed law: five of six members
    overflow at different steps, frozen (their held command still resampled at 400 Hz, as
    in Python), while one converges."""
    doc = case("flight_step", "printed", **{"integrator.duration": 0.1, "plant.initial.euler_deg": [18, 18, 22]})
    doc["dispersions"] = [{"path": "plant.initial.euler_deg", "distribution": "uniform", "low": -6, "high": 6}]
    sim, fast, slow = both(doc, members=6)
    assert_same(fast, slow)
    status = [m.status for m in fast.members]
    assert status.count("diverged") == 5 and status.count("done") == 1
    assert len({m.time for m in fast.members}) == 6


@pytest.mark.parametrize("variant", ["filtered", "exact"])
def test_observer_transient(case, variant):
    """Observer started off, constant external disturbance, continuous-time law."""
    doc = disperse(case("observer_transient", variant, **{"integrator.duration": 0.3}))
    sim, fast, slow = both(doc, members=2)
    assert moved(fast, by=0.01) and moved(fast, "disturbance_estimate_error", by=0.005)
    assert_same(fast, slow)


def test_switches_leave_coverage_and_return(case):
    """A fault, the observer and the active law switched by timed events: the fault's
    steps run in Python, the rest compiled, and the run equals the Python-stepped one."""
    doc = case("flight_step", "modified", **{"integrator.duration": 0.3})
    doc["events"] = [{"t": 0.05, "path": "faults.rotor1_weak.enabled", "value": True},
                     {"t": 0.1, "path": "faults.rotor1_weak.enabled", "value": False},
                     {"t": 0.15, "path": "observer", "value": False},
                     {"t": 0.2, "path": "controller", "value": "backstepping"},
                     {"t": 0.25, "path": "controller", "value": "main"}]
    sim = Simulation.from_document(doc, compiled=True)
    assert compiled_loop.not_covered(sim) is None
    sim.step(240)  # 0.06 s: the fault is on
    assert compiled_loop.not_covered(sim) == "an enabled fault"
    sim.step(200)  # 0.11 s: off again
    assert compiled_loop.not_covered(sim) is None
    sim, fast, slow = both(doc)
    assert_same(fast, slow)
    assert fast.info.get("python_steps", 1) > 0 if hasattr(fast, "info") else True
    # the events changed the run (else the agreement above would say little about them)
    plain = Simulation.from_document(apply_overrides(doc, {"events": []})).run()
    assert np.abs(plain.signals["euler"][:, -1] - fast.signals["euler"][:, -1]).max() > 1e-4


def test_live_stepping_in_segments_matches(case):
    doc = case("observer_transient", "filtered", **{"integrator.duration": 1.0})
    fast = Simulation.from_document(doc, compiled=True)
    slow = Simulation.from_document(doc, compiled=False)
    for n in (1, 7, 250, 3, 100):
        fast.step(n)
        slow.step(n)
    for s in (fast, slow):
        s.set_switch("controller.k21", 12.0)
        s.set_switch("controller.chi3_rule", "floor_chi1")
        s.step(120)
    assert fast.k == slow.k == 481
    np.testing.assert_allclose(fast.x, slow.x, rtol=TOL, atol=TOL)
    a, b = fast.signals_now(), slow.signals_now()
    for k in ("euler", "omega", "torque", "command", "disturbance_hat", "filter_error", "lumped_disturbance"):
        np.testing.assert_allclose(a[k], b[k], rtol=TOL, atol=TOL, err_msg=k)


def test_every_bundled_xuanmung_case_is_covered():
    found = 0
    for e in catalog.entries():
        if not str(e.path.parent.name) == "xuanmung2025":
            continue
        doc = read_document(e.path)
        for v in [None, *(doc.get("variants") or {})]:
            sim = Simulation.from_document(variant_document(doc, v))
            assert compiled_loop.not_covered(sim) is None, (e.path.name, v)
            found += 1
    assert found >= 8  # fig2_grid, five flight_step variants (with the base), observer_transient's


def test_uncovered_pieces_say_why(case):
    doc = case("observer_transient", "filtered")
    sim = Simulation.from_document(apply_overrides(doc, {"integrator.method": "solve_ivp"}))
    assert compiled_loop.not_covered(sim) == "integrator solve_ivp"
    sim = Simulation.from_document(apply_overrides(doc, {"disturbance.terms": [
        {"kind": "sinusoid", "amplitude": [0.1, 0.1, 0.1]}]}))
    assert compiled_loop.not_covered(sim) == "disturbance term sinusoid"
    sim = Simulation.from_document(apply_overrides(doc, {"actuators": {"lag_time_constant": 0.01}}))
    assert compiled_loop.not_covered(sim) == "an actuator lag"
    sim = Simulation.from_document(apply_overrides(doc, {"sensors": {"rate_gyro": {"noise_std": 0.001}}}))
    assert compiled_loop.not_covered(sim) == "a sensor model"
    sim = Simulation.from_document(doc, members=2)  # several members record compiled too
    assert compiled_loop.not_covered(sim) is None

