"""Counter-based random numbers: member i gets the same draws alone or in a batch.

Noise inside the integration loop must be drawn for all members at once (no loop over
members), yet member i's numbers may not depend on which other members share its batch.
A counter-based generator gives both: each number is a hash of
``(run seed, member index, stream, sample counter, component)`` through SplitMix64's
finaliser (Steele et al., 2014), evaluated as vectorised uint64 arithmetic.

Draws made once at set-up (Monte Carlo dispersions) use a numpy ``Generator`` per member
seeded with ``SeedSequence(seed, spawn_key=(i,))`` instead (:func:`member_generator`).
"""

from __future__ import annotations

import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLD = np.uint64(0x9E3779B97F4A7C15)


def _mix(z: np.ndarray) -> np.ndarray:
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def uniform(seed: int, members: np.ndarray, stream: int, counter: int, n: int) -> np.ndarray:
    """``(len(members), n)`` uniforms in [0, 1)."""
    with np.errstate(over="ignore"):
        key = _mix(np.uint64(seed & 0xFFFFFFFFFFFFFFFF) * _GOLD + np.uint64(stream))
        key = _mix(key ^ (np.uint64(counter & 0xFFFFFFFFFFFFFFFF) * _GOLD))
        m = _mix(np.asarray(members, dtype=np.uint64) * _GOLD + key)
        z = _mix(m[:, None] + (np.arange(1, n + 1, dtype=np.uint64) * _GOLD)[None, :])
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)


def normal(seed: int, members: np.ndarray, stream: int, counter: int, n: int) -> np.ndarray:
    """``(len(members), n)`` standard normals (Box-Muller on two uniform draws)."""
    u = uniform(seed, members, stream, counter, 2 * n)
    u1 = 1.0 - u[:, :n]  # in (0, 1]
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u[:, n:])


def member_generator(seed: int, member: int) -> np.random.Generator:
    """The numpy Generator for set-up draws of one member."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(member,)))
