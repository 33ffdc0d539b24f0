# SPDX-License-Identifier: MIT
"""Real-valued front end of the fixed model: ``evaluate_fixed`` -> CSV columns."""

from __future__ import annotations

import functools

import numpy as np

from octofuzz.golden.fixed.config import FixedConfig, load_fixed_config
from octofuzz.golden.fixed.constants import build_constants
from octofuzz.golden.fixed.model import FixedModel
from octofuzz.golden.names import NO_RULE_FIRED, raw_name, saturated_name
from octofuzz.golden.spec import FisSpec

__all__ = ["quantize_inputs", "model_for", "evaluate_fixed"]


@functools.lru_cache(maxsize=8)
def _model(spec: FisSpec, config: FixedConfig) -> FixedModel:
    return FixedModel(build_constants(spec, config))


def model_for(spec: FisSpec, config) -> FixedModel:
    """Cached :class:`FixedModel` for ``spec`` and a config path, name or ``FixedConfig``."""
    return _model(spec, load_fixed_config(config, spec))


def quantize_inputs(spec: FisSpec, model: FixedModel, x_float) -> tuple[np.ndarray, np.ndarray]:
    """Real inputs ``(n, n_inputs)`` -> raw words (half-up on magnitude, saturated to the format)
    and a bool ``(n, n_inputs)`` that is True where the real value is outside the spec range."""
    c = model.constants
    x = np.asarray(x_float, dtype=np.float64)
    if x.ndim == 1:
        x = x.reshape(1, -1)
    if x.ndim != 2 or x.shape[1] != len(c.input_names):
        raise ValueError(f"x must be (n, {len(c.input_names)}), got {np.shape(x_float)}")
    raw = np.empty(x.shape, dtype=np.int64)
    outside = np.zeros(x.shape, dtype=bool)
    for i, fmt in enumerate(c.input_formats):
        raw[:, i], _ = fmt.from_real(x[:, i], "half-up")
        var = spec.inputs[i]
        outside[:, i] = (x[:, i] < var.lo) | (x[:, i] > var.hi)
    return raw, outside


def evaluate_fixed(spec: FisSpec, config, x_float) -> dict[str, np.ndarray]:
    """Columns: output names (real), ``<output>_raw``, ``<input>_saturated``, ``no_rule_fired``."""
    model = model_for(spec, config)
    c = model.constants
    raw, outside = quantize_inputs(spec, model, x_float)
    res = model.infer_raw(raw)
    cols: dict[str, np.ndarray] = {}
    for o, name in enumerate(c.output_names):
        cols[name] = c.output_formats[o].to_real(res.outputs_raw[:, o])
    for o, name in enumerate(c.output_names):
        cols[raw_name(name)] = res.outputs_raw[:, o]
    flags = res.input_saturated | outside
    for i, name in enumerate(c.input_names):
        cols[saturated_name(name)] = flags[:, i].astype(np.int64)
    cols[NO_RULE_FIRED] = res.no_rule_fired.astype(np.int64)
    return cols
