"""Live sessions without a browser: the WebSocket API, the session cap, idle reaping, and
a session whose worker dies (clients are told; it restarts from its event timeline)."""

import asyncio
import json
import os
import signal

import httpx
import pytest
import websockets

from tests import helpers
from tests.helpers import LabServer


@pytest.fixture
def server(tmp_path):
    servers = []

    def start(*args):
        s = LabServer(tmp_path / f"d{len(servers)}", "--workers", "1", *args).start()
        servers.append(s)
        return s

    yield start
    for s in servers:
        s.stop()


def open_session(srv, scenario="demos/quadrotor_step"):
    return helpers.open_session(srv.url, scenario)


def test_websocket_api_drives_a_session(server):
    srv = server()
    sid, token = open_session(srv, "demos/spacecraft_slew")

    async def drive():
        url = f"ws://127.0.0.1:{srv.port}/ws/live/{sid}"
        async with websockets.connect(url + f"?token={token}") as ws, websockets.connect(url) as viewer:
            async def reply(cmd):
                await ws.send(json.dumps(cmd))
                while True:
                    m = json.loads(await ws.recv())
                    if m["type"] == "reply":
                        return m

            frame = json.loads(await ws.recv())
            assert frame["type"] == "frame" and "q" in frame["signals"]
            assert (await reply({"cmd": "pause"}))["ok"]
            t0 = (await reply({"cmd": "step", "n": 50}))["t"]
            r = await reply({"cmd": "set", "path": "controller.kp", "value": 20.0})
            assert r["ok"]
            bad = await reply({"cmd": "set", "path": "faults.nope.enabled", "value": True})
            assert not bad["ok"] and "no fault named 'nope'" in bad["error"]
            bad = await reply({"cmd": "warp"})
            assert not bad["ok"] and "unknown command" in bad["error"]
            bad = await reply({"cmd": "speed", "value": 1e6})
            assert not bad["ok"] and "0.1 to 100" in bad["error"]
            await viewer.send(json.dumps({"cmd": "reset"}))
            while True:
                m = json.loads(await viewer.recv())
                if m["type"] == "reply":
                    break
            assert not m["ok"] and "read-only" in m["error"]
            return t0

    t0 = asyncio.run(drive())
    st = httpx.get(f"{srv.url}/api/live/{sid}").json()
    assert st["t"] == pytest.approx(t0) and st["playing"] is False
    assert [(e["path"], e["value"]) for e in st["events"]] == [("controller.kp", 20.0)]
    assert st["switches"]["controller.kp"] == 20.0


def test_lab_full_and_idle_reaping(server):
    srv = server("--max-sessions", "2", "--idle-timeout", "3")
    a, _ = open_session(srv)
    b, _ = open_session(srv)
    r = httpx.post(f"{srv.url}/live/new", data={"scenario": "demos/quadrotor_step"})
    assert r.status_code == 503 and "The lab is full" in r.text
    helpers.wait_until(lambda: not httpx.get(f"{srv.url}/api/live/{a}").json()["alive"], "the idle session to be reaped",
                       poll=0.5)
    st = httpx.get(f"{srv.url}/api/live/{a}").json()
    assert not st["alive"] and "idle" in st["ended"]
    c, _ = open_session(srv)  # room again
    assert httpx.get(f"{srv.url}/api/live/{c}").json()["alive"]


def test_dead_session_is_reported_and_restarts_from_its_timeline(server):
    srv = server()
    sid, token = open_session(srv)
    httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token}, json={"cmd": "pause"})
    httpx.post(f"{srv.url}/api/live/{sid}/command", params={"token": token},
               json={"cmd": "set", "path": "faults.rotor1_weak.enabled", "value": True})
    pid = helpers.session_pid(srv)

    async def watch():
        async with websockets.connect(f"ws://127.0.0.1:{srv.port}/ws/live/{sid}?token={token}") as ws:
            await ws.recv()
            os.kill(pid, signal.SIGKILL)
            while True:
                m = json.loads(await asyncio.wait_for(ws.recv(), 20))
                if m["type"] == "ended":
                    return m

    ended = asyncio.run(watch())
    assert "died" in ended["reason"] or "ended" in ended["reason"]
    st = httpx.get(f"{srv.url}/api/live/{sid}").json()
    assert not st["alive"]
    r = httpx.post(f"{srv.url}/api/live/{sid}/restart", params={"token": token}, timeout=60).json()
    new_sid, new_token = r["url"].split("/live/")[1].split("?token=")
    # the replay applies the event when its time comes
    st2 = helpers.wait_until(lambda: (lambda s: s if s["events"] else None)(httpx.get(f"{srv.url}/api/live/{new_sid}").json()),
                             "the replayed event", poll=0.2)
    assert st2["alive"]
    assert [e["path"] for e in st2["events"]] == ["faults.rotor1_weak.enabled"]
    assert st2["switches"]["faults.rotor1_weak.enabled"] is True


def test_per_client_session_cap(server):
    srv = server("--max-sessions-per-client", "1")
    sid, token = open_session(srv)
    r = httpx.post(f"{srv.url}/live/new", data={"scenario": "demos/quadrotor_step"})
    assert r.status_code == 503 and "at most 1 per client" in r.text
    httpx.delete(f"{srv.url}/api/live/{sid}", params={"token": token})
    open_session(srv)  # room again once the first is closed
