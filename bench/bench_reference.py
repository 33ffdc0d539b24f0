# SPDX-License-Identifier: MIT
"""Float reference engine vs scikit-fuzzy and pyfuzzylite on the paper spec (2101 samples).

One run, same inputs (uniform in the +-30 deg range), same output resolution:

- ``octofuzz eval --spec paper --input in.csv --output out.csv`` on 100,000 rows, timed
  as a subprocess: Python start-up, imports, spec loading, CSV read and write included;
- the engine in-process (fast path on 100,000 rows; the naive dense path on fewer);
- scikit-fuzzy ``ControlSystemSimulation`` with array inputs and one ``compute()``, and
  pyfuzzylite's vectorised ``Engine.process()``: both pin numpy < 2, so they run in
  ``build/bench-venv`` (created here from PyPI; skipped with the reason if that fails),
  timed inside that process for ``compute``/``process`` only (their set-up not counted).

Prints evaluations/s (wall clock and CPU time: the machine may be shared) and the ratio of
``octofuzz eval`` to the faster competitor. Goal: >= 100x.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "build" / "bench" / "reference"
VENV = ROOT / "build" / "bench-venv"
COMPETITOR_PINS = [
    "numpy==1.26.4",
    "scipy==1.14.1",
    "networkx==3.6.1",
    "packaging==26.4",
    "scikit-fuzzy==0.5.0",
    "pyfuzzylite==8.0.6",
]
ROWS = 100_000
DENSE_ROWS = 1_000
SKFUZZY_ROWS = 300
FUZZYLITE_ROWS = 1_000
REPEATS = 3
GOAL = 100.0


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _ensure_venv() -> str | None:
    """Path of the competitors' python, or None after printing why it is unavailable."""
    python = VENV / "bin" / "python"
    stamp = VENV / ".bench-pins"
    if python.exists() and stamp.exists() and stamp.read_text() == "\n".join(COMPETITOR_PINS):
        return str(python)
    print(f"creating {VENV.relative_to(ROOT)} with {' '.join(COMPETITOR_PINS)} ...", flush=True)
    try:
        subprocess.run(
            [sys.executable, "-m", "venv", str(VENV)], check=True, capture_output=True, text=True
        )
        subprocess.run(
            [str(python), "-m", "pip", "install", "--quiet", *COMPETITOR_PINS],
            check=True,
            capture_output=True,
            text=True,
            timeout=900,
        )
    except (subprocess.SubprocessError, OSError) as exc:
        detail = getattr(exc, "stderr", "") or str(exc)
        print(
            f"competitors skipped: cannot build {VENV.relative_to(ROOT)}: "
            f"{detail.strip().splitlines()[-1] if detail.strip() else exc}"
        )
        return None
    stamp.write_text("\n".join(COMPETITOR_PINS))
    return str(python)


def _time_cli(csv_in: Path, csv_out: Path) -> tuple[list[float], list[float]]:
    walls, cpus = [], []
    cmd = [
        sys.executable,
        "-m",
        "octofuzz",
        "eval",
        "--spec",
        "paper",
        "--input",
        str(csv_in),
        "--output",
        str(csv_out),
    ]
    for _ in range(REPEATS):
        cpu0, t0 = _children_cpu(), time.perf_counter()
        subprocess.run(cmd, check=True, cwd=ROOT)
        walls.append(time.perf_counter() - t0)
        cpus.append(_children_cpu() - cpu0)
    return walls, cpus


def _rate(rows: int, seconds: float) -> str:
    return f"{rows / seconds:12,.0f}"


