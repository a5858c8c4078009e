"""A compiled loop's inputs that change only with the switch state, packed once per state.

A live session hands its loop a segment of three or four steps thirty times a second; packing
the gains, the actuator chain, the observer's gains and the disturbance terms into the
kernel's arrays each time cost more than the steps. They derive from the components and
their switches alone, and a :class:`~sim_core.simulation.Simulation` makes a new
``switch_epoch`` whenever a switch changes (or it is reset), so a loop packs them once per
epoch. The packed arrays are kept beside the simulation (weakly: they go with it), not in
it: a loop writes no state of the simulation it runs.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable
from weakref import WeakKeyDictionary

if TYPE_CHECKING:
    from sim_core.simulation import Simulation


class PerSwitchState:
    """``build(sim)``, computed again only when ``sim.switch_epoch`` moved."""

    def __init__(self, build: Callable[["Simulation"], Any]):
        self.build = build
        self._by_sim: WeakKeyDictionary = WeakKeyDictionary()
        self.__doc__ = build.__doc__

    def __call__(self, sim: "Simulation") -> Any:
        got = self._by_sim.get(sim)
        if got is None or got[0] != sim.switch_epoch:
            got = (sim.switch_epoch, self.build(sim))
            self._by_sim[sim] = got
        return got[1]


def per_switch_state(build: Callable[["Simulation"], Any]) -> PerSwitchState:
    """Decorate a loop's packing function: its result is reused while the switches stay put."""
    return PerSwitchState(build)
