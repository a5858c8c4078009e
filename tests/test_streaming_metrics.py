"""Metrics taken sample by sample as the run goes: the same values as evaluating the whole
recording, whatever the run keeps, in the compiled loop and in Python."""

import json
import subprocess
import sys

import numpy as np
import pytest

from sim_core import catalog, compiled_loop
from sim_core.metrics import evaluate
from sim_core.scenario import Metric, apply_overrides, read_document, variant_document
from sim_core.simulation import Simulation
from sim_core.streaming_metrics import MetricStream

METRICS = [
    Metric(name="settle", kind="settling_time", signal="x", threshold=0.4),
    Metric(name="settle_c", kind="settling_time", signal="x", component=1, threshold=0.1),
    Metric(name="settle_never", kind="settling_time", signal="x", threshold=50.0),
    Metric(name="sse", kind="steady_state_error", signal="x"),
    Metric(name="sse_w", kind="steady_state_error", signal="x", window=0.5, reduce="max_abs"),
    Metric(name="ssmax", kind="steady_state_max", signal="x", window=0.3),
    Metric(name="energy", kind="energy", signal="x"),
    Metric(name="energy_until", kind="energy", signal="x", until=1.1),
    Metric(name="effort", kind="effort", signal="x"),
    Metric(name="rmse", kind="rmse", signal="x"),
    Metric(name="rmse_w", kind="rmse", signal="x", window=0.7),
    Metric(name="final", kind="final", signal="x", component=2),
    Metric(name="max", kind="max", signal="x"),
    Metric(name="max_abs", kind="max_abs", signal="x"),
    Metric(name="max_abs_c", kind="max_abs", signal="x", component=0),
    Metric(name="overshoot", kind="overshoot", signal="x"),
    Metric(name="crossing", kind="crossing", signal="x"),
    Metric(name="path", kind="path_length", signal="x"),
]


def test_stream_equals_evaluating_the_whole_recording():
    rng = np.random.default_rng(4)
    T = 61
    t = np.linspace(0.0, 3.0, T)
    x = np.exp(-t)[None, :, None] * rng.normal(size=(5, 1, 3)) + 0.05 * rng.normal(size=(5, T, 3))
    x[3, 20:] = np.nan  # a diverged member: nan propagates as numpy's reductions do
    whole = {m.name: evaluate(m, t, {"x": x}) for m in METRICS}
    assert np.ptp(whole["settle"][:3]) > 0 and np.isfinite(whole["energy"][0])  # the data exercise them
    for cuts in ([T], [1] * T, [7, 1, 30, 23]):
        stream = MetricStream(METRICS, t[0], t[-1])
        i = 0
        for n in cuts:
            stream.feed(t[i:i + n], {"x": x[:, i:i + n]})
            i += n
        got = stream.values()
        for m in METRICS:
            np.testing.assert_allclose(got[m.name], whole[m.name], rtol=1e-13, atol=1e-13, err_msg=f"{m.name} {cuts}")


def _fed_in_blocks(metrics: list, t: np.ndarray, sig: dict, cuts: list[int]) -> dict:
    """The values of a stream of ``metrics`` fed ``sig`` in blocks of ``cuts`` samples, after
    checking that it kept no series for any of them."""
    stream = MetricStream(metrics, t[0], t[-1])
    assert stream.whole == []
    i = 0
    for n in cuts:
        stream.feed(t[i:i + n], {k: v[:, i:i + n] for k, v in sig.items()})
        i += n
    assert all(len(v) == 0 for v in stream._series.values()) and stream._t == []
    return stream.values()


PATHS = [
    Metric(name="euler_path", kind="euler_path_length", signal="q"),
    Metric(name="path_agent", kind="path_length", signal="p", agent=1),
    Metric(name="path_agents", kind="path_length", signal="p"),
]


