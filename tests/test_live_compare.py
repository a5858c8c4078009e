"""Compare mode and the live Monte Carlo ensemble of a live session, in-process, on all four
plant kinds: the comparison steps in lock-step with the main run from the same document,
seed and switches (so with the same controller it is the same run), the ensemble carries its
median and 5-95 % band; lab events replay; the typed command model names the bad field."""

import numpy as np
import pytest

from web.commands import CommandError, parse_command, split_events, validate_lab_events
from web.live_session import LiveSession

KINDS = {  # scenario, gains of the main law that change the run
    "rigid_spacecraft": ("demos/spacecraft_slew", {"kp": 30.0}),
    "quadrotor_attitude": ("demos/quadrotor_step", {"kp": 80.0}),
    "relative_pose": ("demos/chaser_approach", {"kp_attitude": 8.0}),
    "formation": ("demos/formation_sync", {"kp": 6.0}),
}


def ok(s, **cmd):
    r = s.command(cmd)
    assert r["ok"], r
    return r["frame"]


@pytest.mark.parametrize("kind", list(KINDS))
def test_compare_with_the_same_law_is_the_same_run_and_other_gains_differ(scenario_doc, kind):
    sid, gains = KINDS[kind]
    s = LiveSession(scenario_doc(sid), seed=None)
    assert s.sim.plant.kind == kind
    fault = s.sim.faults.names[0] if s.sim.faults.names else None
    if fault:
        ok(s, cmd="set", path=f"faults.{fault}.enabled", value=True)
    s._advance(7)
    f = ok(s, cmd="compare", controller="main")  # started mid-run: caught up through the same timeline
    assert f["compare"]["controller"] == "main" and f["compare"]["step"] == f["step"] == 7
    s._advance(23)
    f = s.frame()
    assert f["compare"]["step"] == 30
    for k, v in f["signals"].items():
        np.testing.assert_array_equal(f["compare"]["signals"][k], v, err_msg=k)
    if fault:
        assert s.compare.sim.switches()[f"faults.{fault}.enabled"] is True

    f = ok(s, cmd="compare", controller="main", gains=gains)
    assert f["compare"]["gains"] == gains
    s._advance(20)
    f = s.frame()
    assert not np.allclose(f["compare"]["signals"]["command"], f["signals"]["command"], atol=1e-9)
    g, v = next(iter(gains.items()))
    assert s.compare.sim.switches()[f"controller.{g}"] == v and s.sim.switches()[f"controller.{g}"] != v
    f = ok(s, cmd="compare", controller=None)
    assert "compare" not in f
    paths = [(e["path"], e["value"]) for e in f["events"] if e["path"].startswith("lab.")]
    assert paths == [("lab.compare", "main"), ("lab.compare", {"controller": "main", "gains": gains}),
                     ("lab.compare", None)]


def test_compare_with_another_option_keeps_its_controller_and_mirrors_the_rest(scenario_doc):
    s = LiveSession(scenario_doc("demos/spacecraft_slew"), seed=None)
    ok(s, cmd="compare", controller="basilisk_mrp")
    s._advance(20)
    ok(s, cmd="set", path="faults.wheel_x_weak.enabled", value=True)
    ok(s, cmd="set", path="controller", value="basilisk_mrp")  # the main's choice is not the comparison's
    ok(s, cmd="set", path="controller", value="main")
    s._advance(20)
    f = s.frame()
    assert s.compare.sim.switches()["controller"] == "basilisk_mrp"
    assert s.compare.sim.switches()["faults.wheel_x_weak.enabled"] is True
    assert not np.allclose(f["compare"]["signals"]["q"], f["signals"]["q"])
    r = s.command({"cmd": "compare", "controller": "nope"})
    assert not r["ok"] and "unknown controller 'nope'" in r["error"] and r["field"] == "controller"
    r = s.command({"cmd": "compare", "controller": "main", "gains": {"zeta": 1.0}})
    assert not r["ok"] and r["field"] == "gains.zeta"
    assert s.compare.controller == "basilisk_mrp"  # a refused command changes nothing


@pytest.mark.parametrize("kind", list(KINDS))
def test_ensemble_steps_in_lock_step_with_its_band(scenario_doc, kind):
    s = LiveSession(scenario_doc(KINDS[kind][0]), seed=3)
    s._advance(5)
    f = ok(s, cmd="ensemble", members=12)
    assert s.ensemble.sim.B == 12 and s.ensemble.sim.k == 5
    s._advance(15)
    f = s.frame()
    e = f["ensemble"]
    assert e["members"] == 12 and e["step"] == f["step"] == 20
    assert set(e["median"]) and set(e["median"]) == set(e["p5"]) == set(e["p95"])
    spread = 0.0
    for k in e["median"]:
        lo, med, hi = (np.asarray(e[p][k]) for p in ("p5", "median", "p95"))
        assert np.all(lo <= med + 1e-12) and np.all(med <= hi + 1e-12), k
        spread = max(spread, float(np.max(hi - lo)))
    assert spread > 0  # the dispersions drew different members
    present = s.ensemble.sim.signals_now()
    assert set(e["median"]) == {name for _, name, _ in s.view.charts(s.sim) if name in present}  # the plotted ones
    f = ok(s, cmd="ensemble", members=0)
    assert "ensemble" not in f
    assert [(e["path"], e["value"]) for e in f["events"]] == [("lab.ensemble", 12), ("lab.ensemble", 0)]


