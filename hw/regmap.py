# SPDX-License-Identifier: MIT
"""The AXI4-Lite register map of a fuzzy core, described ONCE and rendered three ways.

:func:`fuzzy_register_map` builds the description (a :class:`RegisterMap`) from the core's
constants; :mod:`hw.axil` builds the register block from it, :func:`render_c_header` writes
``octofuzz_regs.h`` and :func:`render_markdown` the table in the docs. Nothing is written
twice by hand: offsets, masks, reset values and the ID value all come from here.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

from golden.names import clean_identifier

__all__ = [
    "MAGIC",
    "Field",
    "Register",
    "RegisterMap",
    "config_id",
    "fuzzy_register_map",
    "render_c_header",
    "render_markdown",
]

#: Read-only MAGIC register value: ASCII "OFZ1".
MAGIC = 0x4F465A31

_ACCESS = ("ro", "rw", "w1c", "w1s")


@dataclass(frozen=True)
class Field:
    """Bits ``[lsb, lsb + width)`` of a register; ``access`` in ro/rw/w1c/w1s (w1s = self-
    clearing pulse when 1 is written)."""

    name: str
    lsb: int
    width: int
    access: str
    description: str

    @property
    def mask(self) -> int:
        return ((1 << self.width) - 1) << self.lsb


@dataclass(frozen=True)
class Register:
    """A 32-bit register at byte ``offset``; ``value`` is its constant content for constant
    read-only registers (MAGIC, ID, INFO), else ``None``."""

    name: str
    offset: int
    description: str
    fields: tuple[Field, ...]
    value: int | None = None
    signal: str | None = None  # core port a data register mirrors (IN_* / OUT_*)

    @property
    def access(self) -> str:
        kinds = {f.access for f in self.fields}
        return "ro" if kinds == {"ro"} else "/".join(sorted(kinds))


@dataclass(frozen=True)
class RegisterMap:
    """All registers of one core; ``prefix`` starts every C macro (e.g. ``OFZ_PAPER_Q``)."""

    core: str
    prefix: str
    registers: tuple[Register, ...]
    addr_bits: int = 12

    def by_name(self, name: str) -> Register:
        for reg in self.registers:
            if reg.name == name:
                return reg
        raise KeyError(name)


def config_id(spec_sha256: str, config_sha256: str) -> int:
    """ID register value: the first 32 bits of SHA-256(spec SHA-256 hex + config SHA-256 hex)."""
    digest = hashlib.sha256((spec_sha256 + config_sha256).encode("ascii")).hexdigest()
    return int(digest[:8], 16)


def _c_name(text: str) -> str:
    return clean_identifier(text).upper()


def fuzzy_register_map(
    constants, *, core: str, spec_sha256: str, config_sha256: str, latency: int
) -> RegisterMap:
    """Register map of the AXI4-Lite wrapper of fuzzy core ``core`` (module name)."""
    c = constants
    n_in, n_out = len(c.input_names), len(c.output_names)
    arch = 1 if c.architecture == "wavg" else 0
    info = n_in | (n_out << 8) | (arch << 16) | (min(latency, 255) << 24)
    regs = [
        Register(
            "MAGIC",
            0x00,
            'Constant 0x4F465A31 ("OFZ1"): an octofuzz core is there.',
            (Field("MAGIC", 0, 32, "ro", "0x4F465A31"),),
            value=MAGIC,
        ),
        Register(
            "ID",
            0x04,
            "First 32 bits of SHA-256(spec SHA-256 + config SHA-256).",
            (Field("ID", 0, 32, "ro", "spec + config hash"),),
            value=config_id(spec_sha256, config_sha256),
        ),
        Register(
            "INFO",
            0x08,
            "Core shape: inputs, outputs, architecture, latency (clocks).",
            (
                Field("N_INPUTS", 0, 8, "ro", "number of inputs"),
                Field("N_OUTPUTS", 8, 8, "ro", "number of outputs"),
                Field("ARCH", 16, 1, "ro", "0 = centroid, 1 = wavg"),
                Field("LATENCY", 24, 8, "ro", "core latency in clocks (255 = 255 or more)"),
            ),
            value=info,
        ),
        Register(
            "CTRL",
            0x0C,
            "Write START=1 to run one inference on the IN_* registers "
            "(ignored while BUSY); IRQ_EN enables the interrupt on DONE.",
            (
                Field("START", 0, 1, "w1s", "write 1: start (reads 0)"),
                Field("IRQ_EN", 1, 1, "rw", "1: irq = DONE"),
            ),
        ),
        Register(
            "STATUS",
            0x10,
            "BUSY while an inference runs; DONE when OUT_*/FLAGS hold its "
            "result (write 1 to clear; START also clears it).",
            (
                Field("BUSY", 0, 1, "ro", "inference running"),
                Field("DONE", 1, 1, "w1c", "result ready (interrupt source)"),
            ),
        ),
        Register(
            "FLAGS",
            0x14,
            "Flags of the last result.",
            tuple(
                Field(
                    f"{_c_name(name)}_SATURATED",
                    i,
                    1,
                    "ro",
                    f"input {name} was outside its range and was clamped",
                )
                for i, name in enumerate(c.input_names)
            )
            + (
                Field(
                    "NO_RULE_FIRED", n_in, 1, "ro", "no rule fired: outputs are the range midpoints"
                ),
            ),
        ),
        Register(
            "SCRATCH",
            0x18,
            "Free read/write word (bus check; no effect on the core).",
            (Field("SCRATCH", 0, 32, "rw", "any value"),),
        ),
    ]
    base_in = 0x20
    for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
        regs.append(
            Register(
                f"IN_{_c_name(name)}",
                base_in + 4 * i,
                f"Input {name}: raw {fmt} word in bits [{fmt.width - 1}:0] (upper bits ignored).",
                (Field("RAW", 0, fmt.width, "rw", f"{fmt} raw word"),),
                signal=f"s_{name}",
            )
        )
    base_out = base_in + ((4 * n_in + 0x1F) // 0x20) * 0x20
    for o, (name, fmt) in enumerate(zip(c.output_names, c.output_formats, strict=True)):
        regs.append(
            Register(
                f"OUT_{_c_name(name)}",
                base_out + 4 * o,
                f"Output {name}: raw {fmt} word, {'sign' if fmt.signed else 'zero'}-extended "
                "to 32 bits.",
                (Field("RAW", 0, 32, "ro", f"{fmt} raw word, extended"),),
                signal=f"m_{name}",
            )
        )
    last = max(r.offset for r in regs)
    if last >= 1 << 12:
        raise ValueError(f"{core}: register map needs more than 4 KiB")
    return RegisterMap(
        core=core, prefix=f"OFZ_{_c_name(core.removeprefix('octofuzz_'))}", registers=tuple(regs)
    )


def _c_comment(text: str) -> str:
    """``text`` made safe inside ``/* ... */`` (a ``*/`` in it would end the comment)."""
    return text.replace("*/", "* /").replace("/*", "/ *")


def render_c_header(maps: list[RegisterMap]) -> str:
    """``octofuzz_regs.h``: offsets, masks/shifts and constant values, one block per core."""
    lines = [
        "/* SPDX-License-Identifier: MIT */",
        "/* octofuzz_regs.h: AXI4-Lite register maps of the octofuzz cores.",
        " * Generated by octofuzz hw.regmap from the same description as the RTL; do not edit.",
        " * Offsets are in bytes from the core's AXI base address; every register is 32 bits.",
        " */",
        "#ifndef OCTOFUZZ_REGS_H",
        "#define OCTOFUZZ_REGS_H",
        "",
    ]
    for rmap in maps:
        p = rmap.prefix
        lines.append(f"/* ---- {rmap.core} ---- */")
        for reg in rmap.registers:
            lines.append(f"/* {reg.name}: {_c_comment(reg.description)} */")
            lines.append(f"#define {p}_{reg.name}_OFFSET 0x{reg.offset:03X}u")
            if reg.value is not None:
                lines.append(f"#define {p}_{reg.name}_VALUE 0x{reg.value:08X}u")
            for f in reg.fields:
                if f.width == 32:
                    continue
                lines.append(f"#define {p}_{reg.name}_{f.name}_SHIFT {f.lsb}u")
                lines.append(f"#define {p}_{reg.name}_{f.name}_MASK 0x{f.mask:08X}u")
        lines.append("")
    lines.append("#endif /* OCTOFUZZ_REGS_H */")
    return "\n".join(lines) + "\n"


def render_markdown(maps: list[RegisterMap]) -> str:
    """Markdown tables of the register maps (the same content as the C header)."""
    out = [
        "# octofuzz AXI4-Lite register maps",
        "",
        "Generated by `octofuzz rtl` (hw.regmap); do not edit. Offsets in bytes; all "
        "registers 32 bits; access: ro read-only, rw read/write, w1c write 1 to clear, "
        "w1s write 1 to pulse.",
        "",
    ]
    for rmap in maps:
        out += [
            f"## {rmap.core}",
            "",
            "| offset | register | access | fields | description |",
            "|---|---|---|---|---|",
        ]
        for reg in rmap.registers:
            fields = "; ".join(
                f"`{f.name}` [{f.lsb + f.width - 1}:{f.lsb}] {f.access}" for f in reg.fields
            )
            desc = reg.description
            if reg.value is not None:
                desc += f" Value 0x{reg.value:08X}."
            out.append(f"| 0x{reg.offset:03X} | `{reg.name}` | {reg.access} | {fields} | {desc} |")
        out.append("")
    return "\n".join(out)
