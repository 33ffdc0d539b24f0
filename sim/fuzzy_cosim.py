# SPDX-License-Identifier: MIT
"""RTL-vs-golden cosimulation of the fuzzy controller cores (both architectures).

The device under test is the *emitted* SystemVerilog of the core (``octofuzz.hw.emit.emit_sv``, the
same text ``make rtl`` writes). Its ports are the ``i`` / ``o`` streams of
:func:`octofuzz.hw.fuzzy_common.stream_signature` (``i__valid`` / ``i__ready`` / ``i__payload``,
``o__valid`` / ``o__ready`` / ``o__payload``), so the generic stream benches
(:mod:`octofuzz.sim.tb_stream_vectors`, cocotb) and the batched C++ harness
(:mod:`octofuzz.sim.harness`) drive every core the same way.

Payload layouts: :func:`octofuzz.golden.vectors.layout.fuzzy_layouts`, the one definition the core's
ports are made from (in = the raw input words; out = every output raw word, every
``<input>_saturated`` flag, then ``no_rule_fired``; first field in the low bits). The
expected payload is packed from :meth:`octofuzz.golden.fixed.FixedModel.infer_raw`, so every output
bit and every flag is compared.

- :func:`prepare_fuzzy_dut`: emit the core for a :class:`~octofuzz.golden.fixed.FixedConstants`.
- :func:`harness_check`: stream raw input words (chunks) through the C++ harness and compare
  with the golden model; returns a :class:`CosimReport` with the first mismatches decoded.
- :func:`cocotb_check`: the same vectors through the cocotb benches (idle cycles,
  backpressure, mid-stream reset, full rate).
- :func:`planted_constants`: a copy of the constants with one golden constant off by one LSB
  (to prove the check fails).
"""

from __future__ import annotations

import dataclasses
import json
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from octofuzz.golden.atomic_write import write_text_atomic
from octofuzz.golden.fixed import FixedModel
from octofuzz.golden.vectors.layout import WordLayout, fuzzy_layouts
from octofuzz.hw.emit import sha256_bytes, sv_text
from octofuzz.sim.harness import build_stream_harness, run_stream_harness
from octofuzz.sim.runner import DEFAULT_BUILD_ROOT, CocotbResults, run_cocotb

__all__ = [
    "FuzzyDut",
    "CosimMismatch",
    "CosimReport",
    "core_name",
    "prepare_fuzzy_dut",
    "expected_payload",
    "harness_check",
    "harness_check_sharded",
    "harness_executable",
    "cocotb_check",
    "planted_constants",
]


def core_name(constants) -> str:
    """Module name of the emitted core: ``fuzzy_<architecture>``."""
    return f"fuzzy_{constants.architecture}"


@dataclass(frozen=True)
class FuzzyDut:
    """An emitted core, ready for :func:`harness_check` / cocotb (toplevel ``name``)."""

    constants: object
    core_sv: Path
    in_layout: WordLayout
    out_layout: WordLayout
    latency: int
    ii: int
    name: str

    @property
    def sources(self) -> list[Path]:
        return [self.core_sv]


def prepare_fuzzy_dut(constants, *, out_dir: Path | str | None = None) -> FuzzyDut:
    """Emit the core for ``constants`` into ``out_dir``.

    The default folder is ``build/sim/rtl/<name>-<sha256 of the core text>/``, so concurrent
    runs on different constants (a planted bug beside the real core) never overwrite each
    other; files are written atomically.
    """
    from octofuzz.hw.build import make_core

    c = constants
    core = make_core(c)
    name = core_name(c)
    text_sv = sv_text(core, name=name)
    if out_dir is None:
        out = DEFAULT_BUILD_ROOT / "rtl" / f"{name}-{sha256_bytes(text_sv.encode())[:16]}"
    else:
        out = Path(out_dir)
    core_sv = write_text_atomic(out / f"{name}.sv", text_sv)
    in_layout, out_layout = fuzzy_layouts(c)
    return FuzzyDut(
        constants=c,
        core_sv=core_sv,
        in_layout=in_layout,
        out_layout=out_layout,
        latency=core.latency,
        ii=core.ii,
        name=name,
    )


