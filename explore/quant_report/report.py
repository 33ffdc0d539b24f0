# SPDX-License-Identifier: MIT
"""Build the quantisation report: numbers, figures, Hopfield check, then the page.

:func:`build_quant_report` measures everything (nothing is written), :func:`write_quant_report`
writes the PNGs, ``index.html`` (self-contained: PNGs embedded), ``summary.md`` and
``report.json`` into one folder. Resource estimates come from the caller (golden/ cannot import
hw/): a dict ``{config name: estimate dict}`` as produced by
:func:`octofuzz.hw.estimate.estimate_core`.
"""

from __future__ import annotations

import json
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from octofuzz.explore.quant_report.field import ErrorField, error_field, float_field
from octofuzz.explore.quant_report.hopfield_check import HopfieldAgreement, check_hopfield
from octofuzz.golden.fixed import FixedConfig, build_constants
from octofuzz.golden.fixed.quant import QuantReport, quant_errors
from octofuzz.golden.hopfield_spec import HopfieldSpec
from octofuzz.golden.names import clean_identifier
from octofuzz.golden.spec import FisSpec
from octofuzz.golden.tool_versions import REPORT_TOOLS, tool_versions

__all__ = [
    "ConfigSection",
    "QuantReportData",
    "build_quant_report",
    "write_quant_report",
]


def _git_commit() -> str:
    try:
        proc = subprocess.run(
            ["git", "rev-parse", "--short=12", "HEAD"],
            capture_output=True,
            text=True,
            cwd=Path(__file__).resolve().parent,
            timeout=10,
        )
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            cwd=Path(__file__).resolve().parent,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if proc.returncode != 0:
        return "unknown"
    return proc.stdout.strip() + (" (uncommitted changes)" if dirty.stdout.strip() else "")


@dataclass
class ConfigSection:
    """Everything the report shows about one fixed config."""

    arg: str
    config: FixedConfig
    quant: QuantReport
    field: ErrorField | None
    worst_output: str
    resources: dict | None
    figures: dict[str, Path] = field(default_factory=dict)  # label -> PNG path

    @property
    def slug(self) -> str:
        return clean_identifier(self.config.name, keep="-", digit_first=True)


@dataclass
class QuantReportData:
    spec: FisSpec
    grid: int
    surface_points: int
    each_output: bool
    sections: list[ConfigSection]
    hopfield: list[tuple[HopfieldSpec, list[HopfieldAgreement]]]
    tools: dict[str, str]
    commit: str
    command: str


def build_quant_report(
    spec: FisSpec,
    configs: list[tuple[str, FixedConfig]],
    *,
    grid: int = 601,
    surface_points: int = 61,
    each_output: bool = False,
    resources: dict[str, dict] | None = None,
    hopfield_specs: list[HopfieldSpec] = (),
    command: str = "",
) -> QuantReportData:
    """Measure every config (table, field) and check every Hopfield spec."""
    ref = float_field(spec, grid) if len(spec.inputs) >= 2 else None
    sections = []
    for arg, config in configs:
        build_constants(spec, config)
        quant = quant_errors(spec, config, points_per_input=grid)
        worst = max(quant.outputs, key=lambda o: o.pct(o.max_abs)).name
        fld = error_field(spec, config, grid, ref) if ref is not None else None
        sections.append(
            ConfigSection(arg, config, quant, fld, worst, (resources or {}).get(config.name))
        )
    hop = [(h, check_hopfield(h)) for h in hopfield_specs]
    return QuantReportData(
        spec,
        grid,
        surface_points,
        each_output,
        sections,
        hop,
        tool_versions(REPORT_TOOLS),
        _git_commit(),
        command,
    )


def _point_xy(data: QuantReportData):
    names = data.spec.input_names
    p = data.sections[0].quant.point if data.sections else {}
    if len(names) >= 2 and names[0] in p and names[1] in p:
        return (p[names[0]], p[names[1]])
    return None


