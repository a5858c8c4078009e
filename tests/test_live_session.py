"""A live session in-process: a timed event that does not apply is reported on the session,
which goes on, instead of killing its worker."""

from web.live_session import LiveSession


def test_a_failing_timed_event_is_reported_and_the_session_goes_on(scenario_doc):
    doc = scenario_doc("demos/spacecraft_slew")
    doc["events"] = [{"t": 0.05, "path": "../../etc/passwd", "value": 1},
                     {"t": 0.10, "path": "controller.kp", "value": 12.0}]
    s = LiveSession(doc, seed=None)
    s._advance(8)  # up to t = 0.08: the bad event falls due
    frame = s.frame()
    assert len(frame["errors"]) == 1 and "etc/passwd" in frame["errors"][0] and "unknown switch" in frame["errors"][0]
    assert frame["playing"] is False and s.sim.k > 0
    s._advance(10)  # the session goes on and the next event applies
    assert s.sim.switches()["controller.kp"] == 12.0
    assert [p for _, p, _ in s.sim.events] == ["controller.kp"]


def test_a_frame_crosses_to_the_server_as_strict_json_text_decoded_only_when_asked(scenario_doc):
    """The session encodes each frame once (non-finite numbers as null, as strict JSON); the
    server keeps that text, relays it as it is and decodes it only when the state is asked for."""
    import json
    import multiprocessing as mp

    from server.finite_json import dumps_finite
    from web.session_manager import Session

    assert dumps_finite({"a": float("nan"), "b": [1.5, float("-inf")], "c": (2, "x")}) == '{"a":null,"b":[1.5,null],"c":[2,"x"]}'
    here, there = mp.Pipe()
    s = LiveSession(scenario_doc("demos/spacecraft_slew"), seed=None, conn=here)
    s._advance(5)
    s._send_frame(s.frame())
    msg = there.recv()
    assert set(msg) == {"type", "json", "clients"} and msg["type"] == "frame" and msg["clients"] == 0

    def strict(text):
        def refuse(c):
            raise AssertionError(f"non-finite {c} in a frame")
        return json.loads(text, parse_constant=refuse)

    sent = strict(msg["json"])
    assert sent["step"] == 5 and sent["signals"]["omega"] == s.frame()["signals"]["omega"]
    relay = Session(id="x", token="t", doc={}, seed=None, proc=None, conn=None)
    assert relay.frame is None
    relay.frame_json = msg["json"]
    assert relay.frame == sent
    s._advance(3)
    s._send_frame(s.frame())
    relay.frame_json = there.recv()["json"]
    assert relay.frame["step"] == 8  # a new frame's text is decoded anew


def test_a_command_brings_the_frame_that_answers_it_forward(scenario_doc, monkeypatch):
    """A session waits for its next frame on its command pipe: a command wakes it, and the
    frame that shows the command's effect goes out then, not at the frame schedule. The
    schedule here is one frame a day, so after the first frame only the command can have
    brought one. The waits block without a time limit: the suite's hang guard
    (pyproject.toml's pytest ``timeout``) fails the test if nothing ever comes."""
    import multiprocessing as mp
    import threading

    from web import live_session

    monkeypatch.setattr(live_session, "FRAME_HZ", 1.0 / 86400.0)
    here, there = mp.Pipe()
    s = LiveSession(scenario_doc("demos/spacecraft_slew"), seed=None, conn=here)
    s.start_viser("k" * 32)  # its two views, on loopback
    loop = threading.Thread(target=s.serve_forever, daemon=True)
    loop.start()
    try:
        first = there.recv()
        assert first["type"] == "frame" and '"playing":true' in first["json"]
        there.send({"cmd": "pause", "id": 1})
        got = []
        while not any(m["type"] == "frame" for m in got):
            got.append(there.recv())
        assert got[0]["type"] == "reply" and got[0]["id"] == 1 and got[0]["ok"]
        frame = next(m for m in got if m["type"] == "frame")
        assert '"playing":false' in frame["json"]
    finally:
        there.send({"cmd": "shutdown"})
        loop.join()
        for srv in s.servers:
            srv.stop()
    assert not loop.is_alive()


def test_session_processes_run_nicer_than_the_server(scenario_doc):
    """A live session's process runs SESSION_NICENESS nicer than the process that started it
    (the lab server, which relays every session's frames and commands)."""
    import os

    from web.live_session import SESSION_NICENESS
    from web.session_manager import SessionManager

    manager = SessionManager(max_sessions=1)
    try:
        s = manager.create(scenario_doc("demos/spacecraft_slew"), seed=0)
        mine = os.getpriority(os.PRIO_PROCESS, 0)
        assert os.getpriority(os.PRIO_PROCESS, s.proc.pid) == min(19, mine + SESSION_NICENESS)
    finally:
        manager.shutdown()
