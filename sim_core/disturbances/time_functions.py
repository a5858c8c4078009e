"""Disturbance time functions: a sum of structured terms, each a vector over the plant's
disturbance axes (3 torque axes, or force + torque for the relative-pose plant)::

    constant:  a
    sinusoid:  a ⊙ sin(ω t + φ)               (ω in rad/s, per axis or scalar)
    step:      a for t >= t0 (and t < t1 when given)
    ramp:      a (t - t0) for t >= t0

e.g. seed-000 §6.1, ``d = 0.01 [sin t, cos t, sin 2t]`` is three sinusoid terms or one with
``frequency: [1, 1, 2]`` and ``phase: [0, 1.5708, 0]``. Nothing here evaluates user text.
"""

from __future__ import annotations

from typing import Annotated, Literal, Optional, Union

import numpy as np
from pydantic import BaseModel, Field

from sim_core.types import FiniteFloat, NonNegFloat

Vec = list[FiniteFloat]


class _Term(BaseModel):
    model_config = {"extra": "forbid"}


class Constant(_Term):
    kind: Literal["constant"] = "constant"
    value: Vec


class Sinusoid(_Term):
    kind: Literal["sinusoid"] = "sinusoid"
    amplitude: Vec
    frequency: Union[FiniteFloat, Vec] = Field(default=1.0, description="angular frequency, rad/s")
    phase: Union[FiniteFloat, Vec] = Field(default=0.0, description="phase, rad")


class Step(_Term):
    kind: Literal["step"] = "step"
    value: Vec
    time: NonNegFloat = 0.0
    until: Optional[NonNegFloat] = None


class Ramp(_Term):
    kind: Literal["ramp"] = "ramp"
    slope: Vec
    start: NonNegFloat = 0.0


Term = Annotated[Union[Constant, Sinusoid, Step, Ramp], Field(discriminator="kind")]


class DisturbanceParams(BaseModel):
    model_config = {"extra": "forbid"}
    enabled: bool = True
    terms: list[Term] = []


def term_size(term: _Term) -> int:
    return len(getattr(term, "value", None) or getattr(term, "amplitude", None) or getattr(term, "slope"))


class Disturbance:
    """``d(t)`` for every member: ``(B, n)``; members may differ in their term values."""

    def __init__(self, members: list[DisturbanceParams], size: int):
        self.size = size
        self.enabled = members[0].enabled
        self.terms = []
        base = members[0].terms
        for k, term in enumerate(base):
            if term_size(term) != size:
                raise ValueError(f"disturbance.terms.{k}: expected {size} components, got {term_size(term)}")
            per = [m.terms[k] for m in members]
            arr = lambda name: np.asarray([np.broadcast_to(np.asarray(getattr(p, name), float), (size,)) for p in per])  # noqa: E731
            if term.kind == "constant":
                self.terms.append(("constant", arr("value")))
            elif term.kind == "sinusoid":
                self.terms.append(("sinusoid", arr("amplitude"), arr("frequency"), arr("phase")))
            elif term.kind == "step":
                self.terms.append(("step", arr("value"), term.time, np.inf if term.until is None else term.until))
            else:
                self.terms.append(("ramp", arr("slope"), term.start))
        self.B = len(members)

    def __call__(self, t: float) -> np.ndarray:
        out = np.zeros((self.B, self.size))
        if not self.enabled:
            return out
        for term in self.terms:
            kind = term[0]
            if kind == "constant":
                out = out + term[1]
            elif kind == "sinusoid":
                out = out + term[1] * np.sin(term[2] * t + term[3])
            elif kind == "step":
                if term[2] <= t < term[3]:
                    out = out + term[1]
            elif t >= term[2]:
                out = out + term[1] * (t - term[2])
        return out
