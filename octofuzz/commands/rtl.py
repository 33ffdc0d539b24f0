# SPDX-License-Identifier: MIT
"""``octofuzz rtl``: SystemVerilog cores, AXI4-Lite tops, register map and manifest."""

from __future__ import annotations

__all__ = ["register", "run"]


def register(tree) -> None:
    p = tree.add(
        ("rtl",),
        help="emit SystemVerilog (cores + AXI4-Lite tops), register map "
        "(octofuzz_regs.h, regmap.md) and manifest.json",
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
    p.add_argument("--out", default="build/rtl", help="output folder (default build/rtl)")
    p.add_argument(
        "--no-check",
        action="store_true",
        help="skip the pyslang + verilator --lint-only -Wall checks",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from hw.build import build_rtl

    build = build_rtl(
        args.spec,
        args.fixed,
        args.hopfield,
        args.out,
        check=not args.no_check,
        mexhat_args=args.mexhat,
    )
    for cb in build.cores:
        extra = ""
        if cb.kind == "fuzzy":
            extra = f" ({cb.architecture}, latency {cb.latency} clk, II {cb.ii} clk)"
        elif cb.kind == "mexhat":
            extra = f" ({cb.architecture}, latency {cb.latency} clk, 1 pixel/clk)"
        print(f"{cb.sv}{extra}")
        if cb.axis_top is not None:
            print(f"{cb.axis_top} (AXI4-Stream video top)")
        if cb.axil_top is not None:
            print(f"{cb.axil_top} (AXI4-Lite top) + {cb.axil_regs}")
    print(
        f"{build.out_dir}/octofuzz_regs.h, regmap.md, manifest.json "
        f"({len(build.files)} files)"
        + ("" if args.no_check else "; pyslang and verilator -Wall: clean")
    )
    return 0