def test_paths_stream_with_angles_unwrapped_as_numpy_and_keep_no_series():
    """The path lengths are accumulated sample by sample (the previous sample kept per
    member), the Euler angles' jumps past π unwrapped as ``np.unwrap`` does, whatever the
    blocks; the stream keeps no series for them."""
    rng = np.random.default_rng(7)
    T = 80
    t = np.linspace(0.0, 4.0, T)
    yaw = 0.5 + 2.0 * t[None, :] * rng.uniform(0.8, 1.2, size=(4, 1))  # passes +π (and 3π): ψ jumps by -2π
    pitch = 0.3 * np.sin(t)[None, :] * np.ones((4, 1))
    q = np.stack([np.cos(yaw / 2) * np.cos(pitch / 2), -np.sin(yaw / 2) * np.sin(pitch / 2),
                  np.cos(yaw / 2) * np.sin(pitch / 2), np.sin(yaw / 2) * np.cos(pitch / 2)], axis=-1)
    p = np.cumsum(rng.normal(size=(4, T, 3, 3)), axis=1)  # three agents' positions
    q[2, 50:] = np.nan  # a diverged member
    sig = {"q": q, "p": p}
    whole = {m.name: evaluate(m, t, sig) for m in PATHS}
    raw = np.diff(np.stack([np.arctan2(2 * (q[..., 0] * q[..., 3] + q[..., 1] * q[..., 2]),
                                       1 - 2 * (q[..., 2] ** 2 + q[..., 3] ** 2))], -1), axis=1)
    assert (np.abs(raw[[0, 1, 3]]) > np.pi).any()  # the yaw does jump: the unwrapping is exercised
    assert np.isnan(whole["euler_path"][2]) and whole["path_agents"].shape == (4, 3)
    for cuts in ([T], [1] * T, [5, 1, 41, 33]):
        got = _fed_in_blocks(PATHS, t, sig, cuts)
        for m in PATHS:
            assert got[m.name].shape == whole[m.name].shape
            np.testing.assert_allclose(got[m.name], whole[m.name], rtol=1e-12, atol=0, err_msg=f"{m.name} {cuts}")
    assert whole["euler_path"][0] == pytest.approx(np.sum(np.linalg.norm(np.diff(
        np.stack([yaw[0], pitch[0], np.zeros(T)], -1), axis=0), axis=-1)), rel=1e-9)  # the unwrapped path itself


EXCURSIONS = [
    Metric(name="overshoot", kind="overshoot", signal="x"),
    Metric(name="crossing", kind="crossing", signal="x"),
    Metric(name="crossing_c", kind="crossing", signal="x", component=2),
    Metric(name="crossing_agent", kind="crossing", signal="p", agent=1),
]


def _departures(T: int) -> np.ndarray:
    """Components of (8, T, 3) that try the side rule of overshoot and crossing (the side of
    the first sample beyond 1e-6 of the largest magnitude)."""
    t = np.linspace(0.0, 6.0, T)
    x = np.zeros((8, T, 3))
    decay = np.exp(-t) * np.cos(3.0 * t)
    x[0] = np.stack([2.0 * decay, -0.5 * decay, 0.1 * np.exp(-2 * t)], -1)  # from either side
    x[1, :, 2] = 1e-19 * (-1.0) ** np.arange(T) * (1 + np.arange(T))  # growing rounding-level chatter ...
    x[1, 40:, 2] = -np.sin(t[40:] - t[40]) * np.exp(-(t[40:] - t[40]))  # ... then a departure below zero
    x[1, :, 1] = np.where(t < 1.0, 1e-9, -3e4 * np.sin(2.0 * (t - 1.0)) * np.exp(-(t - 1.0)))  # 1e-9 is under 1e-6 max
    x[2, :, 2] = 1e-305 * (-1.0) ** np.arange(T) * (1 + np.arange(T))  # below the 1e-300 floor throughout
    x[3, 10:] = 1.0 - np.exp(-t[10:, None] * np.array([1.0, 2.0, 3.0]))  # starts at zero, never crosses
    x[4] = decay[:, None] * np.array([1.0, -1.0, 0.3])
    x[4, 30:, 1] = np.nan  # a diverged member
    x[5] = decay[:, None] * np.array([1.0, 1.0, 1.0])
    x[5, 25, 0] = np.inf
    # more sign changes of the running maximum than the stream keeps, all within 1e-6 of the
    # final maximum: the first departure (below zero) is dropped, so the value is nan, not a guess
    x[6, :, 0] = -((-1.0) ** np.arange(T)) * (1.0 + 0.01 * np.arange(T))
    x[7] = 0.0  # never leaves zero
    return x