def _figures(data: QuantReportData, out: Path) -> None:
    from octofuzz.explore.quant_report.figures import (
        plot_heatmap,
        plot_heatmaps,
        plot_histogram,
        plot_surfaces,
    )

    spec = data.spec
    units = {v.name: v.unit for v in spec.outputs}
    in_units = (spec.inputs[0].unit, spec.inputs[1].unit) if len(spec.inputs) >= 2 else ("", "")
    point = _point_xy(data)
    for s in data.sections:
        if s.field is None:
            continue
        name, w = s.config.name, s.worst_output
        title = f"{spec.name} / {name} ({s.config.architecture}) vs float Mamdani"
        s.figures["heatmap"] = plot_heatmap(
            s.field, w, out / f"heatmap-{s.slug}.png", unit=units[w], title=title, point=point
        )
        o = next(q for q in s.quant.outputs if q.name == w)
        s.figures["histogram"] = plot_histogram(
            s.field.abs_error[s.field.output_index(w)],
            out / f"histogram-{s.slug}.png",
            unit=units[w],
            title=f"{title}: |error| of {w}",
            rms=o.rms,
            p999=o.p999,
            max_abs=o.max_abs,
        )
        s.figures["surfaces"] = plot_surfaces(
            s.field,
            w,
            out / f"surfaces-{s.slug}.png",
            units=(*in_units, units[w]),
            title=title,
            points=data.surface_points,
        )
        if data.each_output:
            s.figures["heatmaps"] = plot_heatmaps(
                s.field, out / f"heatmaps-{s.slug}.png", units=units, title=title, point=point
            )
            for name_o in spec.output_names:
                if name_o == w:
                    continue
                s.figures[f"surfaces {name_o}"] = plot_surfaces(
                    s.field,
                    name_o,
                    out / f"surfaces-{s.slug}-{name_o}.png",
                    units=(*in_units, units[name_o]),
                    title=title,
                    points=data.surface_points,
                )


def _json(data: QuantReportData) -> dict:
    def err(o):
        return {
            "name": o.name,
            "unit": o.unit,
            "span": o.span,
            "max_abs": o.max_abs,
            "max_pct": o.pct(o.max_abs),
            "rms": o.rms,
            "rms_pct": o.pct(o.rms),
            "p999": o.p999,
            "p999_pct": o.pct(o.p999),
            "point_fixed": o.point_fixed,
            "point_float": o.point_float,
            "point_error": o.point_error,
        }

    return {
        "spec": {
            "name": data.spec.name,
            "sha256": data.spec.source_sha256,
            "resolution": data.spec.resolution,
        },
        "grid": data.grid,
        "commit": data.commit,
        "tools": data.tools,
        "command": data.command,
        "configs": [
            {
                "name": s.config.name,
                "source": s.arg,
                "sha256": s.config.source_sha256,
                "architecture": s.config.architecture,
                "worst_output": s.worst_output,
                "n_points": s.quant.n_points,
                "point": s.quant.point,
                "outputs": [err(o) for o in s.quant.outputs],
                "resources": s.resources,
                "figures": {k: p.name for k, p in s.figures.items()},
            }
            for s in data.sections
        ],
        "hopfield": [
            {
                "spec": h.name,
                "neurons": h.neurons,
                "mode": a.mode,
                "vectors": a.vectors,
                "agree": a.agree,
            }
            for h, agreements in data.hopfield
            for a in agreements
        ],
    }


def write_quant_report(data: QuantReportData, out_dir) -> dict[str, Path]:
    """Write PNGs, ``index.html``, ``summary.md`` and ``report.json``; returns their paths."""
    from octofuzz.explore.quant_report.page import render_html, render_markdown
    from octofuzz.golden.atomic_write import write_text_atomic

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _figures(data, out)
    paths = {
        "html": out / "index.html",
        "markdown": out / "summary.md",
        "json": out / "report.json",
    }
    write_text_atomic(paths["json"], json.dumps(_json(data), indent=2, default=_np) + "\n")
    write_text_atomic(paths["markdown"], render_markdown(data))
    write_text_atomic(paths["html"], render_html(data))
    return paths


def _np(v):
    if isinstance(v, np.generic):
        return v.item()
    return str(v)
