# SPDX-License-Identifier: MIT
"""The operator matrix: small specs covering every AND x implication x aggregation x
defuzzifier, OR / NOT / weights and Sugeno of both orders, each taken spec -> fixed -> RTL
-> cosim (issue 17, item 6).

A :class:`Case` is one combination at one input width. :func:`spec_text` and
:func:`config_text` write it as the TOML a user would; :func:`run_case` emits the core,
streams the vectors through it (all 2^16 input pairs at 8-bit inputs, a random sample at
the production width) and checks that a one-LSB error planted in a golden constant is
reported. :func:`short_matrix` is the set in ``make test`` (every option value at least
once, every defuzzifier with both ANDs, both implications and both aggregations: a pairwise
covering of the centroid factors); :func:`full_matrix` is every combination, run by
``make verify-matrix`` (``python -m octofuzz.sim.fuzzy_matrix``).

Specs are two inputs of three sets (a trapezoid, a triangle or gaussian, a trapezoid or
gbell), one output of three sets, nine rules: small enough that a core verilates in about
15 s of CPU, big enough that every rule path and every output set is used.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

__all__ = [
    "Case",
    "CaseResult",
    "full_matrix",
    "short_matrix",
    "spec_text",
    "config_text",
    "write_case",
    "run_case",
    "main",
]

ANDS = ("min", "prod")
IMPLICATIONS = ("min", "prod")
AGGREGATIONS = ("max", "sum")
DEFUZZIFIERS = ("centroid", "bisector", "mom", "som", "lom")
RULE_SETS = ("plain", "or-max", "or-probor", "not", "weights", "mixed")
SUGENO_DEFUZZ = ("wtaver", "wtsum")

#: Input formats by width: 8-bit (exhaustive) and the production width (random sample).
INPUT_FORMATS = {8: "sQ3.4", 12: "sQ3.8"}
#: Random vectors per case at the production width.
RANDOM_COUNT = 20_000


@dataclass(frozen=True)
class Case:
    """One combination. ``architecture`` is ``centroid`` | ``wavg`` | ``sugeno``;
    ``rules`` one of :data:`RULE_SETS`; ``order`` (0 or 1) and a Sugeno ``defuzz``
    (``wtaver`` | ``wtsum``) only for ``sugeno``; ``width`` the input width (8 or 12)."""

    architecture: str
    and_method: str = "min"
    implication: str = "min"
    aggregation: str = "max"
    defuzz: str = "centroid"
    rules: str = "plain"
    order: int = 0
    width: int = 8

    @property
    def name(self) -> str:
        if self.architecture == "sugeno":
            parts = ["sugeno", f"o{self.order}", self.defuzz, self.and_method]
        elif self.architecture == "wavg":
            parts = ["wavg", self.and_method]
        else:
            parts = ["c", self.and_method, self.implication, self.aggregation, self.defuzz]
        parts += [self.rules, f"w{self.width}"]
        return "-".join(parts).replace("_", "-")


@dataclass
class CaseResult:
    """What :func:`run_case` measured (times in seconds of wall clock)."""

    name: str
    vectors: int
    mismatches: int
    planted_mismatches: int
    latency: int
    ii: int
    emit_seconds: float
    cosim_seconds: float
    first_mismatch: str = ""
    #: rows of the planted run whose golden outputs the plant changes: each must mismatch
    planted_expected: int = 0

    @property
    def passed(self) -> bool:
        planted = self.planted_mismatches == self.planted_expected > 0
        return self.mismatches == 0 and planted


# -- the matrix ------------------------------------------------------------------------
def full_matrix(widths=(8, 12)) -> list[Case]:
    """Every combination at each width: centroid AND x implication x aggregation x
    defuzzifier on plain rules, the rule variants (OR max / probor, NOT, weights, all
    three) on centroid and wavg with both ANDs, wavg plain, Sugeno order x defuzz x AND."""
    cases = []
    for w in widths:
        for a, i, g, d in itertools.product(ANDS, IMPLICATIONS, AGGREGATIONS, DEFUZZIFIERS):
            cases.append(Case("centroid", a, i, g, d, "plain", width=w))
        for a, r in itertools.product(ANDS, RULE_SETS[1:]):
            cases.append(Case("centroid", a, rules=r, width=w))
        for a, r in itertools.product(ANDS, RULE_SETS):
            cases.append(Case("wavg", a, rules=r, width=w))
        for o, d, a in itertools.product((0, 1), SUGENO_DEFUZZ, ANDS):
            cases.append(Case("sugeno", a, defuzz=d, order=o, width=w))
    return cases


def short_matrix() -> list[Case]:
    """The ``make test`` set: 12 cores at 8-bit inputs plus 2 at the production width.

    Centroid: six cores, every defuzzifier at least once, every pair of values of the three
    two-valued factors (AND x implication, AND x aggregation, implication x aggregation)
    at least once, each rule variant once (``mixed``: prod AND, probor, NOT and weights
    together, the folded front end's longest combination); wavg with both ANDs (the
    ``mixed`` rules on prod); Sugeno of both orders and both defuzzifiers; one centroid and
    one Sugeno core at 12-bit inputs (random vectors). Every defuzzifier against every other
    factor is :func:`full_matrix` (``make verify-matrix``)."""
    centroid = [
        ("min", "min", "max", "centroid", "plain"),
        ("prod", "prod", "sum", "bisector", "or-max"),
        ("min", "prod", "sum", "mom", "not"),
        ("prod", "min", "max", "som", "or-probor"),
        ("min", "min", "sum", "lom", "weights"),
        ("prod", "prod", "max", "centroid", "mixed"),
    ]
    cases = [Case("centroid", a, i, g, d, r) for a, i, g, d, r in centroid]
    cases += [
        Case("wavg", "min", rules="plain"),
        Case("wavg", "prod", rules="mixed"),
        Case("sugeno", "min", defuzz="wtaver", order=0, rules="plain"),
        Case("sugeno", "prod", defuzz="wtaver", order=1, rules="mixed"),
        Case("sugeno", "min", defuzz="wtsum", order=0, rules="weights"),
        Case("sugeno", "prod", defuzz="wtsum", order=1, rules="plain"),
        Case("centroid", "prod", "prod", "sum", "centroid", "mixed", width=12),
        Case("sugeno", "min", defuzz="wtaver", order=1, rules="plain", width=12),
    ]
    return cases


# -- the spec and the config ----------------------------------------------------------
_GRID = [("N", "N", "N"), ("N", "Z", "N"), ("N", "P", "Z"),
         ("Z", "N", "N"), ("Z", "Z", "Z"), ("Z", "P", "P"),
         ("P", "N", "Z"), ("P", "Z", "P"), ("P", "P", "P")]  # fmt: skip


def _rule_rows(variant: str) -> tuple[list[str], list[list]]:
    """Extra columns and rows of the nine-rule grid for a rule variant."""
    rows = [list(r) for r in _GRID]
    extra: list[str] = []
    if variant in ("or-max", "or-probor", "mixed"):
        extra.append("connective")
        for k, row in enumerate(rows):
            row.append("or" if k in (1, 5, 7) else "and")
    if variant in ("weights", "mixed"):
        extra.insert(0, "weight")
        weights = {0: 0.5, 4: 0.75, 8: 0.3}
        for k, row in enumerate(rows):
            row.insert(3, weights.get(k, 1))
    if variant in ("not", "mixed"):
        rows[2][1] = "!Z"  # N and not Z
        rows[6][0] = "!N"  # not N and N
    return extra, rows


def spec_text(case: Case) -> str:
    """The spec of ``case`` as TOML (``docs/spec-format.md``)."""
    sugeno = case.architecture == "sugeno"
    or_method = "probor" if case.rules in ("or-probor", "mixed") else "max"
    head = [
        "[fis]",
        f'name = "{case.name}"',
        f'type = "{"sugeno" if sugeno else "mamdani"}"',
        f'and = "{case.and_method}"',
        f'or = "{or_method}"',
    ]
    if sugeno:
        head.append(f'defuzz = "{case.defuzz}"')
    else:
        head += [
            f'implication = "{case.implication}"',
            f'aggregation = "{case.aggregation}"',
            f'defuzz = "{case.defuzz}"',
            "resolution = 201",
        ]
    body = [
        "",
        "[[inputs]]",
        'name = "a"',
        "range = [-4, 4]",
        "[inputs.sets]",
        'N = ["trapezoid", -4, -4, -2, 0]',
        'Z = ["triangle", -2, 0, 2]',
        'P = ["trapezoid", 0, 2, 4, 4]',
        "",
        "[[inputs]]",
        'name = "b"',
        "range = [-4, 4]",
        "[inputs.sets]",
        'N = ["trapezoid", -4, -4, -2.5, -0.5]',
        'Z = ["gaussian", 0, 0.9]',
        'P = ["gbell", 1.5, 2, 3.5]',
        "",
        "[[outputs]]",
        'name = "y"',
        "range = [-8, 8]",
        "[outputs.sets]",
    ]
    if not sugeno:
        body += [
            'N = ["triangle", -8, -5, -1]',
            'Z = ["gaussian", 0, 1.5]',
            'P = ["trapezoid", 1, 4, 6, 8]',
        ]
    elif case.order == 0:
        body += ['N = ["constant", -5.5]', 'Z = ["constant", 0.25]', 'P = ["constant", 6]']
    else:
        body += [
            'N = ["linear", 0.5, -0.25, -4]',
            'Z = ["linear", 0.75, 0.5, 0]',
            'P = ["linear", -0.5, 1.25, 3.5]',
        ]
    extra, rows = _rule_rows(case.rules)
    columns = ", ".join(f'"{c}"' for c in ["a", "b", "y", *extra])
    cells = [
        "  [" + ", ".join(f'"{v}"' if isinstance(v, str) else f"{v:g}" for v in row) + "],"
        for row in rows
    ]
    rules = ["", "[rules]", f"columns = [{columns}]", "rows = [", *cells, "]"]
    return "\n".join(head + body + rules) + "\n"


def config_text(case: Case) -> str:
    """The fixed-point config of ``case`` as TOML (``docs/fixed-point.md``)."""
    lines = [
        "[fixed]",
        f'name = "{case.name}-q"',
        f'architecture = "{case.architecture}"',
        "",
        "[formats]",
        f'input = "{INPUT_FORMATS[case.width]}"',
        'membership = "uQ1.7"',
        'strength = "uQ1.7"',
        'output = "sQ4.6"',
        "",
        "[rounding]",
        'constants = "half-even"',
        'and_prod = "half-up"',
        'strength = "half-up"',
        'implication = "half-even"',
        'divide = "half-even"',
        "",
        "[accumulators]",
        "numerator_bits = 40",
        "denominator_bits = 24",
    ]
    if case.architecture == "centroid":
        lines += ["", "[centroid]", "samples = 32", "lanes = 4"]
    return "\n".join(lines) + "\n"


def write_case(case: Case, folder: Path | str) -> tuple[Path, Path]:
    """Write ``<name>.toml`` and ``<name>-q.toml`` into ``folder``; return their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    spec = folder / f"{case.name}.toml"
    spec.write_text(spec_text(case))
    config = folder / f"{case.name}-q.toml"
    config.write_text(config_text(case))
    return spec, config


