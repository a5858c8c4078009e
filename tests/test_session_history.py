"""A live session's history (web.session_history): bounded whatever the run's length, the
whole run kept at a coarser spacing; CSV columns per signal component with empty cells where
a run was off; the PNG draws the view's charts."""

import csv
import io

import numpy as np
import pytest

from web import session_history
from web.live_session import LiveSession
from web.session_history import SessionHistory

CHARTS = [("error (deg)", "err", lambda s: np.degrees(s)[:, None]), ("rate", "omega", lambda s: s)]


def _sig(t: float, members: int = 1) -> dict:
    return {"q": np.tile([np.cos(t), np.sin(t), 0.0, 0.0], (members, 1)),
            "omega": np.tile([t, 2 * t, 3 * t], (members, 1)) + np.arange(members)[:, None],
            "err": np.full(members, 0.1 * t)}


def test_history_stays_bounded_and_spans_the_run(monkeypatch):
    monkeypatch.setattr(session_history, "MAX_ROWS", 100)
    h = SessionHistory(CHARTS, ("q", "omega"))
    for k in range(1000):
        h.push(0.01 * k, _sig(0.01 * k))
    assert 50 <= len(h.rows) <= 100
    t = np.array([r["t"][0] for r in h.rows])
    assert t[0] == 0.0 and t[-1] > 9.0 and np.all(np.diff(t) > 0)
    assert np.ptp(np.diff(t)) < 1e-9  # evenly spaced: every other row dropped, then every second frame kept


def test_csv_has_a_column_per_component_and_blank_cells_where_a_run_was_off():
    h = SessionHistory(CHARTS, ("q", "omega"))
    h.push(0.0, _sig(0.0))
    h.push(0.1, _sig(0.1), compare=_sig(0.2), ensemble={k: v for k, v in _sig(0.1, members=5).items()})
    h.push(0.2, _sig(0.2))
    rows = list(csv.reader(io.StringIO(h.csv())))
    head = rows[0]
    assert head[:6] == ["t", "q[0]", "q[1]", "q[2]", "q[3]", "omega[0]"]
    assert "err" in head and "compare.omega[2]" in head and "ensemble.p50.omega[1]" in head
    col = {n: i for i, n in enumerate(head)}
    assert float(rows[2][col["omega[1]"]]) == pytest.approx(0.2)
    assert float(rows[2][col["compare.omega[1]"]]) == pytest.approx(0.4)
    assert float(rows[2][col["err"]]) == pytest.approx(0.01)
    # the ensemble's median of member offsets 0..4 on omega[0] = 0.1 + 2
    assert float(rows[2][col["ensemble.p50.omega[0]"]]) == pytest.approx(2.1)
    assert float(rows[2][col["ensemble.p50.err[0]"]]) == pytest.approx(np.degrees(0.01))
    assert rows[1][col["compare.q[0]"]] == "" and rows[3][col["compare.q[0]"]] == ""
    assert len({len(r) for r in rows}) == 1


def test_png_draws_each_chart():
    from PIL import Image

    h = SessionHistory(CHARTS, ("q", "omega"))
    for k in range(50):
        h.push(0.1 * k, _sig(0.1 * k), compare=_sig(0.05 * k))
    img = Image.open(io.BytesIO(h.png("demo")))
    assert img.size == (800, 440)
    px = np.asarray(img.convert("RGB"))
    assert len(np.unique(px.reshape(-1, 3), axis=0)) > 20


def test_a_live_session_keeps_its_frames_and_a_reset_clears_them(scenario_doc):
    s = LiveSession(scenario_doc("demos/spacecraft_slew"), seed=None)
    for _ in range(5):
        s.command({"cmd": "step", "n": 10})
        s.history.push(s.sim.t, *s.signals())
    rows = list(csv.reader(io.StringIO(s.export("csv")["data"])))
    assert len(rows) == 6 and float(rows[-1][0]) == pytest.approx(s.sim.t)
    assert s.export("xlsx")["ok"] is False and "format" in s.export("xlsx")["error"]
    s.command({"cmd": "reset"})
    assert s.history.rows == []
