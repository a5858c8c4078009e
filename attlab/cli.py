"""``attlab``: list, run and describe scenarios.

::

    attlab list
    attlab run FILE|ID [--set dotted.path=value ...] [--members N] [--seed S] [--out DIR] [--json]
    attlab schema
    attlab verify [PAPER-or-FILE ...] [--json]   (exit 1 when a claim fails or a known mismatch holds)
    attlab claims                              (the papers' claims counted by kind, as in the README)
    attlab report PAPER --out DIR
    attlab serve [--host 127.0.0.1] [--port 8000] [--data DIR] [--workers N] [--dask ADDRESS]
    attlab submit FILE [--server URL] [--members N] [--set ...] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Sequence

# Nothing here imports sim_core at module level: importing it loads (or builds) the kernel
# cache, whose folder --cache-dir may still change (main() applies it first).


def _cmd_list(args) -> int:
    from rich.console import Console

    from sim_core import catalog
    from rich.table import Table

    table = Table("id", "description", box=None, show_header=True)
    for e in catalog.entries():
        table.add_row(e.id, e.description[:100] + ("…" if len(e.description) > 100 else ""))
    Console(width=160).print(table)
    return 0


class _LazyProgress:
    """A rich progress bar that appears only once a run has taken more than a second."""

    def __init__(self, label: str, enabled: bool):
        self.label, self.enabled = label, enabled
        self.t0 = time.perf_counter()
        self.bar = None
        self.task = None

    def __call__(self, frac: float) -> None:
        if not self.enabled:
            return
        if self.bar is None:
            if time.perf_counter() - self.t0 < 1.0:
                return
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                                TimeRemainingColumn(), transient=True)
            self.bar.start()
            self.task = self.bar.add_task(self.label, total=1.0)
        self.bar.update(self.task, completed=frac)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


#: a recording stride past any run's length: the run keeps its first and final samples only
_FINAL_ONLY = 2**62


def _cmd_run(args) -> int:
    from sim_core.scenario import ScenarioError, parse_override

    from attlab.api import run_document, scenario_document
    from attlab.output import ChunkWriter

    try:
        overrides = dict(parse_override(s) for s in args.set or [])
        document = scenario_document(args.file, overrides=overrides)
        if args.members < 1:
            raise ScenarioError(f"--members: expected a whole number >= 1, got {args.members}")
        if args.seed is not None and not 0 <= args.seed < 2**63:
            raise ScenarioError(f"--seed: expected a whole number from 0 to 2**63 - 1, got {args.seed}")
        if args.record_every is not None and args.record_every < 1:
            raise ScenarioError(f"--record-every: expected a whole number >= 1, got {args.record_every}")
        if args.out:
            _check_out_dir(Path(args.out))
            _check_out_space(Path(args.out), document, args.members, args.seed, args.record_every)
        name = document.scenario.name
    except ScenarioError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    prog = _LazyProgress(name, enabled=sys.stderr.isatty() or not args.json)
    try:  # large batches run in member chunks (sim_core/batch.py), merged into one result
        keep = (args.record_every or "auto") if args.out else _FINAL_ONLY
        writer = ChunkWriter(Path(args.out)) if args.out else None
        result = run_document(document, members=args.members, seed=args.seed, progress=prog, record_every=keep,
                              on_chunk=writer.add if writer else None)
    except ScenarioError as e:
        prog.close()
        print(f"error: {e}", file=sys.stderr)
        return 2
    prog.close()
    summary = result.summary()
    if args.out:
        try:
            summary["files"] = writer.finish(result.raw)
        except OSError as e:
            print(f"error: --out {args.out}: cannot write the results there: {e.strerror or e}", file=sys.stderr)
            return 2
    if args.json:
        print(json.dumps(summary))
    else:
        _print_summary(summary)
    return 0 if result.status == "done" else 3


def _check_out_space(out: Path, document, members: int, seed, record_every) -> None:
    """Fail before the run when the recording --out would write cannot fit on its disk (it
    is written chunk by chunk, so memory holds one chunk; the disk holds all of it, about
    twice over while the NPZ is merged)."""
    import shutil

    from sim_core.batch import default_record_every, kept_every, record_bytes_per_member
    from sim_core.scenario import ScenarioError
    from sim_core.simulation import Simulation

    probe = Simulation.from_document(document.doc, members=1, seed=seed, source=document.source, disperse=False)
    every = record_every or default_record_every(probe, members)
    need = 2 * record_bytes_per_member(probe, record_every=every) * members
    free = shutil.disk_usage(out).free
    if need > free:
        samples = probe.n_steps // kept_every(probe, every) + 2
        raise ScenarioError(f"--out {out}: the recording would take about {need / 2e9:.3g} GB ({members} members × "
                            f"{samples} samples), twice that while it is merged, and {free / 1e9:.3g} GB are free: "
                            "record fewer signals (record) or every n-th step (--record-every)")


def _check_out_dir(out: Path) -> None:
    """Fail before the run, not after it, when ``--out`` cannot hold the results."""
    import os

    from sim_core.scenario import ScenarioError

    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as e:
        raise ScenarioError(f"--out {out}: cannot write the results there: {e.strerror or e}") from None


def _print_summary(s: dict) -> None:
    from rich.console import Console

    c = Console()
    c.print(f"[bold]{s['scenario']}[/bold]  status: {s['status']}  members: {s['members']}  "
            f"t = {s['t_final']:.3f} s  steps: {s['steps']}  wall: {s['wall_time']:.2f} s")
    if s["members"] == 1:
        for k, v in s["metrics"].items():
            c.print(f"  {k}: {v}")
        for k in ("q", "omega", "euler", "p"):
            if k in s["final"]:
                c.print(f"  final {k}: {s['final'][k]}")
    else:
        for k, st in (s["statistics"] or {}).items():
            c.print(f"  {k}: mean {st['mean']}  std {st['std']}  p95 {st['p95']}")
    if "files" in s:
        c.print(f"  wrote {', '.join(s['files'].values())}")


def _cmd_schema(args) -> int:
    from sim_core.scenario import Scenario

    print(json.dumps(Scenario.model_json_schema(), indent=2))
    return 0


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        if v == float("inf"):
            return "never"
        return f"{v:.4g}"
    return str(v)


def _cmd_verify(args) -> int:
    from sim_core.scenario import ScenarioError

    from attlab.api import verify_rows

    try:
        rows = verify_rows(args.refs, jobs=args.jobs)
    except ScenarioError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        from rich.console import Console
        from rich.table import Table

        t = Table("case", "claim", "kind", "paper", "measured", "test", "holds", "status", box=None)
        for r in rows:
            style = {"holds": "green", "FAILED": "bold red", "mismatch": "yellow", "NOW-HOLDS": "bold magenta"}[r["status"]]
            measured = r.get("measured_text") or _fmt(r["measured"])
            t.add_row(r["scenario"], r["claim"], r["kind"], _fmt(r["paper"]), measured, r["test"],
                      "yes" if r["holds"] else "no", f"[{style}]{r['status']}[/{style}]")
        Console(width=160).print(t)
        bad = [r for r in rows if not r["ok"]]
        if bad:
            print(f"{len(bad)} claim(s) not as declared: " + ", ".join(f"{r['scenario']}:{r['claim']} ({r['status']})" for r in bad),
                  file=sys.stderr)
    return 1 if any(not r["ok"] for r in rows) else 0


def _cmd_claims(args) -> int:
    from attlab.claims import claims_table

    print(claims_table())
    return 0


def _cmd_report(args) -> int:
    from sim_core.scenario import ScenarioError

    from attlab.report import write_report

    try:
        index = write_report(args.paper, Path(args.out), jobs=args.jobs)
    except ScenarioError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {index}")
    return 0


def _cmd_serve(args) -> int:
    import uvicorn

    from server.config import ServerConfig
    from sim_core import kernel_cache
    from web.app import create_lab_app

    kernel_cache.ensure()  # load or build the kernels here, before any worker process starts
    cfg = dict(data_dir=Path(args.data), dask_address=args.dask, max_attempts=args.max_attempts,
               cors_origins=args.cors_origin or [])
    try:
        limits = _parse_limits(args.limit or [])
    except ValueError as e:
        print(f"error: --limit: {e}", file=sys.stderr)
        return 2
    if limits:
        from server.config import Limits

        cfg["limits"] = Limits(**limits)
    if args.workers:
        cfg["workers"] = args.workers
    if args.chunk_members:
        cfg["chunk_members"] = args.chunk_members
    try:
        app = create_lab_app(ServerConfig(**cfg), max_sessions=args.max_sessions,
                             idle_timeout=args.idle_timeout, max_per_client=args.max_sessions_per_client)
    except OSError as e:
        print(f"error: data directory {args.data}: {e.strerror or e}", file=sys.stderr)
        return 2
    print(f"Attitude Lab on http://{args.host}:{args.port}/  (API docs at /docs, data in {args.data})", flush=True)
    # X-Forwarded-For is believed only from a proxy the operator names: otherwise any client
    # could claim another address (and pass the per-client session cap)
    proxies = ",".join(args.forwarded_allow_ips or [])
    builder = kernel_cache.build_parts_in_background()  # a cold machine: the compiled loops, while the lab serves
    try:
        uvicorn.run(app, host=args.host, port=args.port, log_level=args.log_level,
                    proxy_headers=bool(proxies), forwarded_allow_ips=proxies or None)
    finally:
        if builder is not None and builder.poll() is None:
            builder.terminate()  # a loop half-built is rebuilt by the next process that runs it
    return 0


def _parse_limits(items: list[str]) -> dict:
    from server.config import Limits

    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or name not in Limits.model_fields:
            raise ValueError(f"{item!r}: expected NAME=NUMBER with NAME one of {sorted(Limits.model_fields)}")
        try:
            out[name] = float(value)
        except ValueError:
            raise ValueError(f"{item!r}: {value!r} is not a number") from None
    return out


def _cmd_submit(args) -> int:
    from sim_core.scenario import ScenarioError, parse_override, read_document

    from sim_core import catalog
    from server.client import LabClient, LabError

    try:
        path = catalog.resolve(args.file)
        doc = read_document(path)
        overrides = dict(parse_override(s) for s in args.set or [])
    except ScenarioError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    lab = LabClient(args.server)
    try:
        job = lab.submit(doc, members=args.members, seed=args.seed, overrides=overrides)
    except LabError as e:
        detail = e.detail if isinstance(e.detail, str) else "; ".join(f"{d['path']}: {d['message']}" for d in e.detail)
        print(f"error: {path}: {detail}", file=sys.stderr)
        return 2
    except Exception as e:
        print(f"error: cannot reach {args.server}: {e}", file=sys.stderr)
        return 2
    from rich.progress import Progress

    status = "queued"
    with Progress(transient=True) as bar:
        task = bar.add_task(f"job {job}", total=1.0)
        for ev in lab.events(job):
            bar.update(task, completed=ev["progress"], description=f"job {job} {ev['status']}")
            status = ev["status"]
    info = lab.job(job)
    if info["status"] not in ("done", "diverged"):
        print(f"job {job} {info['status']}: {info['error']}", file=sys.stderr)
        return 1
    files = lab.download(job, args.out) if args.out else {}
    print(json.dumps({"job": job, "status": info["status"], "files": files}))
    return 0 if status == "done" else 3


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="attlab", description="Attitude Lab: attitude-control simulations")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="bundled scenarios with one-line descriptions").set_defaults(func=_cmd_list)
    r = sub.add_parser("run", help="run a scenario file or bundled scenario id")
    r.add_argument("file")
    r.add_argument("--set", action="append", metavar="PATH=VALUE", help="override a field by dotted path")
    r.add_argument("--members", type=int, default=1, help="Monte Carlo members (uses the scenario's dispersions)")
    r.add_argument("--seed", type=int, default=None)
    r.add_argument("--out", default=None, help="write signals.csv, signals.npz and summary.json here")
    r.add_argument("--json", action="store_true", help="print the summary as JSON")
    r.add_argument("--record-every", type=int, default=None, metavar="N",
                   help="with --out: keep every N-th step (default: the scenario's stride for one member, "
                        "about 1,000 samples a member for a Monte Carlo run); the metrics sample at the "
                        "scenario's rate whatever is kept, and without --out only the final state is kept")
    _add_cache_dir(r)
    r.set_defaults(func=_cmd_run)
    sub.add_parser("schema", help="print the scenario JSON Schema").set_defaults(func=_cmd_schema)
    v = sub.add_parser("verify", help="run the paper claims and compare with the paper")
    v.add_argument("refs", nargs="*", metavar="PAPER-or-FILE", help="paper folder (hu2017), scenario id or file")
    v.add_argument("--json", action="store_true")
    v.add_argument("--jobs", type=int, default=None, help="worker processes (default: one per core)")
    _add_cache_dir(v)
    v.set_defaults(func=_cmd_verify)
    sv = sub.add_parser("serve", help="start the lab server (REST API, batch jobs, share links)")
    sv.add_argument("--host", default="127.0.0.1")
    sv.add_argument("--port", type=int, default=8000)
    sv.add_argument("--data", default="lab-data", help="SQLite file and results go here")
    sv.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per core)")
    sv.add_argument("--dask", default=None, metavar="ADDRESS", help="send chunks to this Dask scheduler instead")
    sv.add_argument("--chunk-members", type=int, default=None, help="members per chunk at most (default 2000)")
    sv.add_argument("--max-attempts", type=int, default=2, help="runs of a chunk whose worker died (2: retry once)")
    sv.add_argument("--max-sessions", type=int, default=40, help="live sessions at once")
    sv.add_argument("--cors-origin", action="append", metavar="ORIGIN", help="allow this origin by CORS (default: none)")
    sv.add_argument("--max-sessions-per-client", type=int, default=5, help="live sessions one client address may hold")
    sv.add_argument("--idle-timeout", type=float, default=120.0, help="seconds before an unwatched live session is closed")
    sv.add_argument("--log-level", default="warning")
    sv.add_argument("--forwarded-allow-ips", action="append", metavar="ADDRESS",
                    help="trust X-Forwarded-For from this reverse proxy (default: from nobody)")
    sv.add_argument("--limit", action="append", metavar="NAME=VALUE",
                    help="change one of the request limits (server/config.py), e.g. max_response_bytes=1e8")
    _add_cache_dir(sv)
    sv.set_defaults(func=_cmd_serve)
    sb = sub.add_parser("submit", help="submit a scenario to a lab server and download its results")
    sb.add_argument("file")
    sb.add_argument("--server", default="http://127.0.0.1:8000")
    sb.add_argument("--members", type=int, default=1)
    sb.add_argument("--seed", type=int, default=None)
    sb.add_argument("--set", action="append", metavar="PATH=VALUE")
    sb.add_argument("--out", default=None)
    sb.set_defaults(func=_cmd_submit)
    cl = sub.add_parser("claims", help="count the papers' claims by kind (the README's table), without running them")
    cl.set_defaults(func=_cmd_claims)
    rp = sub.add_parser("report", help="the paper's figures as PNG and an index.html with the claims")
    rp.add_argument("paper")
    rp.add_argument("--out", required=True)
    rp.add_argument("--jobs", type=int, default=None)
    _add_cache_dir(rp)
    rp.set_defaults(func=_cmd_report)
    return p


def _add_cache_dir(p: argparse.ArgumentParser) -> None:
    p.add_argument("--cache-dir", default=None, metavar="DIR",
                   help="keep compiled kernels here (default: $ATTLAB_CACHE_DIR or the user's cache folder)")


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "cache_dir", None):
        if "sim_core" in sys.modules:
            print("error: --cache-dir must be given before the lab's core is loaded", file=sys.stderr)
            return 2
        import os

        os.environ["ATTLAB_CACHE_DIR"] = str(Path(args.cache_dir).resolve())
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
