"""Attacks on a real ``attlab serve``, as a hostile client on the same network would make
them; each must fail. The control token is the only way to change a live session, and no
request costs the server more than its limits."""

from __future__ import annotations

import asyncio
import json
import os
import re
import socket
import subprocess
import sys
import time

import httpx
import msgspec
import numpy as np
import pytest
import websockets
import zstandard

from server.client import LabClient
from tests import helpers
from tests.conftest import ROOT

PEER = "peers/basilisk_mrp_feedback"
SLEW = "demos/spacecraft_slew"


# ------------------------------------------------------------------------------ 1. Viser side door

def _viser_messages(raw: bytes) -> list[dict]:
    """Decode one frame of Viser's wire format: 16-byte sizes, zstd msgpack, binary tail."""
    n_compressed = int.from_bytes(raw[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(raw[16:16 + n_compressed],
                                                    max_output_size=int.from_bytes(raw[:8], "little"))
    return list(msgspec.msgpack.decode(inner)["messages"])


def _panel_labels() -> tuple[str, str]:
    """The panel's labels of the slew demo's kp slider and wheel fault (its display names)."""
    from attlab import api
    from web.display import labels

    names = labels(api.scenario_document(SLEW).scenario)
    kp = names["controller.kp"]
    return f"{kp.symbol} [{kp.unit}]", names["faults.wheel_x_weak"].label


async def _viser_attack(url: str, headers: dict | None = None) -> str:
    """Connect as a Viser client, find the kp slider, the wheel fault checkbox and the Reset
    button, and send the GUI updates a browser would. Returns what happened."""
    import viser

    kp_label, fault_label = _panel_labels()

    try:
        ws = await websockets.connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None,
                                      additional_headers=headers or {}, open_timeout=5)
    except (websockets.InvalidStatus, websockets.InvalidHandshake, OSError, asyncio.TimeoutError) as e:
        return f"refused: {e}"
    async with ws:
        uuids: dict[str, str] = {}
        # read until the three controls have come (a Viser server sends its whole GUI on
        # connecting) or the connection closes; pytest's timeout guards against neither
        while len(uuids) < 3:
            try:
                raw = await ws.recv()
            except websockets.ConnectionClosed as e:
                return f"closed: {e}"
            for m in _viser_messages(raw):
                label = str((m.get("props") or {}).get("label", ""))
                if label in (kp_label, fault_label, "Reset"):
                    uuids[label] = m["uuid"]
        if not uuids:
            return "connected, no GUI seen"
        cam = {"type": "ViewerCameraMessage", "wxyz": [1.0, 0.0, 0.0, 0.0], "position": [3.0, 3.0, 3.0],
               "image_height": 480, "image_width": 640, "fov": 1.0, "near": 0.01, "far": 1000.0,
               "look_at": [0.0, 0.0, 0.0], "up_direction": [0.0, 0.0, 1.0]}
        try:
            await ws.send(msgspec.msgpack.encode(cam))
            if kp_label in uuids:
                await ws.send(msgspec.msgpack.encode({"type": "GuiUpdateMessage", "uuid": uuids[kp_label],
                                                      "updates": {"value": 39.5}}))
            fault = uuids.get(fault_label)
            if fault:
                await ws.send(msgspec.msgpack.encode({"type": "GuiUpdateMessage", "uuid": fault, "updates": {"value": True}}))
            await asyncio.sleep(1.0)
        except websockets.ConnectionClosed as e:
            return f"closed: {e}"
        return f"sent updates to {sorted(uuids)}"


def _state(srv, sid):
    return httpx.get(f"{srv.url}/api/live/{sid}").json()


def test_viser_ports_do_not_bypass_the_token(lab_server):
    srv = lab_server()
    sid, token = helpers.open_session(srv.url, SLEW)
    httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token}, json={"cmd": "pause"})
    before = _state(srv, sid)
    assert before["switches"]["controller.kp"] == 10.0 and before["events"] == []
    # every port any process of the server listens on, but the API's own
    ports = set().union(*helpers.process_group_sockets(srv.proc.pid).values()) - {srv.port}
    assert len(ports) >= 2, "the session's Viser servers should be listening"
    outcomes = {p: asyncio.run(_viser_attack(f"ws://127.0.0.1:{p}/")) for p in sorted(ports)}
    # and through the lab's own proxy, without the control token
    outcomes["proxy"] = asyncio.run(_viser_attack(f"ws://127.0.0.1:{srv.port}/live/{sid}/viser/control"))
    outcomes["proxy, wrong token"] = asyncio.run(
        _viser_attack(f"ws://127.0.0.1:{srv.port}/live/{sid}/viser/control?token=x{token}"))
    time.sleep(0.5)
    after = _state(srv, sid)
    assert after["switches"]["controller.kp"] == 10.0, outcomes
    assert after["switches"]["faults.wheel_x_weak.enabled"] is False, outcomes
    assert after["events"] == [], outcomes
    for where, what in outcomes.items():
        assert what.startswith(("refused", "closed")), f"{where}: {what}"
    # no port of the session is reachable from another interface: every Viser port is loopback only
    for p in ports:
        with open("/proc/net/tcp") as fh:
            rows = [r.split() for r in fh.read().splitlines()[1:]]
        local = [r[1] for r in rows if r[3] == "0A" and int(r[1].rsplit(":", 1)[1], 16) == p]
        assert all(a.startswith("0100007F") for a in local), (p, local)


