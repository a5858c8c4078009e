"""The compiled closed loops, one module per plant family.

Each module integrates whole segments of a :class:`~sim_core.simulation.Simulation` in
machine code, with the same per-member kernels the Python-stepped loop calls through their
generalized ufuncs, and provides:

- ``PLANT``: the plant kind it integrates;
- ``not_covered(sim) -> str | None``: why ``sim`` in its current switch state is outside
  what it compiles (None: it runs it);
- ``advance(sim, n, record) -> (steps, aux) | None``: run ``n`` steps; with ``record``,
  the recording steps and their stage-1 signals, shaped ``(B, R, ...)``, in the form
  :meth:`Simulation.signals_now` reads;
- ``warm()``: compile (or load) its kernels with the one signature the lab calls, under
  the kernel cache's lock (:mod:`sim_core.kernel_cache`).

:mod:`sim_core.compiled_loop` dispatches to them.
"""
