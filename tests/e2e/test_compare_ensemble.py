"""Compare mode and the live Monte Carlo cloud in a real browser: a second controller chosen
in the panel runs as a ghost in the same scene with both traces in every chart, and a share
link replays the comparison; an ensemble draws its members and a 5-95 % band; invalid
commands are refused naming the field (the ghost and cloud of the other plant kinds are
drawn in tests/test_live_compare.py). Saves the README's screenshots of both."""

import json
from pathlib import Path

import httpx
import numpy as np
from websockets.sync.client import connect

from tests.e2e.conftest import ACTION_TIMEOUT, ARTIFACTS
from tests.e2e.test_live_lab import command, open_live, scroll_to, state, wait_for

SCREENSHOTS = Path(__file__).resolve().parents[2] / "docs" / "screenshots"


def finished(lab, sid):
    s = state(lab, sid)
    return s if s["status"] == "finished" else None


def test_compare_ghost_both_traces_and_share_replay(page, browser, lab):
    sid, token, frame = open_live(page, lab, "demos/spacecraft_slew")
    pick = frame.get_by_label("Compare with")
    pick.wait_for()
    wait_for(lambda: state(lab, sid)["t"] > 0.5, what="the run to start")
    pick.click()
    frame.get_by_role("option", name="basilisk_mrp").click()
    wait_for(lambda: state(lab, sid).get("compare"), what="the comparison")
    command(lab, sid, token, cmd="reset")  # the slew from the start: the comparison stays on, from t = 0

    # the comparison runs as a ghost node of the control view's Viser scene
    st = wait_for(lambda: (lambda s: s if (s.get("compare") or {}).get("ghost") else None)(state(lab, sid)),
                  what="the ghost in the scene")
    assert st["compare"]["controller"] == "basilisk_mrp" and st["compare"]["ghost"] == "/ghost"
    ev = [e for e in st["events"] if e["path"] == "lab.compare"]
    assert [(e["t"], e["value"]) for e in ev] == [(0.0, "basilisk_mrp")]
    wait_for(lambda: "Comparing with basilisk_mrp" in page.locator("#lab").inner_text(), what="the page's note")
    # every chart has both traces: the compare run's series are in its legend, and the readout is side by side
    frame.get_by_text("0 basilisk_mrp").first.wait_for()
    assert frame.get_by_text("0 basilisk_mrp").count() >= 3  # attitude error, rate, torque, wheels
    frame.get_by_text("compare (basilisk_mrp)").first.wait_for()
    wait_for(lambda: state(lab, sid)["t"] > 1.0, what="the run to go on")
    command(lab, sid, token, cmd="set", path="faults.wheel_x_weak.enabled", value=True)  # on both runs
    wait_for(lambda: state(lab, sid)["t"] > 4.0, what="the two runs to part")
    sig = state(lab, sid)
    assert not np.allclose(sig["compare"]["signals"]["q"], sig["signals"]["q"])
    scroll_to(frame.get_by_text("attitude error (deg)"))
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SCREENSHOTS / "compare_mode.png"))

    # pause, share, and the share link replays the comparison from its time on
    command(lab, sid, token, cmd="pause")
    final = state(lab, sid)
    # the button's own click handler, dispatched in the page: a pointer click waits for the
    # renderer's input pipeline, which software GL drawing two spacecraft can hold past 60 s
    # on a busy machine (seen twice); the button is clicked as a pointer in test_live_lab
    page.locator("#share-btn").dispatch_event("click")
    url = wait_for(lambda: page.locator("#share-url").inner_text().strip(), what="the share url")
    other = browser.new_page(viewport={"width": 1400, "height": 850})
    other.set_default_timeout(ACTION_TIMEOUT)  # as the fixture's pages
    other.goto(url)
    other.locator("#start").click()
    other.wait_for_url("**/live/*?token=*")
    sid2, token2 = other.url.split("/live/")[1].split("?token=")
    at = command(lab, sid2, token2, cmd="pause")["frame"]["step"]
    assert at < final["step"]
    command(lab, sid2, token2, cmd="step", n=final["step"] - at)  # to the shared run's step
    replay = state(lab, sid2)
    assert replay["t"] == final["t"]
    assert replay["events"] == final["events"]
    assert replay["compare"]["controller"] == "basilisk_mrp"
    assert replay["compare"]["signals"] == final["compare"]["signals"]
    assert replay["signals"] == final["signals"]
    assert [e["path"] for e in replay["events"]] == ["lab.compare", "faults.wheel_x_weak.enabled"]
    wait_for(lambda: "lab.compare" in other.locator("#timeline").inner_text(), what="the replay's timeline")
    other.close()
    httpx.delete(f"{lab.url}/api/live/{sid}", params={"token": token})
    httpx.delete(f"{lab.url}/api/live/{sid2}", params={"token": token2})


