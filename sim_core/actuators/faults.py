"""Actuator faults, each with an onset time and switchable at run time.

On the delivered channel values ``τ`` (seed-002 eq. 23, seed-004 §2)::

    loss_of_effectiveness:  τ_f = e τ                 (0 <= e <= 1 per channel)
    bias:                   τ_f = τ + b
    stuck:                  τ_f = τ_stuck             (held whatever the command)
    outage:                 τ_f = 0                   (stuck at zero)

A fault is active while ``enabled`` and ``onset <= t < end``, with t the time at the start
of the integration step (faults act at step boundaries, as live switches do). Several faults compose:
effectiveness multiplies, biases add, and a stuck fault overrides both. The controller
never sees any of it. One member's faults are one kernel (:func:`faults_into`), which
:meth:`FaultSet.apply` calls through a generalized ufunc and the compiled loops call directly.
"""

from __future__ import annotations

from typing import Literal, Optional, Sequence, Union

import numpy as np
from pydantic import BaseModel, Field

from sim_core.math.compiled import gufunc, kernel
from sim_core.types import FiniteFloat, NonNegFloat

#: fault kinds by the code :func:`faults_into` dispatches on
KINDS: dict[str, int] = {"loss_of_effectiveness": 0, "bias": 1, "stuck": 2, "outage": 3}


@kernel
def faults_into(tau, kind, on, mask, value, out):
    """One member's delivered channels ``τ_f = F(τ)`` into ``out``: the faults ``k`` with
    ``on[k]``, in order, each on the channels where ``mask[k]`` is 1 (``kind``: codes of
    :data:`KINDS`; ``mask``, ``value``: ``(faults, channels)``): effectiveness multiplies,
    biases add, then stuck values (outage: zero) override both."""
    n = out.shape[0]
    for i in range(n):
        out[i] = tau[i]
    for k in range(kind.shape[0]):
        if on[k] == 0.0 or kind[k] >= 2.0:
            continue
        for i in range(n):
            if mask[k, i] != 0.0:
                out[i] = out[i] * value[k, i] if kind[k] == 0.0 else out[i] + value[k, i]
    for k in range(kind.shape[0]):
        if on[k] == 0.0 or kind[k] < 2.0:
            continue
        for i in range(n):
            if mask[k, i] != 0.0:
                out[i] = 0.0 if kind[k] == 3.0 else value[k, i]


@gufunc("(n),(f),(f),(f,n),(f,n)->(n)")
def _faults(tau, kind, on, mask, value, out):
    faults_into(tau, kind, on, mask, value, out)


class FaultParams(BaseModel):
    model_config = {"extra": "forbid"}

    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", description="switch name: faults.<name>.enabled")
    kind: Literal["loss_of_effectiveness", "stuck", "outage", "bias"]
    channels: Optional[list[int]] = Field(default=None, description="affected channel indices (default all)")
    agent: Optional[int] = Field(default=None, description="formation agent index (default all)")
    value: Union[FiniteFloat, list[FiniteFloat]] = Field(
        default=0.0, description="effectiveness e, stuck value or bias (scalar or one per listed channel)"
    )
    onset: NonNegFloat = 0.0
    end: Optional[NonNegFloat] = None
    enabled: bool = True


