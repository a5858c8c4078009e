"""The live switches of a simulation, as a table every component declares for itself.

A switch is a path (``controller.kp``, ``faults.wheel_x_weak.enabled``, ``graph.edge.0.1``)
with a kind, the values it takes and how to read and apply it. Each component lists its own
(:meth:`Controller.switch_table`, :meth:`FaultSet.switch_table`, the sensors', the
disturbance's, a formation plant's graph links); :meth:`Simulation.switch_table` gathers
them with the controller choice and the observer toggle. The control panel draws its widgets
from :class:`SwitchSpec` (kind, range, choices, group, label), the API lists the same specs,
and :meth:`Simulation.set_switch` applies a value through the table, so a switch path is
written down once, where its component is.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Literal, Optional

import numpy as np
from pydantic import BaseModel


class SwitchSpec(BaseModel):
    """What a switch is, for a panel or an API client."""
    path: str
    kind: Literal["choice", "bool", "number", "vector", "link"]
    group: str
    label: str
    choices: Optional[list[str]] = None
    low: Optional[float] = None
    high: Optional[float] = None
    #: listed by ``Simulation.switches()`` (False: settable but not shown, e.g. a fault's onset)
    listed: bool = True


@dataclass
class Switch:
    spec: SwitchSpec
    get: Callable[[], Any]
    set: Callable[[Any], None]


def finite(v: Any) -> float:
    """``v`` as a finite float (a switch never takes inf or nan)."""
    f = float(v)
    if not np.isfinite(f):
        raise ValueError(f"expected a finite number, got {v!r}")
    return f


def switch(path: str, kind: str, group: str, label: str, get: Callable[[], Any], set: Callable[[Any], None],
           **spec: Any) -> Switch:
    return Switch(SwitchSpec(path=path, kind=kind, group=group, label=label, **spec), get, set)


def _plain(v: Any) -> Any:
    """A switch value as JSON: numbers finite (a non-finite one as None), arrays as lists."""
    if isinstance(v, (bool, str)) or v is None:
        return v
    a = np.asarray(v, dtype=float)
    if a.ndim == 0:
        return float(a) if np.isfinite(a) else None
    return [x if np.isfinite(x) else None for x in a.ravel().tolist()]


def table_rows(sim: Any) -> list[dict]:
    """``sim``'s switch table for an API client: each :class:`SwitchSpec`'s fields and the
    switch's ``value`` now (member 0 for per-member gains), in the table's order."""
    return [dict(sw.spec.model_dump(), value=_plain(sw.get())) for sw in sim.switch_table().values()]
