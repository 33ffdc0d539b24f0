# SPDX-License-Identifier: MIT
"""Drive a fuzzy core's stream ports in the Amaranth simulator (quick unit checks).

The exhaustive RTL-vs-golden proof runs the emitted SystemVerilog in Verilator (sim/);
this is the fast in-Python check used by the hw unit tests: random idle cycles on the
input, random backpressure on the output, every accepted word collected in order.
"""

from __future__ import annotations

import random

import numpy as np
from amaranth.sim import Simulator

from octofuzz.golden.names import NO_RULE_FIRED, saturated_name

__all__ = ["run_stream"]


def run_stream(
    core,
    x_raw,
    *,
    seed: int = 0,
    idle: float = 0.2,
    stall: float = 0.2,
    max_cycles: int | None = None,
) -> dict:
    """Feed ``x_raw`` (int, ``(n, n_inputs)``) through ``core``; return the collected
    ``outputs_raw`` ``(n, n_outputs)``, ``input_saturated`` ``(n, n_inputs)``,
    ``no_rule_fired`` ``(n,)`` plus ``cycles`` and ``accept_cycle``/``output_cycle`` lists."""
    c = core.constants
    x_raw = np.asarray(x_raw, dtype=np.int64)
    n = x_raw.shape[0]
    rng = random.Random(seed)
    ins = [core.i.payload[name] for name in c.input_names]
    outs = [core.o.payload[name] for name in c.output_names]
    sats = [core.o.payload[saturated_name(name)] for name in c.input_names]
    got_out, got_sat, got_nrf, acc_cyc, out_cyc = [], [], [], [], []
    limit = max_cycles or (n * (getattr(core, "ii", 1) + 4) * 4 + 200 + 4 * core.latency)
    state = {"cycles": 0}

    async def bench(ctx):
        sent = 0
        cycle = 0
        valid = False
        while len(got_out) < n:
            if cycle > limit:
                raise TimeoutError(f"stream stuck after {cycle} cycles ({len(got_out)}/{n})")
            if not valid and sent < n and rng.random() >= idle:
                valid = True
                for port, v in zip(ins, x_raw[sent].tolist(), strict=True):
                    ctx.set(port, int(v))
            ctx.set(core.i.valid, valid)
            ready = rng.random() >= stall
            ctx.set(core.o.ready, ready)
            # sample the handshake before the edge
            i_ready = ctx.get(core.i.ready)
            o_valid = ctx.get(core.o.valid)
            if o_valid and ready:
                got_out.append([ctx.get(p) for p in outs])
                got_sat.append([ctx.get(p) for p in sats])
                got_nrf.append(ctx.get(core.o.payload[NO_RULE_FIRED]))
                out_cyc.append(cycle)
            accepted = valid and i_ready
            await ctx.tick()
            if accepted:
                acc_cyc.append(cycle)
                sent += 1
                valid = False
            cycle += 1
        state["cycles"] = cycle

    sim = Simulator(core)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    return {
        "outputs_raw": np.array(got_out, dtype=np.int64).reshape(n, len(outs)),
        "input_saturated": np.array(got_sat, dtype=bool).reshape(n, len(sats)),
        "no_rule_fired": np.array(got_nrf, dtype=bool),
        "cycles": state["cycles"],
        "accept_cycle": acc_cyc,
        "output_cycle": out_cyc,
    }
