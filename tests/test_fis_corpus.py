# SPDX-License-Identifier: MIT
"""Real MATLAB / Octave ``.fis`` files (``tests/data/fis/``, sources in ``SOURCES``): each one
loads and evaluates equal to an independent MATLAB-semantics evaluation, or is refused
naming the line and the feature.

The evaluator below is written from MATLAB's Fuzzy Logic Toolbox documentation (the
membership functions' formulas, ``evalfis`` with 101 output points, ``defuzz``), with its
own ``.fis`` reader; it imports nothing from ``octofuzz``.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from octofuzz.golden.errors import SpecError
from octofuzz.golden.reference import infer
from octofuzz.golden.spec_loader import load_spec

DATA = Path(__file__).parent / "data" / "fis"
FILES = sorted(p.name for p in DATA.glob("*.fis"))

# the files refused, and what the refusal must name
REFUSED = {
    "investment_portfolio.fis": "line 32: AndMethod='einstein_product' is not supported",
    "sugeno_tip_calculator.fis": "line 38: AndMethod='einstein_product' is not supported",
    "slcp1.fis": "line 40: MF2 appears twice (lines 39 and 40)",
    "aleexiisscv__fuzzy.fis": "line 7: NumRules=54 but 42 rule lines follow [Rules]",
}


# ------------------------------------------------------------ an independent .fis reader


def _strip(line: str) -> str:
    out, quoted = [], False
    for ch in line:
        if ch == "'":
            quoted = not quoted
        if ch in "%#" and not quoted:
            break
        out.append(ch)
    return "".join(out).strip()


def _num(tok: str) -> float:
    try:
        return float(tok)
    except ValueError:
        # MATLAB's readfis evaluates the text: the corpus has [-pi/4 pi/4]
        m = re.fullmatch(r"([-+]?)(\d*\.?\d*)\*?pi(?:/(\d+))?", tok)
        assert m, tok
        return (-1 if m[1] == "-" else 1) * float(m[2] or 1) * math.pi / float(m[3] or 1)


def read_fis(text: str) -> dict:
    sections: dict[str, list[str]] = {}
    current = None
    for raw in text.splitlines():
        line = _strip(raw)
        if not line:
            continue
        if line.startswith("[") and line.endswith("]"):
            current = line[1:-1].strip().lower()
            sections[current] = []
        elif current is not None:
            sections[current].append(line)

    def keys(name):
        out = {}
        for line in sections[name]:
            k, _, v = line.partition("=")
            out[k.strip().lower()] = v.strip()
        return out

    system = {k: v.strip("'") for k, v in keys("system").items()}

    def variables(kind):
        out, k = [], 1
        while f"{kind}{k}" in sections:
            entries = keys(f"{kind}{k}")
            lo, hi = (_num(t) for t in entries["range"].strip("[]").split())
            mfs = {}
            for key, value in entries.items():
                if key.startswith("mf") and key[2:].isdigit():
                    m = re.match(r"'[^']*'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]", value)
                    mfs[int(key[2:])] = (m[1], [_num(t) for t in m[2].split()])
            out.append({"range": (lo, hi), "mfs": [mfs[i] for i in sorted(mfs)]})
            k += 1
        return out

    rules = []
    for line in sections["rules"]:
        m = re.match(r"([-\d\s.]+),([-\d\s.]+)\(([^)]*)\)\s*:\s*(\d)", line)
        rules.append(
            (
                [int(float(t)) for t in m[1].split()],
                [int(float(t)) for t in m[2].split()],
                float(m[3]),
                int(m[4]),
            )
        )
    return {
        "system": system,
        "inputs": variables("input"),
        "outputs": variables("output"),
        "rules": rules,
    }


# ------------------------------------------------ MATLAB's membership functions (its docs)


def _sig(x, a, c):
    return 1.0 / (1.0 + np.exp(-a * (x - c)))


def _smf(x, a, b):
    m = (a + b) / 2
    return np.select(
        [x <= a, x <= m, x <= b],
        [0.0, 2 * ((x - a) / (b - a)) ** 2, 1 - 2 * ((x - b) / (b - a)) ** 2],
        1.0,
    )


def _zmf(x, a, b):
    m = (a + b) / 2
    return np.select(
        [x <= a, x <= m, x <= b],
        [1.0, 1 - 2 * ((x - a) / (b - a)) ** 2, 2 * ((x - b) / (b - a)) ** 2],
        0.0,
    )


def _rise(x, a, b):  # 0 below a, 1 from b on, linear between; a == b: a step at a
    if a == b:
        return np.where(x >= a, 1.0, 0.0)
    return np.clip((x - a) / (b - a), 0.0, 1.0)


def _fall(x, c, d):  # 1 up to c, 0 from d on; c == d: 1 up to and at c
    if c == d:
        return np.where(x <= c, 1.0, 0.0)
    return np.clip((d - x) / (d - c), 0.0, 1.0)


def mf(kind: str, p, x):
    x = np.asarray(x, dtype=float)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        if kind == "trimf":
            a, b, c = p[:3]
            y = np.minimum(_rise(x, a, b), _fall(x, b, c))
            return np.where((x < a) | (x > c), 0.0, y)
        if kind == "trapmf":
            a, b, c, d = p[:4]
            y = np.minimum(_rise(x, a, b), _fall(x, c, d))
            return np.where((x < a) | (x > d), 0.0, y)
        if kind == "gaussmf":
            s, c = p[:2]
            return np.exp(-((x - c) ** 2) / (2 * s**2))
        if kind == "gauss2mf":
            s1, c1, s2, c2 = p[:4]
            y1 = np.where(x <= c1, np.exp(-((x - c1) ** 2) / (2 * s1**2)), 1.0)
            y2 = np.where(x >= c2, np.exp(-((x - c2) ** 2) / (2 * s2**2)), 1.0)
            return y1 * y2
        if kind == "gbellmf":
            a, b, c = p[:3]
            return 1.0 / (1.0 + np.abs((x - c) / a) ** (2 * b))
        if kind == "sigmf":
            return _sig(x, p[0], p[1])
        if kind == "dsigmf":
            return np.abs(_sig(x, p[0], p[1]) - _sig(x, p[2], p[3]))
        if kind == "psigmf":
            return _sig(x, p[0], p[1]) * _sig(x, p[2], p[3])
        if kind == "smf":
            return _smf(x, p[0], p[1])
        if kind == "zmf":
            return _zmf(x, p[0], p[1])
        if kind == "pimf":
            return _smf(x, p[0], p[1]) * _zmf(x, p[2], p[3])
        if kind == "linsmf":
            return _rise(x, p[0], p[1])
        if kind == "linzmf":
            return (
                np.where(x < p[0], 1.0, _fall(x, p[0], p[1]))
                if p[0] == p[1]
                else _fall(x, p[0], p[1])
            )
    raise AssertionError(kind)


# ---------------------------------------------------------------- evalfis, MATLAB's way


def evalfis(fis: dict, x: np.ndarray) -> np.ndarray:
    sysd = fis["system"]
    sugeno = sysd.get("type", "mamdani").lower() == "sugeno"
    and_op = np.minimum if sysd.get("andmethod", "min") == "min" else np.multiply
    or_op = np.maximum if sysd.get("ormethod", "max") == "max" else (lambda a, b: a + b - a * b)
    n_in = len(fis["inputs"])
    out = np.zeros((len(fis["outputs"]),))
    strengths = []
    for ante, _cons, weight, conn in fis["rules"]:
        terms = []
        for i, k in enumerate(ante):
            if k == 0:
                continue
            kind, p = fis["inputs"][i]["mfs"][abs(k) - 1]
            mu = float(mf(kind, p, x[i]))
            terms.append(1.0 - mu if k < 0 else mu)
        op = and_op if conn == 1 else or_op
        w = terms[0]
        for t in terms[1:]:
            w = float(op(w, t))
        strengths.append(w * weight)
    for j, var in enumerate(fis["outputs"]):
        lo, hi = var["range"]
        if sugeno:
            num = den = 0.0
            for (_, cons, _, _), w in zip(fis["rules"], strengths, strict=True):
                if cons[j] == 0:
                    continue
                kind, p = var["mfs"][cons[j] - 1]
                z = p[0] if kind == "constant" else float(np.dot(p[:n_in], x) + p[n_in])
                num += w * z
                den += w
            if den == 0:
                out[j] = (lo + hi) / 2
            else:
                out[j] = num / den if sysd.get("defuzzmethod") == "wtaver" else num
            continue
        y = np.linspace(lo, hi, 101)
        agg = np.zeros(101)
        for (_, cons, _, _), w in zip(fis["rules"], strengths, strict=True):
            if cons[j] == 0:
                continue
            kind, p = var["mfs"][cons[j] - 1]
            shape = mf(kind, p, y)
            implied = np.minimum(w, shape) if sysd.get("impmethod") == "min" else w * shape
            agg = np.maximum(agg, implied) if sysd.get("aggmethod") == "max" else agg + implied
        method = sysd.get("defuzzmethod", "centroid")
        if agg.sum() == 0:
            out[j] = (lo + hi) / 2
        elif method == "centroid":
            out[j] = float((y * agg).sum() / agg.sum())
        elif method == "bisector":
            out[j] = y[np.argmax(np.cumsum(agg) >= agg.sum() / 2)]
        else:
            top = y[agg == agg.max()]
            if method == "mom":
                out[j] = top.mean()
            elif method == "som":
                out[j] = top[np.argmin(np.abs(top))]
            else:
                out[j] = top[np.argmax(np.abs(top))]
    return out


# ------------------------------------------------------------------------------ tests


def test_sources_list_every_file():
    rows = [
        line.split("\t")
        for line in (DATA / "SOURCES").read_text().splitlines()
        if line and not line.startswith("#")
    ]
    assert sorted(r[0] for r in rows) == FILES
    assert all(len(r) == 4 and re.fullmatch(r"[0-9a-f]{40}", r[3]) for r in rows)
    assert len(FILES) >= 30 and len({r[1] for r in rows}) >= 10


def test_at_least_90_percent_load():
    loaded = [f for f in FILES if f not in REFUSED]
    assert len(loaded) / len(FILES) >= 0.9, (len(loaded), len(FILES))


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_refused_naming_the_line(name):
    with pytest.raises(SpecError) as info:
        load_spec(DATA / name)
    assert REFUSED[name] in str(info.value)


@pytest.mark.parametrize("name", [f for f in FILES if f not in REFUSED])
def test_loads_and_matches_matlab_semantics(name):
    path = DATA / name
    spec = load_spec(path)
    fis = read_fis(path.read_bytes().decode("utf-8", errors="replace"))
    rng = np.random.default_rng(sum(name.encode()))
    lo = np.array([v["range"][0] for v in fis["inputs"]])
    hi = np.array([v["range"][1] for v in fis["inputs"]])
    x = lo + (hi - lo) * rng.random((12, len(lo)))
    x = np.vstack([x, (lo + hi) / 2])
    got = infer(spec, x, mode="matlab").outputs
    want = np.array([evalfis(fis, row) for row in x])
    width = np.array([max(v["range"][1] - v["range"][0], 1.0) for v in fis["outputs"]], dtype=float)
    err = np.abs(got - want) / width
    assert err.max() <= 1e-9, (name, err.max(), got[err.argmax() // got.shape[1]])


@pytest.mark.parametrize("name", [f for f in FILES if f not in REFUSED])
def test_round_trips_through_toml_and_fis(name, tmp_path):
    import dataclasses
    import tomllib

    from octofuzz.golden.fis_matlab import dumps_fis
    from octofuzz.golden.spec_loader import spec_from_mapping
    from octofuzz.golden.spec_toml import dumps_spec

    spec = load_spec(DATA / name)
    toml = spec_from_mapping(tomllib.loads(dumps_spec(spec)), label="x.toml")
    assert dataclasses.replace(toml, source=spec.source) == spec
    fis = tmp_path / "x.fis"
    fis.write_text(dumps_fis(spec), encoding="utf-8")
    again = load_spec(fis)
    assert again.rules == spec.rules
    assert again.inputs == spec.inputs and again.outputs == spec.outputs
