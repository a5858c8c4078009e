"""The live page on a 1366x768 screen (a classroom projector, a student's laptop): the 3-D
view, the run controls and two charts show without scrolling; and a session's data downloads
from the page as CSV (checked against the same scenario stepped again by the library) and
its charts as a PNG."""

import csv
import io

import httpx
import numpy as np
import pytest

from tests.e2e.conftest import ACTION_TIMEOUT, ARTIFACTS
from tests.e2e.test_live_lab import command, state, wait_for

WIDTH, HEIGHT = 1366, 768


@pytest.fixture
def small_page(browser):
    ctx = browser.new_context(viewport={"width": WIDTH, "height": HEIGHT}, accept_downloads=True)
    ctx.set_default_timeout(ACTION_TIMEOUT)
    pg = ctx.new_page()
    yield pg
    ctx.close()


def _open(page, lab, scenario):
    page.goto(f"{lab.url}/live/new?scenario={scenario}")
    page.locator("#start").click()
    page.wait_for_url("**/live/*?token=*")
    sid, token = page.url.split("/live/")[1].split("?token=")
    frame = page.frame_locator("#viewer")
    frame.get_by_text("Play / pause").wait_for()
    return sid, token, frame


def _rect(locator) -> dict:
    return locator.evaluate("e => { const r = e.getBoundingClientRect(); "
                            "return {x: r.x, y: r.y, w: r.width, h: r.height}; }")


@pytest.mark.parametrize("scenario", ["demos/spacecraft_slew", "demos/quadrotor_step", "demos/formation_sync"])
def test_view_panel_and_two_charts_fit_1366x768(small_page, lab, scenario):
    page = small_page
    sid, token, frame = _open(page, lab, scenario)
    frame.locator(".uplot").nth(1).wait_for()
    wait_for(lambda: state(lab, sid)["t"] > 0.3, what="the run to start")
    page.screenshot(path=str(ARTIFACTS / f"layout_{scenario.split('/')[1]}.png"))

    # the page itself does not scroll
    size = page.evaluate("() => [document.documentElement.scrollWidth, document.documentElement.scrollHeight]")
    assert size[0] <= WIDTH and size[1] <= HEIGHT, f"the page scrolls: {size}"
    view = _rect(page.locator("#viewer"))  # the Viser page: 3-D view and panel
    assert view["y"] + view["h"] <= HEIGHT + 0.5 and view["x"] + view["w"] <= WIDTH + 0.5

    def on_screen(r: dict) -> bool:  # a rectangle inside the Viser page, wholly visible on the screen
        return (r["w"] > 0 and r["h"] > 0 and r["x"] >= 0 and r["y"] >= 0
                and r["x"] + r["w"] <= view["w"] + 0.5 and r["y"] + r["h"] <= view["h"] + 0.5)

    canvases = frame.locator("canvas").evaluate_all(
        "els => els.map(e => { const r = e.getBoundingClientRect(); return {x: r.x, y: r.y, w: r.width, h: r.height}; })")
    scene = max(canvases, key=lambda r: r["w"] * r["h"])  # the 3-D view
    assert scene["w"] >= 0.5 * view["w"] and scene["h"] >= 0.8 * view["h"], scene
    assert on_screen(_rect(frame.get_by_text("Play / pause"))), "the run controls are not on screen"
    charts = [_rect(frame.locator(".uplot").nth(i)) for i in range(frame.locator(".uplot").count())]
    visible = [c for c in charts if on_screen(c)]
    assert len(visible) >= 2, f"{len(visible)} chart(s) on screen of {len(charts)}: {charts}"
    assert all(c["h"] >= 100 for c in visible[:2])  # readable, not squeezed
    httpx.delete(f"{lab.url}/api/live/{sid}", params={"token": token})


def test_session_data_downloads_as_csv_and_its_charts_as_png(small_page, lab):
    from PIL import Image

    from attlab import api
    from web.scenes import view_for

    page = small_page
    scenario = "demos/spacecraft_slew"
    sid, token, frame = _open(page, lab, scenario)
    wait_for(lambda: state(lab, sid)["t"] > 1.0, what="the run to go on")
    command(lab, sid, token, cmd="compare", controller="basilisk_mrp")
    wait_for(lambda: state(lab, sid)["t"] > 2.0, what="the compared runs to go on")
    command(lab, sid, token, cmd="pause")
    paused = state(lab, sid)

    # the view draws two spacecraft in software GL: on a busy machine the page can take longer
    # than Playwright's default 30 s to scroll the link into view
    with page.expect_download() as dl:
        page.locator("#download-csv").click()
    assert dl.value.suggested_filename.endswith(".csv")
    rows = list(csv.reader(io.StringIO(open(dl.value.path(), encoding="utf-8").read())))
    head, body = rows[0], rows[1:]
    assert head[0] == "t" and "q[0]" in head and "omega[2]" in head and "compare.q[0]" in head
    assert len(body) > 30  # a row per frame at 30 Hz for about 2 s
    t = np.array([float(r[0]) for r in body])
    assert t[0] <= 0.1 and np.all(np.diff(t) >= 0) and t[-1] == pytest.approx(paused["t"], abs=1e-9)
    col = {name: i for i, name in enumerate(head)}
    q = np.array([[float(r[col[f"q[{i}]"]]) for i in range(4)] for r in body])
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)
    # the comparison's cells are empty before it started, filled after
    cq = [r[col["compare.q[0]"]] for r in body]
    assert cq[0] == "" and cq[-1] != ""

    # the last row is the paused state, and the same scenario stepped again by the library to
    # that time gives the same attitude
    np.testing.assert_allclose(q[-1], paused["signals"]["q"], atol=1e-12)
    sim = api.simulation(api.scenario_document(scenario).doc)
    sim.step(int(round(t[-1] / sim.h)))
    assert sim.t == pytest.approx(t[-1], abs=1e-9)
    np.testing.assert_allclose(q[-1], sim.signals_now()["q"][0], atol=1e-9)

    with page.expect_download() as dl:
        page.locator("#download-png").click()
    assert dl.value.suggested_filename.endswith(".png")
    img = Image.open(dl.value.path())
    charts = [c for c in view_for(sim).charts(sim) if c[1] in sim.signals_now()]
    assert img.format == "PNG" and img.size[0] == 800 and img.size[1] == pytest.approx(220 * len(charts), abs=2)
    px = np.asarray(img.convert("RGB"), dtype=float)
    assert px.std() > 10.0 and len(np.unique(px.reshape(-1, 3), axis=0)) > 20  # drawn, not blank

    # a download the session does not have, and one of a session that is gone
    assert httpx.get(f"{lab.url}/api/live/{sid}/history.xlsx").status_code == 404
    httpx.delete(f"{lab.url}/api/live/{sid}", params={"token": token})
    gone = httpx.get(f"{lab.url}/api/live/{sid}/history.csv")
    assert gone.status_code in (404, 409) and "session" in gone.text
