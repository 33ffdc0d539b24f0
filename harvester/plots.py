# SPDX-License-Identifier: MIT
"""PNG plots of the harvester model: the paper's Figure 3 (V vs turns) and V vs field / distance.

Matplotlib with the Agg backend (no display); each file is written to a
temporary name beside its target and renamed, so a failed run never leaves a
half-written PNG.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

from octofuzz.golden.atomic_write import atomic_path

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from octofuzz.harvester.model import (  # noqa: E402
    HarvesterSpec,
    angular_frequency_rad_s,
    induced_voltage_V,
    line_current_for_reference_A,
    line_field_uT,
    max_linear_field_uT,
)

__all__ = [
    "TURNS_PNG",
    "FIELD_PNG",
    "plot_voltage_vs_turns",
    "plot_voltage_vs_field",
    "write_plots",
]

TURNS_PNG = "fig3_voltage_vs_turns.png"
FIELD_PNG = "voltage_vs_field.png"


def _voltage_V(spec: HarvesterSpec, *, turns, field_uT):
    return induced_voltage_V(
        turns=turns,
        omega_rad_s=angular_frequency_rad_s(spec.frequency_Hz),
        cross_section_m2=spec.core.cross_section_m2,
        flux_density_T=np.asarray(field_uT) * 1e-6,
        relative_permeability=spec.core.relative_permeability,
    )


def _save(fig, path: Path) -> Path:
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120, format="png")
    finally:
        plt.close(fig)
    return path


def plot_voltage_vs_turns(spec: HarvesterSpec, path: str | Path) -> Path:
    """Figure 3: V (mV) against N at the spec's field, with matched-load power on a second axis."""
    n_max = int(round(spec.coil.turns * 1.25, -3)) or spec.coil.turns * 2
    turns = np.linspace(0, n_max, 201)
    volts = _voltage_V(spec, turns=turns, field_uT=spec.flux_density_uT)
    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    ax.plot(turns, volts * 1e3, color="tab:blue", label="voltage (eq. 1)")
    v_here = float(_voltage_V(spec, turns=spec.coil.turns, field_uT=spec.flux_density_uT))
    ax.plot(
        [spec.coil.turns],
        [v_here * 1e3],
        "o",
        color="tab:blue",
        label=f"this spec: N = {spec.coil.turns}, {v_here * 1e3:.1f} mV",
    )
    if spec.paper_voltage_mV is not None:
        ax.plot(
            [40000],
            [spec.paper_voltage_mV],
            "x",
            color="k",
            markersize=10,
            label=f"paper: N = 40000, {spec.paper_voltage_mV:g} mV",
        )
    ax.set_xlabel("number of turns N")
    ax.set_ylabel("output voltage per harvester (mV RMS)")
    ax.set_xlim(0, n_max)
    ax.set_ylim(0, None)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(
        f"Figure 3: V = N w A B mu_r  ({spec.frequency_Hz:g} Hz, B = "
        f"{spec.flux_density_uT:g} uT, A = {spec.core.cross_section_m2:.4g} m^2, "
        f"mu_r = {spec.core.relative_permeability:g})",
        fontsize=9,
    )
    fig.tight_layout()
    return _save(fig, Path(path))


def plot_voltage_vs_field(spec: HarvesterSpec, path: str | Path) -> Path:
    """V against the field B (left) and against the distance below a calibrated line (right)."""
    limit = max_linear_field_uT(spec)
    fig, (ax_b, ax_d) = plt.subplots(1, 2, figsize=(11.0, 4.5))

    field = np.geomspace(0.1, limit, 200)
    ax_b.loglog(
        field, _voltage_V(spec, turns=spec.coil.turns, field_uT=field) * 1e3, color="tab:blue"
    )
    ax_b.axvspan(limit, limit * 10, color="tab:gray", alpha=0.25)
    ax_b.text(
        limit * 1.15,
        0.05,
        "core\nsaturated",
        fontsize=8,
        va="bottom",
        transform=ax_b.get_xaxis_transform(),
    )
    v_here = float(_voltage_V(spec, turns=spec.coil.turns, field_uT=spec.flux_density_uT))
    ax_b.plot([spec.flux_density_uT], [v_here * 1e3], "o", color="tab:blue")
    ax_b.annotate(
        f"{spec.flux_density_uT:g} uT: {v_here * 1e3:.1f} mV",
        (spec.flux_density_uT, v_here * 1e3),
        textcoords="offset points",
        xytext=(8, -14),
        fontsize=8,
    )
    ax_b.set_xlim(0.1, limit * 10)
    ax_b.set_xlabel("external flux density B (uT RMS)")
    ax_b.set_ylabel("output voltage per harvester (mV RMS)")
    ax_b.set_title(f"V vs B, N = {spec.coil.turns} (linear up to {limit:.0f} uT)", fontsize=9)
    ax_b.grid(True, which="both", alpha=0.3)

    line = spec.line
    distance = np.geomspace(0.2, line.conductor_height_m - line.reference_height_m, 200)
    b_uT = line_field_uT(line.conductor_height_m - distance, line)
    volts_mV = _voltage_V(spec, turns=spec.coil.turns, field_uT=b_uT) * 1e3
    ok = b_uT <= limit
    ax_d.loglog(distance[ok], volts_mV[ok], color="tab:blue", label="linear (eq. 1)")
    if not ok.all():
        cut = distance[~ok].max()
        ax_d.axvspan(
            distance.min(),
            cut,
            color="tab:gray",
            alpha=0.25,
            label=f"core saturated (B > {limit:.0f} uT)",
        )
    ref_d = line.conductor_height_m - line.reference_height_m
    ref_mV = float(_voltage_V(spec, turns=spec.coil.turns, field_uT=line.reference_field_uT)) * 1e3
    ax_d.plot([ref_d], [ref_mV], "o", color="tab:blue")
    ax_d.annotate(
        f"{line.reference_height_m:g} m above ground: {line.reference_field_uT:g} uT, "
        f"{ref_mV:.1f} mV",
        (ref_d, ref_mV),
        textcoords="offset points",
        xytext=(8, 4),
        fontsize=8,
    )
    ax_d.set_xticks([0.2, 0.5, 1, 2, 5, 10])
    ax_d.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax_d.set_xlabel("distance below the middle phase conductor (m)")
    ax_d.set_ylabel("output voltage per harvester (mV RMS)")
    ax_d.invert_xaxis()
    current = line_current_for_reference_A(line)
    ax_d.set_title(
        f"under a flat 3-phase line: h = {line.conductor_height_m:g} m, "
        f"s = {line.phase_spacing_m:g} m, {current:.0f} A\n(scaled to "
        f"{line.reference_field_uT:g} uT at {line.reference_height_m:g} m above ground)",
        fontsize=9,
    )
    ax_d.grid(True, which="both", alpha=0.3)
    ax_d.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    return _save(fig, Path(path))


def write_plots(spec: HarvesterSpec, out_dir: str | Path) -> list[Path]:
    """Both PNGs into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    return [
        plot_voltage_vs_turns(spec, out / TURNS_PNG),
        plot_voltage_vs_field(spec, out / FIELD_PNG),
    ]
