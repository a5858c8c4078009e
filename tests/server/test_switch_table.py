"""The switch table over the API: what each component declares (path, kind, range or
choices) is what a client reads, from a bundled scenario and from a live session, and every
switch it lists is one a ``set`` command takes, with the value read back from the session."""

import httpx
import pytest

from tests import helpers

SLEW = "demos/spacecraft_slew"


def _new_value(row: dict):
    """A value for a listed switch other than its current one, inside its declared range."""
    kind, v = row["kind"], row["value"]
    if kind == "bool":
        return not v
    if kind == "choice":
        return next(c for c in row["choices"] if c != v)
    if kind == "link":
        return 0.0 if v else 1.0
    if kind == "number":
        lo, hi = row["low"], row["high"]
        return 0.5 * (lo + hi) if lo is not None and hi is not None and 0.5 * (lo + hi) != v else v * 1.5 + 0.1
    return [0.25 if x != 0.25 else 0.5 for x in v]  # a vector (a fault's value, inside [0, 1])


def test_scenario_and_live_session_list_the_same_switches_and_each_one_sets(lab_server):
    srv = lab_server()
    doc = httpx.get(f"{srv.url}/api/scenarios/{SLEW}", timeout=60).json()
    table = {r["path"]: r for r in doc["switches"]}
    assert table["controller"]["choices"] == ["main", "basilisk_mrp"]
    assert table["controller.kp"]["kind"] == "number" and table["controller.kp"]["high"] > table["controller.kp"]["low"]
    assert table["faults.wheel_x_weak.enabled"]["kind"] == "bool"

    sid, token = helpers.open_session(srv.url, SLEW)
    httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token}, json={"cmd": "pause"})
    live = httpx.get(f"{srv.url}/api/live/{sid}/switches", timeout=30).json()
    assert [r["path"] for r in live] == [r["path"] for r in doc["switches"]]
    assert [r["value"] for r in live] == [r["value"] for r in doc["switches"]]  # the same run at t = 0

    listed = [r for r in live if r["listed"]]
    assert len(listed) >= 10
    for row in listed:
        value = _new_value(row)
        r = httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token},
                       json={"cmd": "set", "path": row["path"], "value": value}, timeout=30)
        assert r.status_code == 200 and r.json()["ok"], (row["path"], r.text)
        got = r.json()["frame"]["switches"][row["path"]]
        assert got == pytest.approx(value), row["path"]
    after = {r["path"]: r["value"] for r in httpx.get(f"{srv.url}/api/live/{sid}/switches", timeout=30).json()}
    assert after["controller"] == "basilisk_mrp" and after["faults.wheel_x_weak.enabled"] is True
    # a path the table does not have is refused, naming what there is
    r = httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token},
                   json={"cmd": "set", "path": "controller.kq", "value": 1.0}, timeout=30)
    assert not r.json()["ok"] and "kq" in r.json()["error"] and "'kp'" in r.json()["error"]
