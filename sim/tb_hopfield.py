# SPDX-License-Identifier: MIT
"""cocotb benches of :class:`octofuzz.hw.hopfield.HopfieldCore` against
:mod:`octofuzz.golden.hopfield`.

Environment (set by ``tests/test_hopfield_cosim.py``):

- ``OCTOFUZZ_HOPFIELD_SPEC``: spec path or built-in name (the one the RTL was built from);
- ``OCTOFUZZ_HOPFIELD_VECTORS``: ``all`` (every one of the 3^N ternary inputs) or
  ``random:COUNT`` (COUNT random ternary inputs);
- ``OCTOFUZZ_TB_SEED`` (default 1).

Every input is sent in both update modes (the mode is a runtime input bit, so one build
serves both), in a shuffled order with random idle cycles and random backpressure. The
expected output of each word is computed by the integer golden model
(:func:`octofuzz.golden.hopfield.recall_batch_raw`), bit for bit on every field and flag.
"""

from __future__ import annotations

import os
import random

import cocotb
import numpy as np
from cocotb.triggers import RisingEdge

from octofuzz.golden.hopfield import (
    MODES,
    all_ternary_vectors,
    decode_ternary_codes,
    encode_ternary,
    recall_batch_raw,
)
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.vectors.layout import hopfield_layouts
from octofuzz.sim.streams import StreamTB

SPEC = load_hopfield_spec(os.environ.get("OCTOFUZZ_HOPFIELD_SPEC", "hopfield-paper"))
VECTORS = os.environ.get("OCTOFUZZ_HOPFIELD_VECTORS", "all")
SEED = int(os.environ.get("OCTOFUZZ_TB_SEED", "1"))


#: the core's payloads, from their one definition (octofuzz.hw.hopfield builds its ports
#: from it too)
IN_LAYOUT, OUT_LAYOUT = hopfield_layouts(SPEC)


def _bits(mask_row) -> int:
    return sum(int(b) << i for i, b in enumerate(mask_row))


def expected_words(vectors_raw: np.ndarray, mode: str, invalid=None) -> list[dict[str, int]]:
    """Golden outputs, one dict of raw output fields per input row."""
    batch = recall_batch_raw(SPEC, vectors_raw, mode=mode)
    state = encode_ternary(batch.state_raw)
    invalid = np.zeros(len(vectors_raw), dtype=bool) if invalid is None else invalid
    return [
        {
            "state": int(state[r]),
            "iterations": int(batch.iterations[r]),
            "converged": int(batch.converged[r]),
            "repaint": _bits(batch.repaint_mask[r]),
            "white": _bits(batch.white_mask[r]),
            "input_invalid": int(invalid[r]),
        }
        for r in range(len(vectors_raw))
    ]


def _describe(expected, actual):
    exp, tag = expected
    if actual == exp:
        return None
    diff = {k: (exp[k], actual[k]) for k in exp if exp[k] != actual[k]}
    return f"input {tag}: field (expected, actual) {diff}"


def make_tb(dut, *, idle: float, backpressure: float, seed: int) -> StreamTB:
    return StreamTB(
        dut,
        idle=idle,
        backpressure=backpressure,
        seed=seed,
        decode=OUT_LAYOUT.unpack_word,
        describe=_describe,
    )


def stimulus(rng: random.Random) -> list[tuple[int, tuple[dict, str]]]:
    """(input word, (expected fields, description)) for every vector in both modes, shuffled."""
    if VECTORS == "all":
        vectors = all_ternary_vectors(SPEC.neurons)
    else:
        count = int(VECTORS.split(":")[1])
        nprng = np.random.default_rng(rng.randrange(1 << 30))
        vectors = nprng.integers(-1, 2, size=(count, SPEC.neurons))
    packed = encode_ternary(vectors)
    words = []
    for mode_bit, mode in enumerate(MODES):
        for r, exp in enumerate(expected_words(vectors, mode)):
            word = IN_LAYOUT.pack_word({"vector": int(packed[r]), "mode": mode_bit})
            words.append((word, (exp, f"{vectors[r].tolist()} {mode}")))
    rng.shuffle(words)
    return words


def cycles_budget(n_words: int) -> int:
    per_word = SPEC.max_iterations * SPEC.neurons + 4
    return n_words * per_word * 4 + 1000


@cocotb.test()
async def every_input_both_modes_with_idle_and_backpressure(dut):
    rng = random.Random(SEED)
    tb = make_tb(dut, idle=0.3, backpressure=0.4, seed=SEED + 1)
    await tb.reset()
    words = stimulus(rng)
    for word, expected in words:
        tb.send(word, expected)
    await tb.drain(timeout_cycles=cycles_budget(len(words)))
    tb.check()
    assert tb.scoreboard.matched == len(words)
    dut._log.info("%s: %d words matched bit for bit", SPEC.name, tb.scoreboard.matched)


@cocotb.test()
async def reset_mid_stream(dut):
    rng = random.Random(SEED + 10)
    tb = make_tb(dut, idle=0.2, backpressure=0.5, seed=SEED + 11)
    await tb.reset()
    words = stimulus(rng)[:200]
    for word, expected in words:
        tb.send(word, expected)
    while tb.driver.accepted < len(words) // 3:
        await RisingEdge(tb.clock)
    # let a recall get under way (not idle) before pulling reset
    for _ in range(rng.randrange(1, 4)):
        await RisingEdge(tb.clock)
    await tb.reset(cycles=2)
    before = tb.scoreboard.compared
    again = words[:100]
    for word, expected in again:
        tb.send(word, expected)
    await tb.drain(timeout_cycles=cycles_budget(len(again)))
    tb.check()
    assert tb.scoreboard.compared - before == len(again)


@cocotb.test()
async def invalid_codes_read_as_zero_and_flagged(dut):
    rng = random.Random(SEED + 20)
    tb = make_tb(dut, idle=0.1, backpressure=0.3, seed=SEED + 21)
    await tb.reset()
    n = SPEC.neurons
    # even rows: valid codes only; odd rows: any 2-bit code (10 = invalid) in any slot
    codes = [
        [
            rng.choice((0b00, 0b01, 0b11) if r % 2 == 0 else (0b00, 0b01, 0b10, 0b11))
            for _ in range(n)
        ]
        for r in range(100)
    ]
    packed = [sum(c << (2 * i) for i, c in enumerate(row)) for row in codes]
    values, invalid = decode_ternary_codes(packed, n)
    for mode_bit, mode in enumerate(MODES):
        for r, exp in enumerate(expected_words(values, mode, invalid)):
            word = IN_LAYOUT.pack_word({"vector": packed[r], "mode": mode_bit})
            tb.send(word, (exp, f"code {packed[r]:#x} {mode}"))
    await tb.drain(timeout_cycles=cycles_budget(200))
    tb.check()
    assert tb.scoreboard.matched == 200
    assert invalid.any() and not invalid.all()
