# SPDX-License-Identifier: MIT
"""The cheapest config within an error budget: from the swept rows, estimate the minimal
passing ones, pick the smallest by summed xc7z020 fraction, and write it with its evidence."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from octofuzz.explore import sweep as ex
from octofuzz.explore.quant_report.figures import plot_pareto
from octofuzz.golden.atomic_write import write_text_atomic
from octofuzz.golden.names import clean_identifier
from octofuzz.golden.spec import FisSpec

__all__ = ["BudgetChoice", "NoConfigMeetsBudget", "choose_within_budget", "write_choice"]


class NoConfigMeetsBudget(Exception):
    """No swept config meets the budget; ``str()`` says which came closest."""


@dataclass
class BudgetChoice:
    """The chosen row, the minimal candidates it was chosen from, and the device overflow
    (resource names the xc7z020 cannot hold; empty when it fits)."""

    best: ex.SweepRow
    candidates: list[ex.SweepRow]
    passing: int
    overflow: list[str]


def choose_within_budget(
    rows: list[ex.SweepRow],
    budget: ex.Budget,
    *,
    spec: FisSpec,
    base: dict,
    estimate: Callable,
    on_candidates: Callable[[int, int], None] | None = None,
    on_estimate: Callable[[int, int, ex.SweepRow], None] | None = None,
    on_estimated: Callable[[int, int, ex.SweepRow], None] | None = None,
) -> BudgetChoice:
    """Estimate the minimal passing rows (no other passing row is narrower in every width)
    and choose the cheapest; a config the xc7z020 cannot hold is only chosen when no
    candidate fits (and then reported in ``overflow``). ``on_estimate`` / ``on_estimated``
    are called before and after each candidate's estimate (``k``, ``n``, row)."""
    passing = [r for r in rows if r.budget_ok == "yes"]
    if not passing:
        valid = [r for r in rows if r.max_pct]
        best = min(valid, key=lambda r: r.worst_max_pct) if valid else None
        hint = (
            f"; the smallest max |error| was {best.worst_max_abs:.4g} "
            f"({best.worst_max_pct:.4g} % of range) for {best.config}"
            if best
            else ""
        )
        raise NoConfigMeetsBudget(
            f"no config of the {len(rows)} swept meets --budget {budget.text}{hint}; "
            "widen the --vary ranges"
        )
    candidates = ex.minimal_candidates(rows)
    if on_candidates:
        on_candidates(len(passing), len(candidates))
    for k, row in enumerate(candidates, start=1):
        if on_estimate:
            on_estimate(k, len(candidates), row)
        ex.add_estimates(spec, base, [row], estimate)
        if on_estimated:
            on_estimated(k, len(candidates), row)
    fitting = [r for r in candidates if not ex.device_overflows(r.resources)]
    best = min(fitting or candidates, key=lambda r: (ex.device_cost(r.resources), r.worst_max_pct))
    return BudgetChoice(best, candidates, len(passing), ex.device_overflows(best.resources))


def budget_slug(text: str) -> str:
    """A config-name-safe form of a budget (``1%`` -> ``1pct``)."""
    return clean_identifier(text.replace("%", "pct"), digit_first=True)


def write_choice(
    choice: BudgetChoice,
    budget: ex.Budget,
    *,
    spec: FisSpec,
    base: dict,
    base_arg: str,
    names: list[str],
    grid: int,
    command: str,
    config_path: Path,
    out: Path,
) -> dict:
    """Write the chosen config (with a header saying why), ``budget.md`` and ``pareto.png``
    into ``out``; return the config document."""
    best = choice.best
    _config, doc = ex.make_config(spec, base, best.params)
    doc["fixed"]["name"] = f"{spec.name}-budget-{budget_slug(budget.text)}"
    res = best.resources
    header = [
        f"Written by `{command}`.",
        f"Cheapest config (summed fraction of the xc7z020's LUT/FF/DSP/BRAM) meeting max |error|"
        f" <= {budget.text} on every output vs the float reference ({grid} points per "
        "input).",
        f"Base {base_arg}; parameters: "
        + ", ".join(f"{k} = {v}" for k, v in best.params.items())
        + ".",
        "Measured max |error|: "
        + ", ".join(f"{o} {v:.4g}" for o, v in best.max_abs.items())
        + f" ({best.worst_max_pct:.4g} % of range at worst).",
        f"Estimated (yosys synth_xilinx): {res['lut']} LUT, {res['ff']} FF, {res['dsp48e1']} "
        f"DSP48E1, {res['ramb18']} RAMB18, {res['ramb36']} RAMB36; Fmax est "
        f"{res['fmax_mhz_est']:.0f} MHz; latency {res['latency']}, II {res['ii']} clocks.",
        "Accumulator widths are the exact worst case of the spec for these formats.",
    ]
    if choice.overflow:
        header.append("WARNING: no candidate fits the xc7z020: " + ", ".join(choice.overflow) + ".")
    ex.write_config(config_path, doc, spec, header)
    table = ex.format_table(choice.candidates, names)
    write_text_atomic(
        out / "budget.md",
        f"# Budget {budget.text} for `{spec.name}`\n\n"
        f"Chosen: `{doc['fixed']['name']}` written to `{config_path}`\n\n"
        f"Candidates (estimated):\n\n{table}\n",
    )
    plot_pareto(
        choice.candidates,
        out / "pareto.png",
        title=f"{spec.name}: configs meeting {budget.text} (minimal ones, estimated)",
        budget_pct=min(100 * budget.limit(v.hi - v.lo) / (v.hi - v.lo) for v in spec.outputs),
    )
    return doc
