# SPDX-License-Identifier: MIT
"""WaveDrom diagram of the AXI4-Lite START-to-DONE sequence, from a real cosimulation trace.

``python -m octofuzz.sim.axil_wavedrom [CONFIG]`` (default ``paper-q8-wavg``) emits the AXI4-Lite
top as ``octofuzz rtl`` does, runs :mod:`octofuzz.sim.tb_axil_start` in a Verilator build with
``--trace``, and prints the WaveDrom JSON of the clocks from the START write to the read that sees
DONE, sampled at each rising edge of ``aclk`` (docs/hardware.md shows it).
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from octofuzz.sim.vcd_signals import read_vcd, value_at

__all__ = ["SIGNALS", "trace_start_to_done", "wavedrom"]

#: (VCD name, label, data?) of the rows of the diagram.
SIGNALS = (
    ("s_axi_awvalid", "AWVALID", False),
    ("s_axi_awaddr", "AWADDR", True),
    ("s_axi_wdata", "WDATA", True),
    ("s_axi_bvalid", "BVALID", False),
    ("s_axi_arvalid", "ARVALID", False),
    ("s_axi_araddr", "ARADDR", True),
    ("s_axi_rvalid", "RVALID", False),
    ("s_axi_rdata", "RDATA", True),
    ("irq", "irq", False),
)


def wavedrom(vcd: Path, *, ctrl: int, status: int, done: int) -> dict:
    """The WaveDrom dict of ``vcd``: from the clock whose AW channel carries the CTRL write to
    the clock whose read of STATUS returns DONE (both included, plus one clock either side).
    Data rows show their value only in the clocks where their channel is valid."""
    names = {"aclk", *(n for n, _l, _d in SIGNALS), "s_axi_wvalid"}
    sig, _unit = read_vcd(vcd, names)
    edges = [t for t, v in sig["aclk"] if v == 1]
    start = next(
        k
        for k, t in enumerate(edges)
        if value_at(sig["s_axi_awvalid"], t) and value_at(sig["s_axi_awaddr"], t) == ctrl
    )
    stop = next(
        k
        for k, t in enumerate(edges)
        if k > start and value_at(sig["s_axi_rvalid"], t) and value_at(sig["s_axi_rdata"], t) & done
    )
    # sample just before each edge: what the edge takes
    ticks = [t - 1 for t in edges[max(start - 1, 0) : stop + 2]]
    valid_of = {
        "s_axi_awaddr": "s_axi_awvalid",
        "s_axi_wdata": "s_axi_wvalid",
        "s_axi_araddr": "s_axi_arvalid",
        "s_axi_rdata": "s_axi_rvalid",
    }
    rows = [{"name": "aclk", "wave": "p" + "." * (len(ticks) - 1)}]
    for name, label, is_data in SIGNALS:
        wave, data, last = "", [], None
        for t in ticks:
            if is_data:
                shown = value_at(sig[valid_of[name]], t)
                value = f"0x{value_at(sig[name], t):03X}" if shown else None
                if value is None:
                    wave += "x" if last != "x" else "."
                    last = "x"
                elif value == last:
                    wave += "."
                else:
                    wave += "="
                    data.append(value)
                    last = value
            else:
                bit = str(value_at(sig[name], t))
                wave += "." if bit == last else bit
                last = bit
        row = {"name": label, "wave": wave}
        if data:
            row["data"] = data
        rows.append(row)
    return {
        "signal": rows,
        "head": {"text": f"START write (CTRL 0x{ctrl:03X}) to the STATUS read that sees DONE"},
        "config": {"hscale": 1},
    }


def trace_start_to_done(config: str = "paper-q8-wavg", work: Path | None = None) -> dict:
    """Run the traced bench on ``config``'s AXI4-Lite top; return the WaveDrom dict."""
    from octofuzz.golden.fixed import load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.hw.build import build_rtl
    from octofuzz.hw.ps_binding import fuzzy_core_register_map
    from octofuzz.sim.runner import run_cocotb

    work = Path(work or tempfile.mkdtemp(prefix="octofuzz-wavedrom-"))
    spec = load_spec("paper")
    rmap = fuzzy_core_register_map(spec, load_fixed_config(config, spec))
    rtl = build_rtl("paper", [config], [], work / "rtl")
    built = next(cb for cb in rtl.cores if cb.kind == "fuzzy")
    off = {r.name: r.offset for r in rmap.registers}
    ins = [r for r in rmap.registers if r.name.startswith("IN_")]
    cfg = work / "start.json"
    cfg.write_text(
        json.dumps(
            {
                "writes": [[r.offset, 0x10 * (k + 1)] for k, r in enumerate(ins)],
                "ctrl": off["CTRL"],
                "status": off["STATUS"],
                "start": 0b11,
                "done": 0b10,
            }
        )
    )
    results = run_cocotb(
        name=f"{built.name}-axil-waves",
        sources=[built.axil_regs, built.axil_top],
        toplevel=f"{built.name}_axil",
        test_module="octofuzz.sim.tb_axil_start",
        extra_env={"OCTOFUZZ_START_CONFIG": str(cfg), "COCOTB_LOG_LEVEL": "WARNING"},
        waves=True,
    )
    vcd = results.results_xml.parent / "dump.vcd"
    return wavedrom(vcd, ctrl=off["CTRL"], status=off["STATUS"], done=0b10)


def main(argv: list[str]) -> int:
    config = argv[0] if argv else "paper-q8-wavg"
    print(json.dumps(trace_start_to_done(config)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
