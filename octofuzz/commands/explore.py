# SPDX-License-Identifier: MIT
"""``octofuzz explore``: word-width sweeps, Pareto plot, cheapest config within an error budget.

Thin wiring: the sweep lives in :mod:`octofuzz.explore.sweep`, the budget search in
:mod:`octofuzz.explore.budget`, the resource estimates in :mod:`octofuzz.explore.resources`
(over :mod:`octofuzz.hw.estimate`, cached), the plot in :mod:`octofuzz.explore.quant_report`.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

from octofuzz.options import integer, output_dir, output_file

__all__ = ["register", "run", "ProgressBar", "DEFAULT_BUDGET_SPACE"]

#: CPU seconds of one config's error at 601 points per input over 2 inputs, and of one new
#: resource estimate (`time octofuzz quant --spec paper --fixed paper-q`: 2.5 s user with the
#: interpreter's start; README: `make synth` 31 s for 3 cores), for the run-time estimate.
SECONDS_PER_CONFIG_601x2 = 2.0
SECONDS_PER_ESTIMATE = 30.0
#: Most points per input range (the memory check refuses large grids on many inputs first).
MAX_GRID = 100_000

#: Searched by ``--budget`` when no ``--vary`` is given (a centroid base also gets
#: ``samples=<the spec's resolution>``: the fixed model then samples the output exactly where
#: the float reference does). Sized for the paper's 1 rpm: narrower words measured > 1 rpm.
DEFAULT_BUDGET_SPACE = ("input.width=14:16", "membership.width=11:13", "output.width=16")


class ProgressBar:
    """:class:`octofuzz.progress.Progress` fed with sweep rows: ``k/n``, eta and the last
    row's config and error (drawn on a terminal only, or with ``OCTOFUZZ_PROGRESS=1``)."""

    def __init__(self, label: str, stream=None):
        self.label, self.stream, self._bar = label, stream, None

    def __call__(self, k: int, n: int, row) -> None:
        from octofuzz.progress import Progress

        if self._bar is None:
            self._bar = Progress(self.label, n, stream=self.stream)
        err = f"max |error| {row.worst_max_pct:.3g} %" if row.max_pct else row.status[:40]
        if row.budget_ok:
            err += f", budget: {row.budget_ok}"
        self._bar(k, f"{row.config or '-'}: {err}")
        if k >= n:
            self._bar.close()


def register(tree) -> None:
    p = tree.add(
        ("explore",),
        help="sweep fixed-point word widths (error vs float, estimated "
        "resources, Pareto plot) or find the cheapest config within an error budget",
    )
    p.add_argument("--spec", required=True, help="fuzzy spec: TOML/.fis path or built-in name")
    p.add_argument(
        "--base",
        default=None,
        metavar="CONFIG",
        help="config whose other settings the sweep keeps (default: built-in "
        "<spec>-q, e.g. paper-q)",
    )
    p.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="PARAM=VALUES",
        help="parameter and values, LO:HI[:STEP] or V1,V2,... (repeatable); "
        "parameters: see octofuzz.explore.sweep.PARAMETERS",
    )
    p.add_argument(
        "--budget",
        default=None,
        metavar="LIMIT",
        help="max |error| on every output, e.g. 1rpm or 0.1%% (of range): find the "
        "cheapest config meeting it and write it as a config TOML",
    )
    p.add_argument(
        "--grid",
        type=integer(2, MAX_GRID, what="grid"),
        default=601,
        metavar="N",
        help="points per input range for the error (default 601, as octofuzz quant)",
    )
    p.add_argument(
        "--screen",
        type=integer(0, MAX_GRID, what="screen grid"),
        default=61,
        metavar="N",
        help="with --budget: reject on an N-point sub-grid first (default 61; 0 = off)",
    )
    p.add_argument(
        "--out",
        type=output_dir,
        default=Path("build/explore"),
        help="output folder (default build/explore); its sweep.csv is resumed",
    )
    p.add_argument(
        "--write",
        type=output_file,
        default=None,
        metavar="PATH",
        help="with --budget: where to write the config (default OUT/budget.toml)",
    )
    p.add_argument(
        "--no-synth",
        action="store_true",
        help="sweep without resource estimates (no Pareto plot; not with --budget)",
    )
    p.add_argument(
        "--cache",
        type=output_dir,
        default=Path("build/cache/estimates"),
        help="resource-estimate cache folder (default build/cache/estimates)",
    )
    p.add_argument(
        "--fresh",
        action="store_true",
        help="discard rows of an earlier run in OUT/sweep.csv instead of resuming",
    )
    p.add_argument(
        "--cluster",
        default=None,
        metavar="local:N|tcp://HOST:PORT",
        help="measure the sweep's points in parallel: N local worker processes or a Dask "
        "scheduler (pip install 'octofuzz[cluster]'); rows are written as points finish",
    )
    p.add_argument("--yes", action="store_true", help="start a sweep estimated over 4 hours")
    p.set_defaults(func=run)