def test_ensemble_cloud_band_stats_and_typed_command_errors(page, lab):
    sid, token, frame = open_live(page, lab, "demos/spacecraft_slew")
    pick = frame.get_by_label("Monte Carlo members")
    pick.wait_for()
    pick.click()
    frame.get_by_role("option", name="50").click()
    wait_for(lambda: state(lab, sid).get("ensemble"), what="the ensemble")
    command(lab, sid, token, cmd="reset")  # the members spread from the start
    st = wait_for(lambda: (lambda s: s if (s.get("ensemble") or {}).get("cloud") == 50 else None)(state(lab, sid)),
                  what="the 50 members drawn")
    e = st["ensemble"]
    assert e["members"] == 50 and [x["path"] for x in st["events"]] == ["lab.ensemble"]
    for k in e["median"]:
        lo, med, hi = (np.asarray(e[p][k]) for p in ("p5", "median", "p95"))
        assert np.all(lo <= med) and np.all(med <= hi), k
    assert np.max(np.asarray(e["p95"]["attitude_error_angle"]) - e["p5"]["attitude_error_angle"]) > 0
    frame.get_by_text("0 p95").first.wait_for()  # the band's edges in the charts' legends
    frame.get_by_text("Monte Carlo: 50 members").first.wait_for()
    wait_for(lambda: state(lab, sid)["t"] > 2.5, what="the cloud to spread")
    scroll_to(frame.get_by_text("attitude error (deg)"))
    page.screenshot(path=str(SCREENSHOTS / "ensemble_cloud.png"))
    ARTIFACTS.mkdir(exist_ok=True)
    frame.locator("canvas").first.screenshot(path=str(ARTIFACTS / "ensemble_canvas.png"))

    # every WebSocket frame carries the statistics
    with connect(f"ws://127.0.0.1:{lab.port}/ws/live/{sid}?token={token}") as ws:
        got = []
        while len(got) < 5:
            m = json.loads(ws.recv())
            if m["type"] == "frame":
                got.append(m)
    for m in got:
        assert m["ensemble"]["members"] == 50 and set(m["ensemble"]["median"]) == set(e["median"])
    command(lab, sid, token, cmd="ensemble", members=None)
    wait_for(lambda: state(lab, sid).get("ensemble") is None, what="the ensemble to stop")

    # typed commands: an invalid one is refused naming its field, over REST (422) and the WebSocket
    def bad(body):
        r = httpx.post(f"{lab.url}/api/live/{sid}/command", params={"token": token}, json=body, timeout=30)
        assert r.status_code == 422, r.text
        return r.json()

    assert bad({"cmd": "ensemble", "members": 5000})["field"] == "members"
    assert bad({"cmd": "compare"})["field"] == "controller"
    assert bad({"cmd": "step", "n": "x"})["field"] == "n"
    r = bad({"cmd": "fly"})
    assert r["field"] == "cmd" and "unknown command 'fly'" in r["error"]
    r = command(lab, sid, token, cmd="compare", controller="nope")
    assert not r["ok"] and r["field"] == "controller" and "unknown controller 'nope'" in r["error"]

    with connect(f"ws://127.0.0.1:{lab.port}/ws/live/{sid}?token={token}") as ws:
        ws.send(json.dumps({"cmd": "compare", "controller": "main", "gains": [1]}))
        while (m := json.loads(ws.recv()))["type"] != "reply":
            pass
    assert not m["ok"] and m["field"] == "gains" and "compare.gains" in m["error"]
    httpx.delete(f"{lab.url}/api/live/{sid}", params={"token": token})
