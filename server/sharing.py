"""Share links: the canonical JSON of (scenario document, variant, overrides, seed, event
timeline) and its content address.

Canonical JSON: keys sorted, no whitespace, UTF-8, numbers as Python prints them (integral
floats written as floats). The id is the first 20 hex digits of its SHA-256, so the same
content always gets the same id and different content (barring a 2⁻⁸⁰ collision) another.

A timeline's events under ``lab.`` (a live session's comparison and Monte Carlo ensemble,
``lab.compare``, ``lab.ensemble``) are not Simulation switches: :func:`split_events` sets
them apart, so that only the others are checked against the scenario here; the live lab
checks and applies its own."""

from __future__ import annotations

import hashlib
import json
from typing import Any


def canonical_json(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def share_id(canonical: str) -> str:
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()[:20]


LAB_PREFIX = "lab."


def split_events(events: list | None) -> tuple[list, list]:
    """(Simulation switch events, lab events under ``lab.``) of a timeline, each in order."""
    sim, lab = [], []
    for e in events or []:
        (lab if str(e.get("path", "")).startswith(LAB_PREFIX) else sim).append(e)
    return sim, lab


def renumber(err, events: list, prefix: str) -> None:
    """Make a RequestError's ``prefix.N`` paths, N counted among the switch events only,
    index the whole timeline ``events``."""
    idx = [i for i, ev in enumerate(events or []) if not str(ev.get("path", "")).startswith(LAB_PREFIX)]
    for e in getattr(err, "errors", None) or []:
        head, _, n = str(e.get("path", "")).rpartition(".")
        if head == prefix and n.isdigit() and int(n) < len(idx):
            e["path"] = f"{prefix}.{idx[int(n)]}"