def _base_arg(args, spec) -> str:
    from octofuzz.golden.errors import UserError
    from octofuzz.golden.spec_source import builtin_names

    if args.base:
        return args.base
    name = f"{spec.name}-q"
    if name in builtin_names("config"):
        return name
    raise UserError(
        f"--base: no built-in config {name!r} for spec {spec.name!r}; give --base CONFIG"
    )


def run(args) -> int:
    from octofuzz.explore import sweep as ex
    from octofuzz.golden.atomic_write import write_text_atomic
    from octofuzz.golden.errors import UserError
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.sim.backends import open_backend, parse_cluster

    cluster = parse_cluster(args.cluster) if args.cluster is not None else None
    spec = load_spec(args.spec)
    base_arg = _base_arg(args, spec)
    from octofuzz.golden.fixed import load_fixed_config

    load_fixed_config(base_arg, spec)  # the base itself must be valid
    base, _ = ex.load_base_doc(base_arg)
    budget = ex.parse_budget(args.budget, spec) if args.budget else None
    if budget is not None and args.no_synth:
        raise UserError(
            "--budget picks the cheapest config by its estimated resources; drop --no-synth"
        )
    from octofuzz.golden.memory import require_grid_memory
    from octofuzz.progress import announce

    points = require_grid_memory("--grid", args.grid, len(spec.inputs), len(spec.outputs))
    vary = list(args.vary)
    if not vary:
        if budget is None:
            raise UserError("--vary: give at least one parameter to sweep (or --budget)")
        vary = list(DEFAULT_BUDGET_SPACE)
        if base.get("fixed", {}).get("architecture") == "centroid":
            vary.append(f"samples={spec.resolution}")
    axes = [ex.parse_vary(v) for v in vary]
    n_configs = ex.combination_count(axes)
    per_config = SECONDS_PER_CONFIG_601x2 * points / 601**2
    if not args.no_synth and budget is None:
        per_config += SECONDS_PER_ESTIMATE  # an upper bound: cached estimates are instant
    announce(
        f"sweep of {n_configs:,} configs", n_configs * per_config, yes=args.yes, field="--vary"
    )
    assignments = ex.combinations(axes)
    names = [a.name for a in axes]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "sweep.csv"
    if args.fresh and csv_path.is_file():
        csv_path.unlink()
    estimate = None  # rows of another RTL generator (or of a --no-synth run) are not reused
    if not args.no_synth:
        from octofuzz.explore.resources import ResourceEstimator

        estimate = ResourceEstimator(spec, cache_dir=args.cache)
    screen = args.screen if (budget is not None and args.screen) else None
    ex.check_resumable(csv_path, names, spec)
    print(
        f"explore: spec {spec.name!r}, base {base_arg}, {len(assignments)} configs "
        f"({' x '.join(f'{a.name}[{len(a.values)}]' for a in axes)}), grid {args.grid}"
        + (f", budget {budget.text}" if budget else "")
        + f"; rows -> {csv_path}",
        file=sys.stderr,
        flush=True,
    )
    interrupted = False
    rows = []
    backend = open_backend(cluster) if cluster is not None else None
    try:
        rows = ex.sweep(
            spec,
            base,
            assignments,
            csv_path=csv_path,
            grid=args.grid,
            estimate=None if budget is not None else estimate,
            budget=budget,
            screen=screen,
            prune=budget is not None,
            progress=ProgressBar("errors" if budget else "sweep"),
            backend=backend,
        )
    except KeyboardInterrupt:
        interrupted = True
        rows = ex.read_rows(csv_path, names, spec)
        print(
            f"\nexplore: interrupted; {len(rows)} finished rows are in {csv_path} "
            "(run the same command again to resume)",
            file=sys.stderr,
        )
    finally:
        if backend is not None:
            backend.close()
    table = ex.format_table(rows, names)
    write_text_atomic(
        out / "sweep.md",
        f"# Sweep of `{spec.name}` from `{base_arg}`\n\nCommand: `{_command(args)}`\n\n{table}\n",
    )
    if estimate is not None and budget is None and rows:
        from octofuzz.explore.quant_report.figures import plot_pareto

        plot_pareto(rows, out / "pareto.png", title=f"{spec.name}: sweep from {base_arg}")
        print(f"wrote {out / 'pareto.png'}", file=sys.stderr)
    print(table)
    print(f"wrote {csv_path} and {out / 'sweep.md'}", file=sys.stderr)
    if interrupted:
        return 130
    if budget is None:
        return 0
    return _budget(args, spec, base, base_arg, rows, names, budget, estimate, out)