def expected_payload(dut: FuzzyDut, result) -> np.ndarray:
    """Packed expected output records from a :class:`octofuzz.golden.fixed.FixedResult`."""
    c = dut.constants
    cols = {n: result.outputs_raw[:, o] for o, n in enumerate(c.output_names)}
    for i, n in enumerate(c.input_names):
        cols[f"{n}_saturated"] = result.input_saturated[:, i].astype(np.int64)
    cols["no_rule_fired"] = result.no_rule_fired.astype(np.int64)
    return dut.out_layout.pack_records(cols)


def _input_payload(dut: FuzzyDut, x_raw: np.ndarray) -> np.ndarray:
    names = dut.constants.input_names
    return dut.in_layout.pack_records({n: x_raw[:, i] for i, n in enumerate(names)})


@dataclass(frozen=True)
class CosimMismatch:
    """One vector whose RTL output differs: raw inputs, expected and actual fields."""

    index: int
    inputs: dict[str, int]
    expected: dict[str, int]
    actual: dict[str, int] | None  # None: an output word that matched no input

    def describe(self) -> str:
        ins = " ".join(f"{k}={v}" for k, v in self.inputs.items())
        if self.actual is None:
            return f"#{self.index}: {ins}: unexpected extra output word"
        diff = [
            f"{k}: expected {self.expected[k]} actual {self.actual[k]}"
            for k in self.expected
            if self.expected[k] != self.actual[k]
        ]
        return f"#{self.index}: {ins}: " + "; ".join(diff)


@dataclass
class CosimReport:
    """Outcome of one cosimulation run."""

    count: int
    mismatches: int
    seconds: float
    cycles: int
    first: list[CosimMismatch] = field(default_factory=list)

    @property
    def per_second(self) -> float:
        return self.count / self.seconds if self.seconds > 0 else float("inf")

    @property
    def ok(self) -> bool:
        return self.mismatches == 0

    def summary(self) -> str:
        return (
            f"{self.count} vectors, {self.mismatches} mismatches, {self.seconds:.1f} s, "
            f"{self.per_second:,.0f} vectors/s, {self.cycles} cycles"
        )


def harness_check(
    dut: FuzzyDut,
    x_chunks: Iterable[np.ndarray],
    *,
    model: FixedModel | None = None,
    idle_pct: int = 0,
    backpressure_pct: int = 0,
    seed: int = 1,
    max_report: int = 10,
    reset_gap: int = 0,
    build_root: Path | str | None = None,
) -> CosimReport:
    """Stream every chunk of raw inputs (in order) through the RTL (C++ harness) and compare
    with ``model`` (default: the golden model of ``dut.constants``)."""

    def numbered():
        start = 0
        for x in x_chunks:
            x = np.asarray(x, dtype=np.int64)
            yield start, x
            start += len(x)

    return harness_check_sharded(
        dut,
        [numbered()],
        model=model,
        idle_pct=idle_pct,
        backpressure_pct=backpressure_pct,
        seed=seed,
        max_report=max_report,
        reset_gap=reset_gap,
        build_root=build_root,
    )


def harness_executable(dut: FuzzyDut, *, build_root: Path | str | None = None) -> Path:
    """The (cached) C++ harness build of ``dut``."""
    return build_stream_harness(
        name=f"{dut.name}-harness",
        sources=dut.sources,
        toplevel=dut.name,
        in_bytes=dut.in_layout.nbytes,
        out_bytes=dut.out_layout.nbytes,
        build_root=build_root,
        extra_flags=harness_workaround_flags(dut.constants),
    )


