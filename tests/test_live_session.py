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
