"""The actuator chain from a controller's command to the plant input.

::

    c   = A u_cmd                      allocation to the actuator channels
    c_s = sat(c)                       per-channel saturation (seed-000 §2.5)
    τ̇   = (c_s - τ) / T_n              first-order lag (seed-000 eq. 18), τ = c_s if T_n = 0
    τ_f = F(τ, t)                      faults (loss of effectiveness, stuck, outage, bias)
    u_p = D τ_f                        distribution to the plant input

``A`` defaults to the plant's own (pseudo-inverse of the wheel axes, of the rotor mixer) or
to the pseudo-inverse or transpose of ``D`` when asked; ``D`` defaults to identity. The
lag state ``τ`` is integrated with the plant.
"""

from __future__ import annotations

from typing import Literal, Optional, Union

import numpy as np
from pydantic import BaseModel, Field

from sim_core.actuators.faults import FaultSet
from sim_core.actuators.thrusters import SquareCantedThrusters
from sim_core.math import saturate
from sim_core.math.compiled import kernel
from sim_core.math.functions import clip_scalar, matvec
from sim_core.types import Matrix, NonNegFloat, PosFloat


@kernel
def channels_into(u, A, lim, out):
    """One member's channel demand ``sat(A u)`` into ``out`` (:meth:`ActuatorChain.channels`;
    ``A`` with no rows: identity, ``lim`` empty: no saturation)."""
    for i in range(out.shape[0]):
        if A.shape[0] > 0:
            c = 0.0
            for j in range(u.shape[0]):
                c += A[i, j] * u[j]
        else:
            c = u[i]
        out[i] = clip_scalar(c, lim[i]) if lim.shape[0] > 0 else c


@kernel
def to_plant_into(tau, D, out):
    """One member's plant input ``D τ_f`` into ``out`` (:meth:`ActuatorChain.to_plant`; ``D``
    with no rows: identity)."""
    for i in range(out.shape[0]):
        if D.shape[0] > 0:
            s = 0.0
            for j in range(tau.shape[0]):
                s += D[i, j] * tau[j]
            out[i] = s
        else:
            out[i] = tau[i]


class ActuatorParams(BaseModel):
    model_config = {"extra": "forbid"}

    allocation: Union[Literal["default", "pinv", "transpose"], Matrix] = Field(
        default="default",
        description="command → channels: a matrix, 'pinv' or 'transpose' of distribution, or the plant's default",
    )
    distribution: Optional[Matrix] = Field(default=None, description="channels → plant input (default identity)")
    thrusters: Optional[SquareCantedThrusters] = Field(
        default=None, description="a thruster cluster whose geometry gives the distribution (instead of distribution)")
    saturation: Optional[Union[PosFloat, list[PosFloat]]] = Field(
        default=None, description="per-channel magnitude limit (scalar or one per channel)"
    )
    lag_time_constant: NonNegFloat = Field(default=0.0, description="first-order lag T_n, s (0 = none)")


class ActuatorChain:
    def __init__(self, params: ActuatorParams, plant, faults: FaultSet, command_size: int):
        if params.thrusters is not None and params.distribution is not None:
            raise ValueError("actuators: give thrusters or distribution, not both")
        D = None if params.distribution is None else np.asarray(params.distribution, dtype=float)
        if params.thrusters is not None:
            D = params.thrusters.matrix()
        if isinstance(params.allocation, str):
            if params.allocation == "default":
                A = plant.default_allocation() if D is None else np.linalg.pinv(D)
            elif D is None:
                raise ValueError(f"actuators.allocation: '{params.allocation}' needs actuators.distribution")
            else:
                A = np.linalg.pinv(D) if params.allocation == "pinv" else D.T
        else:
            A = np.asarray(params.allocation, dtype=float)
        self.A, self.D = A, D
        plant_in = plant.input_shape[-1]
        n_ch = A.shape[0] if A is not None else (D.shape[1] if D is not None else command_size)
        if A is not None and A.shape[1] != command_size:
            raise ValueError(f"actuators.allocation: expected {command_size} columns (the command size), got {A.shape[1]}")
        if D is not None and (D.shape[0] != plant_in or D.shape[1] != n_ch):
            raise ValueError(f"actuators.distribution: expected shape ({plant_in}, {n_ch}), got {D.shape}")
        if D is None and n_ch != plant_in:
            raise ValueError(
                f"actuators: {n_ch} channels but the plant takes {plant_in} inputs; give actuators.distribution"
            )
        self.channel_shape = plant.input_shape[:-1] + (n_ch,)
        sat = params.saturation
        if isinstance(sat, list) and len(sat) != n_ch:
            raise ValueError(f"actuators.saturation: expected 1 or {n_ch} limits, got {len(sat)}")
        self.limit = None if sat is None else np.asarray(sat, dtype=float)
        self.T = float(params.lag_time_constant)
        self.faults = faults

    def state_shapes(self) -> dict[str, tuple[int, ...]]:
        return {"actuator_lag": self.channel_shape} if self.T > 0 else {}

    def channels(self, u_cmd: np.ndarray) -> np.ndarray:
        """Allocated and saturated channel demand."""
        c = u_cmd if self.A is None else matvec(self.A, u_cmd)
        return saturate(c, self.limit)

    def output(self, t: float, demand: np.ndarray, lag: np.ndarray | None) -> np.ndarray:
        """Delivered channel values after lag and faults."""
        return self.faults.apply(t, lag if self.T > 0 else demand)

    def lag_derivative(self, demand: np.ndarray, lag: np.ndarray) -> np.ndarray:
        return (demand - lag) / self.T

    def to_plant(self, delivered: np.ndarray) -> np.ndarray:
        return delivered if self.D is None else matvec(self.D, delivered)
