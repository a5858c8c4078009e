"""MkDocs hook: pages generated at build time from the lab's own descriptions.

- ``reference/scenario-format.md`` from the scenario JSON Schema (``attlab schema``);
- ``reference/rest-api.md`` from the server's OpenAPI document;
- ``papers/<paper>.md``, one a paper, with the claims table read from its scenario files
  (nothing is run).

Nothing is written into the source tree: the pages exist only in the build.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any


def _cell(text: Any) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _type(s: dict) -> str:
    """A JSON Schema node as a short type expression."""
    if "$ref" in s:
        name = s["$ref"].rsplit("/", 1)[-1]
        return f"[{name}](#{name.lower()})"
    if "const" in s:
        return f"`{json.dumps(s['const'])}`"
    if "enum" in s:
        return " \\| ".join(f"`{json.dumps(v)}`" for v in s["enum"])
    for key in ("anyOf", "oneOf"):
        if key in s:
            return " or ".join(_type(x) for x in s[key])
    t = s.get("type", "any")
    if t == "array":
        return f"list of {_type(s.get('items', {}))}"
    if t == "object" and "additionalProperties" in s and isinstance(s["additionalProperties"], dict):
        return f"mapping of {_type(s['additionalProperties'])}"
    return str(t)


def _bounds(s: dict) -> str:
    marks = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}
    return ", ".join(f"{m} {s[k]}" for k, m in marks.items() if k in s)


def _model_table(name: str, s: dict) -> list[str]:
    lines = [f"### {name}", ""]
    if s.get("description"):
        lines += [_cell(s["description"]), ""]
    props = s.get("properties", {})
    if not props:
        return lines + [f"Type: {_type(s)}", ""]
    required = set(s.get("required", []))
    lines += ["| field | type | default | description |", "|---|---|---|---|"]
    for field, p in props.items():
        default = "required" if field in required else f"`{json.dumps(p['default'])}`" if "default" in p else ""
        desc = " ".join(x for x in (p.get("description", ""), _bounds(p)) if x)
        lines.append(f"| `{field}` | {_type(p)} | {_cell(default)} | {_cell(desc)} |")
    return lines + [""]


def scenario_format() -> str:
    from sim_core.scenario import Scenario

    schema = Scenario.model_json_schema()
    lines = ["# Scenario format", "",
             "Generated from the scenario JSON Schema (`attlab schema` prints it). A scenario file is YAML "
             "with these fields; components are chosen by `kind`, and their parameter models follow "
             "(including those of installed component packages).", "",
             "## Scenario", ""]
    lines += _model_table("Scenario", schema)[2:]
    lines += ["## Parts", ""]
    for name, sub in sorted(schema.get("$defs", {}).items()):
        lines += _model_table(name, sub)
    return "\n".join(lines)


def rest_api() -> str:
    from server.app import create_app
    from server.config import ServerConfig

    with tempfile.TemporaryDirectory() as d:
        doc = create_app(ServerConfig(data_dir=Path(d), workers=1)).openapi()
    lines = ["# REST API", "", f"Generated from the server's OpenAPI document ({_cell(doc['info']['title'])} "
             f"{doc['info']['version']}; a running server serves it at `/openapi.json` and `/docs`).", "",
             _cell(doc["info"].get("description", "")), "", "## Endpoints", ""]
    for path, ops in doc["paths"].items():
        for method, op in ops.items():
            lines += [f"### `{method.upper()} {path}`", ""]
            if op.get("summary"):
                lines += [f"**{_cell(op['summary'])}**", ""]
            if op.get("description"):
                lines += [op["description"].strip(), ""]
            params = op.get("parameters", [])
            if params:
                lines += ["| parameter | in | type | required | description |", "|---|---|---|---|---|"]
                for p in params:
                    lines.append(f"| `{p['name']}` | {p['in']} | {_type(p.get('schema', {}))} | "
                                 f"{'yes' if p.get('required') else 'no'} | {_cell(p.get('description', ''))} |")
                lines.append("")
            body = op.get("requestBody", {}).get("content", {})
            for mime, c in body.items():
                lines += [f"Request body ({mime}): {_type(c.get('schema', {}))}", ""]
            lines += ["| response | description | body |", "|---|---|---|"]
            for code, r in op.get("responses", {}).items():
                schemas = [_type(c.get("schema", {})) for c in r.get("content", {}).values()]
                lines.append(f"| {code} | {_cell(r.get('description', ''))} | {', '.join(schemas)} |")
            lines.append("")
    lines += ["## Schemas", ""]
    for name, sub in sorted(doc.get("components", {}).get("schemas", {}).items()):
        lines += _model_table(name, sub)
    return "\n".join(lines)


def paper_page(folder: str, title: str) -> str:
    from attlab.claims import claim_files
    from sim_core.scenario import read_document, validate

    lines = [f"# {title}", "", f"The claims of the scenarios in `scenarios/{folder}/`, read from the files. "
             f"`attlab verify {folder}` (or `attlab.verify(\"{folder}\")`) evaluates every one and shows paper "
             "against measured.", ""]
    for path in claim_files([folder]):
        sc = validate(read_document(path), str(path))
        lines += [f"## {sc.name}", "", f"`{folder}/{path.stem}`: {_cell(sc.description)}", "",
                  "| claim | kind | the paper says | figure | metric | test | reason |", "|---|---|---|---|---|---|---|"]
        for c in sc.claims:
            lines.append(f"| {_cell(c.id)} | {c.kind} | {_cell(c.quote)} | {_cell(c.figure or '')} | `{_cell(c.metric)}` "
                         f"| {_cell(_test(c))} | {_cell(c.reason or '')} |")
        lines.append("")
    return "\n".join(lines)


def _test(c) -> str:
    from attlab.claims import claim_test

    return claim_test(c)


def papers() -> dict[str, str]:
    from attlab.claims import PAPERS

    return dict(PAPERS)


def on_files(files, config):
    """Add the generated pages to the build."""
    from mkdocs.structure.files import File

    pages = {"reference/scenario-format.md": scenario_format(), "reference/rest-api.md": rest_api()}
    for folder, title in papers().items():
        pages[f"papers/{folder}.md"] = paper_page(folder, title)
    for uri, text in pages.items():
        files.append(File.generated(config, uri, content=text))
    return files
