# SPDX-License-Identifier: MIT
"""``octofuzz report closed-loop``: every controller against every disturbance.

Writes ``report.md`` (the table beside the paper's 1.041 s and 4.036 s), ``summary.csv``,
``summary.json`` and one ``<controller>-<disturbance>/`` folder per run (CSV + PNG), and
``overview.png`` (angles of every run, one panel per disturbance).
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from octofuzz.flight.closed_loop import DISTURBANCES, SETTLE_BAND_DEG, metrics
from octofuzz.flight.output import controller_run, json_metrics, write_run
from octofuzz.golden.atomic_write import write_bytes_atomic

__all__ = ["PAPER_FUZZY_S", "PAPER_PID_S", "ROWS", "build_report", "table4_slew_time_s"]

#: Section 3.3 of the paper.
PAPER_FUZZY_S = 1.041
PAPER_PID_S = 4.036

#: (label, controller, spec, fixed config)
ROWS = (
    ("PID (tuned on step + arm)", "pid", None, None),
    ("PD (tuned on step)", "pd", None, None),
    ("fuzzy float, paper", "fuzzy", "paper", None),
    ("fixed, paper, paper-q", "fixed", "paper", "paper-q"),
    ("RTL, paper, paper-q", "rtl", "paper", "paper-q"),
    ("fixed, paper, paper-q-wavg", "fixed", "paper", "paper-q-wavg"),
    ("RTL, paper, paper-q-wavg", "rtl", "paper", "paper-q-wavg"),
    ("fuzzy float, paper-rate", "fuzzy", "paper-rate", None),
    ("fixed, paper-rate, paper-q", "fixed", "paper-rate", "paper-q"),
    ("RTL, paper-rate, paper-q", "rtl", "paper-rate", "paper-q"),
    ("fixed, paper-rate, paper-q-wavg", "fixed", "paper-rate", "paper-q-wavg"),
    ("RTL, paper-rate, paper-q-wavg", "rtl", "paper-rate", "paper-q-wavg"),
)


def table4_slew_time_s(accel_rad_s2: float = 12.0) -> float:
    """Time a rotor needs to reach Table 4's largest change (ΔW1L = 12.552 rad/s in Table 4)."""
    return 12.552 / accel_rad_s2


def _fmt(v, unit="", digits=3):
    return "—" if v is None else f"{v:.{digits}f}{unit}"