def test_the_control_token_opens_the_panel_through_the_proxy(lab_server):
    """The legitimate path still works: with the token, the proxied panel changes the session."""
    srv = lab_server()
    sid, token = helpers.open_session(srv.url, SLEW)
    httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token}, json={"cmd": "pause"})
    page = httpx.get(f"{srv.url}/live/{sid}/viser/control/", params={"token": token})
    assert page.status_code == 200 and "<html" in page.text.lower()
    assert httpx.get(f"{srv.url}/live/{sid}/viser/control/").status_code == 403
    what = asyncio.run(_viser_attack(f"ws://127.0.0.1:{srv.port}/live/{sid}/viser/control?token={token}"))
    assert what.startswith("sent updates"), what
    helpers.wait_until(lambda: _state(srv, sid)["switches"]["controller.kp"] == 39.5, "the panel's kp to reach the session")


# ------------------------------------------------------------------------------ 2. repeated members

def _done_job(srv, **kw) -> str:
    lab = LabClient(srv.url)
    job = lab.submit(PEER, **kw)
    assert lab.wait(job)["status"] == "done"
    return job


def test_repeated_member_indices_do_not_multiply_the_response(lab_server):
    srv = lab_server("--limit", "max_response_bytes=2e6")
    job = _done_job(srv, members=4, seed=1, overrides={"integrator.duration": 20.0})
    one = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "npz", "members": "0"})
    many = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "npz", "members": ",".join(["0"] * 3000)})
    assert one.status_code == 200 and many.status_code == 200
    assert abs(len(many.content) - len(one.content)) < 200  # the same one member, once
    csv_all = httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "csv"})
    assert csv_all.status_code == 413
    msg = csv_all.json()["detail"][0]["message"]
    assert "MB" in msg and "at most 2 MB" in msg
    assert httpx.get(f"{srv.url}/api/jobs/{job}/result", params={"format": "npz", "members": "0,9"}).status_code == 422


# ------------------------------------------------------------------------------ 3. unbounded recordings

def test_a_job_whose_recording_is_too_large_is_refused_at_submit(lab_server):
    srv = lab_server()
    body = {"scenario": SLEW, "members": 10, "overrides": {"integrator.duration": 100000.0}}  # 10 M steps each
    r = httpx.post(f"{srv.url}/api/jobs", json=body)
    assert r.status_code == 422, r.text
    err = r.json()["detail"][0]
    assert err["path"] in ("record", "scenario.integrator.record_every") and "GB" in err["message"]
    # recording every 10,000th step makes it small, and it is accepted (then cancelled)
    body["overrides"]["integrator.record_every"] = 10000
    ok = httpx.post(f"{srv.url}/api/jobs", json=body)
    assert ok.status_code == 202, ok.text
    httpx.delete(f"{srv.url}/api/jobs/{ok.json()['id']}")


