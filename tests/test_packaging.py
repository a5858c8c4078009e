"""What an installed (not checked-out) copy needs: every module it imports declared, and every
bundled scenario folder shipped with it (pyproject.toml's data-files, which sim_core/catalog.py
reads from the environment's share/attitude-lab/scenarios)."""

import sys

from tests.conftest import ROOT, SCENARIOS

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def test_every_scenario_folder_is_installed_with_the_package():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["data-files"]
    shipped = {dest.rsplit("/", 1)[1]: globs for dest, globs in cfg.items()}
    folders = sorted(p.name for p in SCENARIOS.iterdir() if p.is_dir())
    assert sorted(shipped) == folders
    for name in folders:
        assert shipped[name] == [f"scenarios/{name}/*.yaml"]
        assert not [p for p in (SCENARIOS / name).rglob("*") if p.is_dir()], f"{name}: sub-folders are not shipped"
