"""Disturbance time functions: a sum of structured terms, each a vector over the plant's
disturbance axes (3 torque axes, or force + torque for the relative-pose plant)::

    constant:  a
    sinusoid:  a ⊙ sin(ω t + φ)               (ω in rad/s, per axis or scalar)
    step:      a for t >= t0 (and t < t1 when given)
    ramp:      a (t - t0) for t >= t0

e.g. seed-000 §6.1, ``d = 0.01 [sin t, cos t, sin 2t]`` is three sinusoid terms or one with
``frequency: [1, 1, 2]`` and ``phase: [0, 1.5708, 0]``. Nothing here evaluates user text.
Each term kind is a registered :class:`DisturbanceTerm`, so other packages may add kinds.
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal, Optional, Sequence, Union

import numpy as np
from pydantic import BaseModel, Field, create_model

from sim_core.math.compiled import gufunc, kernel
from sim_core.registry import ComponentParams, components, register
from sim_core.types import FiniteFloat, NonNegFloat

Vec = list[FiniteFloat]


class DisturbanceTerm:
    """The disturbance-term contract: one term of ``d(t)``, evaluated for every member at once.

    Built from the term's parameters of every member (``params``, same kind) and the number of
    disturbance axes ``size`` (3 torque axes in N m; 6 for the relative-pose plant: force in N,
    then torque in N m, follower axes). ``__call__(t)`` returns ``(B, size)``. ``components``
    says how many axes a term's parameters give, so a mismatch is an error naming the term."""

    Params: ClassVar[type[BaseModel]]
    kind: ClassVar[str]
    description: ClassVar[str] = ""

    def __init__(self, params: Sequence[BaseModel], size: int):
        self.B, self.size = len(params), size

    @staticmethod
    def components(params: BaseModel) -> int:
        raise NotImplementedError

    def per_member(self, params: Sequence[BaseModel], name: str) -> np.ndarray:
        """Field ``name`` of every member's term, broadcast to ``(B, size)``."""
        return np.asarray([np.broadcast_to(np.asarray(getattr(p, name), float), (self.size,)) for p in params])

    def __call__(self, t: float) -> np.ndarray:
        raise NotImplementedError


class ConstantParams(ComponentParams):
    kind: Literal["constant"] = "constant"
    value: Vec


@register("disturbance")
class Constant(DisturbanceTerm):
    """``a``."""

    Params = ConstantParams

    def __init__(self, params, size):
        super().__init__(params, size)
        self.value = self.per_member(params, "value")

    @staticmethod
    def components(p):
        return len(p.value)

    def __call__(self, t):
        return self.value


@kernel
def sinusoid_into(a, w, phi, t, out):
    """One member's ``a ⊙ sin(ω t + φ)`` into ``out``."""
    for i in range(out.shape[0]):
        out[i] = a[i] * np.sin(w[i] * t + phi[i])


@gufunc("(n),(n),(n),()->(n)")
def _sinusoid(a, w, phi, t, out):
    sinusoid_into(a, w, phi, t, out)


class SinusoidParams(ComponentParams):
    kind: Literal["sinusoid"] = "sinusoid"
    amplitude: Vec
    frequency: Union[FiniteFloat, Vec] = Field(default=1.0, description="angular frequency, rad/s")
    phase: Union[FiniteFloat, Vec] = Field(default=0.0, description="phase, rad")


@register("disturbance")
class Sinusoid(DisturbanceTerm):
    """``a ⊙ sin(ω t + φ)``."""

    Params = SinusoidParams

    def __init__(self, params, size):
        super().__init__(params, size)
        self.a, self.w, self.phi = (self.per_member(params, n) for n in ("amplitude", "frequency", "phase"))

    @staticmethod
    def components(p):
        return len(p.amplitude)

    def __call__(self, t):
        return _sinusoid(self.a, self.w, self.phi, float(t))


class StepParams(ComponentParams):
    kind: Literal["step"] = "step"
    value: Vec
    time: NonNegFloat = 0.0
    until: Optional[NonNegFloat] = None


@register("disturbance")
class Step(DisturbanceTerm):
    """``a`` for ``t0 <= t < t1`` (``t1`` = ∞ unless ``until`` is given)."""

    Params = StepParams

    def __init__(self, params, size):
        super().__init__(params, size)
        self.value = self.per_member(params, "value")
        self.t0 = params[0].time
        self.t1 = np.inf if params[0].until is None else params[0].until

    @staticmethod
    def components(p):
        return len(p.value)

    def __call__(self, t):
        return self.value if self.t0 <= t < self.t1 else np.zeros_like(self.value)