# -- running a case -------------------------------------------------------------------
def _vectors(case: Case, constants) -> list[np.ndarray]:
    from octofuzz.sim.fuzzy_vectors import exhaustive_chunks, random_raw

    if case.width == 8:
        return list(exhaustive_chunks(constants.input_formats))
    return [random_raw(constants.input_formats, RANDOM_COUNT, seed=17)]


def observable_plant(constants, x: np.ndarray) -> tuple:
    """A golden model with ONE output constant one LSB off, chosen so that the golden
    outputs on ``x`` change (a plant no vector can see would prove nothing about the
    cosim): :func:`octofuzz.sim.fuzzy_cosim.planted_constants` first, then each sample
    point / centroid of each output in turn."""
    import dataclasses

    from octofuzz.golden.fixed import FixedModel
    from octofuzz.sim.fuzzy_cosim import planted_constants

    reference = FixedModel(constants).infer_raw(x).outputs_raw

    def candidates():
        yield planted_constants(constants)
        for field in ("sample_raw", "centroid_raw"):
            arrays = getattr(constants, field, None)
            if arrays is None or len(arrays) == 0:
                continue
            for o, a in enumerate(arrays):
                for k in range(len(a)):
                    changed = [np.array(b, copy=True) for b in arrays]
                    changed[o][k] += 1
                    yield dataclasses.replace(constants, **{field: type(arrays)(changed)})

    for planted in candidates():
        model = FixedModel(planted)
        changed = (model.infer_raw(x).outputs_raw != reference).any(axis=1)
        if changed.any():
            return model, np.flatnonzero(changed)
    raise AssertionError(f"{constants.config_name}: no one-LSB plant changes an output")


