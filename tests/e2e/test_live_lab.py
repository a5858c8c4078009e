"""The live lab in a real browser: gallery, rendering of every plant kind, the control
panel's fault and controller switches, share links that reproduce a run, presenter view."""

import io
import json
import time

import httpx
import numpy as np
import pytest
from playwright.sync_api import Error as PlaywrightError

from sim_core.catalog import entries
from sim_core.math import mrp_from_quat
from tests.e2e.conftest import ACTION_TIMEOUT, ARTIFACTS
from tests.helpers import wait_until



def state(lab, sid):
    return httpx.get(f"{lab.url}/api/live/{sid}").json()


def wait_for(fn, what="condition"):
    """``fn()`` once it is truthy, waiting without a time limit (pytest's timeout is the hang guard)."""
    return wait_until(fn, what, poll=0.2)


def scroll_to(locator):
    """Scroll ``locator`` into view, again if the charts redrew it (a new series replaces its
    element, which Playwright reports as detached instead of finding it again)."""
    def once():
        try:
            locator.scroll_into_view_if_needed()
            return True
        except PlaywrightError as e:
            if "not attached" not in str(e):
                raise
            return False
    wait_for(once, what="the element scrolled into view")


def command(lab, sid, token, **cmd):
    r = httpx.post(f"{lab.url}/api/live/{sid}/command", params={"token": token}, json=cmd, timeout=30)
    assert r.status_code == 200, r.text
    return r.json()


def open_live(page, lab, scenario):
    page.goto(f"{lab.url}/live/new?scenario={scenario}")
    page.locator("#start").click()  # a link opens a page; the button's POST starts the session
    page.wait_for_url("**/live/*?token=*")
    sid, token = page.url.split("/live/")[1].split("?token=")
    frame = page.frame_locator("#viewer")
    frame.locator("canvas").first.wait_for()
    return sid, token, frame


def test_gallery_lists_every_scenario(page, lab):
    page.goto(lab.url + "/")
    ids = page.locator(".scenario").evaluate_all("els => els.map(e => e.dataset.id)")
    assert sorted(ids) == sorted(e.id for e in entries())
    assert page.locator("button.open").count() == len(ids)
    assert page.locator("a[href='/reports/hu2017/index.html']").count() >= 1


@pytest.mark.parametrize("scenario, kind", [
    ("demos/spacecraft_slew", "spacecraft"),
    ("demos/formation_sync", "formation"),
    ("demos/chaser_approach", "chaser_target"),
    ("demos/quadrotor_step", "quadrotor"),
    ("hu2011/stuck_case_i", "thrusters_hu2011"),
    ("mehrabian2015/heterogeneous", "formation_mehrabian2015"),
    ("dong2016/dff", "chaser_dong2016"),
])
def test_live_scenario_renders(page, lab, scenario, kind):
    from PIL import Image

    sid, token, frame = open_live(page, lab, scenario)
    frame.get_by_text("Play / pause").wait_for()
    wait_for(lambda: state(lab, sid)["t"] > 0.2, what="the simulation to run")
    time.sleep(1.5)
    png = frame.locator("canvas").first.screenshot()
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / f"{kind}.png").write_bytes(png)
    page.screenshot(path=str(ARTIFACTS / f"{kind}_page.png"))
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)
    assert img.std() > 10.0  # not blank
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50
    httpx.delete(f"{lab.url}/api/live/{sid}", params={"token": token})


def display_labels(sid: str):
    from attlab import api
    from web.display import labels

    return labels(api.scenario_document(sid).scenario)


