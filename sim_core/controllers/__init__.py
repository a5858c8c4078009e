"""Controllers. Each module registers one law; the package imports them all, so a new
controller is one new module here."""

import sim_core.controllers as _pkg
from sim_core.registry import import_all

import_all(_pkg)
