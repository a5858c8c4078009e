"""The bundled scenarios: every YAML file under the scenarios folder, by id.

A scenario's id is its path below the folder without ``.yaml`` (``demos/spacecraft_slew``);
the folder is ``$ATTLAB_SCENARIOS``, the ``scenarios/`` folder of this checkout, or the copy
an installed package keeps under its environment's ``share/attitude-lab/scenarios``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from sim_core.scenario import ScenarioError, read_document


#: the scenario the lab opens first (the gallery's first button)
DEFAULT_SCENARIO = "demos/spacecraft_slew"


def scenarios_root() -> Path:
    """``$ATTLAB_SCENARIOS``, the checkout's ``scenarios/``, or for an installed copy the one
    pip put under the environment's ``share/attitude-lab/scenarios``."""
    env = os.environ.get("ATTLAB_SCENARIOS")
    if env:
        return Path(env)
    checkout = Path(__file__).resolve().parents[1] / "scenarios"
    if checkout.is_dir():
        return checkout
    import sys

    return Path(sys.prefix) / "share" / "attitude-lab" / "scenarios"


@dataclass
class Entry:
    id: str
    path: Path
    name: str
    description: str


def entries() -> list[Entry]:
    root = scenarios_root()
    out = []
    for p in sorted(root.rglob("*.yaml")):
        if p.name.startswith("_"):  # shared blocks for `extends:`, not scenarios
            continue
        sid = p.relative_to(root).with_suffix("").as_posix()
        try:
            doc = read_document(p)
            name, desc = str(doc.get("name", sid)), " ".join(str(doc.get("description", "")).split())
        except ScenarioError as e:
            name, desc = sid, f"(unreadable: {e})"
        out.append(Entry(sid, p, name, desc))
    return out


def _is_file(p: Path) -> bool:
    try:
        return p.is_file()
    except (OSError, ValueError):  # a name too long for the file system, a NUL byte
        return False


def resolve(ref: str, files: bool = True) -> Path:
    """A file path (only when ``files``: the command line may name any file, the REST API
    only bundled scenarios), a bundled scenario id, or a scenario name."""
    if files and _is_file(Path(ref)):
        return Path(ref)
    root = scenarios_root()
    cand = root / (ref if ref.endswith(".yaml") else ref + ".yaml")
    if _is_file(cand) and (files or cand.resolve().is_relative_to(root.resolve())):
        return cand
    for e in entries():
        if e.name == ref:
            return e.path
    raise ScenarioError(f"{ref}: no such file or bundled scenario (see `attlab list`)")


def papers() -> list[str]:
    """The bundled paper folders: the top-level folders with at least one scenario with claims."""
    return sorted({e.id.split("/")[0] for e in entries() if "/" in e.id and read_document(e.path).get("claims")})
