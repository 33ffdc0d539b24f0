# SPDX-License-Identifier: MIT
"""sim.waves through ``octofuzz cosim``: a planted mismatch (``--plant-lsb``) leaves a VCD whose
window contains the failing output transfer, and a CSV with golden/'s values beside the RTL's;
``--waves`` traces a whole short run."""

from __future__ import annotations

import csv
import re

import pytest
from hw_fixtures import constants_for, write_tiny

from octofuzz import cli


def vcd_values(path, names: set[str]) -> tuple[dict[str, list[tuple[int, int]]], int]:
    """{signal name: [(time, value), ...]} of the signals ``names`` (first declaration), and
    the time unit in ps. By hand (a few lines): pyvcd 0.4, amaranth's pin, refuses Verilator's
    ``$scope module $rootio`` and pyvcd 0.5 cannot be installed beside amaranth 0.5."""
    text = open(path).read()
    header, _, body = text.partition("$enddefinitions")
    m = re.search(r"\$timescale\s+(\d+)\s*(s|ms|us|ns|ps)\s+\$end", header)
    unit = (
        int(m.group(1)) * {"s": 10**12, "ms": 10**9, "us": 10**6, "ns": 1000, "ps": 1}[m.group(2)]
    )
    ids = {}
    for code, ref in re.findall(r"\$var\s+\S+\s+\d+\s+(\S+)\s+(\S+)", header):
        if ref in names:
            ids.setdefault(code, ref)
    out: dict[str, list[tuple[int, int]]] = {n: [] for n in ids.values()}
    now = 0
    tokens = iter(body.split()[1:])  # after "$enddefinitions": "$end", then the changes
    for tok in tokens:
        if tok.startswith("#"):
            now = int(tok[1:])
        elif tok[0] in "bB":  # vector: b<bits> <id>
            code = next(tokens)
            if code in ids:
                out[ids[code]].append((now, int(tok[1:].replace("x", "0").replace("z", "0"), 2)))
        elif tok[0] in "01xz" and tok[1:] in ids:  # scalar: <bit><id>
            out[ids[tok[1:]]].append((now, int(tok[0] == "1")))
    return out, unit


def value_at(changes: list[tuple[int, int]], t: int) -> int:
    v = None
    for time, value in changes:
        if time > t:
            break
        v = value
    return v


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
