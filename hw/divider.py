# SPDX-License-Identifier: MIT
"""Unsigned restoring dividers with the rounding of docs/fixed-point.md ("The division").

Both compute, for ``d > 0`` and ``n < d * 2**q_bits`` (the cores guarantee it: the quotient
is a weighted mean of constants below ``2**q_bits``), ``q0 = n // d``, ``rem = n - q0*d``
and then ``truncate``: ``q0``; ``half-up``: ``q0 + (2*rem >= d)``; ``half-even``:
``q0 + (2*rem > d or (2*rem == d and q0 odd))``. The result has ``q_bits + 1`` bits.
``d == 0`` gives an unspecified quotient (the cores replace it by the midpoint).

* :func:`divide_pipelined` / :class:`PipelinedDivider`: non-restoring, one quotient bit per
  stage, one division accepted per clock, latency ``q_bits + 3``. Each stage adds or
  subtracts on ``d_bits + 2`` bits only (the partial remainder is within ``±2d`` there).
* :class:`RoundBitDivider`: a restoring recurrence one bit per clock (``q_bits + 1``
  cycles), the rounding increment from one more step of it; for the folded centroid core.
"""

from __future__ import annotations

from amaranth.hdl import Cat, Const, Module, Mux, Signal, Value, signed
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from octofuzz.hw.pipeline import Pipeline, Staged

__all__ = [
    "ROUNDINGS",
    "divide_pipelined",
    "round_increment",
    "PipelinedDivider",
    "RoundBitDivider",
]

ROUNDINGS = ("truncate", "half-up", "half-even")


def round_increment(q0: Value, rem: Value, d: Value, rounding: str) -> Value:
    """The rounding increment (0 or 1) decided from the remainder ``rem`` of ``q0``."""
    if rounding not in ROUNDINGS:
        raise ValueError(f"unknown rounding {rounding!r}")
    twice = Cat(Const(0, 1), rem)
    if rounding == "truncate":
        return Const(0, 1)
    if rounding == "half-up":
        return twice >= d
    return (twice > d) | ((twice == d) & q0[0])


def divide_pipelined(
    p: Pipeline, n: Staged, d: Staged, *, q_bits: int, d_bits: int, rounding: str, name: str
) -> Staged:
    """``round(n / d)`` in ``q_bits + 3`` stages of ``p`` (``n``, ``d`` unsigned).

    Non-restoring recurrence: one add-or-subtract of ``d_bits + 2`` bits per quotient bit
    (a single carry chain, the operation chosen by the sign of the partial remainder), then
    one stage that corrects a negative remainder and two that round (decision, increment).
    """
    stage, (nv, dv) = p.align([n, d])
    nv = Value.cast(nv)
    if len(nv) < q_bits + d_bits:
        nv = Cat(nv, Const(0, q_bits + d_bits - len(nv)))
    dv = Value.cast(dv)[:d_bits]
    w = d_bits + 2
    lo = nv[: q_bits - 1]
    # partial remainder >> j, signed, in [-2d, 2d): starts as n >> (q_bits - 1)
    hi = Cat(nv[q_bits - 1 : q_bits + d_bits], Const(0, 1)).as_signed()
    digits = Const(0, 0)
    for j in reversed(range(q_bits)):
        neg = hi[-1]
        b = Mux(neg, Cat(dv, Const(0, 2)), ~Cat(dv, Const(0, 2)))
        # hi + b + cin with cin = ~neg, as ONE adder: ({hi, 1} + {b, cin}) >> 1
        res = (Cat(Const(1, 1), hi) + Cat(~neg, b))[1 : w + 1]
        if j < q_bits - 1:  # the first digit is always +1 (n >= 0): not needed
            digits = p.reg(Cat(~neg, digits), name=f"{name}_p{j}")
        if j > 0:
            hi_next = Cat(lo[j - 1], res[: w - 1]).as_signed()
            hi = p.reg(hi_next, name=f"{name}_r{j}", shape=signed(w))
            lo = p.reg(lo[: j - 1], name=f"{name}_lo{j}") if j > 1 else lo
        else:
            hi = p.reg(res[: w - 1].as_signed(), name=f"{name}_r{j}", shape=signed(w - 1))
        dv = p.reg(dv, name=f"{name}_d{j}")
        stage += 1
    negf = hi[-1]
    rem = p.reg(Mux(negf, hi + dv, hi)[:d_bits], name=f"{name}_rem", shape=d_bits)
    q0 = p.reg(Cat(~negf, digits), name=f"{name}_q0", shape=q_bits)
    dv = p.reg(dv, name=f"{name}_dfix")
    # rounding in two stages: the decision from the remainder, then the increment
    inc = p.reg(round_increment(q0, rem, dv, rounding), name=f"{name}_inc")
    q0 = p.reg(q0, name=f"{name}_q0d")
    out = p.reg(q0 + inc, name=f"{name}_quot")
    return Staged(out, stage + 3, name)


