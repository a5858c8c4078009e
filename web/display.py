"""Display names of a scenario's switches, from its ``display:`` block
(:class:`sim_core.scenario.Display`): what the gallery and the live panel show instead of
the file's names, which stay the API paths.

:func:`labels` maps switch paths to :class:`Label`:

- ``controller``: the main law; ``controller_options.<name>``: an alternative law;
- ``controller.<gain>``, ``controller_options.<name>.<gain>``: a gain (symbol, unit, equation);
- ``observer``: the observer, ``observer.<parameter>`` its parameters;
- ``faults.<name>``: a fault.

Paths with no display entry are left out (the caller falls back to the path).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Optional, Union

from sim_core.scenario import Scenario, validate


@dataclass(frozen=True)
class Label:
    label: str
    description: str = ""
    symbol: Optional[str] = None
    unit: Optional[str] = None
    equation: Optional[str] = None

    def as_dict(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if v not in (None, "")}


def labels(scenario: Union[Scenario, Mapping[str, Any]]) -> dict[str, Label]:
    """Display names by switch path of a validated scenario or a scenario document."""
    sc = scenario if isinstance(scenario, Scenario) else validate(dict(scenario), "scenario")
    d = sc.display
    out: dict[str, Label] = {}
    for name, params in {"main": sc.controller, **sc.controller_options}.items():
        prefix = "controller" if name == "main" else f"controller_options.{name}"
        law = d.laws.get(params.kind)
        named = d.controllers.get(name) or law
        if named is not None:
            out[prefix] = Label(named.label, named.description)
        for g, gn in (law.gains.items() if law else ()):
            out[f"{prefix}.{g}"] = Label(gn.description or g, gn.description, gn.symbol, gn.unit, gn.equation)
    if sc.observer is not None and sc.observer.kind in d.observers:
        obs = d.observers[sc.observer.kind]
        out["observer"] = Label(obs.label, obs.description)
        for g, gn in obs.gains.items():
            out[f"observer.{g}"] = Label(gn.description or g, gn.description, gn.symbol, gn.unit, gn.equation)
    for f in sc.faults:
        if f.name in d.faults:
            out[f"faults.{f.name}"] = Label(d.faults[f.name].label, d.faults[f.name].description)
    return out


def label(labels_: Mapping[str, Label], path: str) -> str:
    """The display label of ``path``, or the path itself."""
    lab = labels_.get(path)
    return lab.label if lab else path
