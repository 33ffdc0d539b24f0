# SPDX-License-Identifier: MIT
"""Refuse a size before allocating it: the memory it would take, against what the machine has."""

from __future__ import annotations

import os

from octofuzz.golden.errors import UserError

__all__ = ["available_bytes", "format_bytes", "require_memory", "require_grid_memory"]

#: Share of the available memory one command may plan to use (the rest: Python, numpy
#: temporaries the estimate does not count, other processes).
USABLE_FRACTION = 0.75


def available_bytes() -> int:
    """Bytes the kernel says can be allocated now (``MemAvailable``), else physical memory."""
    try:
        with open("/proc/meminfo", encoding="ascii") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 8 << 30


def format_bytes(n: float) -> str:
    """``3.2 GiB`` style, binary units."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024 or unit == "PiB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    raise AssertionError("unreachable")


def require_memory(field: str, nbytes: float, what: str = "") -> None:
    """Raise UserError ``FIELD: needs about X of memory (WHAT), more than the Y available``
    when ``nbytes`` exceeds :data:`USABLE_FRACTION` of :func:`available_bytes`."""
    limit = available_bytes() * USABLE_FRACTION
    if nbytes > limit:
        detail = f" ({what})" if what else ""
        raise UserError(
            f"{field}: needs about {format_bytes(nbytes)} of memory{detail}, more than the "
            f"{format_bytes(limit)} this machine can give"
        )


#: Bytes per grid point of a quantisation-error evaluation, per output and per input
#: (measured: `octofuzz quant --spec paper --grid 601` and `--grid 1201` peak at 154 MB and
#: 437 MB, 262 B per extra point for 8 outputs and 2 inputs; rounded up).
GRID_BYTES_PER_OUTPUT = 40
GRID_BYTES_PER_INPUT = 16


def require_grid_memory(field: str, grid: int, n_inputs: int, n_outputs: int) -> int:
    """The point count ``grid ** n_inputs``, after :func:`require_memory` for its arrays."""
    points = grid**n_inputs
    per_point = GRID_BYTES_PER_OUTPUT * n_outputs + GRID_BYTES_PER_INPUT * n_inputs
    require_memory(field, float(points) * per_point, f"{grid}^{n_inputs} = {points:,} points")
    return points
