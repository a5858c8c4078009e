"""A compiled segment cut into member ranges, one per core, gives every member its own
inputs: each range's kernel sees its members' parameters, not the first range's. The
disturbance parameters are the case that was wrong: they travelled with the shared inputs,
indexed by the member's position in its range, so with a dispersed disturbance the members
of the second range ran under the first range's disturbance."""

import numpy as np
import pytest

from sim_core import catalog, compiled_loop
from sim_core.loops import member_split
from sim_core.scenario import apply_overrides, read_document
from sim_core.simulation import Simulation

#: (scenario, the override that gives it a short run, the disturbance term's parameter to disperse)
CASES = [
    ("hu2017/case_c", {"integrator.duration": 2.0}, "disturbance.terms.0.amplitude"),
    ("hu2011/normal", {"integrator.duration": 2.0}, "disturbance.terms.0.value"),
    ("dong2016/dff", {"integrator.duration": 10.0}, "disturbance.terms.0.amplitude"),
    ("mehrabian2015/formation", {"integrator.duration": 2.0,
                                 "disturbance.terms": [{"kind": "constant", "value": [0.002, -0.001, 0.003]}]},
     "disturbance.terms.0.value"),
]


@pytest.mark.parametrize("sid,short,path", CASES, ids=[c[0] for c in CASES])
def test_a_run_cut_over_the_cores_gives_each_member_its_disturbance(sid, short, path):
    assert member_split.threads() >= 2, "this check needs two cores: on one, nothing is cut"
    doc = apply_overrides(read_document(catalog.resolve(sid)), short)
    spread = dict(doc, dispersions=[{"path": path, "distribution": "uniform", "low": 0.2, "high": 5.0,
                                     "scale": [1.0] * len(apply_overrides(doc, {})["disturbance"]["terms"][0][
                                         path.rsplit(".", 1)[1]])}])
    B = 48
    sim = Simulation.from_document(spread, members=B, seed=3)
    loop, why = compiled_loop.coverage(sim)
    assert why is None
    par = sim.disturbance.kernel_terms()[1]
    assert par.shape[0] == B and np.ptp(par[:, 0, :, 0], axis=0).max() > 0.1  # the members' disturbances differ
    split_work = loop._SPLIT_WORK
    if sid == "mehrabian2015/formation":
        split_work //= sim.plant.n_agents
    assert B * sim.n_steps >= split_work  # a whole-run segment is cut over the cores
    fast = sim.run()
    slow = Simulation.from_document(spread, members=B, seed=3, compiled=False).run()
    same = Simulation.from_document(doc, members=B, seed=3).run()  # every member under the nominal disturbance
    assert fast.info["compiled"] and not slow.info["compiled"]
    name = "q" if "q" in fast.signals else next(iter(fast.signals))
    moved = np.abs(fast.signals[name] - same.signals[name]).max()
    assert moved > 1e-7, f"{name}: the dispersion changed nothing ({moved:.1e})"
    np.testing.assert_allclose(fast.signals[name], slow.signals[name], rtol=0, atol=1e-9 * max(1.0, moved * 1e3),
                               err_msg=f"{sid}: {name}")
    for k in fast.metrics:
        np.testing.assert_allclose(fast.metrics[k], slow.metrics[k], rtol=1e-9, atol=1e-12, err_msg=f"{sid}: {k}")
