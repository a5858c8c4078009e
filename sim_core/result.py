"""The outcome of a run: recorded signals, metrics, events and per-member status."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class MemberStatus:
    status: str = "done"  # done | diverged
    signal: str | None = None  # the state block that left the finite/limit range
    time: float | None = None


@dataclass
class Result:
    scenario: str
    t: np.ndarray
    signals: dict[str, np.ndarray]
    metrics: dict[str, np.ndarray]
    events: list[tuple[float, str, Any]]
    members: list[MemberStatus]
    member_offset: int = 0
    wall_time: float = 0.0
    steps: int = 0
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def status(self) -> str:
        return "diverged" if any(m.status == "diverged" for m in self.members) else "done"

    @property
    def n_members(self) -> int:
        return len(self.members)

    @classmethod
    def concatenate(cls, parts: list["Result"]) -> "Result":
        """Member chunks of one run (same scenario, times and signals) as one Result."""
        first = parts[0]
        return cls(
            scenario=first.scenario,
            t=first.t,
            signals={k: np.concatenate([p.signals[k] for p in parts], axis=0) for k in first.signals},
            metrics={k: np.concatenate([p.metrics[k] for p in parts], axis=0) for k in first.metrics},
            events=list(first.events),
            members=[m for p in parts for m in p.members],
            member_offset=first.member_offset,
            wall_time=sum(p.wall_time for p in parts),
            steps=first.steps,
            info=_merged_path(parts),
        )

    def final(self, name: str) -> np.ndarray:
        return self.signals[name][:, -1]

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary: status, final value of every signal, metrics and statistics."""

        def clean(a):
            a = np.asarray(a, dtype=float)
            return [None if not np.isfinite(v) else float(v) for v in a.ravel()] if a.ndim else (
                None if not np.isfinite(a) else float(a))

        def nest(a):
            a = np.asarray(a, dtype=float)
            return np.where(np.isfinite(a), a, np.nan).tolist() if a.size else []

        single = self.n_members == 1
        final = {k: (nest(v[0, -1]) if single else nest(v[:, -1])) for k, v in self.signals.items()}
        for k, v in final.items():
            final[k] = _none_nan(v)
        metrics = {k: (clean(v)[0] if single else clean(v)) for k, v in self.metrics.items()}
        stats = {}
        for k, v in self.metrics.items():
            v = np.asarray(v, dtype=float)
            fin = v[np.isfinite(v)]
            stats[k] = {
                "mean": float(fin.mean()) if fin.size else None,
                "std": float(fin.std()) if fin.size else None,
                "min": float(fin.min()) if fin.size else None,
                "max": float(fin.max()) if fin.size else None,
                "p5": float(np.percentile(fin, 5)) if fin.size else None,
                "p50": float(np.percentile(fin, 50)) if fin.size else None,
                "p95": float(np.percentile(fin, 95)) if fin.size else None,
                "non_finite": int(v.size - fin.size),
            }
        return {
            "scenario": self.scenario,
            "status": self.status,
            "members": self.n_members,
            "member_offset": self.member_offset,
            "t_final": float(self.t[-1]) if len(self.t) else 0.0,
            "steps": self.steps,
            "wall_time": self.wall_time,
            "compiled": self.info.get("compiled"),
            **({"not_compiled": self.info["not_compiled"]} if self.info.get("not_compiled") else {}),
            "final": final,
            "metrics": metrics,
            "statistics": stats if not single else None,
            "member_status": [m.__dict__ for m in self.members],
            "events": [{"t": t, "path": p, "value": v} for t, p, v in self.events],
        }


def _merged_path(parts: list["Result"]) -> dict[str, Any]:
    """Which path the chunks ran: compiled only if every chunk was."""
    reasons = [p.info["not_compiled"] for p in parts if p.info.get("not_compiled")]
    out: dict[str, Any] = {"compiled": all(p.info.get("compiled", False) for p in parts)}
    if reasons:
        out["not_compiled"] = reasons[0]
    return out


def _none_nan(v):
    if isinstance(v, list):
        return [_none_nan(x) for x in v]
    return None if (isinstance(v, float) and not np.isfinite(v)) else v
