"""What a worker process (or a Dask worker) runs: one chunk of a job, i.e. members
``member_offset .. member_offset + members - 1`` of one sweep point, returned as NPZ bytes.

A chunk's numbers depend only on (document, sweep point, seed, member indices), never on how
the job was split, because each member draws from its own seeded streams. Any error in the
scenario becomes an error message, not a crash."""

from __future__ import annotations

import io
import json
import sys
import traceback
from typing import Any, Callable

import numpy as np

from sim_core.scenario import ScenarioError, apply_overrides
from sim_core.simulation import Simulation

#: how much nicer than the lab server a local worker process runs: batch chunks take the CPU
#: that the server and the live sessions (``web.live_session.SESSION_NICENESS``, less nice)
#: leave, so a Monte Carlo job never stalls a classroom's frames
JOB_NICENESS = 10


def default_record(sim: Simulation) -> list[str]:
    names = list(sim.plant.state_shapes())
    names += list(sim.plant.control_signals(np.zeros((1,) + sim.plant.input_shape)))
    names += ["actuator_output"]
    if "q" in names:
        names += ["attitude_error_angle"]
    return list(dict.fromkeys(names))


def run_chunk(spec: dict[str, Any], progress: Callable[[float], None] | None = None) -> bytes:
    """One chunk, run through the public API (:func:`attlab.api.run_document`)."""
    from attlab import api

    doc = apply_overrides(spec["doc"], spec["point"]) if spec["point"] else spec["doc"]
    document = api.scenario_document(doc)
    record = (spec.get("record") or document.scenario.record
              or default_record(Simulation.from_document(doc, members=1, seed=spec["seed"])))
    if record != document.scenario.record:
        document = api.scenario_document(doc, record=record)
    res = api.run_document(document, members=spec["members"], seed=spec["seed"], progress=progress,
                           member_offset=spec["member_offset"], disperse=spec["disperse"],
                           record_every=spec.get("record_every")).raw
    buf = io.BytesIO()
    arrays = {"t": res.t}
    arrays.update({f"signal__{k}": v for k, v in res.signals.items()})
    arrays.update({f"metric__{k}": v for k, v in res.metrics.items()})
    meta = {"members": [m.__dict__ for m in res.members], "events": [list(e) for e in res.events],
            "scenario": res.scenario, "steps": res.steps, "wall_time": res.wall_time,
            "compiled": res.info.get("compiled"), "not_compiled": res.info.get("not_compiled")}
    arrays["meta"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    np.savez(buf, **arrays)
    return buf.getvalue()


def process_entry(spec: dict[str, Any], out_path: str, conn) -> None:
    """Entry point of a local worker process: progress and the outcome go through ``conn``,
    the result bytes to ``out_path`` (written whole, then renamed)."""
    import os

    os.nice(JOB_NICENESS)
    last = [0.0]

    def progress(f: float) -> None:
        if f - last[0] >= 0.01 or f >= 1.0:
            last[0] = f
            conn.send(("progress", f))

    try:
        data = run_chunk(spec, progress)
        tmp = out_path + ".tmp"
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, out_path)
        conn.send(("done", None))
    except ScenarioError as e:
        conn.send(("error", str(e)))
    except Exception as e:  # a bad scenario must fail its job, not the worker pool
        # the client gets one sentence; the traceback (with the server's paths) goes to the log
        traceback.print_exc(file=sys.stderr)
        conn.send(("error", f"the run failed: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}".rstrip(": ")))
    finally:
        conn.close()
