"""Named blocks of a flat batched state vector ``x`` of shape ``(B, n)``.

Components work on dicts of named arrays; the integrator works on one flat array. The
layout converts between them without copying on the way in (views) and with one
concatenation on the way out.
"""

from __future__ import annotations

import numpy as np


class StateLayout:
    def __init__(self, blocks: dict[str, tuple[int, ...]]):
        self.blocks = dict(blocks)
        self.slices: dict[str, slice] = {}
        i = 0
        for name, shape in self.blocks.items():
            n = int(np.prod(shape, dtype=int))
            self.slices[name] = slice(i, i + n)
            i += n
        self.size = i

    def unpack(self, x: np.ndarray) -> dict[str, np.ndarray]:
        B = x.shape[0]
        return {k: x[:, s].reshape((B,) + self.blocks[k]) for k, s in self.slices.items()}

    def pack(self, parts: dict[str, np.ndarray], B: int) -> np.ndarray:
        out = np.empty((B, self.size))
        for k, s in self.slices.items():
            v = parts.get(k)
            out[:, s] = 0.0 if v is None else np.reshape(v, (B, -1))
        return out

    def block_of(self, column: int) -> str:
        for k, s in self.slices.items():
            if s.start <= column < s.stop:
                return k
        raise IndexError(column)
