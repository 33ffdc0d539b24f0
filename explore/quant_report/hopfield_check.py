# SPDX-License-Identifier: MIT
"""Hopfield network: integer (RTL) model against the float reference over every ternary input.

For each update mode, all 3**N vectors go through :func:`octofuzz.golden.hopfield.recall_batch_raw`
(integer, bit-accurate to the core) and one by one through
:func:`octofuzz.golden.hopfield.recall_float` (naive float64 loops). A vector agrees when the final
state, the iteration count, the converged flag and the repaint decision (positions and colours) are
all equal.
"""

from __future__ import annotations

from dataclasses import dataclass

from octofuzz.golden.errors import UserError
from octofuzz.golden.hopfield import (
    MODES,
    all_ternary_vectors,
    recall_batch_raw,
    recall_float,
    recognised_memory,
)
from octofuzz.golden.hopfield_spec import HopfieldSpec

__all__ = ["HopfieldDecision", "HopfieldAgreement", "MAX_EXHAUSTIVE_NEURONS", "check_hopfield"]

#: 3**12 = 531,441 vectors per mode is the most the naive float loop is asked to run.
MAX_EXHAUSTIVE_NEURONS = 12


@dataclass(frozen=True)
class HopfieldDecision:
    """One input vector's recall by the integer model (and whether the float one agrees)."""

    vector: tuple[int, ...]
    state: tuple[int, ...]
    iterations: int
    converged: bool
    repaint: tuple[tuple[int, str], ...]
    memory: int | None
    agrees: bool


@dataclass(frozen=True)
class HopfieldAgreement:
    spec_name: str
    neurons: int
    mode: str
    vectors: int
    agree: int
    decisions: tuple[HopfieldDecision, ...]  # every vector (kept for small networks only)
    first_mismatch: HopfieldDecision | None

    @property
    def all_agree(self) -> bool:
        return self.agree == self.vectors


def check_hopfield(
    spec: HopfieldSpec, *, keep_decisions_up_to: int = 81
) -> list[HopfieldAgreement]:
    """One :class:`HopfieldAgreement` per mode over all 3**N ternary vectors."""
    if spec.neurons > MAX_EXHAUSTIVE_NEURONS:
        raise UserError(
            f"{spec.source or spec.name}: neurons: {spec.neurons}; the exhaustive integer-vs-"
            f"float check covers at most {MAX_EXHAUSTIVE_NEURONS} (3**N vectors)"
        )
    vectors = all_ternary_vectors(spec.neurons)
    results = []
    for mode in MODES:
        batch = recall_batch_raw(spec, vectors, mode=mode)
        decisions, agree, first = [], 0, None
        for k, row in enumerate(vectors):
            vec = tuple(int(v) for v in row)
            state = tuple(int(v) for v in batch.state_raw[k])
            conv = bool(batch.converged[k])
            repaint = tuple(
                (i, "white" if batch.white_mask[k, i] else "black")
                for i in range(spec.neurons)
                if batch.repaint_mask[k, i]
            )
            ref = recall_float(spec, vec, mode=mode)
            ok = (
                ref.state == state
                and ref.iterations == int(batch.iterations[k])
                and ref.converged == conv
                and tuple(ref.repaint) == repaint
            )
            agree += ok
            d = HopfieldDecision(
                vec,
                state,
                int(batch.iterations[k]),
                conv,
                repaint,
                recognised_memory(spec, state),
                ok,
            )
            if not ok and first is None:
                first = d
            if len(vectors) <= keep_decisions_up_to:
                decisions.append(d)
        results.append(
            HopfieldAgreement(
                spec.name, spec.neurons, mode, len(vectors), agree, tuple(decisions), first
            )
        )
    return results
