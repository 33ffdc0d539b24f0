# SPDX-License-Identifier: MIT
"""PNG figures of the quantisation report and of sweeps (matplotlib Agg, deterministic files).

Every function writes one PNG atomically (no timestamp or software tag in the file) and returns
its path. Errors are ``|fixed - float|`` in the output's unit.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from octofuzz.explore.quant_report.field import ErrorField
from octofuzz.golden.atomic_write import atomic_path

__all__ = ["plot_heatmap", "plot_heatmaps", "plot_histogram", "plot_surfaces", "plot_pareto"]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path) -> Path:
    plt = _plt()
    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png", metadata={"Software": None})
    finally:
        plt.close(fig)
    return path


def _heat(ax, field: ErrorField, o: int, unit: str, point, fig, *, small=False):
    err = field.abs_error[o]
    extent = (field.x[0], field.x[-1], field.y[0], field.y[-1])
    im = ax.imshow(
        err, origin="lower", extent=extent, aspect="auto", cmap="magma", interpolation="nearest"
    )
    cb = fig.colorbar(im, ax=ax, fraction=0.046, pad=0.03)
    cb.set_label(f"|error| [{unit}]")
    if point is not None:
        ax.plot(
            [point[0]],
            [point[1]],
            marker="+",
            color="cyan",
            markersize=10 if not small else 6,
            mew=2,
        )
    ax.set_xlabel(f"{field.x_name} [{field.x_unit}]" if field.x_unit else field.x_name)
    ax.set_ylabel(f"{field.y_name} [{field.y_unit}]" if field.y_unit else field.y_name)
    return err


def plot_heatmap(
    field: ErrorField,
    output: str,
    path,
    *,
    unit: str,
    title: str,
    point: tuple[float, float] | None = None,
) -> Path:
    """|error| of ``output`` over the two inputs; ``point`` (e.g. Table 4's) marked with +."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 5.6), dpi=100)
    o = field.output_index(output)
    err = _heat(ax, field, o, unit, point, fig)
    ax.set_title(
        f"{title}\n|error| of {output}: max {err.max():.3g} {unit} "
        f"({len(field.x)} x {len(field.y)} grid)",
        fontsize=10,
    )
    fig.tight_layout()
    return _save(fig, path)


def plot_heatmaps(
    field: ErrorField,
    path,
    *,
    units: dict[str, str],
    title: str,
    point: tuple[float, float] | None = None,
) -> Path:
    """One small |error| heatmap per output (own colour scale each)."""
    plt = _plt()
    n = len(field.output_names)
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), dpi=90, squeeze=False)
    for o, name in enumerate(field.output_names):
        ax = axes[o // cols][o % cols]
        err = _heat(ax, field, o, units[name], point, fig, small=True)
        ax.set_title(f"{name}: max {err.max():.3g} {units[name]}", fontsize=9)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def plot_histogram(
    abs_error: np.ndarray, path, *, unit: str, title: str, rms: float, p999: float, max_abs: float
) -> Path:
    """Histogram of |error| (log count) with the RMS, 99.9th percentile and max marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=100)
    e = np.asarray(abs_error).ravel()
    top = max(float(e.max()), 1e-12)
    ax.hist(e, bins=80, range=(0.0, top), color="#4477aa", log=True)
    for value, label, style in ((rms, "RMS", ":"), (p999, "p99.9", "--"), (max_abs, "max", "-")):
        ax.axvline(
            value,
            color="#cc3311",
            linestyle=style,
            linewidth=1.4,
            label=f"{label} {value:.3g} {unit}",
        )
    ax.set_xlabel(f"|fixed - float| [{unit}]")
    ax.set_ylabel(f"grid points (of {e.size})")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def plot_surfaces(
    field: ErrorField,
    output: str,
    path,
    *,
    units: tuple[str, str, str],
    title: str,
    points: int = 61,
) -> Path:
    """Float and fixed control surfaces of ``output`` side by side (same axes and z range),
    drawn on ``points`` x ``points`` of the field's grid."""
    plt = _plt()
    o = field.output_index(output)
    step = max(1, (len(field.x) - 1) // (points - 1))
    xs, ys = field.x[::step], field.y[::step]
    gx, gy = np.meshgrid(xs, ys)
    zf = field.ref[o][::step, ::step]
    zq = field.fixed[o][::step, ::step]
    lo = float(min(zf.min(), zq.min()))
    hi = float(max(zf.max(), zq.max()))
    fig = plt.figure(figsize=(12, 5.2), dpi=90)
    for k, (z, name) in enumerate(((zf, "float reference"), (zq, "fixed point"))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.plot_surface(gx, gy, z, cmap="viridis", vmin=lo, vmax=hi, linewidth=0, antialiased=True)
        ax.set_zlim(lo, hi)
        ax.set_xlabel(f"{field.x_name} [{units[0]}]")
        ax.set_ylabel(f"{field.y_name} [{units[1]}]")
        ax.set_zlabel(f"{output} [{units[2]}]")
        ax.set_title(name, fontsize=10)
    fig.suptitle(f"{title}: {output} ({len(xs)} x {len(ys)} of the grid's points)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def _short(params: dict) -> str:
    return ", ".join(f"{k.replace('.width', '')}={v}" for k, v in params.items())


def plot_pareto(rows, path, *, title: str, budget_pct: float | None = None) -> Path:
    """Worst max |error| (% of range) against estimated LUTs and DSP48E1s; Pareto front
    (in LUTs) drawn as a line; ``budget_pct`` as a horizontal line."""
    from octofuzz.explore.sweep import pareto_front

    plt = _plt()
    pts = [
        r for r in rows if r.resources.get("lut") is not None and not math.isnan(r.worst_max_pct)
    ]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), dpi=90)
    for ax, key, label in (
        (axes[0], "lut", "estimated LUTs"),
        (axes[1], "dsp48e1", "estimated DSP48E1"),
    ):
        if pts:
            xs = [r.resources[key] for r in pts]
            ys = [r.worst_max_pct for r in pts]
            colours = ["#228833" if r.budget_ok == "yes" else "#4477aa" for r in pts]
            ax.scatter(xs, ys, c=colours, s=18, alpha=0.8, label="sweep points")
            front = pareto_front(pts, cost=key)
            ax.step(
                [r.resources[key] for r in front],
                [r.worst_max_pct for r in front],
                where="post",
                color="#cc3311",
                linewidth=1.5,
                label="Pareto front",
            )
            for r in front:
                ax.annotate(
                    _short(r.params),
                    (r.resources[key], r.worst_max_pct),
                    fontsize=7,
                    xytext=(4, 4),
                    textcoords="offset points",
                    color="#882211",
                )
            if min(ys) > 0 and max(ys) / min(ys) > 20:
                ax.set_yscale("log")
                ax.yaxis.set_major_formatter(_plt().matplotlib.ticker.FormatStrFormatter("%g"))
        if budget_pct is not None:
            ax.axhline(
                budget_pct,
                color="#ee7733",
                linestyle="--",
                label=f"budget {budget_pct:.3g} % (largest output range)",
            )
        ax.set_xlabel(label + " (yosys synth_xilinx)")
        ax.set_ylabel("worst max |error| over outputs [% of range]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{title} ({len(pts)} points)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)