class PipelinedDivider(wiring.Component):
    """Pipelined divider: ``q`` = rounded ``n / d``, ``latency`` cycles after ``n``, ``d``
    are presented with ``en`` high (the pipeline holds while ``en`` is low).

    Ports: ``en`` In(1), ``n`` In(q_bits + d_bits), ``d`` In(d_bits), ``q`` Out(q_bits + 1).
    """

    def __init__(self, *, q_bits: int, d_bits: int, rounding: str):
        if rounding not in ROUNDINGS:
            raise ValueError(f"unknown rounding {rounding!r}")
        self.q_bits, self.d_bits, self.rounding = q_bits, d_bits, rounding
        self.latency = q_bits + 3
        super().__init__(
            {
                "en": In(1),
                "n": In(q_bits + d_bits),
                "d": In(d_bits),
                "q": Out(q_bits + 1),
            }
        )

    def elaborate(self, platform):
        m = Module()
        p = Pipeline(m, self.en)
        out = divide_pipelined(
            p,
            Staged(self.n, 0, "n"),
            Staged(self.d, 0, "d"),
            q_bits=self.q_bits,
            d_bits=self.d_bits,
            rounding=self.rounding,
            name="div",
        )
        m.d.comb += self.q.eq(out.value)
        return m


class RoundBitDivider(wiring.Component):
    """Restoring division, one quotient bit per clock (``q_bits + 1`` clocks in all); the
    rounding is one more step of the recurrence instead of a compare + increment: after
    ``q_bits`` bits the next step's bit is ``2 rem >= d`` (half-up's increment; half-even
    also needs ``2 rem == d``, i.e. a zero difference).
    Outputs the truncated quotient ``quo`` and the increment ``inc``; the core adds ``inc``
    in the same adder that applies the output's sign (``±(quo + inc)``).
    """

    def __init__(self, *, q_bits: int, d_bits: int, rounding: str):
        if rounding not in ROUNDINGS:
            raise ValueError(f"unknown rounding {rounding!r}")
        self.q_bits, self.d_bits, self.rounding = q_bits, d_bits, rounding
        self.cycles = q_bits + 1
        super().__init__(
            {
                "start": In(1),
                "n": In(q_bits + d_bits),
                "d": In(d_bits),
                "done": Out(1),
                "quo": Out(q_bits),
                "inc": Out(1),
            }
        )

    def elaborate(self, platform):
        m = Module()
        qb, db = self.q_bits, self.d_bits
        rem = Signal(db, reset_less=True)
        num = Signal(qb, reset_less=True)
        den = Signal(db, reset_less=True)
        count = Signal(range(qb + 2))
        wide = Cat(num[-1], rem)  # after q_bits steps num is 0: wide = 2 rem
        # one subtraction; its borrow is the comparison (one carry chain, not two)
        diff = Cat(wide, Const(0, 1)) - Cat(den, Const(0, 2))
        ge = ~diff[-1]
        if self.rounding == "truncate":
            inc = Const(0, 1)
        elif self.rounding == "half-up":
            inc = ge
        else:
            inc = ge & ((diff[: db + 1] != 0) | self.quo[0])
        with m.If(self.start & (count == 0)):
            m.d.sync += [
                rem.eq(self.n[qb : qb + db]),
                num.eq(self.n[:qb]),
                den.eq(self.d),
                self.quo.eq(0),
                count.eq(qb + 1),
                self.done.eq(0),
            ]
        with m.Elif(count > 1):
            m.d.sync += [
                rem.eq(Mux(ge, diff[:db], wide[:db])),
                num.eq(num << 1),
                self.quo.eq(Cat(ge, self.quo)),
                count.eq(count - 1),
            ]
        with m.Elif(count == 1):
            m.d.sync += [self.inc.eq(inc), self.done.eq(1), count.eq(0)]
        return m
