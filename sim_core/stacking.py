"""Stack the parameters of Monte Carlo members into batched arrays.

Every member of a batch has its own validated parameter model; components read numeric
fields as arrays with a leading member axis and require structural fields to agree.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from pydantic import BaseModel


def stack(params: Sequence[BaseModel], name: str, dtype: type = float) -> np.ndarray:
    """``(B, ...)`` array of field ``name`` over the members."""
    return np.asarray([getattr(p, name) for p in params], dtype=dtype)


def columns(params: Sequence[BaseModel], *names: str) -> tuple[np.ndarray, ...]:
    """``(B, 1)`` arrays of scalar fields ``names``: per-member gains that broadcast over a
    component axis (``(B, 3)`` vectors)."""
    return tuple(stack(params, n)[:, None] for n in names)


def common(params: Sequence[BaseModel], name: str) -> Any:
    """A field that must be the same for every member (structure, not numbers)."""
    first = getattr(params[0], name)
    for p in params[1:]:
        if getattr(p, name) != first:
            raise ValueError(
                f"field {name!r} differs between Monte Carlo members; it sets the structure of "
                "the model and cannot be dispersed"
            )
    return first
