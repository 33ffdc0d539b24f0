# SPDX-License-Identifier: MIT
"""Bit-accurate fixed-point model of the fuzzy controller (integer numpy only).

The arithmetic is specified in ``docs/fixed-point.md``; this package is its
executable form and the ONE place that computes every constant the RTL uses.

Public API
----------
``load_fixed_config(path, spec) -> FixedConfig``
    Parse and validate a fixed-point config TOML (``golden/configs/*.toml``;
    a bare name such as ``"paper-q"`` means the built-in file). Raises
    ``octofuzz.golden.errors.ConfigError`` (``FILE: FIELD: reason``) for impossible
    configs, including accumulators that could overflow for ``spec``.

``build_constants(spec, config) -> FixedConstants``
    Every number hw/ needs, computed once (cached per ``(spec, config)``).
    ``FixedConstants`` is a frozen dataclass; fields (``i`` input, ``o`` output):

    - ``architecture`` (``"centroid"`` | ``"wavg"``), ``and_method``, ``implication``,
      ``rounding`` (``RoundingModes``: ``constants``, ``and_prod``, ``strength``,
      ``implication``, ``divide``, ``weight``), ``input_names``, ``output_names``;
    - ``input_formats[i]``, ``input_lo_raw[i]``, ``input_hi_raw[i]`` (saturation bounds);
    - ``membership_format`` (``uQ1.F``), ``strength_format`` (``uQ1.G``);
    - ``membership_rom[i]``: int64 ``(2**width_i, n_sets_i)``, row = the raw input word's
      bit pattern (``QFormat.to_address``), saturation already applied;
    - ``antecedents`` int64 ``(n_rules, n_inputs)``, ``consequents`` ``(n_rules, n_outputs)``,
      set indices, ``-1`` = don't care / no consequent;
    - ``output_formats[o]`` (= quotient format), ``output_lo_raw[o]``, ``output_hi_raw[o]``,
      ``output_mid_raw[o]`` (the no-rule-fired value);
    - wavg: ``centroid_raw[o]`` int64 ``(n_sets_o,)`` consequent-set centroids;
    - centroid: ``samples`` (M), ``lanes``, ``sample_raw[o]`` int64 ``(M,)`` sample points,
      ``sample_membership[o]`` int64 ``(M, n_sets_o)`` in the strength format;
    - ``numerator_bits`` (signed), ``denominator_bits`` (unsigned), and the exact worst cases
      ``numerator_bound[o]``, ``denominator_bound`` they were checked against;
    - the rule front end (C10): ``or_method``, ``negated`` bool ``(n_rules, n_inputs)``,
      ``rule_or`` bool ``(n_rules,)`` (an OR over >= 2 antecedents), ``weight_raw`` int64
      ``(n_rules,)`` (membership format; ``2**F`` = weight 1); ``plain_rules`` is True when
      none of them applies (the paper).
    - ``aggregation`` (``"max"`` | ``"sum"``), ``defuzz`` (centroid architecture: ``centroid``,
      ``bisector``, ``mom``, ``som``, ``lom``) and ``aggregate_bound`` (worst case of one
      sample of the aggregate: ``ONE`` for max, more for sum, which is widened, not clipped).

    Helpers: ``constants.rules_for(o, s)`` (rules whose consequent for output ``o`` is set
    ``s``: the inputs of one max tree / one partial sum).

``FixedModel(constants)``
    The model built from an explicit constants object (override any constant with
    ``dataclasses.replace`` to plant a deliberate one-LSB error, e.g. for the cosim's
    "the check can fail" test). ``FixedModel.from_spec(spec, config)`` builds it normally.

    ``model.infer_raw(x_raw) -> FixedResult``: ``x_raw`` int ``(n, n_inputs)`` raw input words
    (any int64 inside each input format); returns ``outputs_raw`` int64 ``(n, n_outputs)``,
    ``input_saturated`` bool ``(n, n_inputs)``, ``no_rule_fired`` bool ``(n,)``.
    ``model.infer_raw_naive(x_raw)`` is the deliberately literal version of the doc (slow;
    used by tests to check the fast path). Intermediate values for debugging an RTL stage:
    ``model.strengths_raw(x_raw)`` (rule strengths, ``(n, n_rules)``) and
    ``model.accumulators_raw(x_raw)`` (``(num, den)``, ``(n, n_outputs)`` each, before the
    division).

``evaluate_fixed(spec, config, x_float) -> dict[str, np.ndarray]``
    CSV columns in order: output names (real values, float64), ``<output>_raw`` (int64),
    ``<input>_saturated`` (0/1 int64), ``no_rule_fired`` (0/1 int64). ``config`` is a path,
    a built-in name or a ``FixedConfig``. Real inputs are converted with
    ``QFormat.from_real`` (round half-up on the magnitude, saturated to the format);
    ``<input>_saturated`` is raised when the word is outside the range (the hardware's
    flag) or the real value is (as in the float reference).
"""

from octofuzz.golden.fixed.config import FixedConfig, RoundingModes, load_fixed_config
from octofuzz.golden.fixed.constants import FixedConstants, build_constants
from octofuzz.golden.fixed.evaluate import evaluate_fixed, model_for, quantize_inputs
from octofuzz.golden.fixed.model import FixedModel, FixedResult

__all__ = [
    "FixedConfig",
    "RoundingModes",
    "load_fixed_config",
    "FixedConstants",
    "build_constants",
    "FixedModel",
    "FixedResult",
    "evaluate_fixed",
    "model_for",
    "quantize_inputs",
]