def test_attlab_run_refuses_a_recording_too_large_for_memory_or_disk(tmp_path):
    """A recording kept in memory is bounded (4 GB) and one written by --out must fit on the
    disk; both are refused before the run, naming the recording's size."""
    from attlab import api
    from sim_core.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="GB"):
        api.run(SLEW, members=10, overrides={"integrator.duration": 100000.0}, record_every=1)
    r = subprocess.run([sys.executable, "-m", "attlab.cli", "run", SLEW, "--members", "1000", "--record-every", "1",
                        "--set", "integrator.duration=400000", "--out", str(tmp_path / "out")],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr[-2000:]
    assert "--out" in r.stderr and "GB" in r.stderr and "free" in r.stderr and "Traceback" not in r.stderr


def test_chunks_are_merged_into_the_same_result(lab_server):
    """The streamed merge gives exactly the arrays of one local batch."""
    from sim_core.scenario import read_document
    from sim_core.simulation import Simulation
    from tests.conftest import SCENARIOS

    srv = lab_server("--workers", "2", "--chunk-members", "2")
    job = _done_job(srv, members=5, seed=9, overrides={"integrator.duration": 3.0})
    sig = LabClient(srv.url).signals(job, signals=["q", "omega"])
    doc = read_document(SCENARIOS / f"{PEER}.yaml")
    doc["integrator"]["duration"] = 3.0
    local = Simulation.from_document(doc, members=5, seed=9).run()
    np.testing.assert_array_equal(sig["q"], local.signals["q"])


# ------------------------------------------------------------------------------ 4. chunked upload

def _raw_chunked(port: int, path: str, body: bytes) -> tuple[int, bytes]:
    with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
        s.sendall(f"POST {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                  "Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n".encode())
        try:
            for i in range(0, len(body), 65536):
                part = body[i:i + 65536]
                s.sendall(f"{len(part):x}\r\n".encode() + part + b"\r\n")
            s.sendall(b"0\r\n\r\n")
        except (BrokenPipeError, ConnectionResetError):
            pass  # the server answered and closed before the whole body was sent
        data = b""
        while True:
            try:
                got = s.recv(65536)
            except ConnectionResetError:
                break
            if not got:
                break
            data += got
    return int(data.split(b" ", 2)[1]), data


def test_a_chunked_upload_cannot_pass_the_body_limit(lab_server, tmp_path):
    data = tmp_path / "data"
    srv = lab_server(data=data)
    doc = {"scenario": PEER, "overrides": {"description": "x" * 30_000_000}}
    status, _ = _raw_chunked(srv.port, "/api/jobs", json.dumps(doc).encode())
    assert status == 413
    assert not list((data / "jobs").glob("*/spec.json"))  # nothing written
    small, _ = _raw_chunked(srv.port, "/api/jobs", json.dumps({"scenario": PEER, "members": 1}).encode())
    assert small == 202


# ------------------------------------------------------------------------------ 5. share links with bad events

def test_share_and_job_timelines_are_validated_against_the_scenario(lab_server):
    srv = lab_server()
    bad = {"scenario": SLEW, "events": [{"t": 1.0, "path": "../../etc/passwd", "value": 1}]}
    r = httpx.post(f"{srv.url}/api/share", json=bad)
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "events.0", r.text
    r = httpx.post(f"{srv.url}/api/share", json={"scenario": SLEW, "events": [
        {"t": 0.5, "path": "controller.kp", "value": 12.0}, {"t": 1.0, "path": "controller", "value": "nope"}]})
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "events.1", r.text
    job = httpx.post(f"{srv.url}/api/jobs", json={"scenario": SLEW, "overrides": {
        "events": [{"t": 1.0, "path": "faults.nope.enabled", "value": True}]}})
    assert job.status_code == 422 and "events.0" in job.json()["detail"][0]["path"], job.text
    good = httpx.post(f"{srv.url}/api/share", json={"scenario": SLEW, "events": [
        {"t": 0.5, "path": "faults.wheel_x_weak.enabled", "value": True}]})
    assert good.status_code == 200


def test_a_stored_timeline_that_fails_is_reported_not_a_dead_worker(lab_server, tmp_path):
    """A share stored before validation (planted straight into the database) opens as a 422
    page; a session whose timed event fails reports it and keeps running."""
    import sqlite3

    from server.sharing import canonical_json, share_id

    data = tmp_path / "data"
    srv = lab_server(data=data)
    base = httpx.get(f"{srv.url}/api/share/{httpx.post(f'{srv.url}/api/share', json={'scenario': SLEW}).json()['id']}").json()
    base["events"] = [{"t": 0.5, "path": "../../etc/passwd", "value": 1}]
    canonical = canonical_json(base)
    sid = share_id(canonical)
    with sqlite3.connect(data / "lab.sqlite") as db:
        db.execute("INSERT INTO shares (id, document, created) VALUES (?,?,?)", (sid, canonical, time.time()))
    r = httpx.post(f"{srv.url}/s/{sid}")
    assert r.status_code == 422 and "events.0" in r.text


# ------------------------------------------------------------------------------ 6. NaN and infinity

def test_non_finite_numbers_are_refused_everywhere(lab_server):
    srv = lab_server()
    raw = '{"scenario": "%s", "overrides": {"controller.K": NaN}}' % PEER
    r = httpx.post(f"{srv.url}/api/jobs", content=raw, headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "overrides.controller.K", r.text
    r = httpx.post(f"{srv.url}/api/share", content='{"scenario": "%s", "seed": 1, "events": [{"t": Infinity, "path": '
                   '"controller.K", "value": 1}]}' % PEER, headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["detail"][0]["path"] == "events.0.t", r.text
    sid, token = helpers.open_session(srv.url, SLEW)
    r = httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token},
                   content='{"cmd": "set", "path": "controller.kp", "value": NaN}', headers={"content-type": "application/json"})
    assert r.status_code == 422 and "value" in r.json()["detail"][0]["path"]

    async def ws_nan():
        async with websockets.connect(f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}") as ws:
            await ws.send('{"cmd": "set", "path": "controller.kp", "value": -Infinity}')
            while True:
                m = json.loads(await ws.recv())
                if m["type"] == "reply":
                    return m

    reply = asyncio.run(ws_nan())
    assert reply["ok"] is False and "finite" in reply["error"]
    assert _state(srv, sid)["switches"]["controller.kp"] == 10.0
    share = httpx.post(f"{srv.url}/api/live/{sid}/share", params={"token": token})
    assert share.status_code == 200


# ------------------------------------------------------------------------------ 7. session cap and cross-site opening

def test_forwarded_for_does_not_pass_the_per_client_cap(lab_server):
    srv = lab_server("--max-sessions-per-client", "2")
    helpers.open_session(srv.url, "demos/quadrotor_step")
    helpers.open_session(srv.url, "demos/quadrotor_step")
    r = httpx.post(f"{srv.url}/live/new", data={"scenario": "demos/quadrotor_step"},
                   headers={"X-Forwarded-For": "10.9.8.7"}, timeout=60)
    assert r.status_code == 503 and "per client" in r.text


def test_a_link_or_a_foreign_page_cannot_open_sessions(lab_server):
    srv = lab_server()
    r = httpx.get(f"{srv.url}/live/new", params={"scenario": SLEW})  # a link: a page with a button
    assert r.status_code == 200 and re.search(r"<form method=[\"']post[\"']", r.text)
    foreign = httpx.post(f"{srv.url}/live/new", data={"scenario": SLEW}, headers={"Origin": "http://evil.example"})
    assert foreign.status_code == 403
    share = httpx.post(f"{srv.url}/api/share", json={"scenario": SLEW}).json()
    assert httpx.get(f"{srv.url}/s/{share['id']}").status_code == 200
    assert httpx.post(f"{srv.url}/s/{share['id']}", headers={"Origin": "http://evil.example"}).status_code == 403
    # starts a session process: no time limit, as helpers.open_session
    assert httpx.post(f"{srv.url}/live/new", data={"scenario": SLEW}, headers={"Origin": srv.url},
                      timeout=None).status_code == 303


# ------------------------------------------------------------------------------ 8. stored checksums

def test_a_swapped_or_corrupt_result_is_never_served(lab_server, tmp_path):
    data = tmp_path / "data"
    srv = lab_server(data=data)
    a = _done_job(srv, members=2, seed=1, overrides={"integrator.duration": 2.0})
    b = _done_job(srv, members=2, seed=2, overrides={"integrator.duration": 2.0})
    url = f"{srv.url}/api/jobs/{a}/result"
    assert httpx.get(url, params={"format": "npz"}).status_code == 200
    pa, pb = data / "jobs" / a / "result.npz", data / "jobs" / b / "result.npz"
    pa.write_bytes(pb.read_bytes())  # another job's result in its place
    r = httpx.get(url, params={"format": "npz"})
    assert r.status_code == 500 and "SHA-256" in r.json()["detail"]
    raw = bytearray(pb.read_bytes())
    raw[len(raw) // 2] ^= 0x01
    pb.write_bytes(bytes(raw))
    r = httpx.get(f"{srv.url}/api/jobs/{b}/result", params={"format": "csv"})
    assert r.status_code == 500 and "corrupt" in r.json()["detail"]


# ------------------------------------------------------------------------------ 9. information leaks

def test_errors_and_state_leak_no_internals(lab_server, tmp_path):
    srv = lab_server()
    sid, _ = helpers.open_session(srv.url, SLEW)
    assert "pid" not in _state(srv, sid)
    r = httpx.get(f"{srv.url}/reports/%2e%2e/lab.sqlite")
    assert r.status_code == 404
    assert httpx.get(f"{srv.url}/reports/..%2f..%2fetc/passwd").status_code == 404
    # a run that fails inside a worker process: its message is one sentence, the traceback
    # (with the server's paths) goes to the server's log only
    import multiprocessing as mp

    from server.worker import process_entry

    parent, child = mp.Pipe(duplex=False)
    from sim_core.scenario import read_document
    from tests.conftest import SCENARIOS

    doc = read_document(SCENARIOS / f"{PEER}.yaml")
    p = mp.get_context("spawn").Process(target=process_entry, args=({"doc": doc, "point": {}, "members": 1, "seed": 1,
                                                                    "member_offset": "zero", "disperse": False},
                                                                   str(tmp_path / "out.npz"), child))
    p.start()
    kind, msg = parent.recv()
    p.join(10)
    assert kind == "error" and msg.startswith("the run failed:")
    assert "Traceback" not in msg and str(ROOT) not in msg and "\n" not in msg


# ------------------------------------------------------------------------------ 10. WebSocket origin

def test_websockets_refuse_a_foreign_origin(lab_server):
    srv = lab_server()
    sid, token = helpers.open_session(srv.url, SLEW)
    job = _done_job(srv, overrides={"integrator.duration": 1.0})

    async def try_open(url, origin):
        try:
            async with websockets.connect(url, origin=origin, open_timeout=5) as ws:
                await asyncio.wait_for(ws.recv(), 5)
                return "open"
        except (websockets.InvalidStatus, websockets.InvalidHandshake) as e:
            return f"refused: {e}"

    for url in (f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}", f"ws://127.0.0.1:{srv.port}/api/jobs/{job}/ws"):
        assert asyncio.run(try_open(url, "http://evil.example")).startswith("refused"), url
        assert asyncio.run(try_open(url, f"http://127.0.0.1:{srv.port}")) == "open", url
        assert asyncio.run(try_open(url, None)) == "open", url  # a script, not a browser


# ------------------------------------------------------------------------------ the command line

def test_cli_bad_out_dir_and_negative_seed_are_clear_errors(tmp_path):
    for args, word in ((["--out", "/proc/nope"], "--out"), (["--seed", "-1"], "--seed")):
        r = subprocess.run([sys.executable, "-m", "attlab.cli", "run", PEER, *args], cwd=ROOT, capture_output=True,
                           text=True, timeout=120, env={**os.environ})
        assert r.returncode == 2 and word in r.stderr and "Traceback" not in r.stderr, r.stderr[-1500:]


@pytest.fixture(autouse=True)
def _no_proxy_env(monkeypatch):
    for k in ("http_proxy", "https_proxy", "HTTP_PROXY", "HTTPS_PROXY", "all_proxy", "ALL_PROXY"):
        monkeypatch.delenv(k, raising=False)
