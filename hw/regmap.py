# SPDX-License-Identifier: MIT
"""The AXI4-Lite register map of a fuzzy core, described ONCE and rendered three ways.

:func:`fuzzy_register_map` builds the description (a :class:`RegisterMap`) from the core's
constants; :mod:`octofuzz.hw.axil` builds the register block from it, :func:`render_c_header` writes
``octofuzz_regs.h`` and :func:`render_markdown` the table in the docs. Nothing is written
twice by hand: offsets, masks, reset values and the ID value all come from here.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import re
from dataclasses import dataclass

from octofuzz.golden.names import clean_identifier
from octofuzz.golden.qformat import QFormat

__all__ = [
    "ACCESS",
    "ARCH_CODES",
    "MAGIC",
    "Field",
    "Register",
    "RegisterMap",
    "c_name",
    "config_id",
    "fuzzy_register_map",
    "handshake_registers",
    "hash_word",
    "identity_registers",
    "version_word",
    "render_c_header",
    "render_markdown",
    "scratch_register",
]

#: Read-only MAGIC register value: ASCII "OFZ1".
MAGIC = 0x4F465A31

#: Access types of a field (see :class:`Field`).
ACCESS = ("ro", "rw", "w1c", "w1s")


@dataclass(frozen=True)
class Field:
    """Bits ``[lsb, lsb + width)`` of a register; ``access`` is one of :data:`ACCESS`:

    ``ro`` read-only (hardware value), ``rw`` read/write (WSTRB honoured; ``reset`` after
    reset), ``w1s`` write 1 to pulse (reads 0), ``w1c`` event: set by hardware, write 1 to
    clear, a hardware set wins over a simultaneous clear; ``hw_clear`` lets hardware clear it
    too, ``irq_enable`` (``"REG.FIELD"`` of an rw bit) routes it to the interrupt. ``fmt`` is
    the Q format of a raw data word (``..._FRAC_BITS`` / ``..._SIGNED`` in the C header).
    """

    name: str
    lsb: int
    width: int
    access: str
    description: str
    reset: int = 0
    irq_enable: str | None = None
    hw_clear: bool = False
    fmt: QFormat | None = None

    def __post_init__(self):
        if self.access not in ACCESS:
            raise ValueError(f"{self.name}: access {self.access!r} is not one of {ACCESS}")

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


#: ``INFO.ARCH`` per fuzzy architecture.
ARCH_CODES = {"centroid": 0, "wavg": 1, "sugeno": 2}


def config_id(spec_sha256: str, config_sha256: str) -> int:
    """ID register value: the first 32 bits of SHA-256(spec SHA-256 hex + config SHA-256 hex)."""
    digest = hashlib.sha256((spec_sha256 + config_sha256).encode("ascii")).hexdigest()
    return int(digest[:8], 16)


def hash_word(sha256_hex: str) -> int:
    """SPEC_ID / CONFIG_ID register value: the first 32 bits of a SHA-256 (hex digest)."""
    return int(sha256_hex[:8], 16)


def version_word(version: str | None = None) -> int:
    """VERSION register value of an ``X.Y.Z`` version (default: the installed octofuzz):
    ``X << 16 | Y << 8 | Z``, each part clamped to 8 bits (a missing part reads 0)."""
    if version is None:
        try:
            version = importlib.metadata.version("octofuzz")
        except importlib.metadata.PackageNotFoundError:
            version = "0.0.0"
    parts = []
    for text in version.split(".")[:3]:
        digits = re.match(r"\d*", text).group()  # leading digits: "3rc1" -> 3
        parts.append(min(int(digits or 0), 255))
    parts += [0] * (3 - len(parts))
    return parts[0] << 16 | parts[1] << 8 | parts[2]


def c_name(text: str) -> str:
    """``text`` as an upper-case C identifier part (register and macro names)."""
    return clean_identifier(text).upper()


def handshake_registers(*, start: str, status: str, busy: str) -> list[Register]:
    """CTRL (0x0C: START w1s, IRQ_EN) and STATUS (0x10: BUSY, DONE event cleared by software
    or an accepted START) of a one-at-a-time bus top; the strings describe CTRL, STATUS and
    BUSY for this core."""
    return [
        Register(
            "CTRL",
            0x0C,
            start,
            (
                Field("START", 0, 1, "w1s", "write 1: start (reads 0)"),
                Field("IRQ_EN", 1, 1, "rw", "1: irq = DONE"),
            ),
        ),
        Register(
            "STATUS",
            0x10,
            status,
            (
                Field("BUSY", 0, 1, "ro", busy),
                Field(
                    "DONE",
                    1,
                    1,
                    "w1c",
                    "result ready (interrupt source)",
                    irq_enable="CTRL.IRQ_EN",
                    hw_clear=True,
                ),
            ),
        ),
    ]


def scratch_register() -> Register:
    """SCRATCH (0x18): a free read/write word to check the bus path."""
    return Register(
        "SCRATCH",
        0x18,
        "Free read/write word (bus check; no effect on the core).",
        (Field("SCRATCH", 0, 32, "rw", "any value"),),
    )


def identity_registers(
    *, magic: int, what: str, id_value: int, id_text: str, version: int
) -> list[Register]:
    """MAGIC (0x00), ID (0x04) and VERSION (0x1C): the words a driver checks first."""
    return [
        Register(
            "MAGIC",
            0x00,
            f"Constant 0x{magic:08X} ({what}).",
            (Field("MAGIC", 0, 32, "ro", f"0x{magic:08X}"),),
            value=magic,
        ),
        Register("ID", 0x04, id_text, (Field("ID", 0, 32, "ro", "hash"),), value=id_value),
        Register(
            "VERSION",
            0x1C,
            "octofuzz version that generated the RTL.",
            (
                Field("PATCH", 0, 8, "ro", "patch"),
                Field("MINOR", 8, 8, "ro", "minor"),
                Field("MAJOR", 16, 8, "ro", "major"),
            ),
            value=version,
        ),
    ]


def fuzzy_register_map(
    constants,
    *,
    core: str,
    spec_sha256: str,
    config_sha256: str,
    latency: int,
    ii: int,
    version: int | None = None,
) -> RegisterMap:
    """Register map of the AXI4-Lite wrapper of fuzzy core ``core`` (module name); ``latency``
    and ``ii`` in clocks (the core's plan), ``version`` defaults to :func:`version_word`."""
    c = constants
    n_in, n_out = len(c.input_names), len(c.output_names)
    arch = ARCH_CODES[c.architecture]
    info = n_in | (n_out << 8) | (arch << 16)
    ident = identity_registers(
        magic=MAGIC,
        what='"OFZ1": an octofuzz fuzzy core is there',
        id_value=config_id(spec_sha256, config_sha256),
        id_text="First 32 bits of SHA-256(spec SHA-256 hex + config SHA-256 hex).",
        version=version_word() if version is None else version,
    )
    regs = ident[:2] + [
        Register(
            "INFO",
            0x08,
            "Core shape: inputs, outputs, architecture.",
            (
                Field("N_INPUTS", 0, 8, "ro", "number of inputs"),
                Field("N_OUTPUTS", 8, 8, "ro", "number of outputs"),
                Field("ARCH", 16, 2, "ro", "0 = centroid, 1 = wavg, 2 = sugeno"),
            ),
            value=info,
        ),
        *handshake_registers(
            start="Write START=1 to run one inference on the IN_* registers "
            "(ignored while BUSY); IRQ_EN enables the interrupt on DONE.",
            status="BUSY while an inference runs; DONE when OUT_* and FLAGS hold its "
            "result (write 1 to clear; an accepted START clears it too; a result "
            "arriving in the same clock as a clear wins).",
            busy="inference running",
        ),
        Register(
            "FLAGS",
            0x14,
            "Flags of the last result.",
            tuple(
                Field(
                    f"{c_name(name)}_SATURATED",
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
        scratch_register(),
        ident[2],
        Register(
            "SPEC_ID",
            0x20,
            "First 32 bits of the spec's SHA-256.",
            (Field("SPEC_ID", 0, 32, "ro", "hash"),),
            value=hash_word(spec_sha256),
        ),
        Register(
            "CONFIG_ID",
            0x24,
            "First 32 bits of the fixed-point config's SHA-256.",
            (Field("CONFIG_ID", 0, 32, "ro", "hash"),),
            value=hash_word(config_sha256),
        ),
        Register(
            "LATENCY",
            0x28,
            "Core latency: clocks from an accepted input to its result on an idle core.",
            (Field("LATENCY", 0, 32, "ro", "clocks"),),
            value=latency,
        ),
        Register(
            "II",
            0x2C,
            "Core initiation interval: clocks between accepted inputs at full rate.",
            (Field("II", 0, 32, "ro", "clocks"),),
            value=ii,
        ),
    ]
    base_in = 0x40
    for i, (name, fmt) in enumerate(zip(c.input_names, c.input_formats, strict=True)):
        regs.append(
            Register(
                f"IN_{c_name(name)}",
                base_in + 4 * i,
                f"Input {name}: raw {fmt} word in bits [{fmt.width - 1}:0] (upper bits ignored).",
                (Field("RAW", 0, fmt.width, "rw", f"{fmt} raw word", fmt=fmt),),
                signal=f"i.{name}",
            )
        )
    base_out = base_in + ((4 * n_in + 0x1F) // 0x20) * 0x20
    for o, (name, fmt) in enumerate(zip(c.output_names, c.output_formats, strict=True)):
        regs.append(
            Register(
                f"OUT_{c_name(name)}",
                base_out + 4 * o,
                f"Output {name}: raw {fmt} word, {'sign' if fmt.signed else 'zero'}-extended "
                "to 32 bits.",
                (Field("RAW", 0, 32, "ro", f"{fmt} raw word, extended", fmt=fmt),),
                signal=f"o.{name}",
            )
        )
    last = max(r.offset for r in regs)
    if last >= 1 << 12:
        raise ValueError(f"{core}: register map needs more than 4 KiB")
    return RegisterMap(
        core=core, prefix=f"OFZ_{c_name(core.removeprefix('octofuzz_'))}", registers=tuple(regs)
    )


def _c_comment(text: str) -> str:
    """``text`` made safe inside ``/* ... */`` (a ``*/`` in it would end the comment)."""
    return text.replace("*/", "* /").replace("/*", "/ *")


#: Conversion helpers of ``octofuzz_regs.h`` (C99, no libm): raw words <-> real values.
_C_HELPERS = (
    "#include <stdint.h>",
    "",
    "/* Raw word of a `width`-bit field (bits [width-1:0] of a register) as an integer,",
    " * sign-extended when `is_signed`. */",
    "static inline int64_t ofz_word_to_raw(uint32_t word, unsigned width, int is_signed)",
    "{",
    "    uint64_t mask = width >= 32u ? 0xFFFFFFFFu : ((1u << width) - 1u);",
    "    uint64_t raw = (uint64_t)word & mask;",
    "    if (is_signed && width > 0u && (raw >> (width - 1u)) != 0u) {",
    "        return (int64_t)raw - (int64_t)(mask + 1u);",
    "    }",
    "    return (int64_t)raw;",
    "}",
    "",
    "/* Real value of a raw integer with `frac_bits` fractional bits (exact in double for",
    " * raw words up to 53 bits). */",
    "static inline double ofz_raw_to_real(int64_t raw, unsigned frac_bits)",
    "{",
    "    return (double)raw / (double)((uint64_t)1u << frac_bits);",
    "}",
    "",
    "/* Register word for the real value `x`: x * 2^frac_bits rounded to nearest on the",
    " * magnitude, ties away from zero (golden QFormat 'half-up'), saturated to the format. */",
    "static inline uint32_t ofz_real_to_word(double x, unsigned width, unsigned frac_bits,",
    "                                        int is_signed)",
    "{",
    "    double scaled = x * (double)((uint64_t)1u << frac_bits);",
    "    double mag = scaled < 0.0 ? -scaled : scaled;",
    "    double lo = is_signed ? -(double)((uint64_t)1u << (width - 1u)) : 0.0;",
    "    double hi = (is_signed ? (double)((uint64_t)1u << (width - 1u))",
    "                           : (double)((uint64_t)1u << width)) - 1.0;",
    "    uint32_t mask = width >= 32u ? 0xFFFFFFFFu : ((1u << width) - 1u);",
    "    int64_t raw;",
    "    if (mag > 9007199254740992.0) { mag = 9007199254740992.0; } /* 2^53: saturates */",
    "    raw = (int64_t)(mag + 0.5); /* truncation of mag + 1/2 = half-up */",
    "    double r = scaled < 0.0 ? -(double)raw : (double)raw;",
    "    if (r < lo) { r = lo; }",
    "    if (r > hi) { r = hi; }",
    "    return (uint32_t)((uint64_t)(int64_t)r & mask);",
    "}",
    "",
)


def _q_macros(name: str, reg: Register) -> list[str]:
    """Q-format macros of a data register (its field with ``fmt``): width, fractional bits,
    signedness and the two conversions."""
    fields = [f for f in reg.fields if f.fmt is not None]
    if not fields:
        return []
    fmt = fields[0].fmt
    return [
        f'#define {name}_FORMAT "{fmt}"',
        f"#define {name}_WIDTH {fmt.width}u",
        f"#define {name}_FRAC_BITS {fmt.frac_bits}u",
        f"#define {name}_SIGNED {int(fmt.signed)}",
        f"#define {name}_TO_REAL(word) \\",
        f"    ofz_raw_to_real(ofz_word_to_raw((word), {name}_WIDTH, {name}_SIGNED), "
        f"{name}_FRAC_BITS)",
        f"#define {name}_FROM_REAL(x) \\",
        f"    ofz_real_to_word((x), {name}_WIDTH, {name}_FRAC_BITS, {name}_SIGNED)",
    ]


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
        *_C_HELPERS,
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
            lines += _q_macros(f"{p}_{reg.name}", reg)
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
