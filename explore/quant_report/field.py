# SPDX-License-Identifier: MIT
"""Error field of one fixed config over two inputs (what the heatmaps and surfaces show).

The field is the fixed model minus the float Mamdani reference on ``points`` x ``points``
equally spaced values of the first two inputs (both range ends included), every other input
at the middle of its range. For a two-input spec this is exactly the grid of
:func:`octofuzz.golden.fixed.quant.quant_errors` (same points, same functions), so the field's
maximum equals the table's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from octofuzz.golden.fixed.evaluate import evaluate_fixed
from octofuzz.golden.reference import infer
from octofuzz.golden.spec import FisSpec

__all__ = ["ErrorField", "slice_inputs", "float_field", "error_field"]


@dataclass(frozen=True)
class ErrorField:
    """``fixed[o, j, i]`` / ``ref[o, j, i]``: output ``o`` at ``x[i]`` (input ``x_name``),
    ``y[j]`` (input ``y_name``); values in the output's unit."""

    x_name: str
    y_name: str
    x: np.ndarray
    y: np.ndarray
    output_names: tuple[str, ...]
    fixed: np.ndarray
    ref: np.ndarray
    x_unit: str = ""
    y_unit: str = ""

    @property
    def abs_error(self) -> np.ndarray:
        """``|fixed - ref|``, shape ``(n_outputs, len(y), len(x))``."""
        return np.abs(self.fixed - self.ref)

    def output_index(self, name: str) -> int:
        return self.output_names.index(name)


def slice_inputs(spec: FisSpec, points: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x, y, batch)``: axes of the first two inputs and the ``(points**2, n_inputs)`` batch
    (row ``j * points + i`` = ``(x[i], y[j])``, other inputs at their mid-range)."""
    if len(spec.inputs) < 2:
        raise ValueError("an error field needs at least two inputs")
    vx, vy = spec.inputs[0], spec.inputs[1]
    x = np.linspace(vx.lo, vx.hi, points)
    y = np.linspace(vy.lo, vy.hi, points)
    gx, gy = np.meshgrid(x, y)
    batch = np.empty((gx.size, len(spec.inputs)))
    for i, var in enumerate(spec.inputs):
        batch[:, i] = 0.5 * (var.lo + var.hi)
    batch[:, 0] = gx.ravel()
    batch[:, 1] = gy.ravel()
    return x, y, batch


def float_field(spec: FisSpec, points: int) -> np.ndarray:
    """Float reference on the slice, ``(n_outputs, points, points)`` (shared by all configs)."""
    _, _, batch = slice_inputs(spec, points)
    out = infer(spec, batch).outputs
    return out.T.reshape(len(spec.outputs), points, points)


def error_field(spec: FisSpec, config, points: int, ref: np.ndarray | None = None) -> ErrorField:
    """Fixed model of ``config`` against the float reference on the slice."""
    x, y, batch = slice_inputs(spec, points)
    cols = evaluate_fixed(spec, config, batch)
    fixed = np.stack([cols[n] for n in spec.output_names]).reshape(
        len(spec.outputs), points, points
    )
    if ref is None:
        ref = float_field(spec, points)
    return ErrorField(
        spec.inputs[0].name,
        spec.inputs[1].name,
        x,
        y,
        tuple(spec.output_names),
        fixed,
        ref,
        spec.inputs[0].unit,
        spec.inputs[1].unit,
    )
