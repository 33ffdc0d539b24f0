# SPDX-License-Identifier: MIT
"""Bad input to ``rtl --mexhat`` / ``synth --mexhat`` (the frame size of the video core)."""

from __future__ import annotations

import pytest
from bad_input import assert_refused

CORES = ["--spec", "paper", "--fixed", "paper-q"]


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        pytest.param(["rtl", *CORES, "--mexhat", "640"], "--mexhat 640", id="rtl-mexhat-no-x"),
        pytest.param(["rtl", *CORES, "--mexhat", "axb"], "--mexhat axb", id="rtl-mexhat-text"),
        pytest.param(
            ["rtl", *CORES, "--mexhat", "4000x100"], "--mexhat 4000x100", id="rtl-mexhat-wide"
        ),
        pytest.param(["rtl", *CORES, "--mexhat", "1x100"], "--mexhat 1x100", id="rtl-mexhat-1"),
        pytest.param(["rtl", *CORES, "--mexhat", "64x0"], "--mexhat 64x0", id="rtl-mexhat-no-rows"),
        pytest.param(
            ["synth", *CORES, "--mexhat", "64x48x2"], "--mexhat 64x48x2", id="synth-mexhat-3d"
        ),
        pytest.param(
            ["rtl", *CORES, "--mexhat", "64x48", "--mexhat", "64x48"],
            "--mexhat 64x48",
            id="rtl-mexhat-twice",
        ),
    ],
)
def test_mexhat_size_refused(tmp_path, capsys, argv, field):
    (tmp_path / "keep.txt").write_text("mine")  # beside a new --out: nothing may appear
    out = tmp_path / "out"
    assert_refused([*argv, "--out", str(out)], field=field, capsys=capsys, keep=[tmp_path])