class RampParams(ComponentParams):
    kind: Literal["ramp"] = "ramp"
    slope: Vec
    start: NonNegFloat = 0.0


@register("disturbance")
class Ramp(DisturbanceTerm):
    """``a (t - t0)`` for ``t >= t0``."""

    Params = RampParams

    def __init__(self, params, size):
        super().__init__(params, size)
        self.slope = self.per_member(params, "slope")
        self.t0 = params[0].start

    @staticmethod
    def components(p):
        return len(p.slope)

    def __call__(self, t):
        return self.slope * (t - self.t0) if t >= self.t0 else np.zeros_like(self.slope)


def disturbance_model() -> type[BaseModel]:
    """The ``disturbance`` block's model over every registered term kind (built once the
    registry is complete, plugins included)."""
    models = [cls.Params for cls in components("disturbance").values()]
    term: Any = models[0] if len(models) == 1 else Annotated[Union[tuple(models)], Field(discriminator="kind")]
    return create_model("DisturbanceParams", __config__={"extra": "forbid"}, enabled=(bool, True),
                        terms=(list[term], []))


class Disturbance:
    """``d(t)`` for every member: ``(B, n)``, the sum of the terms; members may differ in
    their term values."""

    def __init__(self, members: list[BaseModel], size: int):
        self.size = size
        self.enabled = members[0].enabled
        self.terms: list[DisturbanceTerm] = []
        cls_of = components("disturbance")
        for k, term in enumerate(members[0].terms):
            cls = cls_of[term.kind]
            if cls.components(term) != size:
                raise ValueError(f"disturbance.terms.{k}: expected {size} components, got {cls.components(term)}")
            self.terms.append(cls([m.terms[k] for m in members], size))
        self.B = len(members)

    def switch_table(self) -> list:
        """``disturbance.enabled``."""
        from sim_core.switches import switch

        return [switch("disturbance.enabled", "bool", "Noise and disturbance", "disturbance", lambda: self.enabled,
                       lambda v: setattr(self, "enabled", bool(v)))]

    def __call__(self, t: float) -> np.ndarray:
        out = np.zeros((self.B, self.size))
        if not self.enabled:
            return out
        for term in self.terms:
            out = out + term(t)
        return out

    def kernel_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The terms for a compiled loop (:func:`disturbance_into`): kind codes
        ``(terms,)``, parameters ``(B, terms, 3, size)`` (value, amplitude or slope; frequency;
        phase), members first so that a loop cuts them with its other per-member inputs, and
        times ``(terms, 2)`` (start, end); none while switched off. None when a term has no
        kernel (a kind a plugin added)."""
        terms = self.terms if self.enabled else []
        if any(type(term) not in _TERM_CODES for term in terms):
            return None
        kinds = np.array([_TERM_CODES[type(term)] for term in terms], dtype=np.int64)
        par = np.zeros((self.B, len(terms), 3, self.size))
        times = np.zeros((len(terms), 2))
        for i, term in enumerate(terms):
            if isinstance(term, Sinusoid):
                par[:, i, 0], par[:, i, 1], par[:, i, 2] = term.a, term.w, term.phi
            elif isinstance(term, Ramp):
                par[:, i, 0], times[i] = term.slope, (term.t0, np.inf)
            elif isinstance(term, Step):
                par[:, i, 0], times[i] = term.value, (term.t0, term.t1)
            else:
                par[:, i, 0] = term.value
        return kinds, par, times


#: term classes with a kernel in :func:`disturbance_into`, by its code
_TERM_CODES: dict[type, int] = {Constant: 0, Sinusoid: 1, Step: 2, Ramp: 3}


@kernel
def disturbance_into(kind, par, times, t, out, v):
    """One member's ``d(t) = 0 + Σ terms`` into ``out``, term by term as
    :meth:`Disturbance.__call__` adds them (``kind``, ``times`` and the member's row ``par``
    (terms, 3, size) of :meth:`Disturbance.kernel_terms`; ``v``: scratch of ``out``'s size)."""
    n = out.shape[0]
    for i in range(n):
        out[i] = 0.0
    for k in range(kind.shape[0]):
        if kind[k] == 1:
            sinusoid_into(par[k, 0], par[k, 1], par[k, 2], t, v)
        elif kind[k] == 2:
            on = times[k, 0] <= t < times[k, 1]
            for i in range(n):
                v[i] = par[k, 0, i] if on else 0.0
        elif kind[k] == 3:
            for i in range(n):
                v[i] = par[k, 0, i] * (t - times[k, 0]) if t >= times[k, 0] else 0.0
        else:
            for i in range(n):
                v[i] = par[k, 0, i]
        for i in range(n):
            out[i] = out[i] + v[i]
