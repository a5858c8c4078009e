"""Observers: estimate what is not measured (angular rate, disturbance) from what is.
Each module registers one; the package imports them all."""

import sim_core.observers as _pkg
from sim_core.registry import import_all

import_all(_pkg)
