# SPDX-License-Identifier: MIT
"""The float reference's Sugeno systems, OR, NOT and rule weights against pyfuzzylite's
Takagi-Sugeno engine, on random specs.

pyfuzzylite pins numpy < 2, so it runs in ``build/bench-venv`` (the venv ``make bench``
builds, ``bench/bench_reference.py``); without it the test is skipped with that reason.
"""

from __future__ import annotations

import json
import subprocess
import textwrap
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import spec_from_mapping

ROOT = Path(__file__).resolve().parent.parent
PYTHON = ROOT / "build" / "bench-venv" / "bin" / "python"

pytestmark = pytest.mark.skipif(
    not PYTHON.exists(),
    reason="pyfuzzylite lives in build/bench-venv (numpy < 2); run `make bench` to build it",
)

RUNNER = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    import fuzzylite as fl
    job = json.load(open(sys.argv[1]))
    out = []
    for fll, x in zip(job["fll"], job["x"]):
        engine = fl.FllImporter().from_string(fll)
        x = np.asarray(x, dtype=float)
        for i, var in enumerate(engine.input_variables):
            var.value = x[:, i]
        engine.process()
        out.append(np.atleast_1d(engine.output_variables[0].value).tolist())
    json.dump(out, open(sys.argv[2], "w"))
    """
)

_FL_NORM = {
    "min": "Minimum",
    "prod": "AlgebraicProduct",
    "max": "Maximum",
    "probor": "AlgebraicSum",
}


def _random_spec(rng, k: int) -> dict:
    n_in = int(rng.integers(1, 4))
    inputs = []
    for i in range(n_in):
        centres = np.sort(rng.uniform(-5, 5, 3))
        inputs.append(
            {
                "name": f"x{i}",
                "range": [-5.0, 5.0],
                "sets": {
                    f"s{k}": ["gaussian", float(c), float(rng.uniform(1.0, 3.0))]
                    for k, c in enumerate(centres)
                },
            }
        )
    sets = {}
    for m in range(4):
        if m % 2:
            sets[f"o{m}"] = ["linear", *(float(v) for v in rng.uniform(-3, 3, n_in + 1))]
        else:
            sets[f"o{m}"] = ["constant", float(rng.uniform(-10, 10))]
    rows, seen = [], set()
    while len(rows) < 6:
        cells = []
        for _ in range(n_in):
            s = int(rng.integers(-1, 3))
            cells.append("-" if s < 0 else ("!" if rng.random() < 0.3 else "") + f"s{s}")
        if all(c == "-" for c in cells) or tuple(cells) in seen:
            continue
        seen.add(tuple(cells))
        weight = 1.0 if rng.random() < 0.5 else float(np.round(rng.uniform(0.1, 1.0), 3))
        rows.append([*cells, f"o{int(rng.integers(0, 4))}", weight, str(rng.choice(["and", "or"]))])
    return {
        "fis": {
            "name": f"r{k}",
            "type": "sugeno",
            "and": str(rng.choice(["min", "prod"])),
            "or": str(rng.choice(["max", "probor"])),
            "defuzz": str(rng.choice(["wtaver", "wtsum"])),
        },
        "inputs": inputs,
        "outputs": [{"name": "y", "range": [-100.0, 100.0], "sets": sets}],
        "rules": {
            "columns": [f"x{i}" for i in range(n_in)] + ["y", "weight", "connective"],
            "rows": rows,
        },
    }


def _fll(doc: dict) -> str:
    fis = doc["fis"]
    out = [f"Engine: {fis['name']}"]
    for var in doc["inputs"]:
        out += [
            f"InputVariable: {var['name']}",
            "  enabled: true",
            "  range: -5 5",
            "  lock-range: false",
        ]
        for name, (_, mean, sigma) in var["sets"].items():
            out.append(f"  term: {name} Gaussian {mean!r} {sigma!r}")
    defuzz = "WeightedAverage" if fis["defuzz"] == "wtaver" else "WeightedSum"
    out += [
        "OutputVariable: y",
        "  enabled: true",
        "  range: -100 100",
        "  lock-range: false",
        "  aggregation: none",
        f"  defuzzifier: {defuzz} TakagiSugeno",
        "  default: nan",
        "  lock-previous: false",
    ]
    for name, (shape, *params) in doc["outputs"][0]["sets"].items():
        kind = "Constant" if shape == "constant" else "Linear"
        out.append(f"  term: {name} {kind} {' '.join(repr(p) for p in params)}")
    out += [
        "RuleBlock: rules",
        "  enabled: true",
        f"  conjunction: {_FL_NORM[fis['and']]}",
        f"  disjunction: {_FL_NORM[fis['or']]}",
        "  implication: none",
        "  activation: General",
    ]
    names = [v["name"] for v in doc["inputs"]]
    for *cells, cons, weight, conn in doc["rules"]["rows"]:
        terms = [
            f"{n} is {'not ' if c.startswith('!') else ''}{c.lstrip('!')}"
            for n, c in zip(names, cells, strict=True)
            if c != "-"
        ]
        out.append(f"  rule: if {f' {conn} '.join(terms)} then y is {cons} with {weight!r}")
    return "\n".join(out) + "\n"


def test_sugeno_or_not_weights_equal_pyfuzzylite(tmp_path):
    rng = np.random.default_rng(17)
    docs = [_random_spec(rng, k) for k in range(30)]
    xs = [rng.uniform(-5, 5, (200, len(d["inputs"]))) for d in docs]
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"fll": [_fll(d) for d in docs], "x": [x.tolist() for x in xs]}))
    runner = tmp_path / "runner.py"
    runner.write_text(RUNNER)
    result = tmp_path / "out.json"
    subprocess.run([str(PYTHON), str(runner), str(job), str(result)], check=True, timeout=600)
    theirs = json.loads(result.read_text())
    worst = 0.0
    for doc, x, fl_out in zip(docs, xs, theirs, strict=True):
        spec = spec_from_mapping(doc, label=doc["fis"]["name"])
        ours = infer(spec, x)
        fl_y = np.asarray(fl_out, dtype=float)
        fired = ~ours.no_rule_fired
        assert np.array_equal(fired, np.isfinite(fl_y)), doc["fis"]["name"]
        err = np.abs(ours.outputs[fired, 0] - fl_y[fired]) / 200.0  # output range width
        worst = max(worst, float(err.max(initial=0.0)))
    print(f"worst {worst:.3g} of range over {sum(len(x) for x in xs)} rows")
    assert worst <= 1e-6, worst


# The hand-written fixture (tests/data/sugeno/tsk2.fis, from MATLAB's documented format)
# as pyfuzzylite's FLL, written by hand from the same description (pyfuzzylite 8 reads no
# .fis): gaussmf [sigma mean] -> Gaussian mean sigma, gbellmf [a b c] -> Bell c a b.
TSK2_FLL = """\
Engine: tsk2
InputVariable: error
  enabled: true
  range: -1 1
  lock-range: false
  term: neg Gaussian -1 0.5
  term: pos Gaussian 1 0.5
