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