def test_overshoot_and_crossing_stream_as_the_whole_series_gives_them_and_keep_no_series():
    """The excursions past zero stream: whatever the blocks, each component's sign runs of its
    running maximum give the side of its first departure beyond 1e-6 of its largest magnitude,
    and the values equal evaluating the whole series, except where that departure was one of
    the runs the stream had no room for (nan); the stream keeps no series."""
    from sim_core.streaming_metrics import RUNS

    T = 120
    t = np.linspace(0.0, 6.0, T)
    x = _departures(T)
    p = np.stack([x[:, :, ::-1], -x], axis=2)  # two agents
    sig = {"x": x, "p": p}
    with np.errstate(invalid="ignore"):  # numpy's side times an infinite sample
        whole = {m.name: evaluate(m, t, sig) for m in EXCURSIONS}
    # the data exercise the rule: an approach from below, a start under the threshold, overflow
    assert whole["crossing"][1] > 0.3 and whole["crossing"][6] > 1.0 and np.isfinite(whole["crossing"][6])
    assert np.sign(x[6, 0, 0]) < 0 and (np.diff(np.sign(x[6, :, 0])) != 0).sum() > RUNS
    assert (np.diff(np.sign(x[1, :40, 2])) != 0).sum() > RUNS  # the chatter fills the runs before it is dropped
    assert 0 < whole["crossing_c"][1] < 0.05 < -x[1, :, 2].min()  # from below: the side of the chatter would differ
    assert np.isnan(whole["crossing"][4]) and np.isnan(whole["crossing"][5]) and whole["crossing"][7] == 0.0
    expected = {k: v.copy() for k, v in whole.items()}
    for name in ("overshoot", "crossing", "crossing_agent"):  # the metrics that see member 6's first component
        expected[name][6] = np.nan
    for cuts in ([T], [1] * T, [7, 1, 60, 52]):
        got = _fed_in_blocks(EXCURSIONS, t, sig, cuts)
        for m in EXCURSIONS:
            np.testing.assert_array_equal(got[m.name], expected[m.name], err_msg=f"{m.name} {cuts}")


@pytest.fixture
def peer(scenario_doc):
    return apply_overrides(scenario_doc("peers/basilisk_mrp_feedback"), {
        "integrator.duration": 6.0,
        "actuators": {"saturation": [0.25, 0.3, 0.3]},
        "metrics": [
            {"name": "settle", "kind": "settling_time", "signal": "attitude_error_angle", "threshold": 1.15},
            {"name": "energy", "kind": "energy", "signal": "torque", "until": 4.0},
            {"name": "effort", "kind": "effort", "signal": "command"},
            {"name": "peak_channel", "kind": "max_abs", "signal": "actuator_output", "component": 1},
            {"name": "rate_rmse", "kind": "rmse", "signal": "omega", "window": 2.0},
            {"name": "err_y", "kind": "steady_state_error", "signal": "attitude_error_vector", "component": 1},
            {"name": "err_max", "kind": "steady_state_max", "signal": "attitude_error_vector", "reduce": "max_abs"},
            {"name": "final_rate", "kind": "final", "signal": "omega"},
        ],
    })


def test_compiled_loop_samples_every_metric_itself_and_agrees_with_python(peer):
    fast = Simulation.from_document(peer, members=6, seed=2)
    stream = MetricStream(fast.scenario.metrics, 0.0, fast.n_steps * fast.h)
    loop, why = compiled_loop.coverage(fast)
    assert why is None and compiled_loop.metrics_in_loop(loop, fast, stream)
    a = fast.run()
    b = Simulation.from_document(peer, members=6, seed=2, compiled=False).run()
    assert a.info["compiled"] and not b.info["compiled"] and b.info["not_compiled"] == "compiled=False"
    assert np.abs(a.signals["q"][:, -1] - a.signals["q"][:, 0]).max() > 0.05  # the run moved
    assert (np.abs(a.signals["actuator_output"]) >= 0.3 - 1e-12).any()  # the saturation binds
    for k in a.metrics:
        assert np.isfinite(a.metrics[k]).any(), k
        np.testing.assert_allclose(a.metrics[k], b.metrics[k], rtol=0, atol=1e-12, err_msg=k)


