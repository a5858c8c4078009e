"""Which compiled closed loop runs a scenario, and the hand-over between it and Python.

:class:`~sim_core.simulation.Simulation` asks :func:`coverage` whenever its switch state
changed (a live switch can move a run in or out of what is compiled) and hands covered
segments to :func:`advance`. Each loop is a module of :mod:`sim_core.loops`; a plant kind
may have several (e.g. the rigid spacecraft without and with wheels), tried in order: the
first that covers the run's current composition runs it. A composition none of them covers
runs the Python-stepped loop, through the same kernels, and :func:`not_covered` says why.
"""

from __future__ import annotations

from types import ModuleType
from typing import TYPE_CHECKING

from sim_core import kernel_cache
from sim_core.math.compiled import PartGufunc
from sim_core.loops import (
    Segment,
    fault_tolerant_spacecraft,
    quadrotor_attitude,
    relative_pose,
    rigid_spacecraft,
    spacecraft_formation,
    wheeled_spacecraft,
)

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

#: the compiled loops of each plant kind, in the order they are tried
LOOPS: dict[str, tuple[ModuleType, ...]] = {}
for _m in (rigid_spacecraft, wheeled_spacecraft, fault_tolerant_spacecraft, quadrotor_attitude, spacecraft_formation,
           relative_pose):
    LOOPS[_m.PLANT] = LOOPS.get(_m.PLANT, ()) + (_m,)


def coverage(sim: "Simulation") -> tuple[ModuleType | None, str | None]:
    """The first loop that covers ``sim`` in its current switch state, and why none does:
    ``(loop, None)`` or ``(None, reason)``. The reason joins its plant kind's loops' reasons,
    leaving out "plant ..." (a plant variant a loop does not integrate) when another loop
    gives a reason within its own plant variant."""
    loops = LOOPS.get(sim.plant.kind, ())
    if not loops:
        return None, f"plant {sim.plant.kind}"
    reasons = []
    for m in loops:
        why = m.not_covered(sim)
        if why is None:
            return m, None
        reasons.append(why)
    inside = [r for r in reasons if not r.startswith("plant ")]
    return None, "; ".join(dict.fromkeys(inside or reasons))


def loop_for(sim: "Simulation") -> ModuleType | None:
    """The first loop that covers ``sim`` in its current switch state (None: none does)."""
    return coverage(sim)[0]


def not_covered(sim: "Simulation") -> str | None:
    """Why ``sim`` in its current switch state cannot run compiled (None: it can; see
    :func:`coverage`)."""
    return coverage(sim)[1]


def part_name(loop: ModuleType) -> str:
    """The loop's name as a part of the kernel cache (its module's name)."""
    return loop.__name__.rsplit(".", 1)[1]


def python_path_needs(loop: ModuleType) -> bool:
    """Whether the Python-stepped path of ``loop``'s compositions calls kernels built with the
    loop's part of the kernel cache (its plant family's ufuncs), so that stepping in
    Python instead of waiting for the loop's build would wait for it all the same."""
    return bool(PartGufunc.by_part.get(part_name(loop)))


def ready(loop: ModuleType) -> ModuleType:
    """``loop`` with its kernels loadable: built and sealed in the kernel cache the first time
    any process on this machine runs it (:func:`sim_core.kernel_cache.part_ready`), with the
    batched ufuncs of its plant family (:class:`~sim_core.math.compiled.PartGufunc`)."""
    if kernel_cache.part_loaded(part_name(loop)):  # every segment asks: answered first
        return loop
    from numba.core.dispatcher import Dispatcher

    dispatchers = [v for v in vars(loop).values()
                   if isinstance(v, Dispatcher) and v.py_func.__module__ == loop.__name__]

    def warm() -> None:
        loop.warm()
        cache = kernel_cache.problem() is None  # a stale core: build in memory, write nothing
        for g in PartGufunc.by_part.get(part_name(loop), []):
            g.build(cache)

    kernel_cache.part_ready(part_name(loop), warm, dispatchers)
    return loop


def ready_part(part: str) -> None:
    """The loop named ``part`` ready (:func:`ready`)."""
    ready(next(m for ms in LOOPS.values() for m in ms if part_name(m) == part))


def advance(loop: ModuleType, sim: "Simulation", n: int, record: bool) -> Segment:
    """Run ``n`` steps of ``sim`` in ``loop`` (which covers it: :func:`coverage`); with
    ``record``, the segment carries the recording steps and their stage-1 signals. ``sim`` is
    read, never written: the caller applies it."""
    return ready(loop).advance(sim, n, record)


def metrics_in_loop(loop: ModuleType, sim: "Simulation", stream) -> bool:
    """Whether ``loop``, running ``sim``, takes every metric's samples itself (a loop module's
    optional ``metrics_in_loop``; otherwise the run feeds its recorded blocks to ``stream``)."""
    hook = getattr(loop, "metrics_in_loop", None)
    return bool(hook is not None and hook(sim, stream))


def advance_with_metrics(loop: ModuleType, sim: "Simulation", n: int, keep_every: int, stream) -> Segment:
    """Run ``n`` steps of ``sim`` in ``loop``, sampling the metrics into ``stream`` in the loop
    and keeping every ``keep_every``-th step's stage-1 signals."""
    return ready(loop).advance_with_metrics(sim, n, keep_every, stream)


def warm(plants: list[str] | None = None, first: tuple[str, ...] = ()) -> None:
    """Build (or find built) every loop of ``plants`` (default: all), each under its lock,
    the loops named in ``first`` before the others."""
    loops = [m for kind, ms in LOOPS.items() if plants is None or kind in plants for m in ms]
    for loop in sorted(loops, key=lambda m: part_name(m) not in first):
        ready(loop)
