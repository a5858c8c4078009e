"""A run's recording as labelled data: an :class:`xarray.Dataset` and a metrics table.

Layout of the Dataset:

- dimensions ``member`` (Monte Carlo members, coordinate = the member's index in the run),
  ``time`` (s), ``agent`` for formations, and one component axis per signal named
  ``<signal>_component`` (``q_component`` = ``w, x, y, z``);
- one data variable per recorded signal, with ``units`` and ``long_name``;
- one ``metric_<name>`` variable per metric over ``member`` (``units``, ``kind``, ``signal``);
- ``status`` (``done`` / ``diverged``), ``diverged_signal`` and ``diverged_time`` per member;
- attributes: the scenario's name, its ``digest`` (SHA-256 of its canonical JSON), the
  document itself as canonical JSON, the seed, variant, overrides and the event timeline.

Everything is stored in types that NetCDF3 holds (float64, int32, strings), so
:func:`write_netcdf` and :func:`read_netcdf` round-trip it identically.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from attlab.signals import component_units, metric_units, signal_info
from sim_core.registry import component
from sim_core.result import Result
from sim_core.scenario import Scenario


def _plain(obj: Any) -> Any:
    """``obj`` with numpy scalars and arrays turned into Python numbers and lists."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def canonical_json(obj: Any) -> str:
    """Keys sorted, no whitespace, UTF-8, no NaN: the same content always gives the same text."""
    return json.dumps(_plain(obj), sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def scenario_digest(doc: dict) -> str:
    """SHA-256 (hex) of the canonical JSON of a scenario document."""
    return hashlib.sha256(canonical_json(doc).encode("utf-8")).hexdigest()


def _components(sc: Scenario) -> list[type]:
    classes = [component("plant", sc.plant.kind), component("controller", sc.controller.kind)]
    classes += [component("controller", c.kind) for c in sc.controller_options.values()]
    if sc.observer is not None:
        classes.append(component("observer", sc.observer.kind))
    return classes


def n_agents(sc: Scenario) -> int | None:
    """Agents of a formation plant, else None."""
    agents = getattr(sc.plant, "agents", None)
    return len(agents) if agents is not None else None


def _dims(name: str, shape: tuple[int, ...], agents: int | None) -> list[str]:
    """Dimension names of a ``(member, time, ...)`` signal. In a formation every signal but
    the (shared) disturbance has the agent axis right after time."""
    dims = ["member", "time"]
    rest = list(shape[2:])
    if agents is not None and name != "disturbance" and rest and rest[0] == agents:
        dims.append("agent")
        rest = rest[1:]
    for i in range(len(rest)):
        dims.append(f"{name}_component" if i == 0 else f"{name}_component_{i}")
    return dims


def to_dataset(result: Result, scenario: Scenario, doc: dict, *, seed: int, variant: str | None = None,
               overrides: dict[str, Any] | None = None, source: str = "") -> xr.Dataset:
    """The labelled Dataset of ``result``, a run of the validated ``scenario`` (document ``doc``)."""
    agents = n_agents(scenario)
    extra = component_units(_components(scenario))
    members = np.arange(result.member_offset, result.member_offset + result.n_members, dtype=np.int32)
    coords: dict[str, Any] = {"member": ("member", members),
                              "time": ("time", np.asarray(result.t, dtype=np.float64), {"units": "s", "long_name": "time"})}
    if agents is not None:
        coords["agent"] = ("agent", np.arange(agents, dtype=np.int32))
    data: dict[str, Any] = {}
    for name, arr in result.signals.items():
        arr = np.asarray(arr, dtype=np.float64)
        dims = _dims(name, arr.shape, agents)
        info = signal_info(name, extra)
        data[name] = (dims, arr, {"units": info.units, "long_name": info.long_name})
        comp = f"{name}_component"
        if comp in dims and info.components is not None and len(info.components) == arr.shape[dims.index(comp)]:
            coords[comp] = (comp, np.asarray(info.components, dtype=object))
    signal_units = {n: data[n][2]["units"] for n in data}
    for m in scenario.metrics:
        if m.name not in result.metrics:
            continue
        su = signal_units.get(m.signal, signal_info(m.signal, extra).units)
        data[f"metric_{m.name}"] = ("member", np.asarray(result.metrics[m.name], dtype=np.float64),
                                    {"units": metric_units(m.kind, su), "kind": m.kind, "signal": m.signal,
                                     "long_name": f"{m.kind} of {m.signal}"})
    data["status"] = ("member", np.asarray([s.status for s in result.members], dtype=object))
    data["diverged_signal"] = ("member", np.asarray([s.signal or "" for s in result.members], dtype=object))
    data["diverged_time"] = ("member", np.asarray([np.nan if s.time is None else s.time for s in result.members],
                                                  dtype=np.float64), {"units": "s"})
    attrs = {
        "scenario": result.scenario,
        "source": source,
        "digest": scenario_digest(doc),
        "scenario_document": canonical_json(doc),
        "seed": str(seed),
        "variant": variant or "",
        "overrides": canonical_json(overrides or {}),
        "events": canonical_json([[t, p, v] for t, p, v in result.events]),
        "steps": int(result.steps),
        "Conventions": "quaternions scalar-first Hamilton [w, x, y, z], body to inertial; SI units",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def metrics_frame(ds: xr.Dataset) -> pd.DataFrame:
    """One row a member: every metric (by its name) and the member's status."""
    cols = {str(k)[len("metric_"):]: ds[k].values for k in ds.data_vars if str(k).startswith("metric_")}
    cols["status"] = ds["status"].values.astype(str)
    return pd.DataFrame(cols, index=pd.Index(ds["member"].values.astype(np.int64), name="member"))


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` as NetCDF3 (scipy engine, no HDF5 needed)."""
    path = Path(path)
    ds.to_netcdf(path, engine="scipy")
    return path


def read_netcdf(path: str | Path) -> xr.Dataset:
    """Read a Dataset written by :func:`write_netcdf` back into memory, identical to what was written."""
    with xr.open_dataset(path, engine="scipy", decode_times=False, decode_timedelta=False) as ds:
        return ds.load()
