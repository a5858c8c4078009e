"""Write a :class:`~sim_core.result.Result` to disk: signals as CSV and NPZ, a JSON summary."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from sim_core.result import Result


def signal_columns(result: Result) -> list[tuple[str, str, tuple]]:
    cols = []
    for name, arr in result.signals.items():
        comp_shape = arr.shape[2:]
        if not comp_shape:
            cols.append((name, name, ()))
        else:
            for idx in np.ndindex(comp_shape):
                cols.append((f"{name}_{'_'.join(map(str, idx))}", name, idx))
    return cols


def write_csv(result: Result, path: Path, append: bool = False) -> None:
    """One row per member and sample; ``append`` adds a later member chunk's rows."""
    cols = signal_columns(result)
    with open(path, "a" if append else "w", newline="") as fh:
        w = csv.writer(fh)
        if not append:
            w.writerow(["member", "t"] + [c[0] for c in cols])
        for b in range(result.n_members):
            block = [result.t] + [result.signals[n][b][(slice(None),) + idx] for _, n, idx in cols]
            for row in zip(*block):
                w.writerow([b + result.member_offset] + [repr(float(v)) for v in row])


def write_npz(result: Result, path: Path) -> None:
    np.savez_compressed(path, t=result.t, **{k: v for k, v in result.signals.items()})


class ChunkWriter:
    """The files of :func:`write_all`, written chunk by chunk while a large run goes: each
    member chunk's rows are appended to ``signals.csv`` and its arrays kept in a part file;
    :meth:`finish` merges the parts into ``signals.npz`` an array at a time
    (:func:`~attlab.npz_stream.stream_concatenate`). :meth:`add` returns the chunk with only
    its final sample, which is all the run's summary needs, so a run's memory is bounded by
    one chunk, not by its members."""

    def __init__(self, out: Path):
        self.out = out
        self.parts: list[Path] = []
        self.out.mkdir(parents=True, exist_ok=True)
        self._parts_dir = out / ".parts"
        self._parts_dir.mkdir(exist_ok=True)
        self.files = {"csv": out / "signals.csv", "npz": out / "signals.npz", "summary": out / "summary.json"}
        self._t: np.ndarray | None = None
        self._keys: list[str] = []

    def add(self, part: Result) -> Result:
        write_csv(part, self.files["csv"], append=bool(self.parts))
        path = self._parts_dir / f"part-{len(self.parts):05d}.npz"
        np.savez(path, **part.signals)
        self.parts.append(path)
        if self._t is None:
            self._t, self._keys = part.t, list(part.signals)
        return Result(scenario=part.scenario, t=part.t[-1:], signals={k: v[:, -1:] for k, v in part.signals.items()},
                      metrics=part.metrics, events=part.events, members=part.members,
                      member_offset=part.member_offset, wall_time=part.wall_time, steps=part.steps, info=part.info)

    def finish(self, result: Result) -> dict[str, str]:
        """Merge the parts, write the summary of ``result`` (the run of every chunk)."""
        from attlab.npz_stream import stream_concatenate

        tmp = self.out / "signals.tmp.npz"
        stream_concatenate(tmp, self.parts, self._keys, {"t": self._t})
        tmp.replace(self.files["npz"])
        for p in self.parts:
            p.unlink(missing_ok=True)
        self._parts_dir.rmdir()
        self.files["summary"].write_text(json.dumps(result.summary(), indent=2))
        return {k: str(v) for k, v in self.files.items()}


def write_all(result: Result, out: Path) -> dict[str, str]:
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": out / "signals.csv", "npz": out / "signals.npz", "summary": out / "summary.json"}
    write_csv(result, files["csv"])
    write_npz(result, files["npz"])
    files["summary"].write_text(json.dumps(result.summary(), indent=2))
    return {k: str(v) for k, v in files.items()}
