"""The observer contract.

An observer has states (``state_shapes``/``initial_state``) integrated with the plant,
returns its estimates as a dict that overrides the matching measurement keys (``omega`` for a
rate observer) via ``estimate``, and their ``derivative`` given the measurement and the
actuator input the plant actually received. With no observer the controller sees the
measured rates (a rate gyro, ideal unless configured).
"""

from __future__ import annotations

from typing import ClassVar, Sequence

import numpy as np
from pydantic import BaseModel

Array = np.ndarray


class Observer:
    Params: ClassVar[type[BaseModel]]
    kind: ClassVar[str]
    plants: ClassVar[frozenset[str]]
    description: ClassVar[str] = ""
    #: reads the true disturbance as an oracle (``meas["disturbance_true"]``), documented per
    #: observer; an instance may set it from its parameters
    needs_true_disturbance: bool = False

    def __init__(self, params: Sequence[BaseModel], plant):
        self.plant = plant

    def state_shapes(self) -> dict[str, tuple[int, ...]]:
        return {}

    def initial_state(self, meas: dict[str, Array]) -> dict[str, Array]:
        return {}

    def estimate(self, states: dict[str, Array], meas: dict[str, Array]) -> dict[str, Array]:
        return {}

    def derivative(self, t, states, meas, plant_input) -> dict[str, Array]:
        return {}

    def normalize(self, states: dict[str, Array]) -> dict[str, Array]:
        """Project states back onto their manifold after a step (unit quaternions)."""
        return states
