"""The public Python API: run a scenario, a Monte Carlo batch or a sweep, verify a paper.

::

    import attlab
    res = attlab.run("peers/basilisk_mrp_feedback", members=10, seed=1)
    ds = res.to_xarray()          # xarray.Dataset: member × time × q_component ...
    res.metrics                   # pandas.DataFrame, one row a member
    res.to_netcdf("run.nc"); attlab.load("run.nc")
    attlab.sweep("demos/spacecraft_slew", {"controller.kp": [0.5, 1, 2]}).to_xarray()
    attlab.verify("hu2017")       # the paper's claims, paper vs measured

A scenario is a bundled id (``demos/spacecraft_slew``), a path to a YAML file or a document
(a dict, as the YAML would read). ``variant`` picks one of its named variants; ``overrides``
set fields by dotted path (``{"controller.kp": 2.0}``) after the variant; ``record`` lists the
signals to keep. The command line's ``run`` and ``verify`` are built on these functions.
"""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

import numpy as np

from sim_core import catalog
from sim_core.batch import run_batch
from sim_core.result import Result
from sim_core.scenario import Scenario, ScenarioError, apply_overrides, read_document, validate, variant_document

if TYPE_CHECKING:  # pragma: no cover
    import matplotlib.axes

    from sim_core.simulation import Simulation
    import pandas as pd
    import xarray as xr

# xarray and pandas (about 0.4 s to import) are loaded by the methods that return them, so
# `attlab run` and the server's workers, which use this module for the run itself, don't pay it.



@dataclass
class Document:
    """A resolved scenario: the document to run (variant and overrides applied), where it
    came from, and its validated model."""

    doc: dict
    source: str
    scenario: Scenario
    variant: str | None = None
    overrides: dict[str, Any] = field(default_factory=dict)


def scenario_document(scenario: str | Path | Mapping[str, Any], *, variant: str | None = None,
                      overrides: Mapping[str, Any] | None = None, record: Sequence[str] | None = None) -> Document:
    """Read, specialise and validate a scenario (raises :class:`ScenarioError` naming the
    source, field path and problem)."""
    if isinstance(scenario, Mapping):
        doc, source = copy.deepcopy(dict(scenario)), str(scenario.get("name", "scenario"))
    elif isinstance(scenario, (str, Path)):
        path = catalog.resolve(str(scenario))
        doc, source = read_document(path), str(path)
    else:
        raise TypeError(f"scenario: expected a bundled id, a path or a dict, got {type(scenario).__name__}")
    doc = variant_document(doc, variant)
    overrides = dict(overrides or {})
    doc = apply_overrides(doc, overrides, source)
    if record is not None:
        doc["record"] = list(record)
    return Document(doc, source, validate(doc, source), variant, overrides)


def _check_run(members: int, seed: int | None) -> None:
    if isinstance(members, bool) or not isinstance(members, (int, np.integer)) or members < 1:
        raise ScenarioError(f"members: expected a whole number >= 1, got {members}")
    if seed is not None and not 0 <= seed < 2**63:
        raise ScenarioError(f"seed: expected a whole number from 0 to 2**63 - 1, got {seed}")


