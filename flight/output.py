# SPDX-License-Identifier: MIT
"""Closed-loop outputs: time-series CSV, raw-word CSV, PNG plots, metrics JSON.

Files are written to a temporary name and renamed, so an interrupted run never leaves
a half-written file in place of a previous one.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from octofuzz.flight.closed_loop import SETTLE_BAND_DEG, Trace
from octofuzz.flight.plant import ROTOR_NAMES
from octofuzz.golden.atomic_write import write_bytes_atomic

__all__ = [
    "JSON_KEYS",
    "controller_run",
    "write_run",
    "plot_run",
    "json_metrics",
    "format_metrics",
]


def controller_run(
    controller: str, disturbance: str, *, spec: str | None, fixed: str | None, cfg, seed: int = 0
) -> Trace:
    """Build the named controller and run it (``rtl`` goes through Verilator)."""
    from octofuzz.flight.closed_loop import run_closed_loop
    from octofuzz.flight.controllers import (
        PD_STEP_TUNED,
        PID_PAPER_TUNED,
        FuzzyFixedController,
        FuzzyFloatController,
        PidController,
    )

    if controller in ("pid", "pd"):
        gains = PID_PAPER_TUNED if controller == "pid" else PD_STEP_TUNED
        return run_closed_loop(PidController(gains), cfg, disturbance, seed=seed)
    from octofuzz.golden.spec_loader import load_spec

    gains = {"rate_gain_s": cfg.rate_gain_s, "input_gain": cfg.input_gain}
    if controller == "fuzzy":
        ctrl = FuzzyFloatController(load_spec(spec), **gains)
        return run_closed_loop(ctrl, cfg, disturbance, seed=seed)
    if controller == "fixed":
        ctrl = FuzzyFixedController(load_spec(spec), fixed, **gains)
        return run_closed_loop(ctrl, cfg, disturbance, seed=seed)
    if controller == "rtl":
        from octofuzz.flight.rtl import run_rtl_loop

        return run_rtl_loop(
            spec_name=spec,
            fixed_config=fixed,
            disturbance=disturbance,
            cfg=cfg,
            seed=seed,
        )
    raise ValueError(controller)


#: Keys of ``--json`` and of ``metrics.json`` / ``summary.json``, in this order.
JSON_KEYS = (
    "settling_s",
    "overshoot_deg",
    "peak_drpm",
    "diverged_s",
    "settling_2pct_theta_s",
    "settling_2pct_phi_s",
    "band_2pct_theta_deg",
    "band_2pct_phi_deg",
)


def json_metrics(met: dict) -> dict:
    """:data:`JSON_KEYS` of the first batch entry, NaN as null (not settled / not diverged)."""
    out = {}
    for key in JSON_KEYS:
        v = float(np.asarray(met[key]).reshape(-1)[0])
        out[key] = None if math.isnan(v) else round(v, 6)
    return out


def _seconds(v) -> str:
    return "not settled" if v is None else f"{v:.3f} s"


def format_metrics(met: dict, t_end_s: float) -> str:
    m = json_metrics(met)
    div = m["diverged_s"]
    if m["settling_s"] is not None:
        settle = f"{m['settling_s']:.3f} s"
    elif div is not None:
        settle = f"not settled: diverged (|angle| > limit) at {div:.3f} s"
    else:
        settle = f"not settled (|angle| >= {SETTLE_BAND_DEG}° at the end of {t_end_s:g} s)"
    bands = ", ".join(
        f"{axis} ±{m[f'band_2pct_{axis}_deg']:.4f}°"
        for axis in ("theta", "phi")
        if m[f"band_2pct_{axis}_deg"] is not None
    )
    two = ", ".join(f"{axis} {_seconds(m[f'settling_2pct_{axis}_s'])}" for axis in ("theta", "phi"))
    over = "n/a" if m["overshoot_deg"] is None else f"{m['overshoot_deg']:.3f}°"
    peak = "n/a" if m["peak_drpm"] is None else f"{m['peak_drpm']:.1f} rpm"
    return (
        f"settling time (|angle| < {SETTLE_BAND_DEG}° and staying): {settle}\n"
        f"settling time (2 % band per axis: {bands}; staying): {two}\n"
        f"overshoot: {over}\npeak rotor-speed change: {peak}"
    )


def _series_csv(tr: Trace) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    rot = [f"dW{n}_rpm" for n in ROTOR_NAMES]
    w.writerow(
        ["t_s", "theta_deg", "phi_deg", "q_deg_s", "p_deg_s", "eta_theta_deg", "eta_phi_deg", *rot]
    )
    for k in range(len(tr.t_s)):
        row = [
            tr.t_s[k],
            tr.theta_deg[k, 0],
            tr.phi_deg[k, 0],
            tr.q_deg_s[k, 0],
            tr.p_deg_s[k, 0],
            tr.eta_theta_deg[k, 0],
            tr.eta_phi_deg[k, 0],
            *tr.drpm[k, 0],
        ]
        w.writerow([f"{v:.9g}" for v in row])
    return buf.getvalue().encode()


def _raw_csv(tr: Trace) -> bytes | None:
    cols = tr.controller_log.get("raw_columns")
    rows = tr.controller_log.get("raw_rows")
    if cols is None or rows is None:
        return None
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([f"{r[0]:.6f}", *[str(int(v)) for v in r[1:]]])
    return buf.getvalue().encode()


def plot_run(tr: Trace, title: str) -> bytes:
    """Two panels: roll/pitch angles with the ±0.1° band; the eight rotor speed changes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    ax1.plot(tr.t_s, tr.theta_deg[:, 0], label="θ pitch (nose down +)")
    ax1.plot(tr.t_s, tr.phi_deg[:, 0], label="φ roll (right down +)")
    ax1.axhspan(
        -SETTLE_BAND_DEG,
        SETTLE_BAND_DEG,
        color="tab:green",
        alpha=0.2,
        label=f"±{SETTLE_BAND_DEG}° band",
    )
    ax1.set_ylabel("angle (deg)")
    ax1.grid(True, alpha=0.3)
    ax1.legend(loc="upper right", fontsize=8)
    ax1.set_title(title, fontsize=10)
    for i, n in enumerate(ROTOR_NAMES):
        ax2.plot(tr.t_s, tr.drpm[:, 0, i], label=n, lw=1.2, ls="-" if n.endswith("R") else "--")
    ax2.set_ylabel("rotor speed − hover (rpm)")
    ax2.set_xlabel("t (s)")
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="upper right", ncol=4, fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


def write_run(out_dir, tr: Trace, met: dict, *, title: str, info: dict) -> list[Path]:
    """``timeseries.csv``, ``controller_raw.csv`` (fixed/rtl), ``plot.png``, ``metrics.json``."""
    out = Path(out_dir)
    written = []
    files = {"timeseries.csv": _series_csv(tr), "plot.png": plot_run(tr, title)}
    raw = _raw_csv(tr)
    if raw is not None:
        files["controller_raw.csv"] = raw
    summary = {**info, **json_metrics(met)}
    files["metrics.json"] = (json.dumps(summary, indent=2) + "\n").encode()
    for name, data in files.items():
        write_bytes_atomic(out / name, data)
        written.append(out / name)
    return written
