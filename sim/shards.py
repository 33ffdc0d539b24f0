# SPDX-License-Identifier: MIT
"""The exhaustive cosimulation as shards of the flattened input index, on any backend, resumable.

**Order.** Pair number ``n`` of a config's input space (``0 <= n < 2 ** total input width``) is
:func:`octofuzz.sim.fuzzy_vectors.exhaustive_rows`: one digit per input, input 0 in the most
significant bits, digit ``d`` = the input's ``d``-th raw word from its minimum. ``--range
START:STOP`` checks pairs ``START .. STOP - 1``; ``--exhaustive`` is ``0:2**bits``.

**Shards.** The range is cut at multiples of the shard size (:func:`shard_size`), minus what the
ledger already holds; each shard is one task (:func:`check_shard`) on a
:class:`~octofuzz.sim.backends.Backend`: the worker emits the core and builds the C++ harness
once (content-keyed cache), streams the golden model's chunks through it, and returns counts,
the first mismatches and the hashes of its golden/, hw/ and sim/ code.

**Ledger** (:class:`Ledger`, JSON lines): line 1 is the header (what is checked: spec, config,
the constants' hash, the space size, stream settings, planted defect, shard size, code hashes),
then one line per finished shard (``start``, ``stop``, ``count``, ``mismatches``, ``first``,
``seconds``, ``cycles``, ``worker``), appended and flushed as each shard finishes. A run started
again with the same ledger checks only the shards it lacks; a ledger or a worker whose code
hashes differ is refused (a run never mixes shards checked by different code).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import os
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from octofuzz.golden.errors import UserError
from octofuzz.golden.fixed import FixedModel
from octofuzz.golden.source_digest import python_sources_digest
from octofuzz.sim.fuzzy_vectors import exhaustive_count, exhaustive_rows

__all__ = [
    "LEDGER_KIND",
    "ShardJob",
    "ShardResult",
    "ShardedRun",
    "Ledger",
    "ledger_header",
    "default_ledger_path",
    "code_hashes",
    "constants_digest",
    "shard_size",
    "plan_shards",
    "planted_at",
    "check_shard",
    "run_sharded",
]

LEDGER_KIND = "octofuzz-cosim-shards"
LEDGER_VERSION = 1
_CHUNK = 1 << 15


@functools.cache
def _code_hashes() -> tuple[tuple[str, str], ...]:
    import octofuzz.golden
    import octofuzz.hw
    import octofuzz.sim

    out = []
    for key, module in (("golden", octofuzz.golden), ("hw", octofuzz.hw), ("sim", octofuzz.sim)):
        folder = Path(module.__file__).resolve().parent
        digest = python_sources_digest(folder.parent, [folder.name], recursive=True)
        if key == "sim":
            cpp = (folder / "stream_harness.cpp").read_bytes()
            digest = hashlib.sha256(digest.encode() + cpp).hexdigest()
        out.append((key, digest))
    return tuple(out)


def code_hashes() -> dict[str, str]:
    """SHA-256 of the Python sources of golden/, hw/ and sim/ (sim/ with its C++ harness):
    the code that decides a shard's outcome. Same text, same hashes, wherever installed
    (read once per process: the code a process runs is the code it imported)."""
    return dict(_code_hashes())


def constants_digest(constants) -> str:
    """SHA-256 of every field of a :class:`~octofuzz.golden.fixed.FixedConstants`."""

    def plain(o):
        return o.tolist() if hasattr(o, "tolist") else str(o)

    doc = json.dumps(dataclasses.asdict(constants), sort_keys=True, default=plain)
    return hashlib.sha256(doc.encode()).hexdigest()


def shard_size(total: int) -> int:
    """Default pairs per shard: ``total / 64`` rounded up to a power of two, within
    ``2**12 .. 2**20`` (65,536 pairs -> 16 shards of 4,096; 2**24 -> 64 of 2**18)."""
    size = 1 << max(0, (max(1, total // 64) - 1).bit_length())
    return max(1 << 12, min(1 << 20, size))


def plan_shards(lo: int, hi: int, size: int, done: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """``[a, b)`` pieces of ``[lo, hi)`` cut at multiples of ``size``, minus the ``done``
    intervals."""
    gaps, at = [], lo
    for a, b in sorted(done):
        if b <= at or a >= hi:
            continue
        if a > at:
            gaps.append((at, min(a, hi)))
        at = max(at, b)
        if at >= hi:
            break
    if at < hi:
        gaps.append((at, hi))
    out = []
    for a, b in gaps:
        while a < b:
            edge = min(b, (a // size + 1) * size)
            out.append((a, edge))
            a = edge
    return out


@dataclass(frozen=True)
class ShardJob:
    """One shard, everything a worker needs (plain data, pickles)."""

    constants: object  # FixedConstants of the RTL
    start: int
    stop: int
    plant_lsb: bool = False  # golden/ built from planted_constants (many pairs differ)
    plant_at: int | None = None  # golden/'s output 0 of pair plant_at with its LSB flipped
    idle_pct: int = 0
    backpressure_pct: int = 0
    seed: int = 0
    max_report: int = 10


@dataclass
class ShardResult:
    """What a worker found in one shard (a ledger line)."""

    start: int
    stop: int
    count: int
    mismatches: int
    cycles: int
    seconds: float
    worker: str
    code: dict = field(default_factory=dict)
    first: list = field(default_factory=list)  # [{"index", "text"}] of the first mismatches

    def line(self) -> dict:
        d = dataclasses.asdict(self)
        d.pop("code")
        return d


def planted_at(model: FixedModel, formats, index: int) -> _PlantedAt:
    """``model`` with output 0 of exhaustive pair ``index`` off by one LSB (a self-check)."""
    return _PlantedAt(model, exhaustive_rows(formats, index, index + 1))


class _PlantedAt:
    """golden/ with output 0 of exactly one input row (the exhaustive pair ``index``) off by
    its LSB: a one-pair defect the run must find, in the shard holding ``index``."""

    def __init__(self, model: FixedModel, row: np.ndarray):
        self.model, self.row, self.constants = model, row, model.constants

    def infer_raw(self, x_raw):
        res = self.model.infer_raw(x_raw)
        hit = np.all(np.asarray(x_raw) == self.row, axis=1)
        if hit.any():
            res.outputs_raw[hit, 0] ^= 1
        return res


_DUTS: dict[str, object] = {}
_DUTS_LOCK = threading.Lock()


def _dut(constants):
    """The emitted core of ``constants``, once per worker process."""
    from octofuzz.sim.fuzzy_cosim import prepare_fuzzy_dut

    key = constants_digest(constants)
    with _DUTS_LOCK:
        if key not in _DUTS:
            _DUTS[key] = prepare_fuzzy_dut(constants)
        return _DUTS[key]


def check_shard(job: ShardJob) -> ShardResult:
    """Stream pairs ``job.start .. job.stop - 1`` through the RTL against golden/ (on a
    worker)."""
    from octofuzz.sim.fuzzy_cosim import harness_check_sharded, planted_constants

    c = job.constants
    dut = _dut(c)
    model = FixedModel(planted_constants(c) if job.plant_lsb else c)
    if job.plant_at is not None:
        model = planted_at(model, c.input_formats, job.plant_at)

    def chunks():
        for a in range(job.start, job.stop, _CHUNK):
            yield a, exhaustive_rows(c.input_formats, a, min(a + _CHUNK, job.stop))

    report = harness_check_sharded(
        dut,
        [chunks()],
        model=model,
        idle_pct=job.idle_pct,
        backpressure_pct=job.backpressure_pct,
        seed=(job.seed + job.start) % (1 << 31),
        max_report=job.max_report,
    )
    return ShardResult(
        start=job.start,
        stop=job.stop,
        count=report.count,
        mismatches=report.mismatches,
        cycles=report.cycles,
        seconds=round(report.seconds, 4),
        worker=f"{socket.gethostname()}:{os.getpid()}",
        code=code_hashes(),
        first=[{"index": m.index, "text": m.describe()} for m in report.first],
    )


def _lock(path: Path):
    """An exclusive lock on ``<ledger>.lock`` (two runs on one ledger would repeat shards)."""
    import fcntl

    path.parent.mkdir(parents=True, exist_ok=True)
    handle = open(path.with_name(path.name + ".lock"), "w")  # noqa: SIM115 - held while open
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        handle.close()
        raise UserError(f"--ledger {path}: another run is using it; wait for it to end") from None
    return handle


class Ledger:
    """The finished shards of one run's space, in a JSON-lines file (module docstring)."""

    def __init__(self, path: Path, header: dict, entries: list[dict], lock=None):
        self.path, self.header, self.entries = path, header, entries
        self._lock = lock

    @classmethod
    def open(cls, path, header: dict, *, fresh: bool = False) -> Ledger:
        """The ledger at ``path`` if it holds the run of ``header`` (else refused), or a new
        one; a last line cut short by a killed run is dropped (that shard runs again)."""
        path = Path(path)
        if path.exists() and not path.is_file():
            raise UserError(f"--ledger {path}: is not a regular file")
        try:
            lock = _lock(path)
        except OSError as exc:
            raise UserError(f"--ledger {path}: cannot write: {exc.strerror or exc}") from None
        try:
            return cls._open(path, header, fresh, lock)
        except OSError as exc:
            lock.close()
            raise UserError(f"--ledger {path}: cannot write: {exc.strerror or exc}") from None
        except BaseException:
            lock.close()
            raise

    @classmethod
    def _open(cls, path: Path, header: dict, fresh: bool, lock) -> Ledger:
        if fresh and path.is_file():
            path.unlink()
        if not path.is_file() or path.stat().st_size == 0:
            path.parent.mkdir(parents=True, exist_ok=True)
            with path.open("w", encoding="utf-8") as fh:
                fh.write(json.dumps(header, sort_keys=True) + "\n")
            return cls(path, header, [], lock)
        data = path.read_bytes()
        lines = data.split(b"\n")
        if not data.endswith(b"\n"):
            lines[-1] = b""  # no newline yet: cut short, even if it parses
        try:
            old = json.loads(lines[0])
            if not isinstance(old, dict) or old.get("kind") != LEDGER_KIND:
                raise ValueError
        except (ValueError, UnicodeDecodeError):
            raise UserError(
                f"--ledger {path}: not an octofuzz shard ledger; remove it or give another --ledger"
            ) from None
        for key in ("golden", "hw", "sim"):
            a, b = old.get("code", {}).get(key, "?"), header["code"][key]
            if a != b:
                raise UserError(
                    f"--ledger {path}: its shards were checked by other {key}/ code "
                    f"({a[:12]}, this is {b[:12]}); a run does not mix them: give --fresh "
                    "or another --ledger"
                )
        for key in sorted(set(old) | set(header)):
            if key != "code" and old.get(key) != header.get(key):
                raise UserError(
                    f"--ledger {path}: holds another run ({key} {old.get(key)!r}, this run "
                    f"{header.get(key)!r}); give --fresh or another --ledger"
                )
        entries, good = [], len(lines[0]) + 1
        for raw in lines[1:]:
            try:
                entry = json.loads(raw)
                a, b = int(entry["start"]), int(entry["stop"])
                int(entry["count"]), int(entry["mismatches"])
                if not 0 <= a < b <= header["total"]:
                    raise ValueError
            except (ValueError, KeyError, TypeError):
                break  # a line cut short (or edited): it and what follows run again
            entries.append(entry)
            good += len(raw) + 1
        if good < len(data):
            with path.open("r+b") as fh:
                fh.truncate(good)
        return cls(path, header, entries, lock)

    def close(self) -> None:
        """Let another run open the ledger (also when this object is collected)."""
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    def done(self) -> list[tuple[int, int]]:
        return [(int(e["start"]), int(e["stop"])) for e in self.entries]

    def add(self, result: ShardResult) -> None:
        """Append one finished shard (flushed and synced: a killed run keeps it)."""
        line = result.line()
        with self.path.open("a", encoding="utf-8") as fh:
            fh.write(json.dumps(line, sort_keys=True) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        self.entries.append(line)


@dataclass
class ShardedRun:
    """Outcome of :func:`run_sharded` over ``[lo, hi)``."""

    lo: int
    hi: int
    ledger: Path
    shards_run: int
    shards_reused: int
    pairs_run: int
    count: int  # pairs of [lo, hi) checked, now or in the ledger
    mismatches: int
    seconds: float  # wall time of the shards run now
    first: list = field(default_factory=list)  # [{"index", "text"}] in index order
    workers: list = field(default_factory=list)  # distinct worker ids of this run

    @property
    def per_second(self) -> float:
        return self.pairs_run / self.seconds if self.seconds > 0 else 0.0


def ledger_header(
    constants,
    *,
    spec_name: str,
    config_name: str,
    size: int,
    plant_lsb: bool,
    plant_at: int | None,
    idle_pct: int,
    backpressure_pct: int,
    seed: int,
) -> dict:
    return {
        "kind": LEDGER_KIND,
        "version": LEDGER_VERSION,
        "spec": spec_name,
        "config": config_name,
        "architecture": constants.architecture,
        "constants_sha256": constants_digest(constants),
        "total": exhaustive_count(constants.input_formats),
        "shard_size": size,
        "plant": "lsb" if plant_lsb else (f"at {plant_at}" if plant_at is not None else ""),
        "idle_pct": idle_pct,
        "backpressure_pct": backpressure_pct,
        "seed": seed,
        "code": code_hashes(),
    }


def default_ledger_path(header: dict, folder: Path) -> Path:
    """``<folder>/<config>-<16 hex of the header>.shards.jsonl``: a new file for other code."""
    key = hashlib.sha256(json.dumps(header, sort_keys=True).encode()).hexdigest()[:16]
    stem = "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in header["config"])
    return Path(folder) / f"{stem}-{key}.shards.jsonl"


def run_sharded(
    constants,
    *,
    backend,
    ledger: Ledger,
    lo: int,
    hi: int,
    plant_lsb: bool = False,
    plant_at: int | None = None,
    idle_pct: int = 0,
    backpressure_pct: int = 0,
    seed: int = 0,
    max_report: int = 10,
    progress: Callable[[int, int, float], None] | None = None,
    task: Callable[[ShardJob], ShardResult] | None = None,
) -> ShardedRun:
    """Check pairs ``[lo, hi)``: the shards ``ledger`` lacks run on ``backend``, each written
    to the ledger as it finishes. ``progress(pairs_done, pairs_to_do, pairs_per_s)`` after
    each shard; ``task`` is what a worker runs per shard (default :func:`check_shard`; a test
    passes one that kills its worker)."""
    task = task or check_shard
    size = int(ledger.header["shard_size"])
    todo = plan_shards(lo, hi, size, ledger.done())
    reused = [e for e in ledger.entries if e["start"] < hi and e["stop"] > lo]
    mine = ledger.header["code"]
    jobs = [
        ShardJob(
            constants,
            a,
            b,
            plant_lsb=plant_lsb,
            plant_at=plant_at,
            idle_pct=idle_pct,
            backpressure_pct=backpressure_pct,
            seed=seed,
            max_report=max_report,
        )
        for a, b in todo
    ]
    to_do = sum(b - a for a, b in todo)
    done_pairs, workers = 0, set()
    t0 = time.perf_counter()
    if jobs:
        for job, result in backend.map_unordered(task, jobs):
            for key in ("golden", "hw", "sim"):
                if result.code.get(key) != mine[key]:
                    raise UserError(
                        f"--cluster: worker {result.worker} runs other {key}/ code "
                        f"({result.code.get(key, '?')[:12]}, here {mine[key][:12]}); install "
                        "the same octofuzz on every worker"
                    )
            if result.count != job.stop - job.start:
                raise RuntimeError(
                    f"shard {job.start}:{job.stop}: the harness compared {result.count} pairs"
                )
            ledger.add(result)
            workers.add(result.worker)
            done_pairs += result.count
            if progress is not None:
                elapsed = time.perf_counter() - t0
                progress(done_pairs, to_do, done_pairs / elapsed if elapsed > 0 else 0.0)
    seconds = time.perf_counter() - t0
    inside = [e for e in ledger.entries if e["start"] < hi and e["stop"] > lo]
    count = sum(min(e["stop"], hi) - max(e["start"], lo) for e in inside)
    first = sorted(
        (m for e in inside for m in e.get("first", []) if lo <= m["index"] < hi),
        key=lambda m: m["index"],
    )[:max_report]
    return ShardedRun(
        lo=lo,
        hi=hi,
        ledger=ledger.path,
        shards_run=len(jobs),
        shards_reused=len(reused),
        pairs_run=done_pairs,
        count=count,
        mismatches=sum(e["mismatches"] for e in inside),
        seconds=seconds,
        first=first,
        workers=sorted(workers),
    )