InputVariable: rate
  enabled: true
  range: -2 2
  lock-range: false
  term: slow Trapezoid -3 -2 0 1
  term: fast Bell 2 1 2
OutputVariable: u
  enabled: true
  range: -10 10
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: brake Constant -5
  term: hold Linear 2 -1 0.5
  term: push Linear 4 1 -1
RuleBlock: rules
  enabled: true
  conjunction: AlgebraicProduct
  disjunction: AlgebraicSum
  implication: none
  activation: General
  rule: if error is neg and rate is slow then u is brake with 1
  rule: if error is neg and rate is not fast then u is hold with 0.7
  rule: if error is pos or rate is fast then u is push with 1
  rule: if error is pos then u is hold with 0.4
"""


def test_handwritten_sugeno_fis_converts_and_equals_pyfuzzylite(tmp_path):
    from octofuzz.cli import main
    from octofuzz.golden.spec_loader import load_spec

    fis = ROOT / "tests" / "data" / "sugeno" / "tsk2.fis"
    toml = tmp_path / "tsk2.toml"
    assert main(["spec", "convert", str(fis), "--out", str(toml)]) == 0
    spec, converted = load_spec(fis), load_spec(toml)
    assert converted.rules == spec.rules and converted.outputs == spec.outputs
    g = np.linspace(0, 1, 41)
    x = np.stack(np.meshgrid(-1 + 2 * g, -2 + 4 * g), axis=-1).reshape(-1, 2)
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"fll": [TSK2_FLL], "x": [x.tolist()]}))
    runner = tmp_path / "runner.py"
    runner.write_text(RUNNER)
    result = tmp_path / "out.json"
    subprocess.run([str(PYTHON), str(runner), str(job), str(result)], check=True, timeout=600)
    theirs = np.asarray(json.loads(result.read_text())[0], dtype=float)
    for s in (spec, converted):
        ours = infer(s, x)
        assert not ours.no_rule_fired.any()
        worst = float(np.max(np.abs(ours.outputs[:, 0] - theirs)) / 20.0)
        assert worst <= 1e-6, worst
