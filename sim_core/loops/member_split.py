"""A segment over member ranges, one per core, in threads.

The segment kernels release the GIL and members are independent, so running member ranges
in threads gives exactly the results of one call over all members, on every core."""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from typing import Callable

import numpy as np

_POOL: list[ThreadPoolExecutor] = []


def threads() -> int:
    """The cores this process may run on (at most 8)."""
    try:
        return max(1, min(8, len(os.sched_getaffinity(0))))
    except AttributeError:  # not Linux
        return max(1, min(8, os.cpu_count() or 1))


def _pool() -> ThreadPoolExecutor:
    if not _POOL:
        _POOL.append(ThreadPoolExecutor(max_workers=threads(), thread_name_prefix="attlab-loop"))
    return _POOL[0]


def run_split(segment: Callable, B: int, split: bool, per_member: tuple, shared: tuple) -> None:
    """``segment(*per_member, *shared)`` with every array of ``per_member`` (members first)
    cut into one range per core when ``split``, else in the calling thread."""
    parts = min(threads(), B) if split else 1
    if parts <= 1:
        segment(*per_member, *shared)
        return
    cuts = np.linspace(0, B, parts + 1).astype(int)
    futures = [_pool().submit(segment, *[a[lo:hi] for a in per_member], *shared)
               for lo, hi in zip(cuts[:-1], cuts[1:])]
    for f in futures:
        f.result()
