# SPDX-License-Identifier: MIT
"""Control surfaces (the paper's Figure 6): one output of the float engine over two inputs."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from octofuzz.golden.atomic_write import atomic_path
from octofuzz.golden.errors import UserError
from octofuzz.golden.reference import infer
from octofuzz.golden.spec import FisSpec

__all__ = ["Surface", "control_surface", "plot_surface"]


@dataclass(frozen=True)
class Surface:
    """``z[i, j]`` = output at ``x[j]`` (input ``x_name``), ``y[i]`` (input ``y_name``)."""

    x_name: str
    y_name: str
    z_name: str
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    units: tuple[str, str, str]


def control_surface(
    spec: FisSpec,
    output: str,
    *,
    x_name: str | None = None,
    y_name: str | None = None,
    points: int = 61,
    fixed: dict[str, float] | None = None,
) -> Surface:
    """Evaluate ``output`` on a ``points`` x ``points`` grid over two inputs (the first two by
    default); other inputs sit at ``fixed[name]`` or the middle of their range."""
    if output not in spec.output_names:
        raise UserError(
            f"--output {output}: unknown output (outputs: {', '.join(spec.output_names)})"
        )
    if len(spec.inputs) < 2 and y_name is not None:
        raise UserError(f"--y {y_name}: the spec has a single input")
    names = list(spec.input_names)
    x_name = x_name or names[0]
    y_name = y_name or (names[1] if len(names) > 1 else None)
    for flag, name in (("--x", x_name), ("--y", y_name)):
        if name is not None and name not in names:
            raise UserError(f"{flag} {name}: unknown input (inputs: {', '.join(names)})")
    if x_name == y_name:
        raise UserError(f"--x and --y name the same input {x_name}")
    if not 2 <= points <= 1001:
        raise UserError(f"--points {points}: must be in [2, 1001]")
    fixed = dict(fixed or {})
    for name in fixed:
        if name not in names:
            raise UserError(f"--at {name}: unknown input (inputs: {', '.join(names)})")
        if name in (x_name, y_name):
            raise UserError(f"--at {name}: is on an axis of the plot (--x / --y), not fixed")
    vx = spec.inputs[names.index(x_name)]
    xs = np.linspace(vx.lo, vx.hi, points)
    if y_name is None:
        ys = np.zeros(1)
    else:
        vy = spec.inputs[names.index(y_name)]
        ys = np.linspace(vy.lo, vy.hi, points)
    gx, gy = np.meshgrid(xs, ys)
    batch = np.empty((gx.size, len(names)))
    for i, var in enumerate(spec.inputs):
        batch[:, i] = fixed.get(var.name, 0.5 * (var.lo + var.hi))
    batch[:, names.index(x_name)] = gx.ravel()
    if y_name is not None:
        batch[:, names.index(y_name)] = gy.ravel()
    z = infer(spec, batch).outputs[:, spec.output_names.index(output)].reshape(gx.shape)
    units = (
        vx.unit,
        spec.inputs[names.index(y_name)].unit if y_name else "",
        spec.outputs[spec.output_names.index(output)].unit,
    )
    return Surface(x_name, y_name or "", output, xs, ys, z, units)


def _label(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name


def plot_surface(surface: Surface, path: str | Path, *, title: str = "") -> Path:
    """Write a 3D surface PNG (matplotlib, Agg; no timestamp in the file)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig = plt.figure(figsize=(7, 5.5), dpi=100)
    ax = fig.add_subplot(projection="3d")
    gx, gy = np.meshgrid(surface.x, surface.y)
    ax.plot_surface(gx, gy, surface.z, cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel(_label(surface.x_name, surface.units[0]))
    ax.set_ylabel(_label(surface.y_name, surface.units[1]))
    ax.set_zlabel(_label(surface.z_name, surface.units[2]))
    ax.set_title(title or f"{surface.z_name} over {surface.x_name}, {surface.y_name}")
    fig.tight_layout()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png", metadata={"Software": None})
    finally:
        plt.close(fig)
    return path
