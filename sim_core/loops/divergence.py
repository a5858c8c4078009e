"""The divergence check every compiled loop applies after a step, as the Python loop does
(:meth:`Simulation._check <sim_core.simulation.Simulation._check>`): a member whose new
state has a non-finite entry or one beyond ``divergence_limit`` is frozen and reported."""

from __future__ import annotations

import numpy as np

from sim_core.math.compiled import kernel


@kernel
def first_out_of_range(xn, n, limit) -> int:
    """Index of the first of the ``n`` entries of one member's new state ``xn`` (a scratch row
    may be longer) that is not finite or not below ``limit`` in magnitude; -1 when every
    entry is in range."""
    for i in range(n):
        if not (np.isfinite(xn[i]) and abs(xn[i]) < limit):
            return i
    return -1
