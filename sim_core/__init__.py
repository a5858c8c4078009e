"""Attitude Lab numerical core.

Numerics only: plants, actuators, sensors, disturbances, observers, controllers, the
fixed-step integrator and the :class:`~sim_core.simulation.Simulation` that wires them from
a validated :class:`~sim_core.scenario.Scenario`. Every state array carries a leading member
(Monte Carlo) axis; formations add an agent axis after it.
"""

from sim_core import kernel_cache as _kernel_cache

# Every kernel module is imported here, inside the cache guard: a sealed cache is loaded as
# it is, anything else is (re)built by one process at a time (sim_core/kernel_cache.py).
with _kernel_cache.kernels_ready():
    from sim_core.scenario import Scenario, load_scenario, ScenarioError  # noqa: F401
    from sim_core.simulation import Simulation  # noqa: F401
    from sim_core.result import Result  # noqa: F401
