"""Plants: the vehicles' equations of motion. Every module here registers one plant kind."""

import sim_core.plants as _pkg
from sim_core.registry import import_all

import_all(_pkg)