def harness_workaround_flags(constants) -> tuple[str, ...]:
    """Verilator 5.048's optimiser gave wrong outputs on cores with the general rule front
    end (prod AND / OR / NOT / weights, ``hw/rule_ops.py``) where -O0 and Amaranth's own
    simulator agree with the golden model. Root cause (2026-12-21): a Verilator bug, not X in
    our RTL (the results do not move with --x-assign/--x-initial 0/unique/fast, and every
    table read is in range): ``|{4'h8 >> s, 5'h13 >> s}`` (1-bit wires, the folded front
    end's per-step constant bit tables) is compiled at -O1..-O3 as ``1 & (0xb >> s)``, the
    merged constant cut to the narrower operand's width; minimal reproducer in
    ``tests/data/verilator_bug/``. Those cores are verilated at -O0; the plain min-AND cores
    (the paper's) keep -O3. Sugeno cores (same front end) measured right at -O3 on the
    ``fuzzy_matrix`` sugeno set, so they keep -O3."""
    from octofuzz.hw.plans import general_front_end

    if getattr(constants, "architecture", None) in ("wavg", "centroid") and general_front_end(
        constants
    ):
        return ("-O0",)
    return ()


def harness_check_sharded(
    dut: FuzzyDut,
    shards: Sequence[Iterable[tuple[int, np.ndarray]]],
    *,
    model: FixedModel | None = None,
    idle_pct: int = 0,
    backpressure_pct: int = 0,
    seed: int = 1,
    max_report: int = 10,
    reset_gap: int = 0,
    build_root: Path | str | None = None,
) -> CosimReport:
    """Like :func:`harness_check`, one harness process per shard, all running at once.

    Each shard yields ``(global_start, x_raw_chunk)``; mismatches are reported with global
    vector numbers. A shard's golden model runs in a Python thread (numpy releases the GIL
    for most of the work) while its harness process simulates.
    """
    model = model if model is not None else FixedModel(dut.constants)
    exe = harness_executable(dut, build_root=build_root)
    widest = max(f.width for f in dut.constants.input_formats)
    small = np.int16 if widest <= 16 else np.int32 if widest <= 32 else np.int64
    results: list = [None] * len(shards)
    errors: list[BaseException] = []

    def run_shard(k: int, shard) -> None:
        kept: list[tuple[int, int, np.ndarray]] = []  # (local start, global start, x)
        local = {"n": 0}

        def chunks():
            for start, x in shard:
                x = np.asarray(x, dtype=np.int64)
                exp = expected_payload(dut, model.infer_raw(x))
                kept.append((local["n"], start, x.astype(small)))
                local["n"] += len(x)
                yield _input_payload(dut, x), exp

        try:
            res = run_stream_harness(
                exe,
                chunks(),
                idle_pct=idle_pct,
                backpressure_pct=backpressure_pct,
                seed=seed + k,
                max_report=max_report,
                reset_gap=reset_gap,
            )
            first = [_decode(dut, model, kept, mm.index, mm.actual) for mm in res.reported]
            results[k] = (res, first)
        except BaseException as exc:  # re-raised below
            errors.append(exc)

    t0 = time.perf_counter()
    threads = [threading.Thread(target=run_shard, args=(k, sh)) for k, sh in enumerate(shards)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    seconds = time.perf_counter() - t0
    if errors:
        raise errors[0]
    count = sum(r.records for r, _ in results)
    mismatches = sum(r.mismatches for r, _ in results)
    cycles = max(r.cycles for r, _ in results)
    first = sorted((m for _, f in results for m in f), key=lambda m: m.index)[:max_report]
    return CosimReport(count, mismatches, seconds, cycles, first)


def _decode(dut: FuzzyDut, model, kept, index: int, actual: bytes | None) -> CosimMismatch:
    """Mismatch number ``index`` of one harness run (local order) -> global vector + fields;
    ``kept`` holds ``(local_start, global_start, x)`` of every chunk the run was fed."""
    names = dut.constants.input_names
    for (
        local,
        start,
        x,
    ) in kept:
        if local <= index < local + len(x):
            k = index - local
            index = start + k
            row = np.asarray(x[k : k + 1], dtype=np.int64)
            inputs = {n: int(row[0, i]) for i, n in enumerate(names)}
            exp = expected_payload(dut, model.infer_raw(row))
            expected = {n: int(v[0]) for n, v in dut.out_layout.unpack_records(exp).items()}
            got = None
            if actual is not None:
                row = np.frombuffer(actual, dtype=np.uint8)[None, :]
                got = {n: int(v[0]) for n, v in dut.out_layout.unpack_records(row).items()}
            return CosimMismatch(index, inputs, expected, got)
    return CosimMismatch(-1, {}, {}, None)  # beyond the chunks kept for decoding


def write_tb_config(
    dut: FuzzyDut,
    x_raw: np.ndarray,
    path: Path,
    *,
    model: FixedModel | None = None,
    idle: float = 0.3,
    backpressure: float = 0.4,
    seed: int = 1,
) -> Path:
    """Vectors (+ golden expectations) and settings for :mod:`octofuzz.sim.tb_stream_vectors`."""
    model = model if model is not None else FixedModel(dut.constants)
    x_raw = np.asarray(x_raw, dtype=np.int64)
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    vectors = path.with_suffix(".npz")
    np.savez(
        vectors,
        inputs=_input_payload(dut, x_raw),
        expected=expected_payload(dut, model.infer_raw(x_raw)),
    )
    config = {
        "vectors": str(vectors),
        "out_fields": [[f.name, f.width] for f in dut.out_layout.fields],
        "signed": sorted(f.name for f in dut.out_layout.fields if f.signed),
        "idle": idle,
        "backpressure": backpressure,
        "seed": seed,
        "max_cycles_per_word": max(8, 2 * dut.ii + 4),
        "ii": dut.ii,
        "latency": dut.latency,
    }
    path.write_text(json.dumps(config, indent=1) + "\n")
    return path


def cocotb_check(
    dut: FuzzyDut,
    x_raw: np.ndarray,
    *,
    work_dir: Path,
    model: FixedModel | None = None,
    testcase: str | Sequence[str] | None = None,
    idle: float = 0.3,
    backpressure: float = 0.4,
    seed: int = 1,
    check: bool = True,
) -> CocotbResults:
    """Run :mod:`octofuzz.sim.tb_stream_vectors` on ``dut`` with ``x_raw`` (raises on failure)."""
    cfg = write_tb_config(
        dut,
        x_raw,
        Path(work_dir) / "tb.json",
        model=model,
        idle=idle,
        backpressure=backpressure,
        seed=seed,
    )
    return run_cocotb(
        name=f"{dut.name}-cocotb",
        sources=dut.sources,
        toplevel=dut.name,
        test_module="octofuzz.sim.tb_stream_vectors",
        extra_env={"OCTOFUZZ_TB_CONFIG": str(cfg)},
        testcase=testcase,
        check=check,
    )


def planted_constants(constants):
    """``constants`` with ONE value off by one LSB: the first nonzero consequent centroid
    (``wavg``) or sample point (``centroid``) of output 0 is increased by 1; ``sugeno``: the
    level of output 0's first constant set, or else its first linear set's constant term, by
    one output LSB."""
    c = constants
    if c.architecture == "sugeno":
        # a constant set's level + 1 (output LSB), or else a linear set's constant term
        # + one output LSB at the accumulator's precision
        arrays = [np.array(a, copy=True) for a in c.level_raw]
        linear = c.level_linear[0]
        consts = [s for s in range(len(linear)) if not linear[s]]
        s = consts[0] if consts else 0
        arrays[0][s] += 1 if consts else 1 << (c.linear_frac[0] - c.output_formats[0].frac_bits)
        return dataclasses.replace(c, level_raw=type(c.level_raw)(arrays))
    if c.architecture == "wavg":
        arrays = [np.array(a, copy=True) for a in c.centroid_raw]
        s = int(np.flatnonzero(arrays[0])[0])
        arrays[0][s] += 1
        return dataclasses.replace(c, centroid_raw=type(c.centroid_raw)(arrays))
    arrays = [np.array(a, copy=True) for a in c.sample_raw]
    k = int(np.flatnonzero(arrays[0])[0])
    arrays[0][k] += 1
    return dataclasses.replace(c, sample_raw=type(c.sample_raw)(arrays))
