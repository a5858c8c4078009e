"""The plant contract.

A plant owns named state blocks with per-member shapes (``state_shapes``), produces their
initial values, their time derivatives given the actuator input ``u`` (shape
``(B, *input_shape)``) and the disturbance ``d`` (``(B, *disturbance_shape)``), and the true
signals that sensors measure (``truth``), and the recorded signals it derives
(``control_signals``, ``input_signals``, ``derived_signals``). States are dicts of arrays with a leading member
axis; no method loops over members.
"""

from __future__ import annotations

from typing import ClassVar, Sequence

import numpy as np
from pydantic import BaseModel

Array = np.ndarray
State = dict[str, Array]


class Plant:
    Params: ClassVar[type[BaseModel]]
    kind: ClassVar[str]
    #: the attitude representation controllers of this plant read ("q" for quaternions)
    family: ClassVar[str]

    input_shape: tuple[int, ...]
    disturbance_shape: tuple[int, ...] = (3,)

    def __init__(self, params: Sequence[BaseModel]):
        self.members = len(params)

    def state_shapes(self) -> dict[str, tuple[int, ...]]:
        raise NotImplementedError

    def initial_state(self) -> State:
        raise NotImplementedError

    def derivative(self, t: float, s: State, u: Array, d: Array) -> State:
        raise NotImplementedError

    def normalize(self, s: State) -> State:
        """Project the state back onto its manifold after a step (unit quaternions)."""
        return s

    def truth(self, s: State) -> dict[str, Array]:
        """True signals available to sensors and recorders."""
        return dict(s)

    def control_signals(self, u: Array) -> dict[str, Array]:
        """Recorded names of the actuator input (e.g. body torque)."""
        return {"torque": u}

    def input_signals(self, truth: dict[str, Array], u: Array, d: Array) -> dict[str, Array]:
        """Recorded signals that need the input and the disturbance (e.g. seed 001's lumped
        disturbance); none by default."""
        return {}

    def derived_signals(self, sig: dict[str, Array], ref: dict[str, Array]) -> dict[str, Array]:
        """Recorded signals this plant kind derives from the others and the reference (a
        relative pose's position error, a formation's synchronization errors); the attitude
        error of a quaternion plant is the Simulation's, common to all."""
        return {}

    def switch_table(self) -> list:
        """This plant's live switches (a formation's graph links); none by default."""
        return []

    def default_allocation(self) -> Array | None:
        """Matrix from a controller's command to the actuator channels (None = identity)."""
        return None
