"""The controller contract.

A controller maps the measurement dict (``q`` or ``euler``, ``omega`` as measured or as
estimated by the active observer, and plant-specific signals) and the reference to a
command of shape ``(B, *command_shape)``: a body torque for spacecraft and quadrotors, a
per-agent torque for formations, a wrench for the relative-pose plant. Every numeric
parameter is a gain: stacked per member in ``self.gains`` and changeable between steps
(the live lab's sliders). Controllers with internal states declare ``state_shapes`` and
their ``derivative``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Sequence

import numpy as np
from pydantic import BaseModel

Array = np.ndarray


def along(x: Array, extra: int) -> Array:
    """``x`` (members first) with ``extra`` unit axes after the member axis, so that a
    per-member gain or reference broadcasts against signals with a time axis (B, R, ...)."""
    return x.reshape(x.shape[:1] + (1,) * extra + x.shape[1:]) if extra else x


@dataclass(frozen=True)
class BuildContext:
    """What a law is built with besides its parameters and plant: the scenario's reference
    and the actuator chain's nominal distribution matrix (never the faults), for laws that
    use ‖D‖."""

    reference: dict[str, Array] = field(default_factory=dict)
    distribution: Array | None = None


class Controller:
    Params: ClassVar[type[BaseModel]]
    kind: ClassVar[str]
    #: plant kinds this law is written for
    plants: ClassVar[frozenset[str]]
    description: ClassVar[str] = ""
    #: text parameters that may be switched live, with their allowed values
    options: ClassVar[dict[str, tuple[str, ...]]] = {}

    def __init__(self, params: Sequence[BaseModel], plant, context: "BuildContext | None" = None):
        self.plant = plant
        context = context or BuildContext()
        #: the nominal actuator distribution matrix, from the actuator chain (None = identity)
        self.distribution: np.ndarray | None = context.distribution
        #: the scenario's reference (same dict as passed to ``command``)
        self.reference: dict[str, Array] = context.reference
        self.gains: dict[str, Array] = {}
        for name, field in type(params[0]).model_fields.items():
            if name == "kind":
                continue
            vals = [getattr(p, name) for p in params]
            if isinstance(vals[0], bool) or not isinstance(vals[0], (int, float, list)):
                setattr(self, name, vals[0])
                continue
            self.gains[name] = np.asarray(vals, dtype=float)

    def signals(self, meas: dict[str, Array], ref: dict[str, Array], states: dict[str, Array]) -> dict[str, Array]:
        """The law's own recorded diagnostics (sliding variables, virtual rates ...); none by default."""
        return {}

    def switch_table(self, prefix: str, label: str) -> list:
        """This law's live switches under ``prefix`` (``controller`` or
        ``controller_options.<name>``): each gain (member 0's value shown; a slider from 0 to
        four times it) and each text option."""
        from sim_core.switches import switch

        out = []
        for g, v in self.gains.items():
            first = v[0]
            if first.ndim == 0:
                hi = max(1.0, abs(float(first)) * 4.0)
                spec = {"low": 0.0, "high": hi}
                kind = "number"
            else:
                spec, kind = {}, "vector"
            out.append(switch(f"{prefix}.{g}", kind, "Controller", f"{label}.{g}",
                              lambda g=g: self.gains[g][0].tolist(), lambda v, g=g: self.set_gain(g, v), **spec))
        for g, choices in self.options.items():
            out.append(switch(f"{prefix}.{g}", "choice", "Controller", f"{label}.{g}", lambda g=g: getattr(self, g),
                              lambda v, g=g: self.set_gain(g, v), choices=list(choices)))
        return out

    def set_gain(self, name: str, value) -> None:
        if name in self.options:
            if value not in self.options[name]:
                raise ValueError(f"{name} {value!r}: expected one of {list(self.options[name])}")
            setattr(self, name, value)
            return
        if name not in self.gains:
            raise KeyError(f"controller {self.kind!r} has no gain {name!r}; gains: {sorted(self.gains)}")
        g = self.gains[name]
        g[...] = np.broadcast_to(np.asarray(value, dtype=float), g.shape[1:])

    def g(self, name: str, trailing: int = 1) -> Array:
        """Gain ``name`` shaped to broadcast against ``(B, ..., trailing dims)``."""
        v = self.gains[name]
        return v.reshape(v.shape + (1,) * (trailing - (v.ndim - 1)))

    @classmethod
    def command_shape_for(cls, plant) -> tuple[int, ...]:
        """The command's per-member shape for ``plant`` (known before a law is built, so the
        actuator chain can be built first): a torque per body by default."""
        return plant.input_shape[:-1] + (3,)

    @property
    def command_shape(self) -> tuple[int, ...]:
        return type(self).command_shape_for(self.plant)

    def state_shapes(self) -> dict[str, tuple[int, ...]]:
        return {}

    def initial_state(self, meas: dict[str, Array]) -> dict[str, Array]:
        return {}

    def command(self, t: float, meas: dict[str, Array], ref: dict[str, Array], states: dict[str, Array]) -> Array:
        raise NotImplementedError

    def derivative(self, t, meas, ref, states, applied) -> dict[str, Array]:
        return {}