class RunResult:
    """One run (one member or a Monte Carlo batch) of a scenario.

    ``raw`` is the core's :class:`~sim_core.result.Result` (numpy arrays, leading member axis);
    :meth:`to_xarray` labels it, :attr:`metrics` tabulates the metrics."""

    def __init__(self, raw: Result, document: Document, seed: int):
        self.raw = raw
        self.document = document
        self.seed = seed
        self._ds: xr.Dataset | None = None

    @property
    def name(self) -> str:
        """The scenario's name."""
        return self.raw.scenario

    @property
    def status(self) -> str:
        """``done``, or ``diverged`` when any member diverged."""
        return self.raw.status

    @property
    def members(self) -> int:
        return self.raw.n_members

    def summary(self) -> dict[str, Any]:
        """The JSON-ready summary ``attlab run --json`` prints."""
        return self.raw.summary()

    def to_xarray(self) -> xr.Dataset:
        """The recording as a Dataset (layout in :mod:`attlab.dataset`)."""
        if self._ds is None:
            d = self.document
            from attlab.dataset import to_dataset

            self._ds = to_dataset(self.raw, d.scenario, d.doc, seed=self.seed, variant=d.variant,
                                  overrides=d.overrides, source=d.source)
        return self._ds

    @property
    def metrics(self) -> pd.DataFrame:
        """The metrics, one row a member (index ``member``), and each member's status."""
        from attlab.dataset import metrics_frame

        return metrics_frame(self.to_xarray())

    def to_netcdf(self, path: str | Path) -> Path:
        """Save the Dataset as NetCDF; :func:`load` reads it back identical."""
        from attlab.dataset import write_netcdf

        return write_netcdf(self.to_xarray(), path)

    def plot(self, signal: str | None = None, **kw: Any) -> "matplotlib.axes.Axes":
        """A signal against time with the member band (see :func:`attlab.plotting.plot_signal`)."""
        from attlab.plotting import plot_signal

        return plot_signal(self.to_xarray(), signal, **kw)

    def hist(self, metric: str | None = None, **kw: Any) -> "matplotlib.axes.Axes":
        """A histogram of a metric over the members (see :func:`attlab.plotting.plot_metric`)."""
        from attlab.plotting import plot_metric

        return plot_metric(self.metrics, metric, **kw)

    def replay(self, *, member: int = 0, max_frames: int = 300, speed: float = 1.0, height: int = 420) -> Any:
        """Member ``member`` in 3-D in the live lab's scene for its plant kind, embedded in a
        Jupyter cell (see :func:`attlab.replay.lab_replay_html`)."""
        from attlab.replay import _embed, lab_replay_html

        if not 0 <= member < self.members:
            raise ValueError(f"member: expected 0 to {self.members - 1}, got {member}")
        page = lab_replay_html(self.document.doc, seed=self.seed, member=member, disperse=self.members > 1,
                               max_frames=max_frames, speed=speed)
        return _embed(page, height)

    def __repr__(self) -> str:
        return f"<RunResult {self.name!r}: {self.members} member(s), {len(self.raw.t)} samples, {self.status}>"


def run_document(document: Document, *, members: int = 1, seed: int | None = None,
                 progress: Callable[[float], None] | None = None, member_offset: int = 0,
                 disperse: bool | None = None, record_every: int | str | None = "auto",
                 on_chunk: Callable[[Result], Result] | None = None) -> RunResult:
    """Run a resolved :class:`Document` (large batches in member chunks, as one result).

    ``member_offset`` and ``disperse`` run members ``member_offset .. member_offset +
    members - 1`` of a larger Monte Carlo batch (its dispersions apply when ``disperse``,
    default ``members > 1``): each member draws from its own seeded streams, so a batch run
    in such pieces (the lab server's chunks) gives the numbers of one run.

    ``record_every``: keep every n-th step of the recording (rounded up to a multiple of the
    scenario's ``integrator.record_every``, at which the metrics sample whatever is kept);
    ``None`` keeps the scenario's stride; ``"auto"`` (default) keeps it for a single run and
    at most about 1,000 samples a member for a Monte Carlo batch. ``on_chunk``: see
    :func:`sim_core.batch.run_batch` (the command line's ``--out`` writes chunks with it)."""
    from sim_core.batch import default_record_every
    from sim_core.simulation import Simulation

    _check_run(members, seed)
    seed = document.scenario.seed if seed is None else int(seed)
    if record_every == "auto":
        probe = Simulation.from_document(document.doc, members=1, seed=seed, source=document.source, disperse=False)
        record_every = default_record_every(probe, int(members))
    elif record_every is not None and (isinstance(record_every, bool) or not isinstance(record_every, int)
                                       or record_every < 1):
        raise ScenarioError(f"record_every: expected a whole number >= 1, 'auto' or None, got {record_every!r}")
    if member_offset == 0 and disperse in (None, members > 1):
        raw = run_batch(document.doc, int(members), seed=seed, source=document.source, progress=progress,
                        record_every=record_every, on_chunk=on_chunk)
    else:
        sim = Simulation.from_document(document.doc, members=int(members), seed=seed, source=document.source,
                                       member_offset=int(member_offset), disperse=bool(disperse))
        raw = sim.run(progress=progress, record=document.scenario.record, record_every=record_every)
        raw = on_chunk(raw) if on_chunk is not None else raw
    return RunResult(raw, document, seed)


