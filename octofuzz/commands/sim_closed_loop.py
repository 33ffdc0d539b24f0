# SPDX-License-Identifier: MIT
"""``octofuzz sim closed-loop`` and ``octofuzz report closed-loop`` (logic in sim/)."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

from octofuzz.options import SEED, duration, input_file, output_dir

__all__ = ["register"]

#: CPU seconds per simulated second, measured here (`time octofuzz sim closed-loop
#: --controller fixed --disturbance step`: 3.5 s user for 10 s), for the run-time estimate.
CPU_S_PER_SIM_S = 0.35
#: Longest run (s): the config's own loop.t_end_s range.
MAX_T_END_S = 3600.0

CONTROLLERS = ("fuzzy", "fixed", "rtl", "pid", "pd")
DEFAULT_FIXED = {"fixed": "paper-q", "rtl": "paper-q"}


def _config(args):
    from octofuzz.flight.closed_loop import load_closed_loop_config
    from octofuzz.golden.errors import UserError
    from octofuzz.progress import announce

    cfg = load_closed_loop_config(args.config)
    if args.t_end is not None:
        cfg = dataclasses.replace(cfg, t_end_s=args.t_end)
    disturbances = [args.disturbance] if getattr(args, "disturbance", None) else ["arm"]
    onset = cfg.disturbance.arm_start_s if "arm" in disturbances else 0.0
    if cfg.t_end_s <= onset:
        field = "--t-end" if args.t_end is not None else f"{cfg.source}: loop.t_end_s"
        raise UserError(
            f"{field}: {cfg.t_end_s:g} s ends before the arm disturbance starts "
            f"(disturbance.arm_start_s = {onset:g} s); nothing would be measured"
        )
    runs = 1 if getattr(args, "disturbance", None) else 12
    announce(
        f"{runs} closed-loop run(s) of {cfg.t_end_s:g} s",
        runs * cfg.t_end_s * CPU_S_PER_SIM_S,
        yes=True,
        field="--t-end",
    )
    if getattr(args, "noise", False):
        cfg = dataclasses.replace(
            cfg,
            angle_noise_deg=cfg.angle_noise_deg or 0.05,
            rate_noise_deg_s=cfg.rate_noise_deg_s or 0.2,
        )
    return cfg


def _run_sim(args) -> int:
    from octofuzz.flight.closed_loop import metrics
    from octofuzz.golden.atomic_write import check_folder_replaceable

    if args.out:
        check_folder_replaceable(args.out, field="--out", owned=("metrics.json",))
    from octofuzz.flight.output import controller_run, format_metrics, json_metrics, write_run

    cfg = _config(args)
    fixed = args.fixed or DEFAULT_FIXED.get(args.controller)
    spec = args.spec if args.controller not in ("pid", "pd") else None
    tr = controller_run(
        args.controller, args.disturbance, spec=spec, fixed=fixed, cfg=cfg, seed=args.seed
    )
    met = metrics(tr)
    label = args.controller if spec is None else f"{args.controller} ({spec}"
    if args.controller in ("fixed", "rtl"):
        label += f", {fixed}"
    label += ")" if spec is not None else ""
    if args.out:
        from octofuzz.golden.atomic_write import atomic_folder

        info = {
            "controller": args.controller,
            "spec": spec,
            "fixed": fixed if args.controller in ("fixed", "rtl") else None,
            "disturbance": args.disturbance,
            "seed": args.seed,
            "t_end_s": cfg.t_end_s,
            "config": cfg.source,
        }
        title = f"{label}, disturbance {args.disturbance}"
        out = Path(args.out)
        with atomic_folder(out, field="--out", owned=("metrics.json",)) as tmp:
            paths = [
                out / p.relative_to(tmp) for p in write_run(tmp, tr, met, title=title, info=info)
            ]
    if args.json:
        print(json.dumps(json_metrics(met)))
    else:
        print(f"{label}, disturbance {args.disturbance}:")
        print(format_metrics(met, cfg.t_end_s))
        if args.out:
            print("wrote " + ", ".join(str(p) for p in paths))
    return 0


def _run_report(args) -> int:
    from octofuzz.flight.report import build_report
    from octofuzz.golden.atomic_write import atomic_folder, check_folder_replaceable

    out = Path(args.out)
    check_folder_replaceable(out, field="--out", owned=("summary.json",))
    cfg = _config(args)
    with atomic_folder(out, field="--out", owned=("summary.json",)) as tmp:
        text, results = build_report(cfg, tmp, include_rtl=not args.no_rtl, seed=args.seed)
    text = text.replace(str(tmp), str(out))
    print(text)
    if any(r["rtl_words_equal_fixed"] is False for r in results):
        print("octofuzz: RTL-in-the-loop words differ from the fixed-point loop", file=sys.stderr)
        return 1
    return 0


def _common(p):
    p.add_argument(
        "--config",
        type=input_file,
        metavar="TOML",
        help="closed-loop config overriding the defaults "
        "([loop], [plant], [disturbance]; see docs/closed-loop.md)",
    )
    p.add_argument(
        "--t-end",
        type=duration(0.0, MAX_T_END_S),
        default=None,
        metavar="S",
        help=f"run length, s (0 < S <= {MAX_T_END_S:g}; after the disturbance onset)",
    )
    p.add_argument("--seed", type=SEED, default=0, help="sensor-noise seed (default 0)")
    p.add_argument(
        "--noise",
        action="store_true",
        help="sensor noise (0.05° angle, 0.2°/s rate, 1 sigma) unless the config sets it",
    )


def register(tree) -> None:
    p = tree.add(
        ("sim", "closed-loop"),
        help="closed-loop roll/pitch simulation of the octocopter with one controller",
    )
    p.add_argument(
        "--controller",
        required=True,
        choices=CONTROLLERS,
        help="fuzzy: float reference; fixed: bit-accurate model; rtl: the core "
        "under Verilator; pid: PID baseline (anti-windup) tuned on step + arm; "
        "pd: the PD tuned on the step",
    )
    p.add_argument("--disturbance", required=True, choices=("step", "arm", "slosh"))
    p.add_argument(
        "--spec",
        default="paper",
        help="fuzzy spec (default paper; paper-rate = the rate-damped variant)",
    )
    p.add_argument(
        "--fixed",
        default=None,
        metavar="CONFIG",
        help="fixed-point config for fixed and rtl (default paper-q)",
    )
    p.add_argument(
        "--out",
        type=output_dir,
        metavar="DIR",
        help="write timeseries.csv, plot.png, metrics.json (the folder replaced whole)",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object: settling_s, overshoot_deg, peak_drpm, diverged_s, "
        "settling_2pct_theta_s, settling_2pct_phi_s, band_2pct_theta_deg, band_2pct_phi_deg",
    )
    _common(p)
    p.set_defaults(func=_run_sim)

    r = tree.add(
        ("report", "closed-loop"),
        help="every controller against every disturbance, beside the paper's claims",
    )
    r.add_argument(
        "--out", type=output_dir, default=Path("build/reports/closed-loop"), metavar="DIR"
    )
    r.add_argument("--no-rtl", action="store_true", help="skip the Verilator runs")
    _common(r)
    r.set_defaults(func=_run_report)
