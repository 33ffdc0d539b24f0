# SPDX-License-Identifier: MIT
"""Thin Vivado tops in plain Verilog-2001 (``.v``), rendered from interface groups.

A top has no logic: it declares the ports with Xilinx interface attributes
(``X_INTERFACE_INFO`` / ``X_INTERFACE_PARAMETER``, so the IP packager and the block design
infer the buses, clock, reset and interrupt) and instantiates the Amaranth-emitted module
once, port by port. Groups, in the order given to :func:`render_verilog_top`:

- :class:`AximmSlave` — an AXI4-Lite slave ``S_AXI`` (PROTOCOL, ADDR_WIDTH, DATA_WIDTH, ...);
- :class:`AxisPort` — an AXI4-Stream master or slave (TDATA_NUM_BYTES, HAS_TLAST, ...);
- :class:`Clock` — ASSOCIATED_BUSIF and ASSOCIATED_RESET (and FREQ_HZ when given);
- :class:`Reset` — POLARITY ACTIVE_LOW / ACTIVE_HIGH;
- :class:`Interrupt` — SENSITIVITY (LEVEL_HIGH, EDGE_RISING, ...);
- :class:`Wire` — a plain port (e.g. an LED pin) with a comment.

Each :class:`Pin` names the top's port and the inner module's port (the same by default).
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "AximmSlave",
    "AxisPort",
    "Clock",
    "Interrupt",
    "Pin",
    "Reset",
    "Wire",
    "axil_slave",
    "render_verilog_top",
]


@dataclass(frozen=True)
class Pin:
    """One port: ``name`` on the top, ``inner`` on the instantiated module (default: same);
    ``logical`` is the interface's port name (``AWADDR``, ``TDATA``) for grouped pins."""

    name: str
    direction: str  # "input" | "output"
    width: int = 1
    logical: str = ""
    inner: str = ""

    def __post_init__(self):
        if self.direction not in ("input", "output"):
            raise ValueError(f"{self.name}: direction {self.direction!r}")
        if self.width < 1:
            raise ValueError(f"{self.name}: width {self.width}")


@dataclass(frozen=True)
class AximmSlave:
    """An AXI4-Lite slave interface (``xilinx.com:interface:aximm:1.0``)."""

    bus: str
    pins: tuple[Pin, ...]
    addr_width: int
    data_width: int = 32
    protocol: str = "AXI4LITE"

    def vlnv(self) -> str:
        return "xilinx.com:interface:aximm:1.0"

    def parameter(self) -> str:
        return (
            f"PROTOCOL {self.protocol}, ADDR_WIDTH {self.addr_width}, "
            f"DATA_WIDTH {self.data_width}, READ_WRITE_MODE READ_WRITE, HAS_BURST 0, "
            "HAS_LOCK 0, HAS_PROT 0, HAS_CACHE 0, HAS_QOS 0, HAS_REGION 0, HAS_WSTRB 1, "
            "HAS_BRESP 1, HAS_RRESP 1, SUPPORTS_NARROW_BURST 0, MAX_BURST_LENGTH 1"
        )


@dataclass(frozen=True)
class AxisPort:
    """An AXI4-Stream interface (``xilinx.com:interface:axis:1.0``), ``role`` master/slave;
    the pins' ``logical`` names are TDATA, TVALID, TREADY, TLAST, TUSER, ..."""

    bus: str
    pins: tuple[Pin, ...]
    role: str  # "master" | "slave"

    def vlnv(self) -> str:
        return "xilinx.com:interface:axis:1.0"

    def parameter(self) -> str:
        logical = {p.logical: p for p in self.pins}
        data = logical.get("TDATA")
        nbytes = (data.width + 7) // 8 if data else 0
        user = logical.get("TUSER")
        return (
            f"TDATA_NUM_BYTES {nbytes}, HAS_TREADY {int('TREADY' in logical)}, "
            f"HAS_TLAST {int('TLAST' in logical)}, HAS_TKEEP {int('TKEEP' in logical)}, "
            f"HAS_TSTRB {int('TSTRB' in logical)}, TUSER_WIDTH {user.width if user else 0}"
        )


@dataclass(frozen=True)
class Clock:
    pin: Pin
    busifs: tuple[str, ...]
    reset: str = ""
    freq_hz: int | None = None


@dataclass(frozen=True)
class Reset:
    pin: Pin
    active_low: bool = True


@dataclass(frozen=True)
class Interrupt:
    pin: Pin
    sensitivity: str = "LEVEL_HIGH"