def simulation(scenario: str | Path | Mapping[str, Any], *, variant: str | None = None, members: int = 1,
               seed: int | None = None, overrides: Mapping[str, Any] | None = None) -> "Simulation":
    """A :class:`~sim_core.simulation.Simulation` of ``scenario`` to step yourself (``step(n)``,
    ``signals_now()``, ``set_switch(path, value)``), as the live lab does."""
    from sim_core.simulation import Simulation

    _check_run(members, seed)
    d = scenario_document(scenario, variant=variant, overrides=overrides)
    return Simulation.from_document(d.doc, members=members, seed=seed, source=d.source)


def run(scenario: str | Path | Mapping[str, Any], *, variant: str | None = None, members: int = 1,
        seed: int | None = None, overrides: Mapping[str, Any] | None = None, record: Sequence[str] | None = None,
        progress: Callable[[float], None] | None = None, record_every: int | str | None = "auto") -> RunResult:
    """Run ``scenario`` (a bundled id, a YAML path or a document) with ``members`` Monte Carlo
    members (the scenario's dispersions apply when ``members > 1``) and the given seed
    (default: the scenario's). ``progress`` is called with the fraction done. The metrics
    sample at the scenario's rate whatever is kept; ``record_every`` chooses what the
    recording keeps (:func:`run_document`)."""
    _check_run(members, seed)
    doc = scenario_document(scenario, variant=variant, overrides=overrides, record=record)
    return run_document(doc, members=members, seed=seed, progress=progress, record_every=record_every)


def load(path: str | Path) -> xr.Dataset:
    """A Dataset saved by :meth:`RunResult.to_netcdf` or :meth:`SweepResult.to_netcdf`."""
    from attlab.dataset import read_netcdf

    return read_netcdf(path)


# ----------------------------------------------------------------------------- sweeps


def _coordinate(values: list[Any], path: str) -> tuple[tuple[str, ...], np.ndarray]:
    arr = np.asarray(values)
    if arr.dtype.kind in "iub":
        return ("point",), arr.astype(np.float64) if arr.dtype.kind == "b" else arr.astype(np.int32)
    if arr.dtype.kind == "f":
        return ("point",), arr.astype(np.float64)
    if arr.dtype.kind in "US":
        return ("point",), arr.astype(str).astype(object)
    raise ScenarioError(f"sweep {path}: values must be numbers, lists of numbers of one length, or strings")


