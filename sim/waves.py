# SPDX-License-Identifier: MIT
"""Waveforms of a fuzzy core's cosimulation: a VCD of the window around the first mismatch
(with golden/'s values beside it in a CSV), or of a whole short run.

The fast harness (:mod:`octofuzz.sim.harness`) does not trace. When it reports a mismatch, the
window of vectors around the first one (``WINDOW`` before and after, in the run's order) is streamed
again through the same emitted core in a Verilator build with ``--trace``
(:mod:`octofuzz.sim.tb_waves`, cocotb, full rate); the cores keep no state from one vector to the
next, so the window shows the same mismatch. Written beside each other:

- ``<core>-<what>.vcd``: every signal of the stream core (``clk``, ``rst``,
  ``i__valid/ready/payload``, ``o__valid/ready/payload``, the pipeline);
- ``<core>-<what>.csv``: one row per vector: its index in the run, ``time_ns`` of its output
  transfer in the VCD (the falling edge before the rising edge that takes it), raw inputs,
  and per output field the RTL's and golden/'s value, and ``match`` (0/1).
"""

from __future__ import annotations

import csv
import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from octofuzz.sim.runner import run_cocotb

__all__ = ["WINDOW", "WaveCapture", "capture", "window_rows"]

#: Vectors before and after the first mismatch in a mismatch window.
WINDOW = 8


@dataclass(frozen=True)
class WaveCapture:
    """What :func:`capture` wrote: ``vcd``, ``csv``; ``first_fail`` the run index of the first
    vector whose output differs in the window (None: none does) and ``fail_time_ns`` the time
    of its output transfer in the VCD."""

    vcd: Path
    csv: Path
    first_fail: int | None
    fail_time_ns: float | None
    vectors: int


def window_rows(count: int, index: int, window: int = WINDOW) -> tuple[int, int]:
    """``[start, stop)`` of the run indices ``window`` either side of ``index`` (clipped)."""
    return max(0, index - window), min(count, index + window + 1)


def capture(dut, model, x_raw, *, start: int, out_dir, what: str) -> WaveCapture:
    """Stream ``x_raw`` (run indices ``start``...) through ``dut`` (a
    :class:`octofuzz.sim.fuzzy_cosim.FuzzyDut`) with tracing; compare with ``model``; write the
    VCD and the CSV into ``out_dir`` as ``<core>-<what>.*``."""
    from octofuzz.sim.fuzzy_cosim import expected_payload

    x_raw = np.asarray(x_raw, dtype=np.int64)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    names = dut.constants.input_names
    inputs = dut.in_layout.pack(x_raw)  # the core's i.payload words (golden/vectors/layout)
    work = out_dir / f".{dut.name}-{what}"
    work.mkdir(exist_ok=True)
    beats_file = work / "beats.json"
    cfg = work / "waves.json"
    cfg.write_text(
        json.dumps(
            {
                "inputs": [f"{w:x}" for w in inputs],
                "out": str(beats_file.resolve()),
                "timeout_cycles": (len(inputs) + 4) * max(dut.ii, 1) + dut.latency + 100,
            }
        )
    )
    results = run_cocotb(
        name=f"{dut.name}-waves",
        sources=dut.sources,
        toplevel=dut.name,
        test_module="octofuzz.sim.tb_waves",
        extra_env={
            "OCTOFUZZ_WAVES_CONFIG": str(cfg.resolve()),
            "COCOTB_LOG_LEVEL": "WARNING",
            "GPI_LOG_LEVEL": "WARNING",  # the GPI's start-up lines stay off the user's terminal
        },
        waves=True,
    )
    vcd = out_dir / f"{dut.name}-{what}.vcd"
    shutil.move(results.results_xml.parent / "dump.vcd", vcd)
    beats = json.loads(beats_file.read_text())["beats"]
    shutil.rmtree(work, ignore_errors=True)

    expected = dut.out_layout.unpack_records(expected_payload(dut, model.infer_raw(x_raw)))
    fields = list(dut.out_layout.names)
    actual = {n: [None] * len(x_raw) for n in fields}
    if beats:
        got = dut.out_layout.unpack_records(
            np.array(
                [list(int(w, 16).to_bytes(dut.out_layout.nbytes, "little")) for _t, w in beats],
                dtype=np.uint8,
            )
        )
        for n in fields:
            for k in range(min(len(beats), len(x_raw))):
                actual[n][k] = int(got[n][k])
    csv_path = out_dir / f"{dut.name}-{what}.csv"
    first_fail = fail_time = None
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            ["index", "time_ns", *names, *(f"{n}_{s}" for n in fields for s in ("rtl", "golden"))]
            + ["match"]
        )
        for k in range(len(x_raw)):
            t = beats[k][0] if k < len(beats) else ""
            pairs = [(actual[n][k], int(expected[n][k])) for n in fields]
            ok = all(a == e for a, e in pairs)
            if not ok and first_fail is None:
                first_fail, fail_time = start + k, (t if t != "" else None)
            w.writerow(
                [start + k, t, *(int(v) for v in x_raw[k])]
                + ["" if a is None else a for pair in pairs for a in pair]
                + [int(ok)]
            )
    return WaveCapture(vcd, csv_path, first_fail, fail_time, len(x_raw))
