# SPDX-License-Identifier: MIT
"""octofuzz.sim.waves through ``octofuzz cosim``: a planted mismatch (``--plant-lsb``) leaves a VCD
whose window contains the failing output transfer, and a CSV with golden/'s values beside the RTL's;
``--waves`` traces a whole short run."""

from __future__ import annotations

import csv
import re

import pytest
from hw_fixtures import constants_for, write_tiny

from octofuzz import cli
from octofuzz.sim.vcd_signals import read_vcd as vcd_values
from octofuzz.sim.vcd_signals import value_at


@pytest.mark.sim
@pytest.mark.xdist_group("waves")
def test_planted_mismatch_leaves_a_vcd_with_the_failing_cycle(tmp_path, capsys):
    spec, config = write_tiny(tmp_path / "in", arch="wavg")
    c = constants_for(spec, config)
    out = tmp_path / "waves"
    argv = [
        "cosim",
        "--spec",
        str(spec),
        "--fixed",
        str(config),
        "--count",
        "40",
        "--plant-lsb",
        "--waves-out",
        str(out),
    ]
    assert cli.main(argv) == 1
    text = capsys.readouterr().out
    first = int(re.search(r"^  #(\d+):", text, re.M).group(1))
    vcd_path = re.search(r"^waves +(\S+\.vcd) ", text, re.M).group(1)
    csv_path = re.search(r"^golden +(\S+\.csv)$", text, re.M).group(1)
    rows = list(csv.DictReader(open(csv_path)))
    bad = [r for r in rows if r["match"] == "0"]
    assert int(bad[0]["index"]) == first  # the window holds the run's first mismatch
    y = c.output_names[0]
    assert bad[0][f"{y}_rtl"] != bad[0][f"{y}_golden"]
    # the failing transfer is in the VCD: at its time o__valid and o__ready are high and
    # o__payload carries the RTL's word (output 0 in the low bits, sign-extended here)
    sig, unit_ps = vcd_values(vcd_path, {"clk", "o__valid", "o__ready", "o__payload"})
    t = round(float(bad[0]["time_ns"]) * 1000 / unit_ps)
    assert value_at(sig["o__valid"], t) == 1 and value_at(sig["o__ready"], t) == 1
    width = c.output_formats[0].width
    word = value_at(sig["o__payload"], t) & ((1 << width) - 1)
    if c.output_formats[0].signed and word >> (width - 1):
        word -= 1 << width
    assert word == int(bad[0][f"{y}_rtl"])
    assert t < max(time for time, _v in sig["clk"])  # inside the traced window


@pytest.mark.sim
@pytest.mark.xdist_group("waves")
def test_waves_option_traces_the_whole_short_run(tmp_path, capsys):
    spec, config = write_tiny(tmp_path / "in", arch="wavg")
    out = tmp_path / "waves"
    argv = [
        "cosim",
        "--spec",
        str(spec),
        "--fixed",
        str(config),
        "--count",
        "20",
        "--waves",
        "--waves-out",
        str(out),
    ]
    assert cli.main(argv) == 0
    text = capsys.readouterr().out
    m = re.search(r"^waves +(\S+\.vcd) \((\d+) vectors\), golden values: (\S+\.csv)$", text, re.M)
    rows = list(csv.DictReader(open(m.group(3))))
    assert len(rows) == int(m.group(2)) > 20 and all(r["match"] == "1" for r in rows)
    sig, _unit = vcd_values(m.group(1), {"o__valid"})
    assert sum(v for _t, v in sig["o__valid"]) >= 1
