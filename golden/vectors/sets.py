# SPDX-License-Identifier: MIT
"""Vector sets: inputs chosen here, expected outputs and flags computed by golden/.

A :class:`VectorSet` is everything one exported set holds, independent of file format.
It is fully determined by its :class:`VectorParams` (kind, spec, config, selection, count,
seed), which is what ``manifest.json`` records; ``verify`` regenerates from it (and
recomputes the expected words for the input words actually found in ``inputs.mem``).

Selection
---------
fuzzy, ``random`` (default): *anchors* first -- all inputs 0; the paper's Table 4 point
(dtheta = -3.2 deg, dphi = 1.7 deg) for the built-in ``paper`` spec; every combination of
each input's range ends and format extremes -- then uniform random raw words over each
input's whole format (``numpy.random.default_rng(seed)``) up to ``count``.
fuzzy, ``exhaustive``: every combination of input words, input 0 varying slowest.
hopfield, ``exhaustive``: every one of the 3^N ternary vectors in sync mode, then all again
in async mode. hopfield, ``random``: ``count`` random ternary vectors, each with a random mode.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from octofuzz.golden.errors import UserError
from octofuzz.golden.vectors.layout import WordLayout, fuzzy_layouts, hopfield_layouts

__all__ = [
    "MAX_VECTORS",
    "TABLE4_DEG",
    "VectorParams",
    "VectorSet",
    "fuzzy_vector_set",
    "hopfield_vector_set",
    "generate",
    "expected_raw_for",
    "fuzzy_expected_raw",
    "hopfield_expected_raw",
]

#: Largest set written (the self-test replays it from block RAM; an xc7z020 has 4.9 Mbit).
MAX_VECTORS = 1 << 20
#: The paper's Table 4 perturbation (dtheta, dphi) in degrees, exact decimals.
TABLE4_DEG = ("-3.2", "1.7")
_CHUNK = 1 << 16


@dataclass(frozen=True)
class VectorParams:
    """What determines a set: ``kind`` (``fuzzy`` | ``hopfield``), the spec (path or
    built-in name) and, for fuzzy, the fixed-point config; ``selection`` (``random`` |
    ``exhaustive``), ``count`` (random only) and ``seed``."""

    kind: str
    spec: str
    config: str = ""
    selection: str = "random"
    count: int = 0
    seed: int = 1


@dataclass(frozen=True)
class VectorSet:
    """One set: ``inputs_raw`` (n, input fields) and ``expected_raw`` (n, expected fields)
    as signed field values; ``spec`` / ``config`` identity dicts (name, source, sha256)."""

    params: VectorParams
    name: str
    input_layout: WordLayout
    expected_layout: WordLayout
    inputs_raw: np.ndarray
    expected_raw: np.ndarray
    spec: dict
    config: dict | None

    @property
    def count(self) -> int:
        return int(self.inputs_raw.shape[0])


def _check_count(count: int, what: str) -> None:
    if count > MAX_VECTORS:
        raise UserError(
            f"{what}: {count:,} vectors is more than the {MAX_VECTORS:,} a set may hold "
            "(the self-test replays them from block RAM); use --count or a smaller config"
        )


def _anchor_rows(spec, c) -> list[tuple[int, ...]]:
    rows: list[tuple[int, ...]] = [tuple(0 for _ in c.input_formats)]
    if spec.name == "paper" and len(c.input_formats) == 2:
        pairs = zip(TABLE4_DEG, c.input_formats, strict=True)
        rows.append(tuple(f.raw_from_fraction(Fraction(v)) for v, f in pairs))
    per_input = []
    for i, f in enumerate(c.input_formats):
        words = [int(c.input_lo_raw[i]), int(c.input_hi_raw[i]), f.min_raw, f.max_raw]
        per_input.append(list(dict.fromkeys(words)))
    rows += list(itertools.product(*per_input))
    return list(dict.fromkeys(rows))


def fuzzy_inputs_raw(spec, constants, selection: str, count: int, seed: int) -> np.ndarray:
    """Raw input words (n, n_inputs) for a fuzzy set (see the module docstring)."""
    formats = constants.input_formats
    if selection == "exhaustive":
        total = 1 << sum(f.width for f in formats)
        _check_count(total, "--exhaustive")
        axes = [np.arange(f.min_raw, f.max_raw + 1, dtype=np.int64) for f in formats]
        grid = np.meshgrid(*axes, indexing="ij")
        return np.stack([g.ravel() for g in grid], axis=1)
    _check_count(count, "--count")
    anchors = np.array(_anchor_rows(spec, constants), dtype=np.int64)[:count]
    rng = np.random.default_rng(seed)
    n_random = count - len(anchors)
    cols = [rng.integers(f.min_raw, f.max_raw + 1, size=n_random, dtype=np.int64) for f in formats]
    random_rows = np.stack(cols, axis=1).reshape(n_random, len(formats))
    return np.concatenate([anchors.reshape(-1, len(formats)), random_rows])


def _fuzzy_model(params: VectorParams):
    from octofuzz.golden.fixed import load_fixed_config, model_for
    from octofuzz.golden.spec_loader import load_spec

    spec = load_spec(params.spec)
    config = load_fixed_config(params.config, spec)
    return spec, config, model_for(spec, config)


def fuzzy_expected_raw(model, x_raw: np.ndarray) -> np.ndarray:
    """Expected field values (n, outputs + input flags + 1) of ``model`` for raw inputs."""
    c = model.constants
    parts = [np.zeros((0, len(c.output_names) + len(c.input_names) + 1), dtype=np.int64)]
    for start in range(0, len(x_raw), _CHUNK):
        res = model.infer_raw(x_raw[start : start + _CHUNK])
        parts.append(
            np.concatenate(
                [
                    res.outputs_raw,
                    res.input_saturated.astype(np.int64),
                    res.no_rule_fired.astype(np.int64).reshape(-1, 1),
                ],
                axis=1,
            )
        )
    return np.concatenate(parts).astype(np.int64)


def fuzzy_vector_set(params: VectorParams) -> VectorSet:
    """Inputs + expected outputs and flags of the bit-accurate fixed model
    (octofuzz.golden.fixed)."""
    spec, config, model = _fuzzy_model(params)
    c = model.constants
    x = fuzzy_inputs_raw(spec, c, params.selection, params.count, params.seed)
    in_layout, exp_layout = fuzzy_layouts(c)
    return VectorSet(
        params=params,
        name=config.name,
        input_layout=in_layout,
        expected_layout=exp_layout,
        inputs_raw=x,
        expected_raw=fuzzy_expected_raw(model, x),
        spec={"name": spec.name, "source": spec.source, "sha256": spec.source_sha256},
        config={"name": config.name, "source": config.source, "sha256": config.source_sha256},
    )


def _mask_bits(mask: np.ndarray) -> np.ndarray:
    weights = np.int64(1) << np.arange(mask.shape[1], dtype=np.int64)
    return (mask.astype(np.int64) * weights).sum(axis=1)


def hopfield_vector_set(params: VectorParams) -> VectorSet:
    """Ternary inputs (both modes) + the integer Hopfield model's outputs
    (octofuzz.golden.hopfield)."""
    from octofuzz.golden.hopfield import MODES, all_ternary_vectors, encode_ternary
    from octofuzz.golden.hopfield_spec import load_hopfield_spec

    spec = load_hopfield_spec(params.spec)
    n = spec.neurons
    if 2 * n > 63:
        raise UserError(
            f"{params.spec}: hopfield.neurons: {n} neurons need {2 * n}-bit vector words; "
            "vector export supports at most 31 neurons (63-bit fields)"
        )
    if params.selection == "exhaustive":
        _check_count(2 * 3**n, "--exhaustive")
        base = all_ternary_vectors(n)
        vectors = np.concatenate([base, base])
        modes = np.repeat(np.arange(len(MODES), dtype=np.int64), len(base))
    else:
        _check_count(params.count, "--count")
        rng = np.random.default_rng(params.seed)
        vectors = rng.integers(-1, 2, size=(params.count, n), dtype=np.int64)
        modes = rng.integers(0, len(MODES), size=params.count, dtype=np.int64)
    packed = np.array(encode_ternary(vectors), dtype=object).astype(np.int64)
    inputs = np.stack([packed, modes], axis=1)
    in_layout, exp_layout = hopfield_layouts(spec)
    return VectorSet(
        params=params,
        name=spec.name,
        input_layout=in_layout,
        expected_layout=exp_layout,
        inputs_raw=inputs,
        expected_raw=hopfield_expected_raw(spec, inputs),
        spec={
            "name": spec.name,
            "source": spec.source,
            "sha256": spec.source_sha256,
        },
        config=None,
    )


def hopfield_expected_raw(spec, inputs_raw: np.ndarray) -> np.ndarray:
    """Expected field values (n, 6) of the integer Hopfield model for (vector code, mode)
    rows; an invalid 2-bit code (10) is read as 0 and sets ``input_invalid``, as the core
    does; a mode other than 0/1 is read from its low bit."""
    from octofuzz.golden.hopfield import (
        MODES,
        decode_ternary_codes,
        encode_ternary,
        recall_batch_raw,
    )

    vectors, invalid = decode_ternary_codes(inputs_raw[:, 0].tolist(), spec.neurons)
    vectors = vectors.reshape(-1, spec.neurons)
    modes = inputs_raw[:, 1] & 1
    expected = np.zeros((len(inputs_raw), 6), dtype=np.int64)
    expected[:, 5] = invalid.astype(np.int64)
    for m, mode in enumerate(MODES):
        rows = np.flatnonzero(modes == m)
        if not len(rows):
            continue
        b = recall_batch_raw(spec, vectors[rows], mode=mode)
        expected[rows, 0] = np.array(encode_ternary(b.state_raw), dtype=object).astype(np.int64)
        expected[rows, 1] = b.iterations
        expected[rows, 2] = b.converged.astype(np.int64)
        expected[rows, 3] = _mask_bits(b.repaint_mask)
        expected[rows, 4] = _mask_bits(b.white_mask)
    return expected


def expected_raw_for(params: VectorParams, inputs_raw: np.ndarray) -> np.ndarray:
    """Recompute the expected field values for given input field values (used by verify)."""
    if params.kind == "fuzzy":
        _, _, model = _fuzzy_model(params)
        return fuzzy_expected_raw(model, inputs_raw)
    from octofuzz.golden.hopfield_spec import load_hopfield_spec

    return hopfield_expected_raw(load_hopfield_spec(params.spec), inputs_raw)


def generate(params: VectorParams) -> VectorSet:
    """The set for ``params`` (dispatch on ``params.kind``)."""
    if params.kind == "fuzzy":
        return fuzzy_vector_set(params)
    if params.kind == "hopfield":
        return hopfield_vector_set(params)
    raise UserError(f"vector set kind {params.kind!r}: must be 'fuzzy' or 'hopfield'")
