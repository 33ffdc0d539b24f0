# SPDX-License-Identifier: MIT
"""``octofuzz rtl``: SystemVerilog cores, AXI4-Lite tops, register map, Vivado scripts, FuseSoC
cores and manifest."""

from __future__ import annotations

from pathlib import Path

from octofuzz.options import output_dir

__all__ = ["register", "run", "OWNED"]

#: A folder holding this file was written by an earlier ``rtl``/``synth`` run (may be replaced).
OWNED = ("manifest.json",)


def shown(path: Path, tmp: Path, out: Path) -> Path:
    """``path`` inside the temporary folder ``tmp`` as it is named once ``out`` is in place."""
    return out / Path(path).relative_to(tmp)


def register(tree) -> None:
    p = tree.add(
        ("rtl",),
        help="emit SystemVerilog (cores + AXI4-Lite tops), register map "
        "(octofuzz_regs.h, regmap.md, <core>.rdl), Vivado scripts (vivado/), FuseSoC cores "
        "and manifest.json",
    )
    p.add_argument("--spec", required=True, help="fuzzy spec: TOML/.fis path or built-in name")
    p.add_argument(
        "--fixed",
        action="append",
        required=True,
        metavar="CONFIG",
        help="fixed-point config (repeat for one core per config)",
    )
    p.add_argument(
        "--hopfield",
        action="append",
        default=[],
        metavar="HSPEC",
        help="Hopfield spec (path or built-in name); repeatable",
    )
    p.add_argument(
        "--mexhat",
        action="append",
        default=[],
        metavar="WxH",
        help="Mexican-hat video core for WIDTHxHEIGHT frames (e.g. 640x360); repeatable",
    )
    p.add_argument(
        "--out",
        type=output_dir,
        default=Path("build/rtl"),
        help="output folder, replaced whole when the run succeeds (default build/rtl)",
    )
    p.add_argument(
        "--no-check",
        action="store_true",
        help="skip the pyslang + verilator --lint-only -Wall checks",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from octofuzz.golden.atomic_write import atomic_folder
    from octofuzz.hw.build import build_rtl

    out = Path(args.out)
    with atomic_folder(out, field="--out", owned=OWNED) as tmp:
        build = build_rtl(
            args.spec,
            args.fixed,
            args.hopfield,
            tmp,
            check=not args.no_check,
            mexhat_args=args.mexhat,
        )
    for cb in build.cores:
        extra = ""
        if cb.kind == "fuzzy":
            extra = f" ({cb.architecture}, latency {cb.latency} clk, II {cb.ii} clk)"
        elif cb.kind == "mexhat":
            extra = f" ({cb.architecture}, latency {cb.latency} clk, 1 pixel/clk)"
        print(f"{shown(cb.sv, tmp, out)}{extra}")
        if cb.kind == "mexhat":
            print(f"{shown(cb.axis_top, tmp, out)} (AXI4-Stream video top)")
        if cb.axil_top is not None:
            print(
                f"{shown(cb.axil_top, tmp, out)} (AXI4-Lite top) + {shown(cb.axil_regs, tmp, out)}"
            )
        if cb.axis_core is not None:
            print(
                f"{shown(cb.axis_top, tmp, out)} (AXI4-Stream top, latency {cb.axis_latency} clk)"
                f" + {shown(cb.axis_core, tmp, out)}"
            )
    print(
        f"{out}/octofuzz_regs.h, regmap.md, <core>.rdl (SystemRDL), <core>.core (FuseSoC), "
        "vivado/ (project.tcl, block_design.tcl, ooc.tcl, selftest_<board>.xdc), manifest.json "
        f"({len(build.files)} files)"
        + ("" if args.no_check else "; pyslang and verilator -Wall: clean")
    )
    return 0