class SweepResult:
    """The runs of a sweep: one :class:`RunResult` per point of the cross product of the
    swept values, in order (the last path varies fastest)."""

    def __init__(self, paths: list[str], points: list[dict[str, Any]], runs: list[RunResult]):
        self.paths, self.points, self.runs = paths, points, runs

    def to_xarray(self) -> xr.Dataset:
        """The runs stacked along a ``point`` dimension, with one coordinate per swept path
        (named by the path; a list value gets a second axis ``<path>_component``). Time
        axes that differ between points are joined, missing samples NaN."""
        parts = []
        for r in self.runs:
            ds = r.to_xarray()
            parts.append(ds.drop_attrs() if hasattr(ds, "drop_attrs") else ds.assign_attrs({}))
        import xarray as xr

        out = xr.concat(parts, dim="point", join="outer", data_vars="all", coords="different", compat="equals",
                        combine_attrs="drop")
        out = out.assign_coords(point=("point", np.arange(len(self.points), dtype=np.int32)))
        for p in self.paths:
            dims, arr = _coordinate([pt[p] for pt in self.points], p)
            if arr.ndim == 2:
                dims = ("point", f"{p}_component")
            out = out.assign_coords({p: (dims, arr)})
        first = self.runs[0].to_xarray().attrs
        out.attrs = {k: first[k] for k in ("scenario", "source", "seed", "variant", "Conventions")}
        out.attrs["digests"] = " ".join(r.to_xarray().attrs["digest"] for r in self.runs)
        out.attrs["swept_paths"] = " ".join(self.paths)
        return out

    @property
    def metrics(self) -> pd.DataFrame:
        """One row a (point, member): the swept values and every metric."""
        frames = []
        for i, (pt, r) in enumerate(zip(self.points, self.runs)):
            m = r.metrics.reset_index()
            for j, p in enumerate(self.paths):
                m.insert(j, p, [pt[p]] * len(m))
            m.insert(0, "point", i)
            frames.append(m)
        import pandas as pd

        return pd.concat(frames, ignore_index=True).set_index(["point", "member"])

    def to_netcdf(self, path: str | Path) -> Path:
        from attlab.dataset import write_netcdf

        return write_netcdf(self.to_xarray(), path)

    def __repr__(self) -> str:
        return f"<SweepResult over {self.paths}: {len(self.points)} point(s)>"


def sweep(scenario: str | Path | Mapping[str, Any], values: Mapping[str, Sequence[Any]], *,
          variant: str | None = None, members: int = 1, seed: int | None = None,
          overrides: Mapping[str, Any] | None = None, record: Sequence[str] | None = None) -> SweepResult:
    """Run ``scenario`` at every point of the cross product of ``values`` (dotted path ->
    list of values, applied after ``overrides``), ``members`` members each with the same seed."""
    if not values:
        raise ScenarioError("sweep: expected at least one dotted path with a list of values")
    paths = list(values)
    for p in paths:
        if isinstance(values[p], (str, bytes)) or not len(values[p]):
            raise ScenarioError(f"sweep {p}: expected a non-empty list of values")
    points = [dict(zip(paths, combo)) for combo in itertools.product(*(values[p] for p in paths))]
    for p in paths:
        _coordinate([pt[p] for pt in points], p)  # refuse values a coordinate cannot hold, before running
    runs = [run(scenario, variant=variant, members=members, seed=seed, overrides={**(overrides or {}), **pt},
                record=record) for pt in points]
    return SweepResult(paths, points, runs)


# ----------------------------------------------------------------------------- papers


def verify_rows(paper: str | Path | Sequence[str | Path] | None = None, *, jobs: int | None = None) -> list[dict[str, Any]]:
    """The claim rows of a paper folder (``"hu2017"``), scenario ids or files (a list), or
    every bundled paper (``None``), as ``attlab verify --json`` prints them."""
    from attlab.claims import row_json, verify as evaluate_claims

    refs = [] if paper is None else [paper] if isinstance(paper, (str, Path)) else list(paper)
    return [row_json(r) for r in evaluate_claims([str(r) for r in refs], jobs=jobs)]


def verify(paper: str | Path | Sequence[str | Path] | None = None, *, jobs: int | None = None) -> pd.DataFrame:
    """Evaluate the claims of a paper (see :func:`verify_rows`): one row a claim with the
    paper's value, what we measured, the test it applies, whether it holds and its status
    (``ok`` is False for a failed claim or a known mismatch that now holds)."""
    return claims_frame(verify_rows(paper, jobs=jobs))


def claims_frame(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """Claim rows (as ``attlab verify --json`` prints them) as a DataFrame."""
    cols = ["scenario", "claim", "kind", "paper", "bound", "measured", "test", "holds", "status", "ok",
            "relation", "tolerance", "metric", "figure", "quote", "reason"]
    import pandas as pd

    df = pd.DataFrame(rows)
    if df.empty:
        return pd.DataFrame(columns=cols)
    return df[[c for c in cols if c in df.columns] + [c for c in df.columns if c not in cols]]
