"""Every bundled scenario and variant, run by the path the lab picks (a compiled loop where
one covers it) against the Python-stepped loop on the same kernels, for a few dozen steps
with dispersed members: the same recordings, metrics and statuses. Every bundled case is
covered, with every controller option it can switch to; a composition no loop covers (a
user's) must say why in its run's summary."""

import numpy as np
import pytest

from sim_core import catalog, compiled_loop
from sim_core.scenario import apply_overrides, read_document, variant_document
from sim_core.simulation import Simulation
from tests.helpers import assert_every_case_runs_in

STEPS = 40


def cases():
    out = []
    for e in catalog.entries():
        doc = read_document(e.path)
        for v in [None] + sorted(doc.get("variants") or {}):
            out.append(pytest.param(e.id, v, id=f"{e.id}:{v or 'base'}"))
    return out


@pytest.mark.parametrize("sid,variant", cases())
def test_compiled_path_agrees_with_python(sid, variant):
    doc = variant_document(read_document(catalog.resolve(sid)), variant)
    integ = doc.get("integrator") or {}
    h = float(integ.get("step", 0.01))
    every = int(integ.get("record_every", 1))
    doc = apply_overrides(doc, {"integrator.duration": STEPS * h * max(1, every // 4 or 1)})
    members = 2 if doc.get("dispersions") else 1
    fast_sim = Simulation.from_document(doc, members=members, seed=5, disperse=members > 1)
    covered = compiled_loop.not_covered(fast_sim)
    fast = fast_sim.run()
    slow = Simulation.from_document(doc, members=members, seed=5, disperse=members > 1, compiled=False).run()
    assert fast.steps == slow.steps > 0
    if covered is None:
        assert fast.info["compiled"] is True
    else:  # it still runs, and says why it ran in Python
        assert fast.info["compiled"] is False and fast.info["not_compiled"]
    moved = max((float(np.nanmax(d)) for v in fast.signals.values() if v.shape[1] > 1
                 for d in [np.abs(v[:, -1] - v[:, 0])] if np.isfinite(d).any()), default=0.0)
    assert moved > 0  # the run did something
    np.testing.assert_array_equal(fast.t, slow.t)
    for k in slow.signals:
        np.testing.assert_allclose(fast.signals[k], slow.signals[k], rtol=1e-9, atol=1e-10, err_msg=k)
    for k in slow.metrics:
        np.testing.assert_allclose(fast.metrics[k], slow.metrics[k], rtol=1e-9, atol=1e-10, err_msg=k)
    assert [m.__dict__ for m in fast.members] == [m.__dict__ for m in slow.members]


def test_every_bundled_case_and_controller_option_runs_compiled():
    from sim_core.catalog import entries

    assert_every_case_runs_in(entries(), None, 94)