def run_case(case: Case, folder: Path | str, *, build_root: Path | str | None = None) -> CaseResult:
    """spec -> fixed -> RTL -> cosim for ``case`` (files in ``folder``): 0 mismatches
    expected, and a planted one-LSB constant (golden side) must give mismatches."""
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.sim.fuzzy_cosim import harness_check, prepare_fuzzy_dut

    spec_path, config_path = write_case(case, folder)
    t0 = time.monotonic()
    spec = load_spec(str(spec_path))
    constants = build_constants(spec, load_fixed_config(str(config_path), spec))
    dut = prepare_fuzzy_dut(constants)
    t1 = time.monotonic()
    x = np.concatenate(_vectors(case, constants))
    report = harness_check(
        dut, [x], idle_pct=10, backpressure_pct=10, seed=5, build_root=build_root
    )
    # the planted golden against the same core, on (at most 4096 of) the rows it changes
    # plus as many others: every changed row must be reported
    model, rows = observable_plant(constants, x)
    pick = np.union1d(rows[:4096], np.arange(min(len(x), 4096)))
    planted = harness_check(dut, [x[pick]], model=model, build_root=build_root)
    planted_expected = int(np.isin(pick, rows).sum())
    first = report.first[0].describe() if report.first else ""
    return CaseResult(
        name=case.name,
        vectors=report.count,
        mismatches=report.mismatches,
        planted_mismatches=planted.mismatches,
        planted_expected=planted_expected,
        latency=dut.latency,
        ii=dut.ii,
        emit_seconds=round(t1 - t0, 2),
        cosim_seconds=round(time.monotonic() - t1, 2),
        first_mismatch=first,
    )