def test_a_comparison_started_late_catches_up_over_frames(scenario_doc):
    from web.commands import Compare
    from web.live_session import CATCH_UP_CHUNK

    s = LiveSession(scenario_doc("demos/quadrotor_step"), seed=None)
    s._advance(CATCH_UP_CHUNK + 100)
    s._lab(Compare(cmd="compare", controller="main"), budget=0.0)  # one chunk, then the frames' turn
    f = s.frame()
    assert f["compare"]["catching_up"] and f["compare"]["step"] == CATCH_UP_CHUNK < f["step"]
    assert s._mode() == (None, 0)  # not drawn until level
    s._advance(1, follow_budget=None)
    f = s.frame()
    assert not f["compare"]["catching_up"] and f["compare"]["step"] == f["step"] and s._mode() == ("main", 0)
    assert f["compare"]["signals"] == f["signals"]


def test_lab_events_replay_at_their_time(scenario_doc):
    doc = scenario_doc("demos/spacecraft_slew")
    a = LiveSession(doc, seed=None)
    a._advance(10)
    ok(a, cmd="set", path="faults.wheel_x_weak.enabled", value=True)
    a._advance(5)
    ok(a, cmd="compare", controller="basilisk_mrp")
    a._advance(10)
    ok(a, cmd="ensemble", members=4)
    a._advance(10)
    fa = a.frame()
    replay = dict(doc, events=fa["events"])
    assert split_events(fa["events"])[1] == [e for e in fa["events"] if e["path"].startswith("lab.")]
    b = LiveSession(replay, seed=None)
    b._advance(35)
    fb = b.frame()
    assert fb["events"] == fa["events"]
    assert fb["compare"]["signals"] == fa["compare"]["signals"]
    assert fb["ensemble"]["median"] == fa["ensemble"]["median"]
    # a reset keeps both on, from t = 0 (events of the new timeline)
    f = ok(b, cmd="reset")
    assert [(e["t"], e["path"]) for e in f["events"]] == [(0.0, "lab.compare"), (0.0, "lab.ensemble")]
    assert b.compare.sim.k == 0 and b.ensemble.sim.k == 0
    assert validate_lab_events(fa["events"], ["main", "basilisk_mrp"]) == []
    bad = validate_lab_events([{"t": 0, "path": "lab.compare", "value": "x"}, {"t": 0, "path": "lab.warp", "value": 1}],
                              ["main"])
    assert [e["path"] for e in bad] == ["events.0", "events.1"] and "unknown controller" in bad[0]["message"]


@pytest.mark.parametrize("msg, field, text", [
    ({"cmd": "warp"}, "cmd", "unknown command 'warp'"),
    ({}, "cmd", "cmd: missing"),
    ([1, 2], "cmd", "JSON object"),
    ({"cmd": "step", "n": 0}, "n", "n must be 1..100000"),
    ({"cmd": "step", "n": "many"}, "n", "step.n"),
    ({"cmd": "speed"}, "value", "speed.value: required"),
    ({"cmd": "speed", "value": 1e6}, "value", "0.1 to 100"),
    ({"cmd": "set", "value": 1}, "path", "set.path: required"),
    ({"cmd": "compare"}, "controller", "compare.controller: required"),
    ({"cmd": "compare", "controller": "main", "gain": {}}, "gain", "not a field of the 'compare' command"),
    ({"cmd": "ensemble", "members": 100000}, "members", "members must be 0..256"),
    ({"cmd": "ensemble", "members": "lots"}, "members", "ensemble.members"),
])
def test_invalid_commands_name_the_field(msg, field, text):
    with pytest.raises(CommandError) as e:
        parse_command(msg)
    assert e.value.field == field and text in str(e.value), str(e.value)
    assert e.value.reply() == {"ok": False, "error": str(e.value), "field": field}


def test_view_of_each_kind_draws_its_ghost_and_cloud(scenario_doc):
    """Every plant kind's view module: its scene, charts and frame signals, and its ghost and
    Monte Carlo cloud as nodes of a real Viser scene."""
    import viser

    from web.scenes import VIEWS, view_for

    srv = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        for kind, (sid, gains) in KINDS.items():
            s = LiveSession(scenario_doc(sid), seed=None)
            view = view_for(s.sim)
            assert view.kind == kind and kind in VIEWS
            srv.scene.reset()
            scene = view.scene(srv, s.sim)
            scene.build()
            ok(s, cmd="compare", controller="main", gains=gains)
            ok(s, cmd="ensemble", members=6)
            s._advance(10)
            sig, sig_c, sig_e = s.signals()
            scene.update(sig, 0.1)
            scene.show_ghost("main")
            scene.update_ghost(sig_c)
            scene.show_cloud(6)
            scene.update_cloud(sig_e)
            nodes = srv.scene._handle_from_node_name
            assert scene.GHOST_NODE in nodes and nodes[scene.GHOST_NODE].visible
            cloud = [n for n in nodes if n.startswith(scene.CLOUD_NODE + "/")]
            assert cloud, kind
            scene.show_cloud(0)
            scene.show_ghost(None)
            assert not nodes[scene.GHOST_NODE].visible
            assert not [n for n in srv.scene._handle_from_node_name if n.startswith(scene.CLOUD_NODE + "/")]
            f = s.frame()
            assert set(f["signals"]) <= set(view.frame_signals)
    finally:
        srv.stop()


def test_a_timeline_s_switch_errors_name_the_event_among_lab_events():
    from server.job_request import RequestError
    from server.sharing import renumber

    events = [{"t": 0, "path": "lab.compare", "value": "main"}, {"t": 1, "path": "controller.kp", "value": 1},
              {"t": 2, "path": "lab.ensemble", "value": 5}, {"t": 3, "path": "nope", "value": 1}]
    sim, lab = split_events(events)
    assert [e["t"] for e in sim] == [1, 3] and [e["t"] for e in lab] == [0, 2]
    err = RequestError(422, [{"path": "events.1", "message": "unknown switch"}])  # the 2nd switch event
    renumber(err, events, "events")
    assert err.errors[0]["path"] == "events.3"
