# SPDX-License-Identifier: MIT
"""``octofuzz harvester``: the paper's harvester (eq. 1-2), Figure 3 plots, the energy budget."""

from __future__ import annotations

import json
import math
from pathlib import Path

from octofuzz.harvester.model import (
    evaluate,
    format_report,
    load_harvester_spec,
    paper_candidates,
    with_overrides,
)
from octofuzz.options import finite_float, integer, output_dir

__all__ = ["register", "run"]


#: Most turns one coil can be given (a 10^7-turn coil is already kilometres of wire).
MAX_TURNS = 10**7
#: Largest external field (uT) accepted on the command line (the spec's core then limits it
#: to its linear range): 1 T.
MAX_FIELD_UT = 1e6


def _finite_or_none(value):
    return value if not isinstance(value, float) or math.isfinite(value) else None


def _paper_check(spec) -> str:
    rows = [
        "readings of the paper forced to its voltage, sorted by distance to its power density",
        f"{'f/Hz':>5} {'mu':>8} {'shape':>6} {'wire length':>14} {'Har_Vol':>13} "
        f"{'A/m^2':>10} {'R/ohm':>10} {'Vol/cm^3':>10} {'D/(mW/cm^3)':>12}",
    ]
    for c in paper_candidates(spec):
        rows.append(
            f"{c.frequency_Hz:5g} {c.permeability:>8} {c.shape:>6} {c.turn_length:>14} "
            f"{c.volume:>13} {c.cross_section_m2:10.4g} {c.resistance_ohm:10.4g} "
            f"{c.volume_cm3:10.4g} {c.density_mW_per_cm3:12.4g}"
        )
    return "\n".join(rows)


def run(args) -> int:
    if args.plot is not None:
        from octofuzz.golden.atomic_write import check_folder_replaceable
        from octofuzz.harvester.plots import TURNS_PNG

        check_folder_replaceable(args.plot, field="--plot", owned=(TURNS_PNG,))
    spec = load_harvester_spec(args.spec)
    spec = with_overrides(spec, turns=args.turns, field_uT=args.field_uT)
    report = evaluate(spec)
    written = []
    if args.plot is not None:
        from octofuzz.golden.atomic_write import atomic_folder
        from octofuzz.harvester.plots import TURNS_PNG, write_plots

        out = Path(args.plot)
        with atomic_folder(out, field="--plot", owned=(TURNS_PNG,)) as tmp:
            written = [out / p.relative_to(tmp) for p in write_plots(spec, tmp)]
    if args.json:
        data = {k: _finite_or_none(v) for k, v in report.to_json_dict().items()}
        if written:
            data["plots"] = [str(p) for p in written]
        print(json.dumps(data, indent=2))
        return 0
    print(format_report(report))
    if args.paper_check:
        print(_paper_check(spec))
    for path in written:
        print(f"wrote {path}")
    return 0


def register(tree) -> None:
    parser = tree.add(
        ("harvester",),
        help="Energy harvester of section 3.2: voltage (eq. 1), power density (eq. 2), "
        "Figure 3 plots, and the flight time the eight harvesters buy.",
    )
    parser.add_argument(
        "--spec",
        default="harvester-paper",
        metavar="FILE",
        help="harvester TOML or built-in name (default: harvester-paper)",
    )
    parser.add_argument(
        "--turns",
        type=integer(1, MAX_TURNS, what="number of turns"),
        metavar="N",
        help="number of turns (overrides [coil] turns)",
    )
    parser.add_argument(
        "--field-uT",
        dest="field_uT",
        type=finite_float(0.0, MAX_FIELD_UT, lo_open=True, unit="uT"),
        metavar="B",
        help="external RMS flux density in uT (overrides [field])",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument(
        "--plot",
        type=output_dir,
        metavar="DIR",
        help="also write fig3_voltage_vs_turns.png and voltage_vs_field.png to DIR (the "
        "folder replaced whole)",
    )
    parser.add_argument(
        "--paper-check",
        action="store_true",
        help="also print every reading of the paper forced to 481.8 mV",
    )
    parser.set_defaults(func=run)