def build_report(cfg, out_dir, *, include_rtl: bool = True, seed: int = 0):
    """Run every row against every disturbance; returns (markdown text, list of result dicts)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    results = []
    traces = {}
    fixed_words = {}  # (spec, fixed, disturbance) -> raw rows of the fixed-point loop
    for label, ctrl, spec, fixed in ROWS:
        if ctrl == "rtl" and not include_rtl:
            continue
        for dist in DISTURBANCES:
            tr = controller_run(ctrl, dist, spec=spec, fixed=fixed, cfg=cfg, seed=seed)
            met = metrics(tr)
            slug = f"{ctrl}-{spec or ctrl}-{fixed or 'float'}-{dist}".replace("/", "_")
            write_run(
                out / slug,
                tr,
                met,
                title=f"{label}, {dist}",
                info={
                    "controller": ctrl,
                    "spec": spec,
                    "fixed": fixed,
                    "disturbance": dist,
                    "seed": seed,
                    "t_end_s": cfg.t_end_s,
                },
            )
            final = max(abs(float(tr.theta_deg[-1, 0])), abs(float(tr.phi_deg[-1, 0])))
            words = tr.controller_log.get("raw_rows")
            bit_exact = None
            if ctrl == "fixed":
                fixed_words[(spec, fixed, dist)] = words
            elif ctrl == "rtl" and (spec, fixed, dist) in fixed_words:
                ref = fixed_words[(spec, fixed, dist)]
                bit_exact = bool(ref.shape == words.shape and np.array_equal(ref, words))
            results.append(
                {
                    "label": label,
                    "controller": ctrl,
                    "spec": spec,
                    "fixed": fixed,
                    "disturbance": dist,
                    **json_metrics(met),
                    "final_abs_deg": None if math.isnan(final) else final,
                    "rtl_words_equal_fixed": bit_exact,
                }
            )
            traces[(label, dist)] = tr

    # overview plot
    fig, axes = plt.subplots(len(DISTURBANCES), 1, figsize=(10, 10), sharex=True)
    for ax, dist in zip(axes, DISTURBANCES, strict=True):
        for (label, d), tr in traces.items():
            if d != dist or label.startswith("RTL"):
                continue
            worst = np.maximum(np.abs(tr.theta_deg[:, 0]), np.abs(tr.phi_deg[:, 0]))
            ax.semilogy(tr.t_s, np.clip(worst, 1e-4, None), label=label, lw=1.2)
        ax.axhline(SETTLE_BAND_DEG, color="k", ls=":", lw=1)
        ax.set_ylabel("max(|θ|, |φ|) (deg)")
        ax.set_title(f"disturbance: {dist}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylim(1e-4, 60)
    axes[0].legend(fontsize=7, loc="lower left", ncol=2)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    write_bytes_atomic(out / "overview.png", buf.getvalue())

    # tables
    csv_buf = io.StringIO()
    w = csv.DictWriter(csv_buf, fieldnames=list(results[0]), lineterminator="\n")
    w.writeheader()
    w.writerows(results)
    write_bytes_atomic(out / "summary.csv", csv_buf.getvalue().encode())
    write_bytes_atomic(out / "summary.json", (json.dumps(results, indent=2) + "\n").encode())

    lines = [
        "# Closed-loop octocopter: settling after each disturbance",
        "",
        f"Paper (section 3.3): fuzzy {PAPER_FUZZY_S} s, PID {PAPER_PID_S} s after the Table 4 "
        "step (Δθ = −3.2°, Δφ = 1.7°). Time for one rotor to slew Table 4's largest change "
        f"(120 rpm = 12.552 rad/s) at 12 rad/s²: {table4_slew_time_s():.3f} s: a hypothesis "
        "for where the 1.041 s comes from, not something the paper says.",
        "",
        f"Settling: max(|θ|, |φ|) < {SETTLE_BAND_DEG}° from then to the end of the "
        f"{cfg.t_end_s:g} s run (arm: measured from the start of the arm move). "
        "'diverged' = |angle| passed the small-angle limit and the run was stopped. "
        "Settling 2 %: the same per axis with the standard band, 2 % of the step on that "
        "axis (θ 0.064°, φ 0.034°) or, for arm and slosh, 2 % of that axis's peak |angle| "
        "in the same run.",
        "",
        "| controller | disturbance | settling 0.1° (s) | settling 2 % θ / φ (s) | "
        "overshoot / peak (deg) | peak Δrpm | final max(abs θ, abs φ) (deg) | "
        "RTL words = fixed words |",
        "|---|---|---|---|---|---|---|---|",
        f"| *paper: fuzzy (claimed)* | step | *{PAPER_FUZZY_S}* | — | — | *120* (Table 4) | — | |",
        f"| *paper: PID (claimed)* | step | *{PAPER_PID_S}* | — | — | — | — | |",
    ]
    for r in results:
        if r["settling_s"] is not None:
            settle = f"{r['settling_s']:.3f}"
        elif r["diverged_s"] is not None:
            settle = f"diverged at {r['diverged_s']:.2f} s"
        else:
            settle = "not settled"
        flag = r["rtl_words_equal_fixed"]
        same = "" if flag is None else ("yes, every step" if flag else "**NO**")
        two = " / ".join(
            "—" if r[k] is None else f"{r[k]:.3f}"
            for k in ("settling_2pct_theta_s", "settling_2pct_phi_s")
        )
        lines.append(
            f"| {r['label']} | {r['disturbance']} | {settle} | {two} | "
            f"{_fmt(r['overshoot_deg'])} | "
            f"{_fmt(r['peak_drpm'], digits=1)} | {_fmt(r['final_abs_deg'])} | {same} |"
        )
    lines += [
        "",
        "Like for like: *PD (tuned on step)* against *fuzzy float, paper-rate* on the step "
        "(both tuned by the same grid search on the step's ITAE, neither with integral "
        "action). The PID (integral with anti-windup, tuned on step + arm) has no fuzzy "
        "counterpart: no fuzzy variant here has integral action.",
        "",
        "RTL words = fixed words: every raw input word, output word and flag of the RTL run "
        "equals the fixed-point run's at every control step (same config, same seed).",
        "Per-run CSV/PNG in the sub-folders; overview.png shows all runs.",
        "",
    ]
    text = "\n".join(lines)
    write_bytes_atomic(out / "report.md", text.encode())
    return text, results
