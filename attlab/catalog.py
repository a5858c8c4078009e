"""The bundled scenarios' catalog lives in the core, :mod:`sim_core.catalog` (the server, the
web layer and the command line all read it there); this name is kept for code that imports it."""

from sim_core.catalog import DEFAULT_SCENARIO, Entry, entries, papers, resolve, scenarios_root  # noqa: F401
