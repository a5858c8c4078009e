"""How the math is compiled: one numba decorator for every per-member kernel.

Each operation is written once, as a kernel on one member's vectors (``*_into(a, b, out)``,
writing ``out`` in place). The batched functions the components call are numpy
generalized ufuncs made from that kernel (broadcasting over every leading axis), and the
compiled closed loop (:mod:`sim_core.compiled_loop`) calls the same kernel directly, so
the Python-stepped and the compiled runs share every line of math.

``error_model="numpy"``: a division by zero gives inf/nan (caught by the divergence
check) instead of raising.

Two decorators, by who calls the function:

- :data:`kernel`, a building block (a law, a plant derivative, a quaternion product):
  ``inline="always"``, so it is inlined into its callers (a call boundary with a dozen array
  arguments costs ten times the math); never written to disk on its own. The lab only ever
  reaches it inlined, in a compiled loop, a generalized ufunc or another kernel, and those
  are cached. Called straight from Python (a test, a notebook), it compiles in memory for
  that process: were it cached, that call would write a file into a sealed kernel cache, and
  the next process would find the cache changed and rebuild all of it (about 3 minutes).
- :data:`entry`, what Python calls (a loop's segment, the metric stream's block update):
  ``cache=True``, so the machine code is kept on disk and a new process loads it instead
  of compiling. Each is compiled once, with the one signature the lab calls, in a build
  under the kernel cache's lock; where the cache is, and how concurrent processes share it
  safely, is :mod:`sim_core.kernel_cache` (which every import of ``sim_core`` goes through
  before this module is loaded).

The generalized ufuncs made from kernels (:func:`gufunc`) are cached too, their loops with
them: they are compiled at import, in the core's build. An element-wise function is a
generalized ufunc of scalar core dimensions (``"(),()->()"``), not numba's ``vectorize``,
whose loop LLVM builds again in every process (0.16 s each as a process starts).
"""

from __future__ import annotations

import re
from typing import Callable

from numba import guvectorize, njit

#: every building-block kernel, for the check that no path of the lab compiles one on its own
KERNELS: list = []
_inlined: Callable = njit(cache=False, error_model="numpy", nogil=True, inline="always")


def kernel(func: Callable) -> Callable:
    """A building-block kernel: inlined into its callers, never cached on its own."""
    d = _inlined(func)
    KERNELS.append(d)
    return d


#: a kernel that Python calls: compiled on its own and kept in the kernel cache
entry: Callable = njit(cache=True, error_model="numpy", nogil=True)


def gufunc(layout: str) -> Callable:
    """A float64 generalized ufunc over a kernel written as ``f(*inputs, *outputs)``;
    ``layout`` is numpy's core-dimension signature, e.g. ``"(n),(n)->(n)"``. Scalar
    (``()``) inputs arrive as floats; every output has at least one core dimension."""
    return _gufunc(layout, True)


def _gufunc(layout: str, cache: bool) -> Callable:
    ins, outs = layout.split("->")
    types = [_arg_type(c, False) for c in re.findall(r"\(([^)]*)\)", ins)]
    types += [_arg_type(c, True) for c in re.findall(r"\(([^)]*)\)", outs)]
    return guvectorize(["void(" + ", ".join(types) + ")"], layout, cache=cache)


class PartGufunc:
    """A generalized ufunc compiled with a part of the kernel cache (a compiled loop) instead
    of the core: built the first time it is called, after the part is ready
    (:func:`sim_core.kernel_cache.part_ready`, whose build compiles it under the part's lock;
    :data:`sim_core.kernel_cache.PART_UFUNCS` names its part)."""

    #: every such ufunc, by part: a part's build compiles them with its loop
    by_part: dict[str, list["PartGufunc"]] = {}

    def __init__(self, layout: str, func: Callable):
        self.layout, self.func, self._ufunc = layout, func, None
        self.__name__, self.__doc__ = func.__name__, func.__doc__

    @property
    def part(self) -> str:
        from sim_core.kernel_cache import PART_UFUNCS

        return PART_UFUNCS[(self.func.__module__.rsplit(".", 1)[-1], self.func.__name__)]

    def build(self, cache: bool = True) -> None:
        """Compile it (or load it from the cache: ``cache``), in the part's build."""
        if self._ufunc is None:
            self._ufunc = _gufunc(self.layout, cache)(self.func)

    def __call__(self, *args, **kwargs):
        if self._ufunc is None:
            from sim_core import compiled_loop

            compiled_loop.ready_part(self.part)  # builds this ufunc too, under the part's lock
            self.build()
        return self._ufunc(*args, **kwargs)


def part_gufunc(layout: str) -> Callable:
    """:func:`gufunc` compiled with its part of the kernel cache (:class:`PartGufunc`)."""
    def wrap(func: Callable) -> PartGufunc:
        g = PartGufunc(layout, func)
        from sim_core.kernel_cache import PART_UFUNCS

        PartGufunc.by_part.setdefault(PART_UFUNCS[(func.__module__.rsplit(".", 1)[-1], func.__name__)], []).append(g)
        return g
    return wrap


def _arg_type(core: str, output: bool) -> str:
    nd = len([d for d in core.split(",") if d.strip()])
    if nd == 0 and not output:
        return "float64"
    return "float64[" + ", ".join([":"] * max(nd, 1)) + "]"
