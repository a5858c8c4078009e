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


def write_csv(result: Result, path: Path) -> None:
    cols = signal_columns(result)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["member", "t"] + [c[0] for c in cols])
        for b in range(result.n_members):
            block = [result.t] + [result.signals[n][b][(slice(None),) + idx] for _, n, idx in cols]
            for row in zip(*block):
                w.writerow([b + result.member_offset] + [repr(float(v)) for v in row])


def write_npz(result: Result, path: Path) -> None:
    np.savez_compressed(path, t=result.t, **{k: v for k, v in result.signals.items()})


def write_all(result: Result, out: Path) -> dict[str, str]:
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": out / "signals.csv", "npz": out / "signals.npz", "summary": out / "summary.json"}
    write_csv(result, files["csv"])
    write_npz(result, files["npz"])
    files["summary"].write_text(json.dumps(result.summary(), indent=2))
    return {k: str(v) for k, v in files.items()}
