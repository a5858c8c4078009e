"""Thruster clusters: the torque distribution matrix ``D`` (3×l, column i = r_i × f_i) from
the geometry, for the actuator chain's ``distribution``.

``square_canted`` (seed-004 §1.5, Eq. (27); Eq. (28) is missing from the paper and rebuilt
here): four thrusters at the corners of a square of side 2c in the plane x = -d,
``r_i = [-d, ±c, ±c]`` in cyclic order, each canted θ from -x and pushing tangentially
(45° from the axes) in the y-z plane::

    f_i = [-cos θ, σ_i sin θ t_iy, σ_i sin θ t_iz],   t_i = counter-clockwise tangent at corner i

``pattern: alt`` takes σ = (+, -, +, -) (equal forces give zero net torque), ``ccw`` all +.
With θ = 5° the x-axis authority is about 65× weaker than y and z whatever d and c are.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, Field

from sim_core.math import cross
from sim_core.types import PosFloat


class SquareCantedThrusters(BaseModel):
    model_config = {"extra": "forbid"}
    kind: Literal["square_canted"] = "square_canted"
    d: PosFloat = Field(default=1.0, description="distance of the thruster plane behind the centre of mass, m (ours)")
    c: PosFloat = Field(default=0.5, description="half side of the square, m (ours)")
    cant_deg: float = Field(default=5.0, ge=0.0, lt=90.0, description="cant from -x, degrees (paper: 5)")
    pattern: Literal["alt", "ccw"] = "alt"

    def geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """Positions ``r_i`` (4, 3) and unit force directions ``f_i`` (4, 3) in body axes."""
        d, c, th = self.d, self.c, np.radians(self.cant_deg)
        r = np.array([[-d, c, c], [-d, -c, c], [-d, -c, -c], [-d, c, -c]], dtype=float)
        yz = r[:, 1:] / np.linalg.norm(r[:, 1:], axis=1, keepdims=True)
        tangent = np.stack([-yz[:, 1], yz[:, 0]], 1)
        sense = np.array([1, -1, 1, -1.0]) if self.pattern == "alt" else np.ones(4)
        f = np.concatenate([-np.cos(th) * np.ones((4, 1)), (sense * np.sin(th))[:, None] * tangent], 1)
        return r, f

    def matrix(self) -> np.ndarray:
        r, f = self.geometry()
        return cross(r, f).T
