"""An Attitude Lab component package: a saturated quaternion PD law (:mod:`.law`) and a
square-wave disturbance term (:mod:`.disturbance`), registered through the
``attlab.components`` entry points in ``pyproject.toml``.

The lab's core is imported first, here: the core loads the entry points while it builds its
scenario model, so the modules they name must be importable while this package is."""

import sim_core  # noqa: F401  (before .law and .disturbance; see above)
