# SPDX-License-Identifier: MIT
"""Issue 17's "done when" for Sugeno: the team's hand-written MATLAB sugeno file
(tests/data/sugeno/cart2.fis: 2 inputs, 2 outputs, constant and linear output MFs, two rules
without a consequent on one output) converts with ``octofuzz spec convert``, evaluates equal
to pyfuzzylite's Takagi-Sugeno engine within 1e-6 of each output's range, and its
fixed-point model agrees with its literal path. The RTL half (every 8-bit input pair, 0
mismatches) is ``tests/test_cosim_sugeno.py::test_handwritten_fis_through_the_rtl``.

pyfuzzylite runs in ``build/bench-venv`` (numpy < 2, as ``make bench``); without it the
pyfuzzylite test is skipped with that reason.
"""

from __future__ import annotations

import json
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.fixed import FixedModel, build_constants, load_fixed_config
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "sugeno"
PYTHON = ROOT / "build" / "bench-venv" / "bin" / "python"

RUNNER = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    import fuzzylite as fl
    job = json.load(open(sys.argv[1]))
    engine = fl.FllImporter().from_string(job["fll"])
    x = np.asarray(job["x"], dtype=float)
    for i, var in enumerate(engine.input_variables):
        var.value = x[:, i]
    engine.process()
    json.dump([np.atleast_1d(v.value).tolist() for v in engine.output_variables],
              open(sys.argv[2], "w"))
    """
)

# cart2.fis as pyfuzzylite's FLL, written by hand from the same description (pyfuzzylite 8
# reads no .fis): gaussmf [sigma mean] -> Gaussian mean sigma; a rule's missing consequent
# (0 in the .fis) is simply not named.
CART2_FLL = """\
Engine: cart2
InputVariable: position
  enabled: true
  range: -2 2
  lock-range: false
  term: left Trapezoid -2 -2 -1.2 0
  term: centre Triangle -1 0 1
  term: right Trapezoid 0 1.2 2 2
InputVariable: speed
  enabled: true
  range: -1 1
  lock-range: false
  term: back Gaussian -1 0.35
  term: still Gaussian 0 0.35
  term: ahead Gaussian 1 0.35
OutputVariable: force
  enabled: true
  range: -10 10
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: pushback Constant -7.5
  term: brake Linear -3 -2 0.5
  term: hold Constant 0
  term: assist Linear -1.25 4 0.75
  term: pushfwd Constant 6.25
OutputVariable: torque
  enabled: true
  range: -5 5
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: ccw Constant -3.5
  term: zero Constant 0.2
  term: cw Constant 4
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: none
  activation: General
  rule: if position is left and speed is back then force is pushfwd and torque is cw
  rule: if position is left and speed is still then force is assist and torque is cw
  rule: if position is left and speed is ahead then force is brake
  rule: if position is centre and speed is back then force is assist and torque is zero
  rule: if position is centre and speed is still then force is hold and torque is zero
  rule: if position is centre and speed is ahead then force is brake and torque is zero
  rule: if position is right and speed is back then force is assist
  rule: if position is right and speed is still then force is brake and torque is ccw
  rule: if position is right and speed is ahead then force is pushback and torque is ccw
"""


def _converted(tmp_path):
    from octofuzz.cli import main

    toml = tmp_path / "cart2.toml"
    assert main(["spec", "convert", str(DATA / "cart2.fis"), "--out", str(toml)]) == 0
    spec, converted = load_spec(DATA / "cart2.fis"), load_spec(toml)
    assert converted.rules == spec.rules and converted.outputs == spec.outputs
    assert converted.inputs == spec.inputs
    # 'force' is a SystemVerilog keyword: the output is named force_, labelled 'force'
    assert [v.name for v in spec.outputs] == ["force_", "torque"]
    return spec, converted


@pytest.mark.skipif(
    not PYTHON.exists(),
    reason="pyfuzzylite lives in build/bench-venv (numpy < 2); run `make bench` to build it",
)
def test_handwritten_sugeno_fis_equals_pyfuzzylite(tmp_path):
    spec, converted = _converted(tmp_path)
    g = np.linspace(0, 1, 61)
    x = np.stack(np.meshgrid(-2 + 4 * g, -1 + 2 * g), axis=-1).reshape(-1, 2)
    x = np.concatenate([x, np.random.default_rng(17).uniform([-2, -1], [2, 1], (2000, 2))])
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"fll": CART2_FLL, "x": x.tolist()}))
    runner = tmp_path / "runner.py"
    runner.write_text(RUNNER)
    result = tmp_path / "out.json"
    subprocess.run([str(PYTHON), str(runner), str(job), str(result)], check=True, timeout=600)
    theirs = np.asarray(json.loads(result.read_text()), dtype=float).T  # (rows, outputs)
    for s in (spec, converted):
        ours = infer(s, x)
        assert not ours.no_rule_fired.any() and np.isfinite(theirs).all()
        for j, var in enumerate(s.outputs):
            worst = float(np.max(np.abs(ours.outputs[:, j] - theirs[:, j])) / (var.hi - var.lo))
            print(f"{var.name}: worst {worst:.3g} of range over {len(x)} rows")
            assert worst <= 1e-6, (var.name, worst)


def test_handwritten_sugeno_fis_fixed_point(tmp_path):
    """The 8-bit config: fast path = literal path on every input pair; a rule without a
    consequent on 'torque' is left out of that output's denominator only."""
    spec, _ = _converted(tmp_path)
    c = build_constants(spec, load_fixed_config(DATA / "cart2-q8.toml", spec))
    assert c.architecture == "sugeno" and c.consequents[:, 1].tolist().count(-1) == 2
    words = np.arange(-128, 128)
    x = np.stack(np.meshgrid(words, words, indexing="ij"), -1).reshape(-1, 2)
    model = FixedModel(c)
    fast, naive = model.infer_raw(x), model.infer_raw_naive(x)
    assert np.array_equal(fast.outputs_raw, naive.outputs_raw)
    assert np.array_equal(fast.no_rule_fired, naive.no_rule_fired)
    num, den = model.accumulators_raw(x)
    w = model.strengths_raw(x)
    assert np.array_equal(den[:, 0], w.sum(axis=1))
    assert np.array_equal(den[:, 1], w[:, [0, 1, 3, 4, 5, 7, 8]].sum(axis=1))


def test_a_real_matlab_sugeno_file_in_fixed_point():
    """MathWorks' juggler.fis (9 linear rules, prod AND, gbell inputs) under a 12-bit config:
    the fixed model's fast path equals its literal one, and it stays within 0.2 % of the
    output range of the float reference on octofuzz quant's 601 x 601 grid (measured
    0.106 %, 0.00106 rad)."""
    from octofuzz.golden.fixed.quant import quant_errors

    spec = load_spec(ROOT / "tests" / "data" / "fis" / "juggler.fis")
    config = load_fixed_config(DATA / "juggler-q12.toml", spec)
    c = build_constants(spec, config)
    assert c.and_method == "prod" and all(c.level_linear[0])
    rng = np.random.default_rng(5)
    x = np.stack([rng.integers(f.min_raw, f.max_raw + 1, 3000) for f in c.input_formats], 1)
    model = FixedModel(c)
    assert np.array_equal(model.infer_raw(x).outputs_raw, model.infer_raw_naive(x).outputs_raw)
    report = quant_errors(spec, config)
    assert spec.outputs[0].hi - spec.outputs[0].lo == 1.0  # [-0.5, 0.5]
    assert report.worst_pct <= 0.2, report.worst_pct
