# SPDX-License-Identifier: MIT
"""Defuzzification of sampled fuzzy sets, vectorised over rows.

Each function takes the output ``grid`` (float64 ``(G,)``, increasing) and the
aggregated memberships ``mu`` (float64 ``(n, G)``, >= 0) and returns ``(n,)``.
The methods are those of scikit-fuzzy's ``skfuzzy.defuzz`` with the same
meaning: the membership is taken as piecewise linear between samples, so
``centroid`` and ``bisector`` are exact for that polyline (not the discrete
``sum(x*mu)/sum(mu)`` of MATLAB, which differs by less than one sample step).
``mom``/``som``/``lom`` use the samples whose membership equals the maximum.

Rows whose ``mu`` is zero everywhere are the caller's business (see
:func:`empty_rows`); these functions return a finite but meaningless value
for them.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "DEFUZZERS",
    "centroid_weights",
    "empty_rows",
    "centroid",
    "bisector",
    "mean_of_maximum",
    "smallest_of_maximum",
    "largest_of_maximum",
    "MATLAB_DEFUZZERS",
]


def centroid_weights(grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weights ``(area_w, moment_w)`` with ``area = mu @ area_w`` and ``moment = mu @ moment_w``.

    Exact integrals of the polyline through the samples: on a segment
    ``[x1, x2]`` of width ``h`` the sample ``y1`` weighs ``h/2`` in the area and
    ``h*x1/2 + h**2/6`` in the moment, ``y2`` weighs ``h/2`` and ``h*x1/2 + h**2/3``.
    """
    grid = np.asarray(grid, dtype=np.float64)
    h = np.diff(grid)
    x1 = grid[:-1]
    area_w = np.zeros(grid.shape)
    moment_w = np.zeros(grid.shape)
    area_w[:-1] += 0.5 * h
    area_w[1:] += 0.5 * h
    moment_w[:-1] += 0.5 * h * x1 + h * h / 6.0
    moment_w[1:] += 0.5 * h * x1 + h * h / 3.0
    return area_w, moment_w


def empty_rows(mu: np.ndarray) -> np.ndarray:
    """``(n,)`` bool: the aggregated set of the row is zero at every sample."""
    return ~np.any(mu > 0.0, axis=1)


def centroid(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Centre of gravity of the polyline through ``(grid, mu)``."""
    area_w, moment_w = centroid_weights(grid)
    area = mu @ area_w
    return (mu @ moment_w) / np.maximum(area, np.finfo(np.float64).tiny)


def bisector(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Abscissa that splits the area under the polyline through ``(grid, mu)`` in two halves."""
    n = mu.shape[0]
    h = np.diff(grid)
    y1_all, y2_all = mu[:, :-1], mu[:, 1:]
    cum = np.cumsum(0.5 * h * (y1_all + y2_all), axis=1)
    half = cum[:, -1] / 2.0
    index = np.argmax(cum >= half[:, None], axis=1)
    rows = np.arange(n)
    before = np.where(index > 0, cum[rows, np.maximum(index - 1, 0)], 0.0)
    sub = half - before
    x1, x2 = grid[index], grid[index + 1]
    y1, y2 = mu[rows, index], mu[rows, index + 1]
    width = x2 - x1
    with np.errstate(divide="ignore", invalid="ignore"):
        rect = sub / y1 + x1
        rising = x1 + np.sqrt(2.0 * sub * width / y2)
        falling = x2 - np.sqrt(np.maximum(width * width - 2.0 * sub * width / y1, 0.0))
        slope = (y2 - y1) / width
        general = x1 - (y1 - np.sqrt(np.maximum(y1 * y1 + 2.0 * slope * sub, 0.0))) / slope
    u = np.where(
        y1 == y2,
        rect,
        np.where((y1 == 0.0) & (y2 != 0.0), rising, np.where(y2 == 0.0, falling, general)),
    )
    return np.where(np.isfinite(u), u, x1)


def _maximum_mask(mu: np.ndarray) -> np.ndarray:
    return mu == mu.max(axis=1, keepdims=True)


def mean_of_maximum(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Mean of the samples where ``mu`` reaches its maximum."""
    mask = _maximum_mask(mu)
    return (mask @ grid) / mask.sum(axis=1)


def smallest_of_maximum(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Smallest sample where ``mu`` reaches its maximum."""
    return grid[np.argmax(_maximum_mask(mu), axis=1)]


def largest_of_maximum(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Largest sample where ``mu`` reaches its maximum."""
    mask = _maximum_mask(mu)[:, ::-1]
    return grid[grid.size - 1 - np.argmax(mask, axis=1)]


#: Spec ``defuzz`` name -> function ``(grid, mu) -> (n,)``.
DEFUZZERS = {
    "centroid": centroid,
    "bisector": bisector,
    "mom": mean_of_maximum,
    "som": smallest_of_maximum,
    "lom": largest_of_maximum,
}


# ------------------------------------------------------------------- MATLAB's defuzz (evalfis)


def matlab_centroid(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """MATLAB's discrete centroid ``sum(x .* mu) / sum(mu)``."""
    return (mu @ grid) / np.maximum(mu.sum(axis=1), np.finfo(np.float64).tiny)


def matlab_bisector(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """MATLAB's bisector: the first sample where the running sum of ``mu`` reaches half of
    its total."""
    cum = np.cumsum(mu, axis=1)
    return grid[np.argmax(cum >= cum[:, -1:] / 2.0, axis=1)]


def _abs_extreme(grid: np.ndarray, mu: np.ndarray, largest: bool) -> np.ndarray:
    mask = _maximum_mask(mu)
    mag = np.abs(grid)[None, :]
    if largest:
        key = np.where(mask, mag, -np.inf)
        return grid[np.argmax(key, axis=1)]
    key = np.where(mask, mag, np.inf)
    return grid[np.argmin(key, axis=1)]


def matlab_som(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """MATLAB's ``som``: of the maximisers, the one smallest in absolute value (the first in
    grid order on a tie, as MATLAB's ``min``)."""
    return _abs_extreme(grid, mu, largest=False)


def matlab_lom(grid: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """MATLAB's ``lom``: of the maximisers, the one largest in absolute value (the first in
    grid order on a tie, as MATLAB's ``max``)."""
    return _abs_extreme(grid, mu, largest=True)


#: ``defuzz`` name -> MATLAB ``evalfis`` semantics on the sampled aggregate.
MATLAB_DEFUZZERS = {
    "centroid": matlab_centroid,
    "bisector": matlab_bisector,
    "mom": mean_of_maximum,
    "som": matlab_som,
    "lom": matlab_lom,
}
