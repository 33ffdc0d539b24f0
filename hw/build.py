# SPDX-License-Identifier: MIT
"""Build every RTL file of a spec + fixed configs (+ Hopfield specs) into one folder.

Used by ``octofuzz rtl`` and ``octofuzz synth``. Per fixed config: the stream core
``octofuzz_<config>.sv``, its AXI4-Lite register block ``octofuzz_<config>_axil_regs.sv`` and
the thin Verilog-2001 Vivado top ``octofuzz_<config>_axil.v`` (:mod:`octofuzz.hw.verilog_top`), its
AXI4-Stream block ``octofuzz_<config>_axis_core.sv`` and top ``octofuzz_<config>_axis.v``;
per Hopfield spec its core, its bus module and top (same names); per
``--mexhat WIDTHxHEIGHT`` the Mexican-hat video core ``octofuzz_mexhat_<W>x<H>.sv`` and its
AXI4-Stream video top ``octofuzz_mexhat_<W>x<H>_axis.sv``; then
``octofuzz_regs.h``, ``regmap.md``, one SystemRDL ``<core>.rdl`` per register map
(:mod:`octofuzz.hw.systemrdl`), the Vivado scripts and board constraints in ``vivado/``
(:mod:`octofuzz.hw.vivado`), a FuseSoC ``<core>.core`` per AXI4-Lite core
(:mod:`octofuzz.hw.fusesoc`), a
Verilator waiver file ``<module>.vlt`` beside each Amaranth-emitted ``.sv`` and
``manifest.json``. Every input is loaded and validated before the first file is written; each
file is written atomically.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from octofuzz.golden.errors import UserError
from octofuzz.golden.names import clean_identifier

__all__ = [
    "CoreBuild",
    "RtlBuild",
    "make_core",
    "core_signature",
    "build_rtl",
    "core_ports",
    "parse_frame_size",
]


@dataclass
class CoreBuild:
    """One emitted core: module name, kind, its ``.sv`` and facts for docs and manifest."""

    name: str
    kind: str  # "fuzzy" | "hopfield" | "mexhat"
    sv: Path
    architecture: str = ""
    latency: int | None = None
    ii: int | None = None
    ports: list[dict] = field(default_factory=list)
    axil_top: Path | None = None
    axil_regs: Path | None = None
    axis_top: Path | None = None
    axis_core: Path | None = None
    axis_latency: int | None = None
    axis_packing: dict | None = None


@dataclass
class RtlBuild:
    out_dir: Path
    cores: list[CoreBuild]
    files: list[Path]


def _module_name(text: str) -> str:
    name = clean_identifier(text).strip("_").lower()
    return f"octofuzz_{name}"


def make_core(source):
    """THE core factory: the stream core for ``source`` —
    :class:`octofuzz.golden.fixed.FixedConstants` (``FuzzyWavgCore``, ``FuzzyCentroidCore`` or
    ``FuzzySugenoCore`` by its ``architecture``) or a
    :class:`octofuzz.golden.hopfield_spec.HopfieldSpec` (``HopfieldCore``).
    Its schedule without building it: :func:`octofuzz.hw.plans.plan_for`."""
    arch = getattr(source, "architecture", None)
    if arch == "wavg":
        from octofuzz.hw.fuzzy_wavg import FuzzyWavgCore

        return FuzzyWavgCore(constants=source)
    if arch == "centroid":
        from octofuzz.hw.fuzzy_centroid import FuzzyCentroidCore

        return FuzzyCentroidCore(constants=source)
    if arch == "sugeno":
        from octofuzz.hw.fuzzy_sugeno import FuzzySugenoCore

        return FuzzySugenoCore(constants=source)
    if arch is None and hasattr(source, "neurons"):
        from octofuzz.hw.hopfield import HopfieldCore

        return HopfieldCore(spec=source)
    raise ValueError(f"no RTL core for architecture {arch!r}")


def core_signature(source):
    """The ports of ``make_core(source)`` without building the core (a ``wiring.Signature``)."""
    from octofuzz.hw.payload import hopfield_payload_layouts, stream_core_signature

    if getattr(source, "architecture", None) is None and hasattr(source, "neurons"):
        return stream_core_signature(*hopfield_payload_layouts(source))
    from octofuzz.hw.fuzzy_common import stream_signature

    return stream_signature(source)


def core_ports(component) -> list[dict]:
    """Port list (name, direction, width, signed) of an Amaranth component, as emitted."""
    from amaranth.hdl import Shape
    from amaranth.lib import wiring

    ports = []
    for path, member, _value in component.signature.flatten(component):
        shape = Shape.cast(member.shape)
        ports.append(
            {
                "name": "__".join(map(str, path)),
                "direction": "input" if member.flow == wiring.In else "output",
                "width": shape.width,
                "signed": shape.signed,
            }
        )
    return ports


def _load_hopfield(hspec_arg: str):
    try:
        from octofuzz.golden.hopfield_spec import load_hopfield_spec
    except ImportError as exc:
        raise UserError(
            f"--hopfield {hspec_arg}: octofuzz.golden.hopfield_spec is not available ({exc})"
        ) from None
    try:
        import octofuzz.hw.hopfield as hw_hopfield
    except ImportError as exc:
        raise UserError(
            f"--hopfield {hspec_arg}: octofuzz.hw.hopfield is not available ({exc})"
        ) from None
    spec = load_hopfield_spec(hspec_arg)
    core = make_core(spec)
    if hasattr(hw_hopfield, "core_name"):
        name = hw_hopfield.core_name(spec)
    else:
        name = _module_name(f"hopfield_{spec.name}")
    return spec, core, name


def parse_frame_size(text: str) -> tuple[int, int]:
    """``"640x360"`` -> (640, 360), checked against the Mexican-hat core's limits."""
    from octofuzz.hw.mexhat import MAX_HEIGHT, MAX_WIDTH

    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m:
        raise UserError(f"--mexhat {text}: expected WIDTHxHEIGHT in pixels, e.g. 640x360")
    width, height = int(m.group(1)), int(m.group(2))
    if not (2 <= width <= MAX_WIDTH and 1 <= height <= MAX_HEIGHT):
        raise UserError(
            f"--mexhat {text}: width must lie in [2, {MAX_WIDTH}], height in [1, {MAX_HEIGHT}]"
        )
    return width, height


