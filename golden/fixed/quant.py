# SPDX-License-Identifier: MIT
"""Quantisation error of the fixed model against the float reference (``octofuzz quant``).

Error = fixed-point output (real value of the raw word) minus the float Mamdani reference
(:func:`octofuzz.golden.reference.infer`) at the same REAL input, so input quantisation is included.
Statistics per output over a dense grid of every input's range (both ends included) and
at one named point (Table 4's for the ``paper`` spec).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from octofuzz.golden.errors import UserError
from octofuzz.golden.fixed.evaluate import evaluate_fixed, model_for
from octofuzz.golden.fixed.pwl import approximation_error
from octofuzz.golden.memory import require_grid_memory
from octofuzz.golden.reference import infer
from octofuzz.golden.spec import FisSpec

__all__ = [
    "PAPER_TABLE4_POINT",
    "OutputError",
    "QuantReport",
    "default_point",
    "grid_inputs",
    "quant_errors",
    "format_report",
]

#: Table 4 of the paper: dtheta = -3.2 deg, dphi = 1.7 deg.
PAPER_TABLE4_POINT = {"dtheta": -3.2, "dphi": 1.7}


@dataclass(frozen=True)
class OutputError:
    """Error statistics of one output (its unit); ``span`` = ``hi - lo``."""

    name: str
    unit: str
    span: float
    max_abs: float
    rms: float
    p999: float
    point_fixed: float
    point_float: float

    @property
    def point_error(self) -> float:
        return self.point_fixed - self.point_float

    def pct(self, value: float) -> float:
        """``value`` as a percentage of the output range."""
        return 100.0 * value / self.span


@dataclass(frozen=True)
class QuantReport:
    spec_name: str
    config_name: str
    architecture: str
    points_per_input: int
    n_points: int
    point: dict[str, float]
    outputs: tuple[OutputError, ...]
    #: step 2's unit; for "pwl", per segment-table set ``(input, set, shape, max |pwl - ROM|
    #: in membership LSBs)`` (the exact shapes are 0 by construction and not listed)
    membership_unit: str = "rom"
    pwl_errors: tuple[tuple[str, str, str, int], ...] = ()

    @property
    def worst_pct(self) -> float:
        """Largest max |error| over all outputs, % of that output's range."""
        return max(o.pct(o.max_abs) for o in self.outputs)


def default_point(spec: FisSpec) -> dict[str, float]:
    """Table 4's point for the paper's inputs, else the middle of every input range."""
    if set(PAPER_TABLE4_POINT) == set(spec.input_names):
        return dict(PAPER_TABLE4_POINT)
    return {v.name: (v.lo + v.hi) / 2 for v in spec.inputs}


def grid_inputs(spec: FisSpec, points_per_input: int) -> np.ndarray:
    """Every combination of ``points_per_input`` equally spaced values per input range."""
    axes = [np.linspace(v.lo, v.hi, points_per_input) for v in spec.inputs]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


def _outputs(cols: dict[str, np.ndarray], spec: FisSpec) -> np.ndarray:
    return np.stack([cols[name] for name in spec.output_names], axis=1)


