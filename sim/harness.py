# SPDX-License-Identifier: MIT
"""Batched streaming through a Verilator C++ harness: millions of vectors per minute.

cocotb drives one signal write per Python call (a few 10^4 cycles/s); for exhaustive
checks the vectors go instead through :file:`sim/stream_harness.cpp`, a plain Verilator
``main`` that reads binary records (input payload, expected output payload) from a pipe,
streams them into the core (optionally with random idle cycles and backpressure) and
compares every output word, in order, bit for bit. Python produces the records chunk by
chunk while the harness consumes them, so the golden model and the RTL run on both cores.

- Records are packed by the core's one payload definition,
  :class:`octofuzz.golden.vectors.layout.WordLayout`
  (:meth:`~octofuzz.golden.vectors.layout.WordLayout.pack_records`
  / :meth:`~octofuzz.golden.vectors.layout.WordLayout.unpack_records`: little-endian bytes, first
  field at bit 0, the Amaranth ``StructLayout`` order).
- :func:`build_stream_harness`: cached Verilator build (``build/sim/<name>-<hash>/``).
- :func:`run_stream_harness`: feed ``(inputs, expected)`` chunks; returns
  :class:`HarnessResult` (count, mismatch count, first mismatches, cycles, seconds).
"""

from __future__ import annotations

import os
import subprocess
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from octofuzz.golden import child_process
from octofuzz.sim.runner import build_verilated

__all__ = [
    "HARNESS_CPP",
    "HarnessMismatch",
    "HarnessResult",
    "build_stream_harness",
    "run_stream_harness",
]

HARNESS_CPP = Path(__file__).with_name("stream_harness.cpp")


@dataclass(frozen=True)
class HarnessMismatch:
    """Output word number ``index`` (0-based, input order) differed; ``actual`` its bytes."""

    index: int
    actual: bytes | None  # None: an output word with no input left to match


@dataclass
class HarnessResult:
    records: int
    mismatches: int
    cycles: int
    seconds: float
    reported: list[HarnessMismatch] = field(default_factory=list)

    @property
    def per_second(self) -> float:
        return self.records / self.seconds if self.seconds > 0 else float("inf")


def build_stream_harness(
    *,
    name: str,
    sources: Sequence[os.PathLike | str],
    toplevel: str,
    in_bytes: int,
    out_bytes: int,
    build_root: os.PathLike | str | None = None,
    extra_flags: Sequence[str] = (),
) -> Path:
    """Verilate ``toplevel`` with the stream harness; returns the executable (cached).
    ``extra_flags`` go after the default ones (so ``-O0`` overrides ``-O3``)."""
    flags = ["--prefix", "Vdut", "-CFLAGS", f"-DIN_BYTES={in_bytes} -DOUT_BYTES={out_bytes}"]
    flags += list(extra_flags)
    return build_verilated(
        name=name,
        sources=sources,
        toplevel=toplevel,
        harness_cpp=HARNESS_CPP,
        flags=flags,
        build_root=build_root,
    )


def run_stream_harness(
    exe: os.PathLike | str,
    chunks: Iterable[tuple[np.ndarray, np.ndarray]],
    *,
    idle_pct: int = 0,
    backpressure_pct: int = 0,
    seed: int = 1,
    max_report: int = 10,
    reset_gap: int = 0,
) -> HarnessResult:
    """Stream ``(inputs, expected)`` record chunks (uint8 ``(n, in_bytes)`` / ``(n, out_bytes)``).

    The chunks iterator runs in a writer thread (numpy releases the GIL in most of the
    work), concurrently with the harness process.
    """
    cmd = [
        str(exe),
        "--idle",
        str(idle_pct),
        "--backpressure",
        str(backpressure_pct),
        "--seed",
        str(seed),
        "--max-report",
        str(max_report),
        "--reset-gap",
        str(reset_gap),
    ]
    t0 = time.perf_counter()
    # own process group, killed with this call (an exception, a cancelled task) or with the
    # thread that started it (a killed worker): octofuzz.golden.child_process
    proc = child_process.popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=1 << 20)
    failure: list[BaseException] = []

    def feed() -> None:
        try:
            for inputs, expected in chunks:
                block = np.concatenate([inputs, expected], axis=1)
                proc.stdin.write(np.ascontiguousarray(block).tobytes())
        except BrokenPipeError:
            pass
        except BaseException as exc:  # re-raised in the caller
            failure.append(exc)
        finally:
            try:
                proc.stdin.close()
            except BrokenPipeError:
                pass

    writer = threading.Thread(target=feed, daemon=True)
    try:
        writer.start()
        out = proc.stdout.read().decode()
        writer.join()
        code = proc.wait()
    except BaseException:
        child_process.kill_group(proc)
        raise
    child_process.release(proc)
    seconds = time.perf_counter() - t0
    if failure:
        raise failure[0]
    reported, summary = [], None
    for line in out.splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "M":
            reported.append(HarnessMismatch(int(parts[1]), bytes.fromhex(parts[2])[::-1]))
        elif parts[0] == "E":
            reported.append(HarnessMismatch(int(parts[1]), None))
        elif parts[0] == "S":
            summary = tuple(int(p) for p in parts[1:4])
    if code != 0 or summary is None:
        raise RuntimeError(f"{exe}: harness exit status {code}; output tail: {out[-500:]!r}")
    records, mismatches, cycles = summary
    return HarnessResult(records, mismatches, cycles, seconds, reported)
