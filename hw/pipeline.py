# SPDX-License-Identifier: MIT
"""Stage bookkeeping for stall-able pipelines: values tagged with the stage they are valid in.

A :class:`Pipeline` owns one enable (``en``: the whole pipeline advances when it is high, and
holds every register otherwise) and creates the registers between stages. A
:class:`Staged` value remembers its stage; :meth:`Pipeline.at` delays it to a later stage
with a chain of registers, so operands of one operation are always aligned. Data registers
are ``reset_less`` (no reset network on the datapath, packable into DSP48/BRAM registers);
only the valid bits that the cores keep beside the data are reset.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from amaranth.hdl import Module, Shape, Signal, Value, unsigned

__all__ = ["Staged", "Pipeline", "width_for"]


@dataclass(eq=False)
class Staged:
    """``value`` is valid in pipeline stage ``stage`` (0 = the core's input ports)."""

    value: Value
    stage: int
    name: str = "v"
    _delayed: dict[int, Value] = field(default_factory=dict, repr=False)


class Pipeline:
    """Creates registers clocked in ``sync`` and enabled by ``en``."""

    def __init__(self, m: Module, en: Value, *, prefix: str = "p"):
        self.m = m
        self.en = en
        self.prefix = prefix

    def reg(self, value, *, name: str, shape: Shape | None = None, reset: bool = False) -> Signal:
        """A register loaded with ``value`` when ``en`` is high (no reset unless ``reset``).

        Call it (and :meth:`at`) outside any ``m.If``: the register is created in the
        current control context and would otherwise only advance under that condition.
        """
        value = Value.cast(value)
        sig = Signal(shape if shape is not None else value.shape(), name=name, reset_less=not reset)
        with self.m.If(self.en):
            self.m.d.sync += sig.eq(value)
        return sig

    def stage(self, x: Staged, *, name: str | None = None, shape=None) -> Staged:
        """Register ``x`` once: the result is valid one stage later."""
        name = name or x.name
        return Staged(
            self.reg(x.value, name=f"{name}_s{x.stage + 1}", shape=shape), x.stage + 1, name
        )

    def at(self, x: Staged, stage: int) -> Value:
        """``x`` delayed to ``stage`` (>= its own stage) through enabled registers."""
        if stage < x.stage:
            raise ValueError(f"{x.name} is valid in stage {x.stage}, cannot use it in {stage}")
        if stage == x.stage:
            return x.value
        if stage not in x._delayed:
            prev = self.at(x, stage - 1)
            x._delayed[stage] = self.reg(prev, name=f"{x.name}_d{stage}")
        return x._delayed[stage]

    def align(self, xs: list[Staged]) -> tuple[int, list[Value]]:
        """All of ``xs`` at the latest of their stages."""
        stage = max(x.stage for x in xs)
        return stage, [self.at(x, stage) for x in xs]

    def comb(self, fn, *xs: Staged, name: str) -> Staged:
        """``fn(*values)`` computed combinationally in the latest stage of ``xs``."""
        stage, values = self.align(list(xs))
        return Staged(Value.cast(fn(*values)), stage, name)

    def tree(
        self,
        xs: list[Staged],
        op,
        *,
        name: str,
        levels_per_stage: int = 2,
        shape: Shape | None = None,
    ) -> Staged:
        """Reduce ``xs`` with the binary ``op`` as a balanced tree, registered every
        ``levels_per_stage`` levels; the result is registered (cast to ``shape`` if given)."""
        if not xs:
            raise ValueError(f"{name}: empty reduction")
        stage, level = self.align(xs)
        depth = 0
        while len(level) > 1:
            nxt = [op(level[i], level[i + 1]) for i in range(0, len(level) - 1, 2)]
            if len(level) % 2:
                nxt.append(level[-1])
            level = [Value.cast(v) for v in nxt]
            depth += 1
            if depth % levels_per_stage == 0 and len(level) > 1:
                level = [self.reg(v, name=f"{name}_t{depth}_{i}") for i, v in enumerate(level)]
                stage += 1
        out = self.reg(
            level[0], name=f"{name}_s{stage + 1}", shape=shape if shape is not None else None
        )
        return Staged(out, stage + 1, name)


def width_for(max_value: int) -> Shape:
    """Unsigned shape that holds ``0..max_value``."""
    return unsigned(max(1, int(max_value).bit_length()))