def main() -> int:
    from octofuzz.golden.csv_io import read_columns, write_columns
    from octofuzz.golden.reference import infer
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.golden.spec_toml import spec_to_mapping

    OUT.mkdir(parents=True, exist_ok=True)
    spec = load_spec("paper")
    rng = np.random.default_rng(2026)
    x = rng.uniform(-30, 30, (ROWS, len(spec.inputs)))
    csv_in, csv_out = OUT / "in.csv", OUT / "out.csv"
    write_columns(csv_in, {name: x[:, i] for i, name in enumerate(spec.input_names)})
    print(
        f"paper spec, resolution {spec.resolution}, {len(spec.rules)} rules, "
        f"{len(spec.outputs)} outputs; {ROWS:,} rows uniform in [-30, 30] deg",
        flush=True,
    )

    walls, cpus = _time_cli(csv_in, csv_out)
    cli_out = read_columns(csv_out, spec.output_names)
    t0, c0 = time.perf_counter(), time.process_time()
    fast = infer(spec, x, method="fast").outputs
    fast_wall, fast_cpu = time.perf_counter() - t0, time.process_time() - c0
    t0, c0 = time.perf_counter(), time.process_time()
    dense = infer(spec, x[:DENSE_ROWS], method="dense").outputs
    dense_wall, dense_cpu = time.perf_counter() - t0, time.process_time() - c0
    assert np.array_equal(cli_out, fast), "octofuzz eval CSV differs from infer()"
    assert np.max(np.abs(dense - fast[:DENSE_ROWS])) < 1e-6

    rows = [
        ("octofuzz eval (CLI, start-up incl.)", ROWS, min(walls), min(cpus)),
        ("octofuzz.golden.reference.infer fast", ROWS, fast_wall, fast_cpu),
        ("octofuzz.golden.reference.infer dense (naive)", DENSE_ROWS, dense_wall, dense_cpu),
    ]
    competitors: dict[str, tuple[int, float, float]] = {}
    notes = []
    python = _ensure_venv()
    if python is not None:
        spec_json, x_npy, res_json = OUT / "spec.json", OUT / "x.npy", OUT / "competitors.json"
        spec_json.write_text(json.dumps(spec_to_mapping(spec)))
        np.save(x_npy, x[: max(SKFUZZY_ROWS, FUZZYLITE_ROWS)])
        subprocess.run(
            [
                python,
                str(ROOT / "bench" / "_competitors.py"),
                str(spec_json),
                str(x_npy),
                str(SKFUZZY_ROWS),
                str(FUZZYLITE_ROWS),
                str(res_json),
            ],
            check=True,
        )
        for name, res in json.loads(res_json.read_text()).items():
            if "skipped" in res:
                notes.append(f"{name} skipped: {res['skipped']}")
                continue
            out = np.asarray(res["outputs"])
            diff = np.max(np.abs(out - fast[: res["rows"]]))
            notes.append(
                f"{name}: max |difference| from the engine {diff:.4f} rpm over "
                f"{res['rows']} rows (set-up {res['build_seconds']:.2f} s not counted)"
            )
            competitors[name] = (res["rows"], res["seconds"], res["cpu_seconds"])
            rows.append((f"{name} (compute only)", res["rows"], res["seconds"], res["cpu_seconds"]))

    print(
        f"\n{'engine':40} {'rows':>8} {'wall s':>8} {'eval/s wall':>12} {'cpu s':>8} "
        f"{'eval/s cpu':>12}"
    )
    for name, n, wall, cpu in rows:
        print(f"{name:40} {n:8,} {wall:8.3f} {_rate(n, wall)} {cpu:8.3f} {_rate(n, cpu)}")
    print(
        f"octofuzz eval wall times over {REPEATS} runs: "
        + ", ".join(f"{w:.3f}" for w in walls)
        + " s"
    )
    for note in notes:
        print(note)
    if not competitors:
        print("no competitor ran: ratio not available")
        return 0
    cli_wall_rate = ROWS / min(walls)
    cli_cpu_rate = ROWS / min(cpus)
    best_name, (n, wall, cpu) = max(competitors.items(), key=lambda kv: kv[1][0] / kv[1][1])
    ratio_wall = cli_wall_rate / (n / wall)
    ratio_cpu = cli_cpu_rate / (n / cpu)
    for name, (n_c, wall_c, cpu_c) in competitors.items():
        print(
            f"ratio octofuzz eval / {name}: {cli_wall_rate / (n_c / wall_c):,.0f}x wall, "
            f"{cli_cpu_rate / (n_c / cpu_c):,.0f}x cpu"
        )
    verdict = "met" if min(ratio_wall, ratio_cpu) >= GOAL else "NOT met"
    print(
        f"faster competitor: {best_name}; ratio {ratio_wall:,.0f}x (wall), {ratio_cpu:,.0f}x "
        f"(cpu); goal >= {GOAL:.0f}x: {verdict}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
