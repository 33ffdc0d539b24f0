# SPDX-License-Identifier: MIT
"""Value changes of a few named signals of a VCD file (Verilator's ``--trace`` output).

Written by hand (a few lines) because pyvcd 0.4, the version amaranth 0.5 pins, refuses
Verilator's ``$scope module $rootio`` and pyvcd 0.5 cannot be installed beside amaranth 0.5.
"""

from __future__ import annotations

import re
from pathlib import Path

__all__ = ["read_vcd", "value_at"]

_UNITS_PS = {"s": 10**12, "ms": 10**9, "us": 10**6, "ns": 1000, "ps": 1}


def read_vcd(path, names: set[str]) -> tuple[dict[str, list[tuple[int, int]]], int]:
    """``({name: [(time, value), ...]}, time unit in ps)`` for the signals ``names`` (the
    first declaration of each name: the top level); x and z read as 0."""
    header, _, body = Path(path).read_text().partition("$enddefinitions")
    m = re.search(r"\$timescale\s+(\d+)\s*(s|ms|us|ns|ps)\s+\$end", header)
    unit = int(m.group(1)) * _UNITS_PS[m.group(2)]
    ids: dict[str, str] = {}
    taken = set()
    for code, ref in re.findall(r"\$var\s+\S+\s+\d+\s+(\S+)\s+(\S+)", header):
        if ref in names and ref not in taken:
            ids[code] = ref
            taken.add(ref)
    out: dict[str, list[tuple[int, int]]] = {n: [] for n in ids.values()}
    now = 0
    tokens = iter(body.split()[1:])  # after "$enddefinitions": "$end", then the changes
    for tok in tokens:
        if tok.startswith("#"):
            now = int(tok[1:])
        elif tok[0] in "bB":  # vector: b<bits> <id>
            code = next(tokens)
            if code in ids:
                bits = tok[1:].replace("x", "0").replace("z", "0")
                out[ids[code]].append((now, int(bits, 2)))
        elif tok[0] in "01xz" and tok[1:] in ids:  # scalar: <bit><id>
            out[ids[tok[1:]]].append((now, int(tok[0] == "1")))
    return out, unit


def value_at(changes: list[tuple[int, int]], t: int) -> int | None:
    """The value at time ``t`` (the last change at or before it)."""
    v = None
    for time, value in changes:
        if time > t:
            break
        v = value
    return v
