"""The reference documentation builds with warnings as errors, and its generated pages hold
what they are generated from (the OpenAPI paths, the schema's models, every claim)."""

import html
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _text(path: Path) -> str:
    return html.unescape(re.sub(r"<[^>]+>", " ", path.read_text()))


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(ROOT / "mkdocs.yml"), "-d", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "WARNING" not in r.stderr, r.stderr
    return out


def test_rest_page_lists_every_endpoint(site, tmp_path):
    from server.app import create_app
    from server.config import ServerConfig

    doc = create_app(ServerConfig(data_dir=tmp_path, workers=1)).openapi()
    page = _text(site / "reference" / "rest-api" / "index.html")
    for path, ops in doc["paths"].items():
        for method in ops:
            assert f"{method.upper()} {path}" in page


def test_scenario_page_has_every_model(site):
    from sim_core.scenario import Scenario

    page = _text(site / "reference" / "scenario-format" / "index.html")
    for name in Scenario.model_json_schema()["$defs"]:
        assert re.search(rf"\b{re.escape(name)}\b", page), name
    assert "divergence_limit" in page


def test_paper_pages_have_every_claim(site):
    from attlab.claims import PAPERS

    for folder in PAPERS:
        page = _text(site / "papers" / folder / "index.html")
        files = [p for p in sorted((ROOT / "scenarios" / folder).glob("*.yaml")) if not p.name.startswith("_")]
        ids = [c["id"] for p in files for c in (yaml.safe_load(p.read_text()) or {}).get("claims", [])]
        assert ids, folder
        for cid in ids:
            assert cid in page, (folder, cid)


def test_docstrings_are_rendered(site):
    api = _text(site / "reference" / "python-api" / "index.html")
    assert "attlab.api.run" in (site / "reference" / "python-api" / "index.html").read_text()
    assert "members" in api and "to_xarray" in api and "plot_signal" in api and "replay_html" in api
    comp = _text(site / "reference" / "components" / "index.html")
    for cls in ("Plant", "Controller", "Observer", "DisturbanceTerm", "load_plugins"):
        assert cls in comp
