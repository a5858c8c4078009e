"""Large Monte Carlo batches run as consecutive member chunks, merged into one Result.

One batched integration is fastest while its arrays stay in cache: throughput per member
rises from 100 to about 10,000 members and falls beyond (bench/bench_scaling.py). The
recording also grows with members × samples × signals. :func:`run_batch` therefore runs
members ``0 .. N-1`` in chunks of at most ``chunk_members`` (default: 10,000, fewer when the
recorded signals of a chunk would pass ``max_record_bytes``), each a Simulation with its own
``member_offset``; since every member draws its dispersions and noise from its own
counter-based stream, the merged result is the same as one batch of N.
"""

from __future__ import annotations

import time
from typing import Callable

import numpy as np

from sim_core.result import Result
from sim_core.scenario import ScenarioError
from sim_core.simulation import Simulation
from sim_core.streaming_metrics import whole_series_signals

CHUNK_MEMBERS = 10_000
#: the samples a member of a Monte Carlo run keeps by default (the metrics sample at their own rate)
MC_SAMPLES = 1_000
MAX_RECORD_BYTES = 2 * 1024**3  # the recording of one chunk
MAX_RESULT_BYTES = 4 * 1024**3  # the recording of a whole run (attlab run keeps it in memory)


def default_record_every(sim: Simulation, members: int) -> int | None:
    """The recording stride a run keeps unless told: the scenario's for a single run; for a
    Monte Carlo batch, at most about :data:`MC_SAMPLES` samples a member."""
    if members <= 1:
        return None
    return max(sim.record_every, -(-sim.n_steps // MC_SAMPLES))


def kept_every(sim: Simulation, record_every: int | None) -> int:
    """The stride :meth:`Simulation.run` keeps for ``record_every`` (a multiple of the metrics')."""
    every = sim.record_every
    return every if record_every is None else every * max(1, -(-int(record_every) // every))


def record_bytes_per_member(sim: Simulation, names: list[str] | None = None, record_every: int | None = None) -> int:
    """Bytes the recording of one member of a run like ``sim`` takes: float64 samples of the
    recorded signals (``names``; default the scenario's ``record``, else every signal, as
    :meth:`Simulation.run` records), every ``record_every``-th step (default the scenario's),
    and the series that metrics needing the whole of it keep at the metrics' rate
    (:func:`~sim_core.streaming_metrics.whole_series_signals`)."""
    names = names if names is not None else sim.scenario.record
    sig = sim.signals_now()
    keep = set(n for n in (names if names is not None else sig) if n in sig)
    keep |= {m.signal for m in sim.scenario.metrics if m.signal in sig}
    size = lambda n: int(np.prod(sig[n].shape[1:], dtype=int)) * 8  # noqa: E731
    samples = sim.n_steps // kept_every(sim, record_every) + 2
    whole = sum(size(n) for n in whole_series_signals(sim.scenario.metrics) if n in sig)
    return max(1, sum(size(n) for n in keep) * samples + whole * (sim.n_steps // sim.record_every + 2))


def check_record_size(per_member: int, members: int, samples: int, limit: int = MAX_RESULT_BYTES) -> None:
    """Refuse, before anything runs, a recording larger than ``limit`` bytes."""
    total = per_member * members
    if total > limit:
        raise ScenarioError(
            f"record: the recording would take {total / 1e9:.3g} GB ({members} members × {samples} samples × "
            f"{per_member // max(samples, 1)} bytes); at most {limit / 1e9:.3g} GB: record fewer signals (record) "
            "or every n-th step (integrator.record_every)")


def chunk_size(sim: Simulation, members: int, chunk_members: int | None = None,
               max_record_bytes: int = MAX_RECORD_BYTES, per_member: int | None = None) -> int:
    """Members per chunk for a run of ``members`` like ``sim`` (one member is enough)."""
    size = chunk_members or CHUNK_MEMBERS
    per_member = per_member or record_bytes_per_member(sim)
    return int(max(1, min(size, members, max_record_bytes // per_member)))


def run_batch(doc: dict, members: int, seed: int | None = None, source: str = "scenario",
              chunk_members: int | None = None, progress: Callable[[float], None] | None = None,
              record_every: int | None = None, on_chunk: Callable[[Result], Result] | None = None) -> Result:
    """Members ``0 .. members-1`` of ``doc``, chunked; the same result as one batch, keeping
    every ``record_every``-th step (default the scenario's stride; see
    :func:`default_record_every` for what a user's Monte Carlo run keeps). A recording past
    :data:`MAX_RESULT_BYTES` is refused (:class:`ScenarioError`) first. ``on_chunk`` sees each
    chunk's result as it completes and returns what the run keeps of it (e.g. a writer that
    puts the recording on disk and keeps only the final sample)."""
    keep = on_chunk or (lambda r: r)
    probe = Simulation.from_document(doc, members=1, seed=seed, source=source, disperse=members > 1)
    per_member = record_bytes_per_member(probe, record_every=record_every)
    if on_chunk is None:  # kept in memory: the whole recording must fit
        check_record_size(per_member, members, probe.n_steps // kept_every(probe, record_every) + 2)
    if members == 1:
        return keep(Simulation.from_document(doc, members=1, seed=seed, source=source).run(
            progress=progress, record_every=record_every))
    size = chunk_size(probe, members, chunk_members, per_member=per_member)
    if size >= members:
        return keep(Simulation.from_document(doc, members=members, seed=seed, source=source).run(
            progress=progress, record_every=record_every))
    t0 = time.perf_counter()
    parts: list[Result] = []
    for start in range(0, members, size):
        n = min(size, members - start)
        sim = Simulation.from_document(doc, members=n, seed=seed, member_offset=start, source=source, disperse=True)
        done = start / members
        parts.append(keep(sim.run(progress=None if progress is None else (lambda f, d=done, w=n / members: progress(d + f * w)),
                                  record_every=record_every)))
    merged = Result.concatenate(parts)  # wall_time: the chunks' runs; info: with their set-up
    merged.info["wall_with_setup"] = time.perf_counter() - t0
    merged.info["chunks"] = len(parts)
    return merged