def _command(args) -> str:
    parts = ["octofuzz", "explore", "--spec", args.spec]
    if args.base:
        parts += ["--base", args.base]
    for v in args.vary:
        parts += ["--vary", v]
    if args.budget:
        parts += ["--budget", args.budget]
    parts += ["--grid", str(args.grid), "--out", str(args.out)]
    return shlex.join(parts)


def _budget(args, spec, base, base_arg, rows, names, budget, estimate, out) -> int:
    """Report the budget search of :mod:`octofuzz.explore.budget` (the choice lives there)."""
    from octofuzz.explore.budget import NoConfigMeetsBudget, choose_within_budget, write_choice

    def on_candidates(passing: int, candidates: int) -> None:
        print(
            f"explore: {passing} configs meet {budget.text}; estimating the {candidates} "
            "minimal ones (no other passing config is narrower in every width)",
            file=sys.stderr,
            flush=True,
        )

    def on_estimate(k: int, n: int, row) -> None:
        # one Yosys run gives no progress of its own: say what is running (minutes for a
        # single-lane core with thousands of samples)
        print(
            f"synth {k}/{n}: {row.config} (yosys synth_xilinx; a cached estimate is instant, "
            "a new large core can take minutes)",
            file=sys.stderr,
            flush=True,
        )

    try:
        choice = choose_within_budget(
            rows,
            budget,
            spec=spec,
            base=base,
            estimate=estimate,
            on_candidates=on_candidates,
            on_estimate=on_estimate,
            on_estimated=ProgressBar("synth"),
        )
    except NoConfigMeetsBudget as exc:
        print(f"explore: {exc}", file=sys.stderr)
        return 1
    path = Path(args.write) if args.write else out / "budget.toml"
    doc = write_choice(
        choice,
        budget,
        spec=spec,
        base=base,
        base_arg=base_arg,
        names=names,
        grid=args.grid,
        command=_command(args),
        config_path=path,
        out=out,
    )
    from octofuzz.explore import sweep as ex

    best, res = choice.best, choice.best.resources
    print(ex.format_table(choice.candidates, names))
    print(
        f"cheapest within {budget.text}: {doc['fixed']['name']} "
        f"({', '.join(f'{k}={v}' for k, v in best.params.items())}): worst max |error| "
        f"{best.worst_max_abs:.4g} ({best.worst_max_pct:.4g} % of range), {res['lut']} LUT, "
        f"{res['dsp48e1']} DSP48E1"
    )
    if choice.overflow:
        print(
            f"explore: warning: no config meeting {budget.text} fits the xc7z020 "
            f"({', '.join(choice.overflow)}); {path} is the smallest, for a larger device",
            file=sys.stderr,
        )
    print(
        f"wrote {path}  (use: octofuzz rtl --spec {args.spec} --fixed {path} --out build/rtl,"
        f" or make rtl SPEC={args.spec} FIXED={path})"
    )
    return 0
