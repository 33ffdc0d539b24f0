# SPDX-License-Identifier: MIT
"""The rule front end beyond plain min-AND (docs/fixed-point.md steps 3b-3e) in hardware:
NOT, prod AND, OR (max / probor) and rule weights, left to right over a rule's terms.

:func:`combine_terms` builds one rule's ``m_r`` (membership format) in a
:class:`octofuzz.hw.pipeline.Pipeline`: every product of two degrees (prod AND, the product
inside probor, the weight) is one ``a * b`` registered twice (MREG + PREG, so that it maps to
one DSP48E1), its rounding and the probor add/subtract follow combinationally; min / max
take no stage. The connective and the weight may be constants (wavg: one rule per
instance) or values chosen per clock (the folded centroid front end: a rule per step); the
number of stages comes from :func:`octofuzz.hw.plans.combine_stages` alone.
"""

from __future__ import annotations

from amaranth.hdl import Const, Mux, Value

from octofuzz.hw.pipeline import Pipeline, Staged

__all__ = ["negate", "combine_terms"]


def _round(v: Value, shift: int, mode: str) -> Value:
    """Non-negative ``v / 2**shift`` rounded (the same three modes as step 4)."""
    q = v >> shift
    rem = v[:shift]
    half = 1 << (shift - 1)
    if mode == "truncate":
        return q
    if mode == "half-up":
        return q + (rem >= half)
    return q + ((rem > half) | ((rem == half) & q[0]))


def negate(c, v: Value) -> Value:
    """Step 3c: ``ONE_F - mu`` (exact, ``uQ1.F``)."""
    width = c.membership_format.width
    return (Const(c.one_membership, width) - Value.cast(v))[:width]


def _min(a, b):
    return Mux(a < b, a, b)


def _max(a, b):
    return Mux(a > b, a, b)


def _product(p: Pipeline, c, a: Staged, b: Staged, mode: str, name: str) -> Staged:
    """``round(a * b / 2**F)`` (``uQ1.F``): the multiply registered twice, then rounded."""
    width = c.membership_format.width
    prod = p.comb(lambda x, y: x * y, a, b, name=f"{name}_m")
    prod = p.stage(p.stage(prod))  # MREG + PREG
    f_bits = c.membership_format.frac_bits
    return p.comb(lambda v: _round(v, f_bits, mode)[:width], prod, name=f"{name}_r")


def combine_terms(
    p: Pipeline, c, terms: list[Staged], *, uses_and: bool, uses_or: bool, is_or, weight, name: str
) -> Staged:
    """Steps 3a/3b/3d/3d'/3e over ``terms`` (membership words, left to right; a don't-care
    fed as its connective's identity). ``is_or``: Python bool or a 1-bit Staged (per clock);
    ``uses_and`` / ``uses_or`` say which connectives can occur. ``weight``: ``None`` (no
    step 3e) or the weight word (int constant or Staged, ``uQ1.F``)."""
    width = c.membership_format.width
    mode = c.rounding.and_prod
    acc = terms[0]
    for k, t in enumerate(terms[1:], start=1):
        tag = f"{name}_{k}"
        results = []
        if (uses_and and c.and_method == "prod") or (uses_or and c.or_method == "probor"):
            prod = _product(p, c, acc, t, mode, tag)
        if uses_and:
            if c.and_method == "prod":
                conj = prod
            else:
                conj = p.comb(_min, acc, t, name=f"{tag}_and")
            results.append(conj)
        if uses_or:
            if c.or_method == "probor":
                disj = p.comb(lambda a, b, r: (a + b - r)[:width], acc, t, prod, name=f"{tag}_or")
            else:
                disj = p.comb(_max, acc, t, name=f"{tag}_or")
            results.append(disj)
        if len(results) == 1:
            acc = results[0]
        else:
            sel = is_or
            if not isinstance(sel, Staged):  # a constant needs no delay registers
                sel = Staged(Const(int(is_or), 1), results[0].stage, "or")
            acc = p.comb(lambda s, a, o: Mux(s, o, a), sel, results[0], results[1], name=tag)
    if weight is not None:
        w = weight
        if not isinstance(w, Staged):  # a constant needs no delay registers
            w = Staged(Const(int(weight), width), acc.stage, "wt")
        acc = _product(p, c, acc, w, c.rounding.weight, f"{name}_w")
    return acc
