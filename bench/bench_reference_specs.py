# SPDX-License-Identifier: MIT
"""``octofuzz eval`` on two more specs, each beside the faster peer, as a ratio (issue 17 item 7).

The specs (written by :func:`bench_specs` to ``build/bench/reference-specs/``) keep the paper
spec's structure (2 inputs x 7 sets, the 49 rules of Table 2, 8 outputs) and change the rest:

- ``prodsum-mom``: Mamdani, ``and = "prod"``, prod implication, ``sum`` aggregation, gaussian and
  gbell sets (alternating) on every variable, ``mom``, 2101 output samples;
- ``sugeno``: the same inputs, first- and zero-order consequents (alternating), ``wtaver``.

For each: ``octofuzz eval --spec FILE --input in.csv --output out.csv`` on 100,000 CSV rows as a
subprocess (start-up, imports, spec loading, CSV read and write included; best of
:data:`REPEATS`), and in the same run pyfuzzylite's vectorised ``Engine.process()`` (in
``build/bench-venv``, compute step only, set-up not counted) on the first rows of the same input
(all 100,000 for Sugeno; :data:`MAMDANI_PEER_ROWS` for the Mamdani spec, whose 2101-sample
aggregation makes 100,000 rows take minutes). scikit-fuzzy's ``ControlSystem`` has no prod
implication or sum aggregation, so it does not run here. The outputs are compared on the rows
both ran. Prints rows/s and the ratio (wall clock and CPU time). Goal: >= 200x.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from bench.bench_reference import ROOT, _children_cpu, _ensure_venv

OUT = ROOT / "build" / "bench" / "reference-specs"
ROWS = 100_000
MAMDANI_PEER_ROWS = 2_000
REPEATS = 3
GOAL = 200.0


def _mamdani_sets(lo: float, hi: float):
    from octofuzz.golden.spec import FuzzySet

    names = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
    step = (hi - lo) / 6
    sets = []
    for k, name in enumerate(names):
        c = lo + k * step
        if k % 2 == 0:
            sets.append(FuzzySet(name, "gaussian", (c, 0.45 * step)))
        else:
            sets.append(FuzzySet(name, "gbell", (0.5 * step, 2.0, c)))
    return tuple(sets)


def _sugeno_sets(lo: float, hi: float):
    from octofuzz.golden.spec import FuzzySet

    names = ("NL", "NM", "NS", "Z", "PS", "PM", "PL")
    step = (hi - lo) / 6
    sets = []
    for k, name in enumerate(names):
        c = lo + k * step
        if k % 2 == 0:
            sets.append(FuzzySet(name, "constant", (c,)))
        else:
            sets.append(FuzzySet(name, "linear", (3.0 * (k - 3), -2.0, c)))
    return tuple(sets)


def bench_specs():
    """``{name: FisSpec}``: the two specs above, built from the paper spec."""
    from octofuzz.golden.spec_loader import load_spec

    paper = load_spec("paper")
    inputs = tuple(dataclasses.replace(v, sets=_mamdani_sets(v.lo, v.hi)) for v in paper.inputs)
    mamdani = dataclasses.replace(
        paper,
        name="prodsum_mom",
        and_method="prod",
        implication="prod",
        aggregation="sum",
        defuzz="mom",
        inputs=inputs,
        outputs=tuple(
            dataclasses.replace(v, sets=_mamdani_sets(v.lo, v.hi)) for v in paper.outputs
        ),
        source="bench",
    )
    sugeno = dataclasses.replace(
        paper,
        name="sugeno",
        system_type="sugeno",
        and_method="prod",
        implication="prod",
        aggregation="sum",
        defuzz="wtaver",
        inputs=inputs,
        outputs=tuple(dataclasses.replace(v, sets=_sugeno_sets(v.lo, v.hi)) for v in paper.outputs),
        source="bench",
    )
    return {"prodsum-mom": mamdani, "sugeno": sugeno}


def _time_cli(spec_path: Path, csv_in: Path, csv_out: Path) -> tuple[list[float], list[float]]:
    cmd = [sys.executable, "-m", "octofuzz", "eval", "--spec", str(spec_path)]
    cmd += ["--input", str(csv_in), "--output", str(csv_out)]
    walls, cpus = [], []
    for _ in range(REPEATS):
        cpu0, t0 = _children_cpu(), time.perf_counter()
        subprocess.run(cmd, check=True, cwd=ROOT)
        walls.append(time.perf_counter() - t0)
        cpus.append(_children_cpu() - cpu0)
    return walls, cpus


def _peer(python: str, spec, x: np.ndarray, rows: int, tag: str) -> dict:
    from octofuzz.golden.spec_toml import spec_to_mapping

    spec_json, x_npy, res_json = OUT / f"{tag}.json", OUT / f"{tag}-x.npy", OUT / f"{tag}-res.json"
    spec_json.write_text(json.dumps(spec_to_mapping(spec)))
    np.save(x_npy, x[:rows])
    subprocess.run(
        [python, str(ROOT / "bench" / "_competitors.py"), str(spec_json), str(x_npy), "0"]
        + [str(rows), str(res_json)],
        check=True,
    )
    return json.loads(res_json.read_text())["pyfuzzylite"]


def _ratio(r: float) -> str:
    return f"{r:.2f}x" if r < 10 else f"{r:,.0f}x"


def main() -> int:
    from octofuzz.golden.csv_io import read_columns, write_columns
    from octofuzz.golden.reference import infer
    from octofuzz.golden.spec_toml import dumps_spec

    OUT.mkdir(parents=True, exist_ok=True)
    python = _ensure_venv()
    status = 0
    for tag, spec in bench_specs().items():
        spec_path = OUT / f"{tag}.toml"
        spec_path.write_text(dumps_spec(spec, comment=f"bench/bench_reference_specs.py: {tag}"))
        rng = np.random.default_rng(2026)
        x = rng.uniform(-30, 30, (ROWS, len(spec.inputs)))
        csv_in, csv_out = OUT / f"{tag}-in.csv", OUT / f"{tag}-out.csv"
        write_columns(csv_in, {name: x[:, i] for i, name in enumerate(spec.input_names)})
        print(
            f"\n{tag}: {'Sugeno ' + spec.defuzz if spec.is_sugeno else 'Mamdani'} "
            f"and={spec.and_method}"
            + (
                ""
                if spec.is_sugeno
                else f" implication={spec.implication} aggregation={spec.aggregation} "
                f"defuzz={spec.defuzz} resolution={spec.resolution}"
            )
            + f"; {len(spec.rules)} rules, {len(spec.outputs)} outputs; {ROWS:,} rows",
            flush=True,
        )
        walls, cpus = _time_cli(spec_path, csv_in, csv_out)
        cli = read_columns(csv_out, spec.output_names)
        t0, c0 = time.perf_counter(), time.process_time()
        fast = infer(spec, x).outputs
        fast_wall, fast_cpu = time.perf_counter() - t0, time.process_time() - c0
        assert np.array_equal(cli, fast), "octofuzz eval CSV differs from infer()"
        dense_rows = 500
        dense = infer(spec, x[:dense_rows], method="dense").outputs
        span = np.array([v.hi - v.lo for v in spec.outputs])
        dense_diff = float(np.max(np.abs(dense - fast[:dense_rows]) / span))
        lines = [
            ("octofuzz eval (CLI, start-up incl.)", ROWS, min(walls), min(cpus)),
            ("octofuzz.golden.reference.infer auto", ROWS, fast_wall, fast_cpu),
        ]
        peer = None
        if python is not None:
            rows = ROWS if spec.is_sugeno else MAMDANI_PEER_ROWS
            peer = _peer(python, spec, x, rows, tag)
            if "skipped" in peer:
                print(f"pyfuzzylite skipped: {peer['skipped']}")
                peer = None
            else:
                lines.append(
                    (
                        "pyfuzzylite (compute only)",
                        peer["rows"],
                        peer["seconds"],
                        peer["cpu_seconds"],
                    )
                )
        print(
            f"{'engine':40} {'rows':>8} {'wall s':>8} {'rows/s wall':>12} {'cpu s':>8} "
            f"{'rows/s cpu':>12}"
        )
        for name, n, wall, cpu in lines:
            print(f"{name:40} {n:8,} {wall:8.3f} {n / wall:12,.0f} {cpu:8.3f} {n / cpu:12,.0f}")
        print("octofuzz eval wall times: " + ", ".join(f"{w:.3f}" for w in walls) + " s")
        print(
            f"fast vs dense path on {dense_rows} rows: max |difference| {dense_diff:.3g} of range"
        )
        if peer is None:
            print("no peer ran: ratio not available")
            continue
        out = np.asarray(peer["outputs"])
        diff = np.abs(out - fast[: peer["rows"]]) / span
        print(
            f"pyfuzzylite vs octofuzz on {peer['rows']:,} rows: max |difference| "
            f"{np.nanmax(diff):.3g} of range, median {np.nanmedian(diff):.3g} "
            f"(set-up {peer['build_seconds']:.2f} s not counted)"
        )
        ratio_wall = (ROWS / min(walls)) / (peer["rows"] / peer["seconds"])
        ratio_cpu = (ROWS / min(cpus)) / (peer["rows"] / peer["cpu_seconds"])
        verdict = "met" if min(ratio_wall, ratio_cpu) >= GOAL else "NOT met"
        print(
            f"ratio octofuzz eval / pyfuzzylite ({tag}): {_ratio(ratio_wall)} wall, "
            f"{_ratio(ratio_cpu)} cpu; goal >= {GOAL:.0f}x: {verdict}"
        )
    return status


if __name__ == "__main__":
    sys.exit(main())
