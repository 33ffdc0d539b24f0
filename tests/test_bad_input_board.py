# SPDX-License-Identifier: MIT
"""Bad input of the board-side options: ``octofuzz cosim --waves`` (a full VCD is for a short
run) and ``--waves-out`` (a folder that cannot be written)."""

from __future__ import annotations

import pytest
from bad_input import assert_refused

SPEC_FIXED = ["--spec", "paper", "--fixed", "paper-q8-wavg"]


@pytest.mark.parametrize(
    "argv, field",
    [
        pytest.param(
            ["cosim", *SPEC_FIXED, "--waves", "--exhaustive"],
            "--waves",
            id="cosim-waves-exhaustive",
        ),
        pytest.param(
            ["cosim", *SPEC_FIXED, "--waves", "--count", "20001"], "--waves", id="cosim-waves-long"
        ),
        pytest.param(["cosim", *SPEC_FIXED, "--waves"], "--waves", id="cosim-waves-default-count"),
        pytest.param(
            ["cosim", *SPEC_FIXED, "--waves-out", "{f}"], "--waves-out", id="cosim-waves-out-file"
        ),
    ],
)
def test_refused(argv, field, tmp_path, capsys):
    f = tmp_path / "a-file"
    f.write_text("x\n")
    argv = [a.replace("{f}", str(f)) for a in argv]
    assert_refused(argv, field=field, capsys=capsys, keep=[tmp_path])
