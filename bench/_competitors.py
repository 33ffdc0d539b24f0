# SPDX-License-Identifier: MIT
"""Time scikit-fuzzy and pyfuzzylite on a spec; runs INSIDE build/bench-venv (numpy < 2).

Mamdani specs go to both (scikit-fuzzy only for min/min/max); a Sugeno spec
(``type = "sugeno"``: constant / linear consequents, wtaver / wtsum) to pyfuzzylite's
Takagi-Sugeno engine only. ``N_SKFUZZY = 0`` skips scikit-fuzzy.

Usage: ``python _competitors.py SPEC.json X.npy N_SKFUZZY N_FUZZYLITE OUT.json``.
``SPEC.json`` is ``octofuzz.golden.spec_toml.spec_to_mapping(spec)``; only numpy, scikit-fuzzy,
networkx and pyfuzzylite are imported (never golden/, whose numpy is 2.x).
Writes ``{engine: {"seconds": s, "rows": n, "outputs": [[...]...]} | {"skipped": reason}}``.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np


def _skfuzzy_mf(fuzz, shape, params, universe):
    if shape == "triangle":
        return fuzz.trimf(universe, params)
    if shape == "trapezoid":
        return fuzz.trapmf(universe, params)
    if shape == "gaussian":
        return fuzz.gaussmf(universe, *params)
    if shape == "gbell":
        return fuzz.gbellmf(universe, *params)
    raise ValueError(f"no scikit-fuzzy shape for {shape}")


def run_skfuzzy(spec: dict, x: np.ndarray) -> dict:
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    fis = spec["fis"]
    if fis.get("type") == "sugeno":
        return {"skipped": "scikit-fuzzy has no Sugeno (TSK) systems"}
    if (fis["and"], fis["implication"], fis["aggregation"]) != ("min", "min", "max"):
        return {"skipped": "benchmark builds scikit-fuzzy for min/min/max only"}
    if len(x) == 0:
        return {"skipped": "not asked for (0 rows)"}
    start = time.perf_counter()
    ants, cons = [], []
    for var in spec["inputs"]:
        lo, hi = var["range"]
        a = ctrl.Antecedent(np.linspace(lo, hi, 601), var["name"])  # 0.1 deg: exact breakpoints
        for name, (shape, *params) in var["sets"].items():
            a[name] = _skfuzzy_mf(fuzz, shape, params, a.universe)
        ants.append(a)
    for var in spec["outputs"]:
        lo, hi = var["range"]
        c = ctrl.Consequent(
            np.linspace(lo, hi, fis["resolution"]), var["name"], defuzzify_method=fis["defuzz"]
        )
        for name, (shape, *params) in var["sets"].items():
            c[name] = _skfuzzy_mf(fuzz, shape, params, c.universe)
        cons.append(c)
    n_in = len(ants)
    rules = []
    for row in spec["rules"]["rows"]:
        terms = [ants[i][cell] for i, cell in enumerate(row[:n_in]) if cell != "-"]
        antecedent = terms[0]
        for t in terms[1:]:
            antecedent = antecedent & t
        consequents = [cons[j][cell] for j, cell in enumerate(row[n_in:]) if cell != "-"]
        rules.append(ctrl.Rule(antecedent, consequents))
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), clip_to_bounds=True)
    build = time.perf_counter() - start
    start, cpu = time.perf_counter(), time.process_time()
    for i, a in enumerate(ants):
        sim.input[a.label] = x[:, i]
    sim.compute()
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    outputs = np.stack([np.asarray(sim.output[c.label], dtype=float) for c in cons], axis=1)
    return {
        "seconds": seconds,
        "cpu_seconds": cpu,
        "build_seconds": build,
        "rows": len(x),
        "outputs": outputs.tolist(),
    }


_FL_SHAPES = {
    "triangle": "Triangle",
    "trapezoid": "Trapezoid",
    "gaussian": "Gaussian",
    "gbell": "Bell",
}


def _fll(spec: dict) -> str:
    fis = spec["fis"]
    sugeno = fis.get("type") == "sugeno"
    norm = {"min": "Minimum", "prod": "AlgebraicProduct"}
    agg = {"max": "Maximum", "sum": "UnboundedSum"}
    defuzz = {
        "centroid": "Centroid",
        "bisector": "Bisector",
        "mom": "MeanOfMaximum",
        "som": "SmallestOfMaximum",
        "lom": "LargestOfMaximum",
    }
    out = [f"Engine: {fis['name']}"]
    for var in spec["inputs"]:
        lo, hi = var["range"]
        out += [
            f"InputVariable: {var['name']}",
            "  enabled: true",
            f"  range: {lo} {hi}",
            "  lock-range: true",
        ]
        for name, (shape, *params) in var["sets"].items():
            if shape == "gbell":  # fuzzylite Bell(center, width, slope)
                params = [params[2], params[0], params[1]]
            out.append(f"  term: {name} {_FL_SHAPES[shape]} {' '.join(map(str, params))}")
    for var in spec["outputs"]:
        lo, hi = var["range"]
        if sugeno:  # Takagi-Sugeno: no aggregation, weighted average / sum of the levels
            kind = "WeightedAverage" if fis["defuzz"] == "wtaver" else "WeightedSum"
            out += [
                f"OutputVariable: {var['name']}",
                "  enabled: true",
                f"  range: {lo} {hi}",
                "  lock-range: false",
                "  aggregation: none",
                f"  defuzzifier: {kind} TakagiSugeno",
                f"  default: {(lo + hi) / 2}",
                "  lock-previous: false",
            ]
            for name, (shape, *params) in var["sets"].items():
                term = "Constant" if shape == "constant" else "Linear"
                out.append(f"  term: {name} {term} {' '.join(map(repr, params))}")
            continue
        out += [
            f"OutputVariable: {var['name']}",
            "  enabled: true",
            f"  range: {lo} {hi}",
            "  lock-range: false",
            f"  aggregation: {agg[fis['aggregation']]}",
            f"  defuzzifier: {defuzz[fis['defuzz']]} {fis['resolution']}",
            f"  default: {(lo + hi) / 2}",
            "  lock-previous: false",
        ]
        for name, (shape, *params) in var["sets"].items():
            if shape == "gbell":  # fuzzylite Bell(center, width, slope)
                params = [params[2], params[0], params[1]]
            out.append(f"  term: {name} {_FL_SHAPES[shape]} {' '.join(map(str, params))}")
    out += [
        "RuleBlock: rules",
        "  enabled: true",
        f"  conjunction: {norm[fis['and']]}",
        "  disjunction: Maximum",
        "  implication: none" if sugeno else f"  implication: {norm[fis['implication']]}",
        "  activation: General",
    ]
    names_in = [v["name"] for v in spec["inputs"]]
    names_out = [v["name"] for v in spec["outputs"]]
    for row in spec["rules"]["rows"]:
        ante = " and ".join(f"{n} is {c}" for n, c in zip(names_in, row, strict=False) if c != "-")
        cons = " and ".join(
            f"{n} is {c}" for n, c in zip(names_out, row[len(names_in) :], strict=True) if c != "-"
        )
        out.append(f"  rule: if {ante} then {cons}")
    return "\n".join(out) + "\n"


def run_fuzzylite(spec: dict, x: np.ndarray) -> dict:
    import fuzzylite as fl

    start = time.perf_counter()
    engine = fl.FllImporter().from_string(_fll(spec))
    build = time.perf_counter() - start
    start, cpu = time.perf_counter(), time.process_time()
    for i, var in enumerate(spec["inputs"]):
        engine.input_variable(var["name"]).value = x[:, i]
    engine.process()
    outputs = np.stack(
        [np.asarray(engine.output_variable(v["name"]).value, dtype=float) for v in spec["outputs"]],
        axis=1,
    )
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    return {
        "seconds": seconds,
        "cpu_seconds": cpu,
        "build_seconds": build,
        "rows": len(x),
        "outputs": outputs.tolist(),
    }


def main(argv: list[str]) -> int:
    spec_path, x_path, n_sk, n_fl, out_path = argv
    spec = json.loads(open(spec_path).read())
    x = np.load(x_path)
    result = {}
    for key, func, n in (
        ("scikit-fuzzy", run_skfuzzy, int(n_sk)),
        ("pyfuzzylite", run_fuzzylite, int(n_fl)),
    ):
        try:
            result[key] = func(spec, x[:n])
        except ImportError as exc:
            result[key] = {"skipped": f"not importable: {exc}"}
    with open(out_path, "w") as handle:
        json.dump(result, handle)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