def test_metrics_do_not_depend_on_what_is_kept(peer):
    full = Simulation.from_document(peer, members=4, seed=2).run()
    n = full.steps
    for every in (37, 2**62):
        for compiled in (True, False):
            r = Simulation.from_document(peer, members=4, seed=2, compiled=compiled).run(record_every=every)
            kept = np.arange(0, n, min(every, n))
            assert len(r.t) == len(kept) + 1 and r.t[-1] == pytest.approx(full.t[-1])  # the final time is kept
            np.testing.assert_allclose(r.signals["q"][:, :-1], full.signals["q"][:, kept], rtol=0, atol=1e-12)
            for k in full.metrics:
                np.testing.assert_allclose(r.metrics[k], full.metrics[k], rtol=0, atol=1e-12, err_msg=f"{k} {every}")


def test_a_python_stepped_run_says_why(peer):
    doc = apply_overrides(peer, {"sensors": {"rate_gyro": {"noise_std": 0.001}}})
    r = Simulation.from_document(doc, members=2, seed=2).run()
    assert r.info["compiled"] is False and r.info["not_compiled"] == "a sensor model"
    assert r.summary()["compiled"] is False and r.summary()["not_compiled"] == "a sensor model"


def test_cli_keeps_what_it_is_asked_to(tmp_path):
    run = [sys.executable, "-m", "attlab.cli", "run", "peers/basilisk_mrp_feedback", "--set", "integrator.duration=2",
           "--members", "3", "--json"]
    summary = json.loads(subprocess.run(run, check=True, capture_output=True, text=True).stdout)
    assert summary["compiled"] is True and summary["members"] == 3 and summary["t_final"] == pytest.approx(2.0)
    out = tmp_path / "out"
    subprocess.run(run + ["--out", str(out), "--record-every", "10"], check=True, capture_output=True)
    with np.load(out / "signals.npz") as z:
        assert z["t"].shape == (21,) and z["q"].shape == (3, 21, 4)
    bad = subprocess.run(run + ["--record-every", "0"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--record-every" in bad.stderr


@pytest.mark.parametrize("sid", ["hu2017/case_c", "demos/quadrotor_step", "hu2011/normal", "mehrabian2015/formation",
                                 "dong2016/dff"])
def test_every_loops_metrics_do_not_depend_on_what_is_kept(sid):
    """Whether a loop samples the metrics itself (every loop, for the metrics of the bundled
    scenarios) or feeds them from its recorded blocks at the metrics' rate (a metric of a
    signal the loop's row does not hold), it never feeds them from what the run keeps:
    keeping less changes no metric."""
    doc = read_document(catalog.resolve(sid))
    full = Simulation.from_document(doc).run()
    assert full.info["compiled"] is True and full.metrics
    assert any(np.isfinite(v).any() and np.any(v != 0) for v in full.metrics.values())  # they measured something
    for every in (37, 2**62):
        r = Simulation.from_document(doc).run(record_every=every)
        assert len(r.t) < len(full.t)
        for k in full.metrics:
            np.testing.assert_allclose(r.metrics[k], full.metrics[k], rtol=0, atol=1e-12, err_msg=f"{sid} {k} {every}")


WHEELED = ["hu2017/case_a", "hu2017/case_c", "hu2017/noise", "hu2017/sampled_0p1s", "demos/spacecraft_slew"]
FAULT_TOLERANT = ["hu2011/normal", "hu2011/stuck_case_i", "hu2011/outage", "mehrabian2015/single_sc"]
#: quadrotor cases, shortened: (scenario, variant, duration)
QUADROTOR = [("demos/quadrotor_step", None, 3.0), ("xuanmung2025/flight_step", None, 0.3),
             ("xuanmung2025/flight_step", "backstepping_ours", 0.3), ("xuanmung2025/fig2_grid", None, 0.03)]
#: relative-pose cases, shortened: (scenario, variant, duration)
RELATIVE_POSE = [("dong2016/dff", None, 60.0), ("dong2016/dff", "adt_standin", 60.0),
                 ("dong2016/dff", "adf_standin", 60.0), ("demos/chaser_approach", None, 40.0)]
#: formation cases, shortened: (scenario, variant, duration)
FORMATION = [("mehrabian2015/formation", None, 20.0), ("mehrabian2015/formation", "set1_velocity_free", 20.0),
             ("mehrabian2015/monte_carlo", "baseline_standin", 20.0), ("mehrabian2015/heterogeneous", None, 20.0),
             ("demos/formation_sync", None, 20.0)]


@pytest.mark.parametrize("sid, variant, duration, loop_name",
                         [(s, None, 12.0, "wheeled_spacecraft") for s in WHEELED]
                         + [(s, None, 12.0, "fault_tolerant_spacecraft") for s in FAULT_TOLERANT]
                         + [(s, v, d, "quadrotor_attitude") for s, v, d in QUADROTOR]
                         + [(s, v, d, "relative_pose") for s, v, d in RELATIVE_POSE]
                         + [(s, v, d, "spacecraft_formation") for s, v, d in FORMATION])
def test_a_loop_samples_every_metric_itself_and_agrees_with_python(sid, variant, duration, loop_name):
    """The wheeled loop (observer, wheel friction, noise, sampled control; hu2017's
    Euler-angle path), the loop of the spacecraft under faults (AISMC with its adaptive
    states, thrusters stuck or out from 5 s, the bounded law of seed-003; the law's states
    among the metrics), the quadrotor's (the constrained law with its filter and either
    observer, sampled or not, the baselines; overshoot and crossing) and the relative pose's
    (the DFF law and both stand-ins with their sliding variables, the pose PD; dual-part
    errors, a crossing and the path of p) and the formation's (the synchronization laws with
    and without rate feedback, the Tayebi stand-in, consensus PD; per-agent signals, the
    synchronization errors, a metric of the leader alone and one of the followers) take
    every metric's samples themselves: the stream the loop fed alone holds the same values
    as the Python-stepped run's, and a compiled run's metrics equal them."""
    import importlib

    expected = importlib.import_module(f"sim_core.loops.{loop_name}")
    doc = apply_overrides(variant_document(read_document(catalog.resolve(sid)), variant),
                          {"integrator.duration": duration})
    sim = Simulation.from_document(doc, members=3, seed=5)
    stream = MetricStream(sim.scenario.metrics, 0.0, sim.n_steps * sim.h)
    loop, why = compiled_loop.coverage(sim)
    assert why is None and loop is expected and compiled_loop.metrics_in_loop(loop, sim, stream)
    if sid.startswith("hu2017"):
        assert stream.paths  # hu2017's Euler-angle path is among them
    if loop_name == "quadrotor_attitude" or sid == "dong2016/dff":
        assert stream.excursions  # overshoot or crossing is among them
    if sid == "dong2016/dff":
        assert [m.signal for m in stream.paths] == ["p"]  # and the path of p
    if sid in ("mehrabian2015/monte_carlo", "mehrabian2015/heterogeneous"):
        assert {str(m.agent) for m in stream.streamed} >= {"0", "[1, 2, 3]"}  # the leader's and the followers'
    # the loop alone feeds this stream: every step of the run, then its final sample from numpy
    seg = compiled_loop.advance_with_metrics(loop, sim, sim.n_steps, 2**62, stream)
    assert list(seg.steps) == [0]  # it kept only the first step's signals
    sim._apply(seg)
    with np.errstate(all="ignore"):
        stream.feed(np.array([sim.t]), {k: v[:, None] for k, v in sim.signals_now().items()})
    got = stream.values()
    slow = Simulation.from_document(doc, members=3, seed=5, compiled=False).run()
    fast = Simulation.from_document(doc, members=3, seed=5).run(record_every=2**62)
    assert fast.info["compiled"] and not slow.info["compiled"]
    assert any(np.all(np.isfinite(v)) and np.any(v != 0) for v in got.values())  # they measured something
    for k in slow.metrics:
        np.testing.assert_allclose(got[k], slow.metrics[k], rtol=1e-12, atol=1e-14, err_msg=f"{sid} {k}")
        np.testing.assert_allclose(fast.metrics[k], slow.metrics[k], rtol=1e-12, atol=1e-14, err_msg=f"{sid} {k}")


def test_a_metric_the_loop_cannot_read_sends_the_run_to_the_block_feed():
    """A formation metric of agents 1 and 3 (not one run of agents) or of one component of
    every agent is not read from the loop's row: the run feeds every metric from its recorded
    blocks, and gets the Python-stepped values all the same."""
    doc = apply_overrides(read_document(catalog.resolve("mehrabian2015/formation")), {"integrator.duration": 10.0})
    for extra in ({"name": "odd", "kind": "max_abs", "signal": "torque", "agent": [1, 3]},
                  {"name": "axis", "kind": "max_abs", "signal": "torque", "component": 2}):
        d = dict(doc, metrics=list(doc["metrics"]) + [extra])
        sim = Simulation.from_document(d, members=2, seed=5)
        stream = MetricStream(sim.scenario.metrics, 0.0, sim.n_steps * sim.h)
        loop, why = compiled_loop.coverage(sim)
        assert why is None and not compiled_loop.metrics_in_loop(loop, sim, stream), extra
        fast = sim.run(record_every=2**62)
        slow = Simulation.from_document(d, members=2, seed=5, compiled=False).run()
        assert fast.info["compiled"] and np.all(fast.metrics[extra["name"]] > 0)
        for k in slow.metrics:
            np.testing.assert_allclose(fast.metrics[k], slow.metrics[k], rtol=1e-12, atol=1e-14, err_msg=k)


_BAD_PICK = """
import json, sys
from sim_core import catalog
from sim_core.scenario import ScenarioError, apply_overrides, read_document
from sim_core.simulation import Simulation
sid, duration, metric = sys.argv[1], float(sys.argv[2]), json.loads(sys.argv[3])
doc = apply_overrides(read_document(catalog.resolve(sid)), {"integrator.duration": duration})
doc["metrics"] = list(doc.get("metrics") or []) + [dict(metric, name="bad")]
try:
    Simulation.from_document(doc, members=2).run()
    print("ran")
except ScenarioError as e:
    print("error:", e)
"""


@pytest.mark.parametrize("sid, duration, metric", [
    ("demos/quadrotor_step", 0.5, {"kind": "max", "signal": "euler_error", "component": 10**9}),
    ("hu2017/case_c", 2.0, {"kind": "max", "signal": "omega", "component": 3}),
    ("dong2016/dff", 5.0, {"kind": "crossing", "signal": "position_error", "component": 10**9}),
    ("mehrabian2015/formation", 5.0, {"kind": "max_abs", "signal": "torque", "agent": 0, "component": 10**9}),
    ("mehrabian2015/formation", 5.0, {"kind": "max_abs", "signal": "torque", "agent": [3, 4]}),
])
def test_a_metric_picking_what_its_signal_lacks_is_a_clear_error(sid, duration, metric):
    """A metric's component or agent beyond its signal: the compiled loops index their signal
    row unchecked, so such a metric is never read there (it segfaulted the process before);
    the run stops at its first samples with an error naming the metric, the field and the
    signal's shape. In a process of its own, so a crash fails the test, not the suite."""
    out = subprocess.run([sys.executable, "-c", _BAD_PICK, sid, str(duration), json.dumps(metric)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, f"exit {out.returncode}: {out.stderr[-1500:]}"
    field = "agent" if "component" not in metric else "component"
    assert "metric 'bad'" in out.stdout and f"{field} " in out.stdout and "out of range" in out.stdout, out.stdout


def test_a_segment_cut_short_by_every_member_diverging_samples_its_steps_once():
    """When every member of a fault-tolerant batch diverges early in a segment, the segment
    is run again up to the last divergence; the metrics the loop sampled in the first run are
    put back first, so each step is sampled once (a double sample moves four of them)."""
    doc = apply_overrides(read_document(catalog.resolve("hu2011/normal")),
                          {"integrator.duration": 60.0, "integrator.step": 0.5, "integrator.record_every": 1})
    fast = Simulation.from_document(doc, members=3, seed=5).run(record_every=2**62)
    slow = Simulation.from_document(doc, members=3, seed=5, compiled=False).run()
    assert fast.info["compiled"] and fast.info["python_steps"] == 0 and not slow.info["compiled"]
    assert all(m.status == "diverged" for m in fast.members + slow.members)
    for k in slow.metrics:
        np.testing.assert_allclose(fast.metrics[k], slow.metrics[k], rtol=1e-12, atol=1e-14, err_msg=k)