def test_panel_fault_controller_share_and_presenter(page, browser, lab):
    sid, token, frame = open_live(page, lab, "demos/spacecraft_slew")
    names = display_labels("demos/spacecraft_slew")
    fault = frame.get_by_label(names["faults.wheel_x_weak"].label, exact=True)  # the scenario's display name
    fault.wait_for()
    gain = names["controller.kp"]
    assert gain.symbol and gain.unit  # a gain shows its symbol and unit
    frame.get_by_text(f"{gain.symbol} [{gain.unit}]", exact=True).first.wait_for()
    frame.get_by_text(names["controller"].label).first.wait_for()  # the controller legend
    s0 = state(lab, "" + sid)["signals"]
    assert s0["actuator_output"][0] == pytest.approx(s0["actuator_before_faults"][0])

    # toggling the fault in the panel: an event in the timeline, and the torque halves
    fault.check()
    ev = wait_for(lambda: [e for e in state(lab, sid)["events"] if e["path"] == "faults.wheel_x_weak.enabled"],
                  what="the fault event")
    assert ev[0]["value"] is True
    page.locator("#timeline li.event").first.wait_for()
    assert "faults.wheel_x_weak.enabled" in page.locator("#timeline").inner_text()
    time.sleep(0.5)
    sig = state(lab, sid)["signals"]
    assert abs(sig["actuator_before_faults"][0]) > 1e-4
    assert sig["actuator_output"][0] == pytest.approx(0.5 * sig["actuator_before_faults"][0], rel=1e-9)
    assert sig["actuator_output"][1] == pytest.approx(sig["actuator_before_faults"][1], rel=1e-9)

    # switching the controller mid-run: the MRP law is now the one commanding
    frame.get_by_label("Controller", exact=True).click()
    frame.get_by_role("option", name="basilisk_mrp").click()
    wait_for(lambda: state(lab, sid)["switches"].get("controller") == "basilisk_mrp", what="the controller switch")
    command(lab, sid, token, cmd="pause")
    st = state(lab, sid)
    time.sleep(0.3)
    st = state(lab, sid)
    sig = st["signals"]
    sigma = mrp_from_quat(np.asarray(sig["q"]))
    np.testing.assert_allclose(sig["command"], -5.0 * sigma - 15.0 * np.asarray(sig["omega"]), atol=1e-9)

    # run to the end fast, share, and open the share link in a new page
    command(lab, sid, token, cmd="speed", value=100)
    command(lab, sid, token, cmd="play")
    final = wait_for(lambda: (lambda s: s if s["status"] == "finished" else None)(state(lab, sid)),
                     what="the run to finish")
    page.locator("#share-btn").click()
    url = wait_for(lambda: page.locator("#share-url").inner_text().strip(), what="the share url")
    assert "/s/" in url
    other = browser.new_page(viewport={"width": 1400, "height": 850})
    other.set_default_timeout(ACTION_TIMEOUT)  # as the fixture's pages
    other.goto(url)
    other.locator("#start").click()
    other.wait_for_url("**/live/*?token=*")
    sid2, token2 = other.url.split("/live/")[1].split("?token=")
    assert sid2 != sid
    command(lab, sid2, token2, cmd="speed", value=100)
    replay = wait_for(lambda: (lambda s: s if s["status"] == "finished" else None)(state(lab, sid2)),
                      what="the replay to finish")
    assert [(e["t"], e["path"], e["value"]) for e in replay["events"]] == \
           [(e["t"], e["path"], e["value"]) for e in final["events"]]
    assert replay["t"] == final["t"]
    np.testing.assert_array_equal(replay["signals"]["q"], final["signals"]["q"])
    np.testing.assert_array_equal(replay["signals"]["wheel_speed"], final["signals"]["wheel_speed"])
    other.close()

    # the presenter view watches but cannot change the session
    viewer = browser.new_page(viewport={"width": 1400, "height": 850})
    viewer.set_default_timeout(ACTION_TIMEOUT)  # as the fixture's pages
    viewer.goto(f"{lab.url}/live/{sid}/view")
    vf = viewer.frame_locator("#viewer")
    vf.get_by_text("presenter view: watching only").wait_for()
    assert vf.get_by_label("Controller", exact=True).count() == 0
    assert vf.get_by_text("Play / pause").count() == 0
    assert viewer.locator("#share-btn").count() == 0
    r = httpx.post(f"{lab.url}/api/live/{sid}/command", json={"cmd": "reset"})
    assert r.status_code == 403
    viewer.screenshot(path=str(ARTIFACTS / "presenter_page.png"))
    viewer.close()
    assert state(lab, sid)["t"] == final["t"]  # nothing changed it


def test_xuanmung2025_panel_switches_law_options_observer_and_rotor_fault(page, lab):
    """Seed-001 live: its χ3 rule, observer and stuck-rotor switches in the panel act on the run,
    and its own signals (Euler rates, d̂, e_f) stream in the frames."""
    from PIL import Image

    sid, token, frame = open_live(page, lab, "xuanmung2025/flight_step")
    names = display_labels("xuanmung2025/flight_step")
    rotor = frame.get_by_label(names["faults.rotor2_stuck"].label, exact=True)
    rotor.wait_for()
    wait_for(lambda: state(lab, sid)["t"] > 0.6, what="the run to pass the fault onset")
    png = frame.locator("canvas").first.screenshot()
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / "quadrotor_xuanmung2025.png").write_bytes(png)
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)
    assert img.std() > 10.0 and len(np.unique(img.reshape(-1, 3), axis=0)) > 50  # the quadrotor is drawn
    sig = state(lab, sid)["signals"]
    assert {"euler_rate", "disturbance_hat", "filter_error", "rotor_thrust"} <= set(sig)

    frame.get_by_label("main.chi3_rule").click()
    frame.get_by_role("option", name="printed").click()
    wait_for(lambda: state(lab, sid)["switches"].get("controller.chi3_rule") == "printed", what="the χ3 switch")

    frame.get_by_label(f"Observer: {names['observer'].label}", exact=True).uncheck()
    wait_for(lambda: state(lab, sid)["switches"].get("observer") is False, what="the observer switch")

    rotor.check()
    wait_for(lambda: state(lab, sid)["switches"].get("faults.rotor2_stuck.enabled") is True, what="the fault switch")
    time.sleep(0.5)
    sig = state(lab, sid)["signals"]
    # the printed χ3 rule chatters, so rotor 2 is still being asked for thrust; it delivers none
    assert sig["actuator_output"][1] == 0.0 and abs(sig["actuator_before_faults"][1]) > 0.0
    paths = [e["path"] for e in state(lab, sid)["events"]]
    assert paths == ["controller.chi3_rule", "observer", "faults.rotor2_stuck.enabled"]
    httpx.delete(f"{lab.url}/api/live/{sid}", params={"token": token})