class FaultSet:
    def __init__(self, members: Sequence[Sequence[FaultParams]], channel_shape: tuple[int, ...]):
        self.shape = channel_shape
        base = members[0]
        self.names = [f.name for f in base]
        if len(set(self.names)) != len(self.names):
            raise ValueError("faults: names must be unique")
        B = len(members)
        self.kind, self.mask, self.value, self.onset, self.end, self.enabled = [], [], [], [], [], []
        n_ch = channel_shape[-1]
        for k, f in enumerate(base):
            mask = np.zeros(channel_shape, dtype=bool)
            ch = list(range(n_ch)) if f.channels is None else f.channels
            for c in ch:
                if not 0 <= c < n_ch:
                    raise ValueError(f"faults.{k}.channels: channel {c} not in [0, {n_ch - 1}]")
            if f.agent is not None:
                if len(channel_shape) < 2 or not 0 <= f.agent < channel_shape[0]:
                    raise ValueError(f"faults.{k}.agent: no agent {f.agent} for this plant")
                mask[f.agent, ch] = True
            else:
                mask[..., ch] = True
            vals = np.zeros((B,) + channel_shape)
            for b in range(B):
                v = np.asarray(members[b][k].value, dtype=float)
                if v.ndim == 1 and len(v) != len(ch):
                    raise ValueError(f"faults.{k}.value: expected 1 or {len(ch)} values, got {len(v)}")
                full = np.zeros(n_ch)
                full[ch] = v
                vals[b] = full
            self.kind.append(f.kind)
            self.mask.append(mask)
            self.value.append(vals)
            self.onset.append(f.onset)
            self.end.append(np.inf if f.end is None else f.end)
            self.enabled.append(f.enabled)

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no fault named {name!r}; known: {self.names}") from None

    def set_enabled(self, name: str, on: bool) -> None:
        self.enabled[self.index(name)] = bool(on)

    def set_value(self, name: str, value) -> None:
        k = self.index(name)
        v = np.broadcast_to(np.asarray(value, dtype=float), (self.shape[-1],)) if np.ndim(value) <= 1 else value
        self.value[k] = np.where(self.mask[k], v, 0.0) * np.ones_like(self.value[k])

    def switch_table(self) -> list:
        """Per fault: ``faults.<name>.enabled``, ``.value`` (the faulty channels' values of
        member 0; a loss of effectiveness between 0 and 1) and ``.onset`` (settable, not listed)."""
        from sim_core.switches import finite, switch

        out = []
        for i, n in enumerate(self.names):
            p, kind = f"faults.{n}", self.kind[i]
            out.append(switch(p + ".enabled", "bool", "Faults", f"{n} ({kind})", lambda i=i: self.enabled[i],
                              lambda v, n=n: self.set_enabled(n, bool(v))))
            if kind != "outage":
                lo, hi = (0.0, 1.0) if kind == "loss_of_effectiveness" else (-2.0, 2.0)
                out.append(switch(p + ".value", "vector", "Faults", f"{n} value",
                                  lambda i=i: self.value[i][0][self.mask[i]].tolist(),
                                  lambda v, n=n: self.set_value(n, v), low=lo, high=hi))
            else:
                out.append(switch(p + ".value", "vector", "Faults", f"{n} value",
                                  lambda i=i: self.value[i][0][self.mask[i]].tolist(),
                                  lambda v, n=n: self.set_value(n, v)))
            out.append(switch(p + ".onset", "number", "Faults", f"{n} onset (s)", lambda i=i: self.onset[i],
                              lambda v, i=i: self.onset.__setitem__(i, finite(v)), listed=False))
        return out

    def active(self, t: float) -> list[int]:
        return [k for k in range(len(self.names)) if self.enabled[k] and self.onset[k] <= t < self.end[k]]

    def apply(self, t: float, tau: np.ndarray) -> np.ndarray:
        """The delivered channels ``τ_f`` of every member under the faults active at ``t``."""
        act = self.active(t)
        if not act:
            return tau
        kind = np.array([KINDS[self.kind[k]] for k in act], dtype=float)
        mask = np.stack([self.mask[k] for k in act], axis=-2).astype(float)   # (..., faults, channels)
        value = np.stack([self.value[k] for k in act], axis=-2)
        return _faults(tau, kind, np.ones(len(act)), mask, value)

    def kernel_arrays(self, B: int) -> tuple[np.ndarray, ...]:
        """Every fault for a compiled loop (:func:`faults_into`), whatever its state:
        kind codes, enabled flags, onsets and ends ``(faults,)``, masks ``(faults, channels)``
        and values ``(B, faults, channels)``, the channels flattened (a formation's agents
        one after the other)."""
        F, n = len(self.names), int(np.prod(self.shape))
        kind = np.array([KINDS[k] for k in self.kind], dtype=float)
        enabled = np.array(self.enabled, dtype=float)
        onset, end = np.array(self.onset, dtype=float), np.array(self.end, dtype=float)
        mask = np.array(self.mask, dtype=float).reshape(F, n)
        value = np.ascontiguousarray(np.stack(self.value, axis=1).reshape(B, F, n)) if F else np.zeros((B, 0, n))
        return kind, enabled, onset, end, mask, value
