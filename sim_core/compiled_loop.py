"""Which compiled closed loop runs a scenario, and the hand-over between it and Python.

:class:`~sim_core.simulation.Simulation` asks :func:`not_covered` before every segment (a
live switch can move a run in or out of what is compiled) and hands covered segments to
:func:`advance`. Each plant family's loop is a module of :mod:`sim_core.loops`; a
composition none of them covers runs the Python-stepped loop, through the same kernels,
and :func:`not_covered` says why.
"""

from __future__ import annotations

from types import ModuleType
from typing import TYPE_CHECKING

from sim_core.loops import Segment, rigid_spacecraft

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the compiled loops, by the plant kind each integrates
LOOPS: dict[str, ModuleType] = {m.PLANT: m for m in (rigid_spacecraft,)}


def loop_for(sim: "Simulation") -> ModuleType | None:
    return LOOPS.get(sim.plant.kind)


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can)."""
    loop = loop_for(sim)
    if loop is None:
        return f"plant {sim.plant.kind}"
    return loop.not_covered(sim)


def advance(sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` covered steps of ``sim``; with ``record``, the segment carries the recording
    steps and their stage-1 signals. ``sim`` is read, never written: the caller applies it."""
    return LOOPS[sim.plant.kind].advance(sim, n, record)


def metrics_in_loop(sim: "Simulation", stream) -> bool:
    """Whether the loop that runs ``sim`` takes every metric's samples itself (a loop module's
    optional ``metrics_in_loop``; otherwise the run feeds its recorded blocks to ``stream``)."""
    loop = loop_for(sim)
    hook = getattr(loop, "metrics_in_loop", None)
    return bool(hook is not None and hook(sim, stream))


def advance_with_metrics(sim: "Simulation", n: int, keep_every: int, stream) -> Segment:
    """Run ``n`` covered steps, sampling the metrics into ``stream`` in the loop and keeping
    every ``keep_every``-th step's stage-1 signals."""
    return LOOPS[sim.plant.kind].advance_with_metrics(sim, n, keep_every, stream)


def warm() -> None:
    """Compile (or load) every loop's kernels (called under the kernel cache's lock)."""
    from sim_core import streaming_metrics

    streaming_metrics.warm()
    for loop in LOOPS.values():
        loop.warm()