def quant_errors(
    spec: FisSpec,
    config,
    *,
    points_per_input: int | None = None,
    point: dict[str, float] | None = None,
) -> QuantReport:
    """Fixed vs float over the grid (601 per input for <= 2 inputs, ~361,201 points else)."""
    if points_per_input is None:
        n = len(spec.inputs)
        points_per_input = 601 if n <= 2 else max(2, int(601 ** (2 / n)))
    if points_per_input < 2:
        raise UserError(f"--grid: need at least 2 points per input, got {points_per_input}")
    require_grid_memory("--grid", points_per_input, len(spec.inputs), len(spec.outputs))
    model = model_for(spec, config)
    point = default_point(spec) if point is None else dict(point)
    for name in point:
        if name not in spec.input_names:
            raise UserError(
                f"--at: no input {name!r} in spec {spec.name!r} "
                f"(inputs: {', '.join(spec.input_names)})"
            )
    missing = [n for n in spec.input_names if n not in point]
    if missing:
        raise UserError(f"--at: no value for input(s) {', '.join(missing)}")
    x = grid_inputs(spec, points_per_input)
    fixed = _outputs(evaluate_fixed(spec, config, x), spec)
    ref = infer(spec, x).outputs
    err = np.abs(fixed - ref)
    xp = np.array([[point[n] for n in spec.input_names]])
    p_fixed = _outputs(evaluate_fixed(spec, config, xp), spec)[0]
    p_float = infer(spec, xp).outputs[0]
    outputs = []
    for o, var in enumerate(spec.outputs):
        e = err[:, o]
        outputs.append(
            OutputError(
                name=var.name,
                unit=var.unit,
                span=var.hi - var.lo,
                max_abs=float(e.max()),
                rms=float(np.sqrt(np.mean(e * e))),
                p999=float(np.percentile(e, 99.9)),
                point_fixed=float(p_fixed[o]),
                point_float=float(p_float[o]),
            )
        )
    c = model.constants
    pwl_errors = []
    if c.membership_unit == "pwl":
        for i, var in enumerate(spec.inputs):
            errs = approximation_error(c, i)
            for s, (fs, table) in enumerate(zip(var.sets, c.membership_pwl[i], strict=True)):
                if not table.exact:
                    pwl_errors.append((var.name, fs.name, fs.shape, int(errs[s])))
    return QuantReport(
        spec_name=spec.name,
        config_name=c.config_name,
        architecture=c.architecture,
        points_per_input=points_per_input,
        n_points=int(x.shape[0]),
        point=point,
        outputs=tuple(outputs),
        membership_unit=c.membership_unit,
        pwl_errors=tuple(pwl_errors),
    )


def format_report(report: QuantReport, bound_pct: float | None = None) -> str:
    """Plain-text table: |error| in the output's unit and in % of its range."""
    at = ", ".join(f"{k} = {v:g}" for k, v in report.point.items())
    grid = " x ".join([str(report.points_per_input)] * len(report.point))
    lines = [
        f"quantisation error: spec {report.spec_name!r}, config {report.config_name!r} "
        f"({report.architecture}) vs the float reference",
        f"grid {grid} = {report.n_points} points over every input range; point: {at}",
        "|error| = |fixed - float|; p99.9 = 99.9th percentile (linear interpolation)",
        "",
        f"{'output':<8} {'unit':<5} {'max':>9} {'max %':>7} {'rms':>9} {'rms %':>7} "
        f"{'p99.9':>9} {'p99.9 %':>7} | {'fixed@pt':>10} {'float@pt':>10} {'err@pt':>9} "
        f"{'err %':>7}",
    ]
    for o in report.outputs:
        lines.append(
            f"{o.name:<8} {o.unit:<5} {o.max_abs:9.3f} {o.pct(o.max_abs):7.3f} {o.rms:9.3f} "
            f"{o.pct(o.rms):7.3f} {o.p999:9.3f} {o.pct(o.p999):7.3f} | {o.point_fixed:10.4f} "
            f"{o.point_float:10.4f} {o.point_error:9.4f} {o.pct(abs(o.point_error)):7.3f}"
        )
    lines.append("")
    if report.membership_unit == "pwl":
        if report.pwl_errors:
            parts = ", ".join(f"{i}.{s} ({shape}) {e}" for i, s, shape, e in report.pwl_errors)
            lines.append(
                "membership unit pwl: segment-table sets, max |pwl - ROM| in membership LSBs "
                f"(included in the errors above): {parts}; the linear shapes exact"
            )
        else:
            lines.append("membership unit pwl: every set exact (equal to the ROM at every word)")
    verdict = f"worst max |error|: {report.worst_pct:.3f} % of range"
    if bound_pct is not None:
        ok = report.worst_pct <= bound_pct
        verdict += f" -> {'meets' if ok else 'EXCEEDS'} the bound of {bound_pct:g} %"
    lines.append(verdict)
    return "\n".join(lines)
