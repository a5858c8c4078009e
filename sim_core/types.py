"""Pydantic field types shared by component parameter models (validated at the boundary)."""

from __future__ import annotations

from typing import Annotated

import functools

import numpy as np
from pydantic import AfterValidator, Field

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
NonNegFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
PosFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]


def _len(n: int):
    def check(v: list[float]) -> list[float]:
        if len(v) != n:
            raise ValueError(f"expected {n} numbers, got {len(v)}")
        return v

    return check


Vector3 = Annotated[list[FiniteFloat], AfterValidator(_len(3))]


def _unit_quaternion(v: list[float]) -> list[float]:
    if len(v) != 4:
        raise ValueError(f"expected a quaternion [w, x, y, z] (4 numbers), got {len(v)}")
    n = float(np.linalg.norm(v))
    if n < 1e-6:
        raise ValueError("quaternion has zero norm; expected a unit quaternion [w, x, y, z]")
    if abs(n - 1.0) > 1e-2:
        raise ValueError(f"quaternion norm is {n:.4g}; expected a unit quaternion (norm 1 within 1e-2)")
    return [float(x) / n for x in v]


Quaternion = Annotated[list[FiniteFloat], AfterValidator(_unit_quaternion)]


def _inertia(v: list[list[float]]) -> list[list[float]]:
    """A symmetric positive-definite 3x3 matrix (checked once per distinct value: a Monte
    Carlo batch validates the same inertia for every member)."""
    try:
        return [list(r) for r in _inertia_checked(tuple(tuple(r) for r in v))]
    except TypeError:  # rows that are not sequences: let the check name the shape
        return _inertia_check(v)


@functools.lru_cache(maxsize=256)
def _inertia_checked(v: tuple) -> tuple:
    return tuple(tuple(r) for r in _inertia_check(v))


def _inertia_check(v) -> list[list[float]]:
    a = np.asarray(v, dtype=float)
    if a.shape != (3, 3):
        raise ValueError(f"expected a 3x3 inertia matrix, got shape {a.shape}")
    if not np.allclose(a, a.T, rtol=0, atol=1e-9 * max(1.0, np.abs(a).max())):
        raise ValueError("inertia matrix must be symmetric")
    ev = np.linalg.eigvalsh(a)
    if ev.min() <= 0:
        raise ValueError(f"inertia matrix must be positive definite (eigenvalues {ev.round(6).tolist()})")
    return a.tolist()


def _inertia_any(v):
    """Accept a 3x3 matrix or a 3-vector diagonal."""
    if isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) for x in v):
        return [[float(v[0]), 0.0, 0.0], [0.0, float(v[1]), 0.0], [0.0, 0.0, float(v[2])]]
    return v


from pydantic import BeforeValidator  # noqa: E402

Inertia = Annotated[
    list[list[FiniteFloat]], BeforeValidator(_inertia_any), AfterValidator(_inertia)
]
Matrix = list[list[FiniteFloat]]
