"""The compiled closed loops, one module per plant family.

Each module integrates whole segments of a :class:`~sim_core.simulation.Simulation` in
machine code, with the same per-member kernels the Python-stepped loop calls through their
generalized ufuncs, and provides:

- ``PLANT``: the plant kind it integrates;
- ``not_covered(sim) -> str | None``: why ``sim`` in its current switch state is outside
  what it compiles (None: it runs it);
- ``advance(sim, n, record) -> Segment``: run ``n`` steps from ``sim``'s state (which it
  reads and never writes) and return a :class:`Segment`: the new state, the held command,
  the members that diverged, and with ``record`` the recording steps and their stage-1
  signals, shaped ``(B, R, ...)``, in the form :meth:`Simulation.signals_now` reads; the
  Simulation applies it;
- ``warm()``: compile (or load) its kernels with the one signature the lab calls, under
  the kernel cache's lock (:mod:`sim_core.kernel_cache`).

:mod:`sim_core.compiled_loop` dispatches to them.
"""

from dataclasses import dataclass, field  # noqa: E402

import numpy as np  # noqa: E402


@dataclass
class Segment:
    """What a compiled loop returns for ``n`` steps."""

    n: int
    #: the state after the segment, ``(B, n_x)``: a new array (callers may hold views of the old)
    x: np.ndarray
    #: which members are frozen after it (diverged, now or before)
    frozen: np.ndarray
    #: the held values that carry over to the next step, e.g. ``{"u_cmd": (B, 3)}``
    held: dict[str, np.ndarray] = field(default_factory=dict)
    #: members that diverged in the segment: (member, state column, time)
    diverged: list[tuple[int, int, float]] = field(default_factory=list)
    #: recording steps and their stage-1 signals (None: nothing recorded)
    steps: np.ndarray | None = None
    aux: dict | None = None
    #: sensor sample counters after it (the period a held noise draw belongs to), by sensor
    counters: dict[str, int] = field(default_factory=dict)