@dataclass(frozen=True)
class Wire:
    pin: Pin
    comment: str = ""


@dataclass
class _Decl:
    attrs: list[str] = field(default_factory=list)
    pin: Pin | None = None
    comment: str = ""


def axil_slave(*, bus: str = "S_AXI", prefix: str = "s_axi", addr_width: int) -> AximmSlave:
    """The AXI4-Lite slave of :data:`octofuzz.hw.axil_regfile.AXI_CHANNELS` as a pin group."""
    from octofuzz.hw.axil_regfile import AXI_CHANNELS

    pins = []
    for name, direction, width in AXI_CHANNELS:
        pins.append(
            Pin(
                f"{prefix}_{name}",
                "input" if direction == "in" else "output",
                addr_width if width is None else width,
                logical=name.upper(),
            )
        )
    return AximmSlave(bus=bus, pins=tuple(pins), addr_width=addr_width)


def _decls(group) -> list[_Decl]:
    if isinstance(group, AximmSlave | AxisPort):
        out = []
        for k, pin in enumerate(group.pins):
            d = _Decl(pin=pin)
            d.attrs.append(f'X_INTERFACE_INFO = "{group.vlnv()} {group.bus} {pin.logical}"')
            if k == 0:
                d.attrs.append(f'X_INTERFACE_PARAMETER = "{group.parameter()}"')
            out.append(d)
        return out
    if isinstance(group, Clock):
        params = [f"ASSOCIATED_BUSIF {':'.join(group.busifs)}"]
        if group.reset:
            params.append(f"ASSOCIATED_RESET {group.reset}")
        if group.freq_hz is not None:
            params.append(f"FREQ_HZ {group.freq_hz}")
        return [
            _Decl(
                attrs=[
                    f'X_INTERFACE_INFO = "xilinx.com:signal:clock:1.0 {group.pin.name} CLK"',
                    f'X_INTERFACE_PARAMETER = "{", ".join(params)}"',
                ],
                pin=group.pin,
            )
        ]
    if isinstance(group, Reset):
        polarity = "ACTIVE_LOW" if group.active_low else "ACTIVE_HIGH"
        return [
            _Decl(
                attrs=[
                    f'X_INTERFACE_INFO = "xilinx.com:signal:reset:1.0 {group.pin.name} RST"',
                    f'X_INTERFACE_PARAMETER = "POLARITY {polarity}"',
                ],
                pin=group.pin,
            )
        ]
    if isinstance(group, Interrupt):
        return [
            _Decl(
                attrs=[
                    "X_INTERFACE_INFO = "
                    f'"xilinx.com:signal:interrupt:1.0 {group.pin.name} INTERRUPT"',
                    f'X_INTERFACE_PARAMETER = "SENSITIVITY {group.sensitivity}"',
                ],
                pin=group.pin,
            )
        ]
    if isinstance(group, Wire):
        return [_Decl(pin=group.pin, comment=group.comment)]
    raise TypeError(f"not an interface group: {group!r}")


def render_verilog_top(*, top: str, inner: str, groups, description: str = "") -> str:
    """Verilog-2001 text of module ``top`` wrapping one instance ``u_inner`` of ``inner``."""
    decls = [d for g in groups for d in _decls(g)]
    names = [d.pin.name for d in decls]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ValueError(f"{top}: port names used twice: {dup}")
    lines = [
        "// SPDX-License-Identifier: MIT",
        f"// {top}: Vivado top (Verilog-2001, no logic) around {inner}.",
        "// Generated by octofuzz hw.verilog_top; do not edit.",
    ]
    lines += [f"// {line}" for line in description.splitlines() if line]
    lines += ["`default_nettype none", f"module {top} ("]
    for k, d in enumerate(decls):
        if d.comment:
            lines.append(f"  // {d.comment}")
        for a in d.attrs:
            lines.append(f"  (* {a} *)")
        rng = f"[{d.pin.width - 1}:0]" if d.pin.width > 1 else ""
        sep = "," if k < len(decls) - 1 else ""
        lines.append(f"  {d.pin.direction:6s} wire {rng:7s} {d.pin.name}{sep}".rstrip())
    lines += [");", "", f"  {inner} u_inner ("]
    for k, d in enumerate(decls):
        sep = "," if k < len(decls) - 1 else ""
        lines.append(f"    .{d.pin.inner or d.pin.name}({d.pin.name}){sep}")
    lines += ["  );", "endmodule", "`default_nettype wire", ""]
    return "\n".join(lines)
