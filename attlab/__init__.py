"""Attitude Lab as a Python library.

::

    import attlab
    ds = attlab.run("peers/basilisk_mrp_feedback", members=10).to_xarray()

The public functions and classes live in :mod:`attlab.api` and are loaded on first use, so
that ``attlab`` (and the command line built on it) imports the numerical core only when a
run needs it. ``attlab`` also holds the command line (:mod:`attlab.cli`), the scenario
catalog (:mod:`sim_core.catalog`) and the papers' claims (:mod:`attlab.claims`).
"""

from __future__ import annotations

from typing import Any

__all__ = ["run", "sweep", "verify", "load", "RunResult", "SweepResult", "Document", "scenario_document",
           "run_document", "verify_rows", "claims_frame"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from attlab import api

        return getattr(api, name)
    raise AttributeError(f"module 'attlab' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)
