"""What a run keeps of its signals: the names asked for, every ``keep_every``-th step and
the final step, in arrays allocated once for the whole run.

:meth:`Simulation.run <sim_core.simulation.Simulation.run>` hands the recorder blocks of
signals at the steps it sampled (the metrics' rate, or the kept steps themselves when a
compiled loop samples the metrics inside); the recorder keeps the rows it is asked to keep.
The metrics never read it (:mod:`sim_core.streaming_metrics`).
"""

from __future__ import annotations

import numpy as np

from sim_core.scenario import ScenarioError


class Recorder:
    def __init__(self, names: list[str] | None, members: int, first_step: int, final_step: int, keep_every: int):
        self.names = names
        self.members = members
        self.final_step = final_step
        self.keep_every = keep_every
        n_keep = (final_step - first_step + keep_every - 1) // keep_every + 1
        self.times = np.empty(n_keep)
        self.buf: dict[str, np.ndarray] | None = None
        self.r = 0

    def add(self, steps: np.ndarray, t: np.ndarray, sig: dict[str, np.ndarray]) -> None:
        """Signals ``(B, R, ...)`` at steps ``steps`` (times ``t``); keeps the kept ones."""
        if self.buf is None:
            keep = self.names if self.names is not None else list(sig)
            missing = [n for n in keep if n not in sig]
            if missing:
                raise ScenarioError(f"record: unknown signals {missing}; available: {sorted(sig)}")
            self.buf = {n: np.empty((self.members, len(self.times)) + sig[n].shape[2:]) for n in keep}
        sel = (steps % self.keep_every == 0) | (steps >= self.final_step)
        R = int(sel.sum())
        if not R:
            return
        r = self.r
        for n, arr in self.buf.items():
            arr[:, r:r + R] = sig[n] if R == len(sel) else sig[n][:, sel]
        self.times[r:r + R] = t[sel]
        self.r += R

    def recording(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The kept times and signals."""
        return self.times[:self.r], {n: a[:, :self.r] for n, a in (self.buf or {}).items()}
