# SPDX-License-Identifier: MIT
"""octofuzz.hw.mexhat: parameters, ports and the plan (the RTL itself is checked in
test_mexhat_cosim)."""

from __future__ import annotations

import pytest
from amaranth.lib import wiring

from octofuzz.golden.mexhat_fixed import mexhat_constants
from octofuzz.hw.build import parse_frame_size
from octofuzz.hw.mexhat import MexhatCore, render_axis_video_top

C = mexhat_constants()


@pytest.mark.parametrize(
    ("width", "height", "message"),
    [
        (1, 10, r"width 1: must lie in \[2, 3840\]"),
        (3841, 10, r"width 3841: must lie in \[2, 3840\]"),
        (64, 0, r"height 0: must lie in \[1, 4096\]"),
    ],
)
def test_frame_size_refused(width, height, message):
    with pytest.raises(ValueError, match=message):
        MexhatCore(constants=C, width=width, height=height)


def test_ports_follow_the_constants():
    core = MexhatCore(constants=C, width=640, height=360)
    members = dict(core.signature.members)
    assert set(members) == {"i", "o", "sync_error"}
    assert members["i"].flow == wiring.In and members["o"].flow == wiring.Out
    assert core.input_layout.size == 8 + 2
    assert core.output_layout.size == C.magnitude_bits + 2 == 16
    assert core.slots_per_frame == (640 + 24) * (360 + 24)
    # sigma 6: 25 vertical taps + bias (5 levels), 50 horizontal products + bias (6 levels);
    # S0, S1, window, pairs, 2 product registers; shift register, pairs, 2 product
    # registers; 2 square registers, 2 levels, 14 roots, out
    assert (core.vertical_levels, core.horizontal_levels) == (5, 6)
    assert core.latency == (5 + 1) + 5 + (3 + 1) + 6 + 2 + 2 + 14 + 1


def test_video_top_maps_the_axi_names():
    core = MexhatCore(constants=C, width=64, height=48)
    text = render_axis_video_top(core, top="t", inner="u")
    for port in (
        "s_axis_video_tdata",
        "s_axis_video_tuser",
        "s_axis_video_tlast",
        "m_axis_video_tdata",
        "m_axis_video_tready",
    ):
        assert port in text
    assert "output wire [15:0] m_axis_video_tdata" in text
    assert "{2'd0, o_payload[13:0]}" in text


def test_parse_frame_size():
    assert parse_frame_size("640x360") == (640, 360)
    assert parse_frame_size("3840X2160") == (3840, 2160)
