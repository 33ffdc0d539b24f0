# SPDX-License-Identifier: MIT
"""cocotb benches of the Mexican-hat video core (AXI4-Stream video top) against golden/.

Environment (set by :func:`octofuzz.vision.mexhat_cosim.run_mexhat_cosim`):

- ``OCTOFUZZ_MEXHAT_FRAMES``: ``.npy`` file, u8 frames (count, height, width);
- ``OCTOFUZZ_MEXHAT_SIGMAS``: the scales the RTL was built with, e.g. ``1.5,3,6``;
- ``OCTOFUZZ_MEXHAT_PAUSE``: probability of an idle input cycle and of a stalled output
  cycle (default 0.2; 0 = full rate, for the long runs);
- ``OCTOFUZZ_MEXHAT_REPORT``: optional JSON file the frame test writes its counts to;
- ``OCTOFUZZ_TB_SEED`` (default 1).

Frames go back to back through cocotbext-axi ``AxiStreamSource`` (one AXI4-Stream packet
per line: ``tlast`` on its last pixel, ``tuser`` on the first pixel of a frame) and come
back through ``AxiStreamSink``; every output pixel, ``tuser`` and line length is compared
with :func:`octofuzz.golden.mexhat_fixed.mexhat_fixed_raw`.
"""

from __future__ import annotations

import json
import os
import random
import time

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles
from cocotb.utils import get_sim_time
from cocotbext.axi import AxiStreamBus, AxiStreamFrame, AxiStreamSink, AxiStreamSource

from octofuzz.golden.mexhat_fixed import mexhat_constants, mexhat_fixed_raw

FRAMES = os.environ.get("OCTOFUZZ_MEXHAT_FRAMES", "")
SIGMAS = tuple(float(s) for s in os.environ.get("OCTOFUZZ_MEXHAT_SIGMAS", "1.5,3,6").split(","))
PAUSE = float(os.environ.get("OCTOFUZZ_MEXHAT_PAUSE", "0.2"))
REPORT = os.environ.get("OCTOFUZZ_MEXHAT_REPORT", "")
SEED = int(os.environ.get("OCTOFUZZ_TB_SEED", "1"))
CLOCK_NS = 10


def _pauses(probability: float, rng: random.Random):
    while True:
        yield rng.random() < probability


class MexhatTB:
    """Clock, reset, AXI4-Stream video source and sink of the core's top."""

    def __init__(self, dut):
        self.dut = dut
        cocotb.start_soon(Clock(dut.aclk, CLOCK_NS, unit="ns").start())
        self.source = AxiStreamSource(
            AxiStreamBus.from_prefix(dut, "s_axis_video"), dut.aclk, dut.aresetn, False
        )
        self.sink = AxiStreamSink(
            AxiStreamBus.from_prefix(dut, "m_axis_video"),
            dut.aclk,
            dut.aresetn,
            False,
            byte_lanes=1,
        )
        self.source.log.setLevel("WARNING")
        self.sink.log.setLevel("WARNING")

    async def reset(self):
        self.dut.aresetn.value = 0
        await ClockCycles(self.dut.aclk, 4)
        self.dut.aresetn.value = 1
        await ClockCycles(self.dut.aclk, 2)

    def pause(self, probability: float, seed: int):
        if probability > 0:
            self.source.set_pause_generator(_pauses(probability, random.Random(seed)))
            self.sink.set_pause_generator(_pauses(probability, random.Random(seed + 1)))
        else:
            self.source.clear_pause_generator()
            self.sink.clear_pause_generator()

    async def send_frame(self, frame: np.ndarray):
        for y, line in enumerate(frame):
            user = [0] * len(line)
            if y == 0:
                user[0] = 1
            await self.source.send(AxiStreamFrame(bytes(line.astype(np.uint8)), tuser=user))


def _users(received, width: int) -> list[int]:
    if isinstance(received.tuser, list):
        return [int(u) for u in received.tuser]
    return [int(received.tuser or 0)] * width


@cocotb.test()
async def whole_frames_match_golden(dut):
    """Every pixel of every frame equals the integer model (and tuser/tlast are in place)."""
    frames = np.load(FRAMES)
    count, height, width = frames.shape
    constants = mexhat_constants(SIGMAS)
    tb = MexhatTB(dut)
    tb.pause(PAUSE, SEED)
    await tb.reset()
    t0 = time.monotonic()
    ns0 = get_sim_time("ns")
    sender = cocotb.start_soon(_send_all(tb, frames))
    mismatches = 0
    first = None
    for f in range(count):
        expected = mexhat_fixed_raw(frames[f].astype(np.int64), constants)
        for y in range(height):
            got = await tb.sink.recv()
            data = [int(v) for v in got.tdata]
            users = _users(got, width)
            want_users = [1 if (y == 0 and x == 0) else 0 for x in range(width)]
            if len(data) != width:
                raise AssertionError(f"frame {f} line {y}: {len(data)} pixels, expected {width}")
            bad = [x for x in range(width) if data[x] != expected[y, x]]
            if users != want_users:
                bad.append(-1)
            mismatches += len(bad)
            if bad and first is None:
                x = bad[0]
                first = (
                    f"frame {f} line {y} x {x}: got {data[x] if x >= 0 else users}, "
                    f"expected {int(expected[y, x]) if x >= 0 else want_users}"
                )
    await sender
    seconds = time.monotonic() - t0
    assert int(dut.sync_error.value) == 0, "sync_error raised on a well-formed stream"
    if REPORT:
        with open(REPORT, "w") as fh:
            json.dump(
                {
                    "frames": count,
                    "width": width,
                    "height": height,
                    "pixels": count * width * height,
                    "mismatches": mismatches,
                    "cycles": round((get_sim_time("ns") - ns0) / CLOCK_NS),
                    "seconds": round(seconds, 2),
                    "pause": PAUSE,
                },
                fh,
            )
    assert mismatches == 0, f"{mismatches} mismatches; first: {first}"


async def _send_all(tb: MexhatTB, frames: np.ndarray):
    for frame in frames:
        await tb.send_frame(frame)


@cocotb.test()
async def misplaced_tlast_raises_sync_error(dut):
    """A line one pixel short (tlast early) sets the sticky sync_error flag."""
    frames = np.load(FRAMES)
    _, _height, width = frames.shape
    tb = MexhatTB(dut)
    tb.pause(0.0, SEED)
    await tb.reset()
    assert int(dut.sync_error.value) == 0
    short = bytes(frames[0, 0, : width - 1].astype(np.uint8))
    await tb.source.send(AxiStreamFrame(short, tuser=[1] + [0] * (width - 2)))
    await tb.source.wait()
    await ClockCycles(dut.aclk, 4)
    assert int(dut.sync_error.value) == 1, "sync_error stayed low after a short line"