def build_rtl(
    spec_arg: str,
    fixed_args: list[str],
    hopfield_args: list[str],
    out_dir,
    *,
    check: bool = False,
    mexhat_args: list[str] = (),
) -> RtlBuild:
    """Emit all RTL for the spec and configs into ``out_dir`` (see the module docstring)."""
    from octofuzz.golden.atomic_write import write_text_atomic
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.golden.tool_versions import tool_versions
    from octofuzz.hw import checks
    from octofuzz.hw.axil import STREAM_TOP_WAIVERS, AxiLiteFuzzy, render_axil_top
    from octofuzz.hw.axil_regfile import BUS_WAIVERS
    from octofuzz.hw.axis import AxiStreamFuzzy, render_axis_top
    from octofuzz.hw.emit import emit_sv, write_manifest
    from octofuzz.hw.fusesoc import write_core_files
    from octofuzz.hw.regmap import fuzzy_register_map, render_c_header, render_markdown
    from octofuzz.hw.systemrdl import render_systemrdl
    from octofuzz.hw.vivado import write_vivado_files

    out_dir = Path(out_dir)
    # ---- load and validate everything first (frame sizes before any core is built)
    sizes = []
    for arg in mexhat_args:
        size = parse_frame_size(arg)
        if size in sizes:
            raise UserError(f"--mexhat {arg}: frame size given twice")
        sizes.append(size)
    spec = load_spec(spec_arg)
    fuzzy = []
    names = set()
    for arg in fixed_args:
        config = load_fixed_config(arg, spec)
        constants = build_constants(spec, config)
        name = _module_name(config.name)
        if name in names:
            raise UserError(f"{arg}: fixed: two configs give the same core name {name!r}")
        names.add(name)
        fuzzy.append((arg, config, constants, name, make_core(constants)))
    hopfield = []
    for arg in hopfield_args:
        hspec, core, name = _load_hopfield(arg)
        if name in names:
            raise UserError(f"{arg}: hopfield: core name {name!r} already used")
        names.add(name)
        hopfield.append((arg, hspec, core, name))
    mexhat = []
    if mexhat_args:
        from octofuzz.golden.mexhat_fixed import mexhat_constants
        from octofuzz.hw.mexhat import MexhatCore

        constants = mexhat_constants()
        for arg, (width, height) in zip(mexhat_args, sizes, strict=True):
            name = f"octofuzz_mexhat_{width}x{height}"
            if name in names:
                raise UserError(f"--mexhat {arg}: core name {name!r} already used")
            names.add(name)
            core = MexhatCore(constants=constants, width=width, height=height)
            mexhat.append((arg, core, name))

    # ---- emit
    cores: list[CoreBuild] = []
    files: list[Path] = []
    maps = []
    for _arg, config, constants, name, core in fuzzy:
        sv = emit_sv(core, name=name, out_dir=out_dir)
        files += [sv, checks.write_waivers(sv)]
        rmap = fuzzy_register_map(
            constants,
            core=name,
            spec_sha256=spec.source_sha256,
            config_sha256=config.source_sha256,
            latency=core.latency,
            ii=core.ii,
        )
        maps.append(rmap)
        regs_name = f"{name}_axil_regs"
        regs = emit_sv(
            AxiLiteFuzzy(core=make_core(constants), regmap=rmap),
            name=regs_name,
            out_dir=out_dir,
        )
        files += [regs, checks.write_waivers(regs, extra=BUS_WAIVERS)]
        top = write_text_atomic(
            out_dir / f"{name}_axil.v", render_axil_top(top=f"{name}_axil", inner=regs_name)
        )
        files.append(top)
        axis = AxiStreamFuzzy(core=make_core(constants))
        axis_core = emit_sv(axis, name=f"{name}_axis_core", out_dir=out_dir)
        axis_top = write_text_atomic(
            out_dir / f"{name}_axis.v",
            render_axis_top(top=f"{name}_axis", inner=f"{name}_axis_core", packing=axis.packing),
        )
        files += [axis_core, checks.write_waivers(axis_core), axis_top]
        cores.append(
            CoreBuild(
                name=name,
                kind="fuzzy",
                sv=sv,
                architecture=constants.architecture,
                latency=core.latency,
                ii=core.ii,
                ports=core_ports(core),
                axil_top=top,
                axil_regs=regs,
                axis_top=axis_top,
                axis_core=axis_core,
                axis_latency=axis.latency,
                axis_packing=axis.packing.as_dict(),
            )
        )
    for _arg, hspec, core, name in hopfield:
        from octofuzz.hw.hopfield_axil import AxiLiteHopfield, hopfield_register_map

        sv = emit_sv(core, name=name, out_dir=out_dir)
        files += [sv, checks.write_waivers(sv)]
        bus_core = make_core(hspec)
        rmap = hopfield_register_map(
            hspec,
            core=name,
            input_layout=bus_core.input_layout,
            output_layout=bus_core.output_layout,
        )
        maps.append(rmap)
        regs_name = f"{name}_axil_regs"
        regs = emit_sv(AxiLiteHopfield(core=bus_core, regmap=rmap), name=regs_name, out_dir=out_dir)
        files += [regs, checks.write_waivers(regs, extra=STREAM_TOP_WAIVERS)]
        top = write_text_atomic(
            out_dir / f"{name}_axil.v", render_axil_top(top=f"{name}_axil", inner=regs_name)
        )
        files.append(top)
        cores.append(
            CoreBuild(
                name=name,
                kind="hopfield",
                sv=sv,
                ports=core_ports(core),
                latency=getattr(core, "latency", None),
                ii=getattr(core, "ii", None),
                axil_top=top,
                axil_regs=regs,
            )
        )
    for _arg, core, name in mexhat:
        from octofuzz.hw.mexhat import render_axis_video_top

        sv = emit_sv(core, name=name, out_dir=out_dir)
        top = write_text_atomic(
            out_dir / f"{name}_axis.sv",
            render_axis_video_top(core, top=f"{name}_axis", inner=name),
        )
        vlt = checks.write_waivers(sv)
        write_text_atomic(
            vlt,
            vlt.read_text()
            + "// UNUSEDSIGNAL: the Mexican-hat core drops low bits on purpose: the round-half-up"
            " shifts (docs/vision.md V3, H2), the square root's used-up radicand bits and"
            " differences, the pipeline flags the output does not carry.\n"
            f'lint_off -rule UNUSEDSIGNAL -file "*{sv.name}"\n',
        )
        files += [sv, vlt, top]
        cores.append(
            CoreBuild(
                name=name,
                kind="mexhat",
                sv=sv,
                architecture=f"{core.width}x{core.height}",
                ports=core_ports(core),
                latency=core.latency,
                ii=1,
                axis_top=top,
            )
        )
    if maps:
        files.append(write_text_atomic(out_dir / "octofuzz_regs.h", render_c_header(maps)))
        files.append(write_text_atomic(out_dir / "regmap.md", render_markdown(maps)))
        files += [
            write_text_atomic(out_dir / f"{rmap.core}.rdl", render_systemrdl(rmap)) for rmap in maps
        ]
    board_files = write_vivado_files(out_dir, cores, maps, write_text_atomic)
    files += board_files
    files += write_core_files(
        out_dir,
        cores,
        write_text_atomic,
        version=tool_versions(["octofuzz"])["octofuzz"],
        block_design=board_files[0],
    )

    if check:
        for core in cores:
            # the video top names the core, so pyslang compiles them together
            video = core.kind == "mexhat"
            checks.pyslang_compile([core.axis_top, core.sv] if video else [core.sv])
            checks.verilator_lint(core.sv)
            if core.axil_top is not None:
                checks.pyslang_compile([core.axil_top, core.axil_regs])
                checks.verilator_lint(
                    core.axil_top,
                    extra_files=[core.axil_regs.with_suffix(".vlt"), core.axil_regs],
                    language="1364-2005",
                )
            if core.axis_core is not None:  # fuzzy AXI4-Stream top (Verilog-2001)
                checks.pyslang_compile([core.axis_top, core.axis_core])
                checks.verilator_lint(
                    core.axis_top,
                    extra_files=[core.axis_core.with_suffix(".vlt"), core.axis_core],
                    language="1364-2005",
                )
            if video:  # AXI4-Stream video top (SystemVerilog)
                checks.verilator_lint(
                    core.axis_top, extra_files=[core.sv.with_suffix(".vlt"), core.sv]
                )

    # sources as the user named them (a built-in name, or a path, made relative): the same
    # command in two checkouts gives the same manifest
    inputs = [
        {
            "kind": "spec",
            "name": spec.name,
            "source": spec_arg,
            "sha256": spec.source_sha256,
        }
    ]
    for arg, config, constants, _name, _core in fuzzy:
        inputs.append(
            {
                "kind": "fixed-config",
                "name": config.name,
                "source": arg,
                "architecture": constants.architecture,
                "sha256": config.source_sha256,
            }
        )
    for arg, hspec, _core, _name in hopfield:
        inputs.append(
            {
                "kind": "hopfield-spec",
                "name": hspec.name,
                "source": arg,
                "sha256": getattr(hspec, "source_sha256", ""),
            }
        )
    for arg, core, _name in mexhat:
        inputs.append(
            {
                "kind": "mexhat",
                "source": arg,
                "sigmas_px": list(core.constants.sigmas_px),
                "width": core.width,
                "height": core.height,
            }
        )
    core_info = []
    for cb in cores:
        item = {"module": cb.name, "kind": cb.kind, "file": cb.sv.name, "ports": cb.ports}
        if cb.kind == "fuzzy":
            item.update(
                {
                    "architecture": cb.architecture,
                    "latency": cb.latency,
                    "ii": cb.ii,
                    "axil_top": cb.axil_top.name,
                    "axil_regs": cb.axil_regs.name,
                    "axis_top": cb.axis_top.name,
                    "axis_core": cb.axis_core.name,
                    "axis_latency": cb.axis_latency,
                    "axis_packing": cb.axis_packing,
                }
            )
        elif cb.kind == "mexhat":
            item.update(
                {"frame": cb.architecture, "latency": cb.latency, "axis_top": cb.axis_top.name}
            )
        else:
            item.update(
                {
                    "latency": cb.latency,
                    "ii": cb.ii,
                    "axil_top": cb.axil_top.name,
                    "axil_regs": cb.axil_regs.name,
                }
            )
        core_info.append(item)
    manifest = write_manifest(
        out_dir,
        inputs=inputs,
        files=[f.relative_to(out_dir) for f in files],
        extra={"cores": core_info},
    )
    return RtlBuild(out_dir=out_dir, cores=cores, files=[*files, manifest])
