# SPDX-License-Identifier: MIT
"""Raw-word codec around the bit-accurate model (``octofuzz.golden.fixed``) for the closed loop.

The fixed-point loop and the RTL-in-the-loop share this codec: measurement -> raw
input words (``octofuzz.golden.fixed.quantize_inputs``: half-up, saturated), raw outputs ->
rpm (``QFormat.to_real``). Only the middle step differs: :meth:`FixedCodec.infer_raw`
(the golden model) or the DUT. Flags per step: ``<input>_saturated`` (word at a range
end or real value outside the range, as ``evaluate_fixed``), ``no_rule_fired``.
"""

from __future__ import annotations

import numpy as np

from octofuzz.golden.fixed import model_for, quantize_inputs

__all__ = ["FixedCodec"]


class FixedCodec:
    """Encode/infer/decode for ``spec`` + fixed config (path, built-in name or object)."""

    def __init__(self, spec, fixed_config):
        self.spec = spec
        self.model = model_for(spec, fixed_config)
        self.constants = self.model.constants
        self._outside = None

    @property
    def input_formats(self):
        return self.constants.input_formats

    @property
    def output_formats(self):
        return self.constants.output_formats

    def encode_inputs(self, x_float: np.ndarray) -> np.ndarray:
        """Real inputs (n, n_inputs) -> int64 raw words; remembers the out-of-range flags."""
        raw, outside = quantize_inputs(self.spec, self.model, x_float)
        self._outside = outside
        return raw

    def flags(self, input_saturated: np.ndarray, no_rule_fired: np.ndarray) -> np.ndarray:
        """(n, n_inputs + 1) int64: hardware flags OR real-value range flags, then no_rule_fired."""
        sat = np.asarray(input_saturated, dtype=bool)
        if self._outside is not None and self._outside.shape == sat.shape:
            sat = sat | self._outside
        return np.concatenate(
            [sat.astype(np.int64), np.asarray(no_rule_fired, dtype=np.int64).reshape(-1, 1)],
            axis=1,
        )

    def infer_raw(self, x_raw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Golden model: raw in -> (outputs_raw int64 (n, n_out), flags (n, n_in + 1))."""
        res = self.model.infer_raw(np.asarray(x_raw, dtype=np.int64))
        return res.outputs_raw, self.flags(res.input_saturated, res.no_rule_fired)

    def decode_outputs(self, y_raw: np.ndarray) -> np.ndarray:
        """Raw outputs (n, n_out) -> real values (rpm) in the spec's output order."""
        y_raw = np.asarray(y_raw, dtype=np.int64)
        return np.stack(
            [fmt.to_real(y_raw[:, o]) for o, fmt in enumerate(self.output_formats)], axis=1
        ).astype(np.float64)