# -- the command line (make verify-matrix) ---------------------------------------------
def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m octofuzz.sim.fuzzy_matrix",
        description="Run the operator matrix (spec -> fixed -> RTL -> cosim per case).",
    )
    parser.add_argument("--short", action="store_true", help="the make test set only")
    parser.add_argument("--jobs", type=int, default=2, help="cases at once (default 2)")
    parser.add_argument("--only", default="", help="run cases whose name contains this")
    parser.add_argument("--out", default="build/matrix", help="folder for specs and results")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        print("--jobs: must be at least 1", file=sys.stderr)
        return 2
    cases = short_matrix() if args.short else full_matrix()
    cases = [c for c in cases if args.only in c.name]
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        print(f"--out: {out} exists and is not a folder", file=sys.stderr)
        return 2
    print(f"{len(cases)} cases, {args.jobs} at once", flush=True)
    t0 = time.monotonic()

    def one(case: Case):
        try:
            return run_case(case, out / case.name)
        except Exception as exc:  # reported per case: the matrix goes on
            return CaseResult(case.name, 0, -1, 0, 0, 0, 0.0, 0.0, f"{type(exc).__name__}: {exc}")

    results = []
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for k, r in enumerate(pool.map(one, cases), start=1):
            results.append(r)
            status = "ok" if r.passed else "FAIL"
            print(
                f"[{k}/{len(cases)}] {status:4} {r.name:44} vectors {r.vectors:6} "
                f"mismatches {r.mismatches} planted {r.planted_mismatches}/{r.planted_expected} "
                f"latency {r.latency} II {r.ii} ({r.emit_seconds + r.cosim_seconds:.0f} s)"
                + (f"\n    {r.first_mismatch.splitlines()[0]}" if r.first_mismatch else ""),
                flush=True,
            )
    failed = [r for r in results if not r.passed]
    wall = time.monotonic() - t0
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(
        json.dumps(
            {"wall_seconds": round(wall, 1), "cases": [asdict(r) for r in results]}, indent=2
        )
        + "\n"  # fmt: skip
    )
    print(
        f"{len(results) - len(failed)}/{len(results)} cases passed in {wall:.0f} s "
        f"({sum(r.vectors for r in results)} vectors); results in {out / 'results.json'}"
    )
    return 1 if failed else 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
