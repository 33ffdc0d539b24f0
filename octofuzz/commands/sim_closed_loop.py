# SPDX-License-Identifier: MIT
"""``octofuzz sim closed-loop`` and ``octofuzz report closed-loop`` (logic in sim/)."""

from __future__ import annotations

import dataclasses
import json
import sys

__all__ = ["register"]

CONTROLLERS = ("fuzzy", "fixed", "rtl", "pid", "pd")
DEFAULT_FIXED = {"fixed": "paper-q", "rtl": "paper-q"}


def _config(args):
    from sim.closed_loop import load_closed_loop_config

    cfg = load_closed_loop_config(args.config)
    if args.t_end is not None:
        if args.t_end <= 0:
            from golden.errors import UserError

            raise UserError(f"--t-end {args.t_end}: must be > 0")
        cfg = dataclasses.replace(cfg, t_end_s=args.t_end)
    if getattr(args, "noise", False):
        cfg = dataclasses.replace(
            cfg,
            angle_noise_deg=cfg.angle_noise_deg or 0.05,
            rate_noise_deg_s=cfg.rate_noise_deg_s or 0.2,
        )
    return cfg


def _run_sim(args) -> int:
    from sim.closed_loop import metrics
    from sim.closed_loop_output import controller_run, format_metrics, json_metrics, write_run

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
        paths = write_run(args.out, tr, met, title=title, info=info)
    if args.json:
        print(json.dumps(json_metrics(met)))
    else:
        print(f"{label}, disturbance {args.disturbance}:")
        print(format_metrics(met, cfg.t_end_s))
        if args.out:
            print("wrote " + ", ".join(str(p) for p in paths))
    return 0


def _run_report(args) -> int:
    from sim.closed_loop_report import build_report

    cfg = _config(args)
    text, results = build_report(cfg, args.out, include_rtl=not args.no_rtl, seed=args.seed)
    print(text)
    if any(r["rtl_words_equal_fixed"] is False for r in results):
        print("octofuzz: RTL-in-the-loop words differ from the fixed-point loop", file=sys.stderr)
        return 1
    return 0


def _common(p):
    p.add_argument(
        "--config",
        metavar="TOML",
        help="closed-loop config overriding the defaults "
        "([loop], [plant], [disturbance]; see docs/closed-loop.md)",
    )
    p.add_argument("--t-end", type=float, default=None, metavar="S", help="run length, s")
    p.add_argument("--seed", type=int, default=0, help="sensor-noise seed (default 0)")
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
    p.add_argument("--out", metavar="DIR", help="write timeseries.csv, plot.png, metrics.json")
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
    r.add_argument("--out", default="build/reports/closed-loop", metavar="DIR")
    r.add_argument("--no-rtl", action="store_true", help="skip the Verilator runs")
    _common(r)
    r.set_defaults(func=_run_report)
