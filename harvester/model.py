# SPDX-License-Identifier: MIT
"""The paper's electromagnetic energy harvester (section 3.2) and its energy budget.

Equation 1, the open-circuit EMF of a coil of ``N`` turns on a core of
cross-section ``A`` and relative permeability ``mu_r`` in an external field of
flux density ``B`` alternating at ``omega``::

    V = N * omega * A * B * mu_r          [V]   (RMS when B is RMS)

Equation 2, the power a matched resistive load takes, per harvester volume::

    D = (V**2 / (4 * R)) / Har_Vol        [W/m^3]

``R`` comes from the wire length that the turns and the core's perimeter imply.
Parameters live in a TOML spec (built-in ``harvester-paper`` =
``golden/specs/harvester/harvester-paper.toml``), each named with its unit; see
``docs/harvester.md`` for the derivation of the values the paper leaves out.
Spec problems raise :class:`octofuzz.golden.errors.SpecError` as one line
``FILE: FIELD: reason``; bad overrides raise :class:`octofuzz.golden.errors.UserError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from octofuzz.golden.errors import SpecError, UserError, shown_key
from octofuzz.golden.spec_source import load_source

__all__ = [
    "MU_0_H_PER_M",
    "G_M_PER_S2",
    "CoreSpec",
    "CoilSpec",
    "LineSpec",
    "AirframeSpec",
    "BatterySpec",
    "HarvesterSpec",
    "Winding",
    "HarvesterReport",
    "load_harvester_spec",
    "with_overrides",
    "check_turns",
    "check_field_uT",
    "max_linear_field_uT",
    "angular_frequency_rad_s",
    "induced_voltage_V",
    "matched_load_power_W",
    "power_density_W_per_m3",
    "cross_section_for_voltage_m2",
    "winding",
    "coil_inductance_H",
    "line_current_for_reference_A",
    "line_field_uT",
    "hover_power_W",
    "usable_energy_J",
    "flight_time_gain_s",
    "evaluate",
    "format_report",
    "PaperCandidate",
    "paper_candidates",
]

#: Vacuum permeability (H/m), CODATA 2018 value.
MU_0_H_PER_M = 1.25663706212e-6
#: Standard gravity (m/s^2).
G_M_PER_S2 = 9.80665

_SHAPES = ("circle", "square")
_TURN_LENGTHS = ("core_perimeter", "layered_mean")
_VOLUMES = ("core", "coil_envelope")


# --------------------------------------------------------------------------- spec


@dataclass(frozen=True)
class CoreSpec:
    """Ferromagnetic core: ``shape`` is ``circle`` or ``square``; lengths in metres."""

    material: str
    relative_permeability: float
    conductivity_S_per_m: float
    saturation_flux_density_T: float
    density_kg_per_m3: float
    shape: str
    cross_section_m2: float
    length_m: float
    air_gap_mm: float


@dataclass(frozen=True)
class CoilSpec:
    """Winding: turns, wire, and how the wire length and the volume are counted."""

    turns: int
    wire_diameter_mm: float
    wire_resistance_ohm_per_m: float
    wire_density_kg_per_m3: float
    turn_length: str
    volume: str


@dataclass(frozen=True)
class LineSpec:
    """Flat balanced three-phase line; current scaled to give ``reference_field_uT``."""

    conductor_height_m: float
    phase_spacing_m: float
    reference_height_m: float
    reference_field_uT: float


@dataclass(frozen=True)
class AirframeSpec:
    """Octocopter for the hover-power estimate (momentum theory with a figure of merit)."""

    mass_kg: float
    payload_kg: float
    rotors: int
    rotor_max_thrust_kg: float
    propeller_diameter_m: float
    figure_of_merit: float
    drive_efficiency: float
    air_density_kg_per_m3: float


@dataclass(frozen=True)
class BatterySpec:
    """LiPo packs: energy = packs * capacity * cells * cell voltage * usable fraction."""

    packs: int
    capacity_mAh: float
    cells_in_series: int
    cell_nominal_V: float
    usable_fraction: float


@dataclass(frozen=True)
class HarvesterSpec:
    """Everything equations 1-2 and the budget need; ``source`` names the file."""

    name: str
    description: str
    count: int
    frequency_Hz: float
    flux_density_uT: float
    core: CoreSpec
    coil: CoilSpec
    line: LineSpec
    airframe: AirframeSpec
    battery: BatterySpec
    paper_voltage_mV: float | None
    paper_density_mW_per_cm3: float | None
    source: str
    paper_turns: int | None = None
    paper_flux_density_uT: float | None = None

    def is_paper_case(self) -> bool:
        """True when turns and field are those the ``[paper]`` figures belong to (or unstated)."""
        return (self.paper_turns is None or self.paper_turns == self.coil.turns) and (
            self.paper_flux_density_uT is None or self.paper_flux_density_uT == self.flux_density_uT
        )


#: Largest magnitude of a number in a harvester spec, and of a count (turns, packs, ...):
#: the equations' products stay far inside float64.
MAX_MAGNITUDE = 1e12
MAX_COUNT = 10**9


class _Reader:
    """Typed access to a parsed TOML table with ``FILE: FIELD: reason`` errors."""

    def __init__(self, data: dict[str, Any], label: str):
        self.data = data
        self.label = label
        self.known: dict[str, list[str]] = {}  # section -> keys asked for

    def refuse_unknown(self) -> None:
        """Refuse a table or key no reader asked for (a misspelt key would be ignored)."""
        for section, table in self.data.items():
            if section not in self.known:
                allowed = ", ".join(self.known)
                raise self._fail(shown_key(section), f"unknown table (allowed: {allowed})")
            for key in table:
                if key not in self.known[section]:
                    raise self._fail(
                        f"{section}.{shown_key(key)}",
                        f"unknown key (allowed: {', '.join(self.known[section])})",
                    )

    def _fail(self, field: str, reason: str) -> SpecError:
        return SpecError(f"{self.label}: {field}: {reason}")

    def _raw(self, field: str, what: str, default: Any = ...) -> Any:
        section, key = field.split(".")
        self.known.setdefault(section, []).append(key)
        table = self.data.get(section)
        if table is None:
            if default is not ...:
                return default
            raise self._fail(field, f"missing ([{section}] table absent; {what})")
        if not isinstance(table, dict):
            raise self._fail(section, "must be a table")
        if key not in table:
            if default is not ...:
                return default
            raise self._fail(field, f"missing ({what})")
        return table[key]

    def number(
        self,
        field: str,
        what: str,
        *,
        low: float = 0.0,
        closed: bool = False,
        high: float | None = None,
        default: Any = ...,
    ) -> float:
        """A finite float; ``> low`` (or ``>= low`` when ``closed``), ``<= high``."""
        value = self._raw(field, what, default)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self._fail(field, f"expected a number ({what}), got {value!r}")
        try:
            value = float(value)
        except OverflowError:  # a TOML integer beyond float64
            value = math.inf
        if not math.isfinite(value):
            raise self._fail(field, f"must be finite, got {value}")
        if abs(value) > MAX_MAGNITUDE:
            raise self._fail(field, f"must be <= {MAX_MAGNITUDE:g} ({what}), got {value:g}")
        if value < low or (value == low and not closed):
            bound = f">= {low:g}" if closed else f"> {low:g}"
            raise self._fail(field, f"must be {bound} ({what}), got {value:g}")
        if high is not None and value > high:
            raise self._fail(field, f"must be <= {high:g} ({what}), got {value:g}")
        return value

    def integer(self, field: str, what: str, *, default: Any = ...) -> int:
        value = self._raw(field, what, default)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, int):
            raise self._fail(field, f"expected a whole number ({what}), got {value!r}")
        if not 1 <= value <= MAX_COUNT:
            raise self._fail(field, f"must be in [1, {MAX_COUNT:g}] ({what}), got {value:.20g}")
        return value

    def text(
        self, field: str, what: str, *, choices: tuple[str, ...] | None = None, default: Any = ...
    ) -> str:
        value = self._raw(field, what, default)
        if not isinstance(value, str):
            raise self._fail(field, f"expected a string ({what}), got {value!r}")
        if choices is not None and value not in choices:
            raise self._fail(field, f"must be one of {', '.join(choices)}, got {value!r}")
        return value


def load_harvester_spec(path_or_name: str | Path = "harvester-paper") -> HarvesterSpec:
    """Load and validate a harvester TOML (a path or a built-in name)."""
    src = load_source(path_or_name, "harvester")
    source, label = src.source, src.label
    r = _Reader(src.toml(), label)
    core = CoreSpec(
        material=r.text("core.material", "core material", default="unnamed"),
        relative_permeability=r.number(
            "core.relative_permeability", "mu_r, dimensionless", low=1.0, closed=True
        ),
        conductivity_S_per_m=r.number("core.conductivity_S_per_m", "S/m", closed=True, default=0.0),
        saturation_flux_density_T=r.number("core.saturation_flux_density_T", "tesla", high=3.0),
        density_kg_per_m3=r.number("core.density_kg_per_m3", "kg/m^3"),
        shape=r.text("core.shape", "cross-section shape", choices=_SHAPES),
        cross_section_m2=r.number("core.cross_section_m2", "core cross-section A, m^2"),
        length_m=r.number("core.length_m", "core and coil length, m"),
        air_gap_mm=r.number("core.air_gap_mm", "mm", closed=True, default=0.0),
    )
    coil = CoilSpec(
        turns=r.integer("coil.turns", "number of turns N"),
        wire_diameter_mm=r.number("coil.wire_diameter_mm", "mm"),
        wire_resistance_ohm_per_m=r.number("coil.wire_resistance_ohm_per_m", "ohm/m"),
        wire_density_kg_per_m3=r.number("coil.wire_density_kg_per_m3", "kg/m^3"),
        turn_length=r.text("coil.turn_length", "wire length model", choices=_TURN_LENGTHS),
        volume=r.text("coil.volume", "Har_Vol model", choices=_VOLUMES),
    )
    line = LineSpec(
        conductor_height_m=r.number("line.conductor_height_m", "m"),
        phase_spacing_m=r.number("line.phase_spacing_m", "m"),
        reference_height_m=r.number("line.reference_height_m", "m", closed=True),
        reference_field_uT=r.number("line.reference_field_uT", "uT"),
    )
    if line.reference_height_m >= line.conductor_height_m:
        raise r._fail("line.reference_height_m", "must be below line.conductor_height_m")
    airframe = AirframeSpec(
        mass_kg=r.number("airframe.mass_kg", "kg"),
        payload_kg=r.number("airframe.payload_kg", "kg", closed=True),
        rotors=r.integer("airframe.rotors", "rotor count"),
        rotor_max_thrust_kg=r.number("airframe.rotor_max_thrust_kg", "kgf per rotor"),
        propeller_diameter_m=r.number("airframe.propeller_diameter_m", "m"),
        figure_of_merit=r.number("airframe.figure_of_merit", "0..1", high=1.0),
        drive_efficiency=r.number("airframe.drive_efficiency", "0..1", high=1.0),
        air_density_kg_per_m3=r.number("airframe.air_density_kg_per_m3", "kg/m^3"),
    )
    battery = BatterySpec(
        packs=r.integer("battery.packs", "pack count"),
        capacity_mAh=r.number("battery.capacity_mAh", "mAh per pack"),
        cells_in_series=r.integer("battery.cells_in_series", "LiPo cells per pack"),
        cell_nominal_V=r.number("battery.cell_nominal_V", "V per cell", high=5.0),
        usable_fraction=r.number("battery.usable_fraction", "0..1", high=1.0),
    )
    spec = HarvesterSpec(
        name=r.text("harvester.name", "spec name"),
        description=r.text("harvester.description", "one line", default=""),
        count=r.integer("harvester.count", "harvesters on the airframe"),
        frequency_Hz=r.number("grid.frequency_Hz", "grid frequency, Hz", high=1e6),
        flux_density_uT=r.number("field.flux_density_uT", "RMS flux density B, uT"),
        core=core,
        coil=coil,
        line=line,
        airframe=airframe,
        battery=battery,
        paper_voltage_mV=r.number("paper.voltage_mV", "mV", default=None),
        paper_density_mW_per_cm3=r.number("paper.density_mW_per_cm3", "mW/cm^3", default=None),
        source=source,
        paper_turns=r.integer("paper.turns", "turns of the paper's case", default=None),
        paper_flux_density_uT=r.number("paper.flux_density_uT", "uT", default=None),
    )
    r.refuse_unknown()
    check_field_uT(
        spec.flux_density_uT, spec, label=f"{label}: field.flux_density_uT", error=SpecError
    )
    return spec


def max_linear_field_uT(spec: HarvesterSpec) -> float:
    """Largest external RMS field (uT) whose core flux ``mu_r * B`` stays below saturation."""
    return spec.core.saturation_flux_density_T / spec.core.relative_permeability * 1e6


def check_turns(turns: int, *, label: str = "--turns") -> int:
    """``turns`` if it is a whole number >= 1, else a one-line :class:`UserError`."""
    if isinstance(turns, bool) or not isinstance(turns, int | np.integer):
        raise UserError(f"{label}: expected a whole number of turns, got {turns!r}")
    if turns <= 0:
        raise UserError(f"{label}: the number of turns must be >= 1, got {turns}")
    return int(turns)


def check_field_uT(
    field_uT: float,
    spec: HarvesterSpec,
    *,
    label: str = "--field-uT",
    error: type[UserError] = UserError,
) -> float:
    """``field_uT`` if it is > 0 and keeps the core below saturation, else one-line error."""
    if not isinstance(field_uT, int | float) or not math.isfinite(field_uT):
        raise error(f"{label}: expected a finite field in uT, got {field_uT!r}")
    if field_uT <= 0:
        raise error(f"{label}: the field must be > 0 uT, got {field_uT:g}")
    limit = max_linear_field_uT(spec)
    if field_uT > limit:
        core_T = spec.core.relative_permeability * field_uT * 1e-6
        raise error(
            f"{label}: {field_uT:g} uT would put {core_T:.3g} T in the core (mu_r "
            f"{spec.core.relative_permeability:g}), beyond its "
            f"{spec.core.saturation_flux_density_T:g} T saturation: equation 1 holds only up to "
            f"{limit:.4g} uT"
        )
    return float(field_uT)


def with_overrides(
    spec: HarvesterSpec, *, turns: int | None = None, field_uT: float | None = None
) -> HarvesterSpec:
    """``spec`` with the number of turns and/or the field replaced (validated)."""
    if turns is not None:
        spec = replace(spec, coil=replace(spec.coil, turns=check_turns(turns)))
    if field_uT is not None:
        spec = replace(spec, flux_density_uT=check_field_uT(field_uT, spec))
    return spec


# ---------------------------------------------------------------------- equations


def angular_frequency_rad_s(frequency_Hz):
    """``omega = 2 pi f`` (rad/s)."""
    return 2.0 * math.pi * np.asarray(frequency_Hz, dtype=float)


def induced_voltage_V(
    *, turns, omega_rad_s, cross_section_m2, flux_density_T, relative_permeability
):
    """Equation 1: ``V = N omega A B mu_r`` (V; RMS if B is RMS). Broadcasts over arrays."""
    return (
        np.asarray(turns, dtype=float)
        * omega_rad_s
        * cross_section_m2
        * flux_density_T
        * relative_permeability
    )


def matched_load_power_W(voltage_V, resistance_ohm):
    """Power into a load equal to the coil resistance: ``V^2 / (4 R)`` (W)."""
    return np.asarray(voltage_V, dtype=float) ** 2 / (4.0 * np.asarray(resistance_ohm))


def power_density_W_per_m3(voltage_V, resistance_ohm, volume_m3):
    """Equation 2: ``D = (V^2 / (4 R)) / Har_Vol`` (W/m^3; 1 W/m^3 = 1e-3 mW/cm^3)."""
    return matched_load_power_W(voltage_V, resistance_ohm) / volume_m3


def cross_section_for_voltage_m2(
    voltage_V, *, turns, omega_rad_s, flux_density_T, relative_permeability
):
    """Equation 1 solved for ``A`` (m^2)."""
    return voltage_V / (turns * omega_rad_s * flux_density_T * relative_permeability)


# ----------------------------------------------------------------------- geometry


@dataclass(frozen=True)
class Winding:
    """Coil geometry: close-wound layers of bare wire over the core, lengths in metres."""

    core_width_m: float  #: diameter (circle) or side (square) of the core
    core_perimeter_m: float
    turns_per_layer: int
    layers: int
    build_m: float  #: radial thickness of the winding
    wire_length_m: float
    resistance_ohm: float
    volume_m3: float  #: Har_Vol, per ``CoilSpec.volume``
    core_volume_m3: float
    envelope_volume_m3: float  #: core plus winding
    copper_mass_kg: float
    core_mass_kg: float


def winding(core: CoreSpec, coil: CoilSpec) -> Winding:
    """Wire length, resistance, volume and mass of the coil on ``core``.

    ``turn_length = "core_perimeter"``: every turn is as long as the core's
    perimeter (a single-layer estimate, the paper's level of detail).
    ``"layered_mean"``: turns lie in close-wound layers; a turn at radial offset
    ``t`` from a convex core is ``perimeter + 2 pi t`` long.
    """
    area = core.cross_section_m2
    if core.shape == "circle":
        width = math.sqrt(4.0 * area / math.pi)
        perimeter = math.pi * width
    else:
        width = math.sqrt(area)
        perimeter = 4.0 * width
    wire_d = coil.wire_diameter_mm * 1e-3
    per_layer = max(1, int(core.length_m / wire_d + 1e-9))
    full_layers, rest = divmod(coil.turns, per_layer)
    layers = full_layers + (1 if rest else 0)
    build = layers * wire_d
    if coil.turn_length == "core_perimeter":
        wire_length = coil.turns * perimeter
    else:
        offsets = (np.arange(layers) + 0.5) * wire_d
        counts = np.full(layers, per_layer, dtype=float)
        if rest:
            counts[-1] = rest
        wire_length = float(np.sum(counts * (perimeter + 2.0 * math.pi * offsets)))
    core_volume = area * core.length_m
    envelope = (area + perimeter * build + math.pi * build**2) * core.length_m
    volume = core_volume if coil.volume == "core" else envelope
    copper = wire_length * math.pi * (wire_d / 2.0) ** 2 * coil.wire_density_kg_per_m3
    return Winding(
        core_width_m=width,
        core_perimeter_m=perimeter,
        turns_per_layer=per_layer,
        layers=layers,
        build_m=build,
        wire_length_m=wire_length,
        resistance_ohm=wire_length * coil.wire_resistance_ohm_per_m,
        volume_m3=volume,
        core_volume_m3=core_volume,
        envelope_volume_m3=envelope,
        copper_mass_kg=copper,
        core_mass_kg=core_volume * core.density_kg_per_m3,
    )


def coil_inductance_H(core: CoreSpec, coil: CoilSpec) -> float:
    """Long-solenoid inductance ``mu_0 mu_r N^2 A / l`` (H); no demagnetisation, an upper bound."""
    return (
        MU_0_H_PER_M
        * core.relative_permeability
        * coil.turns**2
        * core.cross_section_m2
        / core.length_m
    )


# ---------------------------------------------------------------- field of a line


def _unit_line_field_T(x_m, y_m, line: LineSpec):
    """RMS |B| (T) at (x, y) for 1 A RMS per phase; conductors at (-s, h), (0, h), (s, h)."""
    x = np.asarray(x_m, dtype=float)
    y = np.asarray(y_m, dtype=float)
    bx = np.zeros(np.broadcast(x, y).shape, dtype=complex)
    by = np.zeros_like(bx)
    for k, xk in enumerate((-line.phase_spacing_m, 0.0, line.phase_spacing_m)):
        phasor = np.exp(-2j * math.pi * k / 3.0)
        dx, dy = x - xk, y - line.conductor_height_m
        r2 = dx**2 + dy**2
        scale = MU_0_H_PER_M / (2.0 * math.pi) * phasor / r2
        bx += -scale * dy
        by += scale * dx
    return np.sqrt(np.abs(bx) ** 2 + np.abs(by) ** 2)


def line_current_for_reference_A(line: LineSpec) -> float:
    """Phase current (A RMS) giving ``reference_field_uT`` at ``reference_height_m``, x = 0."""
    unit = float(_unit_line_field_T(0.0, line.reference_height_m, line))
    return line.reference_field_uT * 1e-6 / unit


def line_field_uT(height_m, line: LineSpec, *, x_m=0.0):
    """RMS field (uT) at ``height_m`` above ground under the calibrated line (ground ignored)."""
    current = line_current_for_reference_A(line)
    return _unit_line_field_T(x_m, height_m, line) * current * 1e6


# ------------------------------------------------------------------ energy budget


def hover_power_W(airframe: AirframeSpec, *, extra_mass_kg: float = 0.0) -> float:
    """Electrical hover power (W): momentum theory per rotor, divided by FM and drive efficiency.

    ``P = n * T_r^1.5 / sqrt(2 rho A_disk) / (FM * eta)`` with ``T_r = m g / n``.
    """
    mass = airframe.mass_kg + airframe.payload_kg + extra_mass_kg
    thrust_per_rotor = mass * G_M_PER_S2 / airframe.rotors
    disk = math.pi * (airframe.propeller_diameter_m / 2.0) ** 2
    ideal = thrust_per_rotor**1.5 / math.sqrt(2.0 * airframe.air_density_kg_per_m3 * disk)
    return airframe.rotors * ideal / (airframe.figure_of_merit * airframe.drive_efficiency)


def usable_energy_J(battery: BatterySpec) -> float:
    """Usable pack energy (J): packs * Ah * cells * V_cell * usable fraction * 3600."""
    return (
        battery.packs
        * battery.capacity_mAh
        * 1e-3
        * battery.cells_in_series
        * battery.cell_nominal_V
        * battery.usable_fraction
        * 3600.0
    )


def flight_time_gain_s(
    energy_J: float,
    hover_W: float,
    harvested_W: float,
    *,
    hover_with_harvesters_W: float | None = None,
) -> float:
    """Extra hover time (s) when ``harvested_W`` covers part of the hover power.

    ``E / (P' - P_h) - E / P`` where ``P'`` is the hover power with the
    harvesters' mass on board (``P`` if not given); written without the
    cancellation of two nearly equal flight times.
    """
    loaded = hover_W if hover_with_harvesters_W is None else hover_with_harvesters_W
    if harvested_W >= loaded:
        return math.inf
    return energy_J * (hover_W - loaded + harvested_W) / (hover_W * (loaded - harvested_W))


# ------------------------------------------------------------------------ report


@dataclass(frozen=True)
class HarvesterReport:
    """All figures for one spec; SI units unless the name says otherwise."""

    spec: HarvesterSpec
    omega_rad_s: float
    voltage_V: float
    winding: Winding
    power_W: float
    density_W_per_m3: float
    inductance_H: float
    reactance_ohm: float
    total_power_W: float
    hover_power_W: float
    hover_power_loaded_W: float
    rotor_hover_thrust_kg: float
    energy_J: float
    flight_time_s: float
    flight_time_gain_s: float
    net_flight_time_gain_s: float
    max_linear_field_uT: float

    def to_json_dict(self) -> dict[str, Any]:
        """Flat dict for ``--json``: the issue's five keys first, then the rest."""
        s, w = self.spec, self.winding
        return {
            "voltage_mV": self.voltage_V * 1e3,
            "resistance_ohm": w.resistance_ohm,
            "power_mW": self.power_W * 1e3,
            "density_mW_per_cm3": self.density_W_per_m3 * 1e-3,
            "flight_time_gain_s": self.flight_time_gain_s,
            "spec": s.name,
            "source": s.source,
            "turns": s.coil.turns,
            "field_uT": s.flux_density_uT,
            "frequency_Hz": s.frequency_Hz,
            "cross_section_m2": s.core.cross_section_m2,
            "wire_length_m": w.wire_length_m,
            "volume_cm3": w.volume_m3 * 1e6,
            "layers": w.layers,
            "inductance_H": self.inductance_H,
            "reactance_ohm": self.reactance_ohm,
            "harvesters": s.count,
            "total_power_mW": self.total_power_W * 1e3,
            "hover_power_W": self.hover_power_W,
            "harvested_fraction_of_hover": self.total_power_W / self.hover_power_W,
            "battery_energy_Wh": self.energy_J / 3600.0,
            "flight_time_s": self.flight_time_s,
            "added_mass_kg": s.count * (w.copper_mass_kg + w.core_mass_kg),
            "net_flight_time_gain_s": self.net_flight_time_gain_s,
            "max_linear_field_uT": self.max_linear_field_uT,
            "paper_voltage_mV": s.paper_voltage_mV,
            "paper_density_mW_per_cm3": s.paper_density_mW_per_cm3,
        }


def evaluate(spec: HarvesterSpec) -> HarvesterReport:
    """Equations 1-2 for one harvester, then eight of them against hover and the batteries."""
    omega = float(angular_frequency_rad_s(spec.frequency_Hz))
    voltage = float(
        induced_voltage_V(
            turns=spec.coil.turns,
            omega_rad_s=omega,
            cross_section_m2=spec.core.cross_section_m2,
            flux_density_T=spec.flux_density_uT * 1e-6,
            relative_permeability=spec.core.relative_permeability,
        )
    )
    w = winding(spec.core, spec.coil)
    power = float(matched_load_power_W(voltage, w.resistance_ohm))
    density = float(power_density_W_per_m3(voltage, w.resistance_ohm, w.volume_m3))
    inductance = coil_inductance_H(spec.core, spec.coil)
    total = spec.count * power
    hover = hover_power_W(spec.airframe)
    added = spec.count * (w.copper_mass_kg + w.core_mass_kg)
    hover_loaded = hover_power_W(spec.airframe, extra_mass_kg=added)
    energy = usable_energy_J(spec.battery)
    a = spec.airframe
    return HarvesterReport(
        spec=spec,
        omega_rad_s=omega,
        voltage_V=voltage,
        winding=w,
        power_W=power,
        density_W_per_m3=density,
        inductance_H=inductance,
        reactance_ohm=omega * inductance,
        total_power_W=total,
        hover_power_W=hover,
        hover_power_loaded_W=hover_loaded,
        rotor_hover_thrust_kg=(a.mass_kg + a.payload_kg) / a.rotors,
        energy_J=energy,
        flight_time_s=energy / hover,
        flight_time_gain_s=flight_time_gain_s(energy, hover, total),
        net_flight_time_gain_s=flight_time_gain_s(
            energy, hover, total, hover_with_harvesters_W=hover_loaded
        ),
        max_linear_field_uT=max_linear_field_uT(spec),
    )


def _vs_paper(value: float, paper: float | None, spec: HarvesterSpec) -> str:
    if paper is None or not spec.is_paper_case():
        return ""
    return f"   (paper {paper:g}: {100.0 * (value / paper - 1.0):+.1f} %)"


def format_report(rep: HarvesterReport) -> str:
    """Human-readable report of :func:`evaluate` (what ``octofuzz harvester`` prints)."""
    s, w, a, b = rep.spec, rep.winding, rep.spec.airframe, rep.spec.battery
    shape = "diameter" if s.core.shape == "circle" else "side"
    lines = [
        f"harvester spec {s.name} ({s.source})",
        f"  N = {s.coil.turns} turns, f = {s.frequency_Hz:g} Hz "
        f"(omega = {rep.omega_rad_s:.2f} rad/s), B = {s.flux_density_uT:g} uT RMS, "
        f"mu_r = {s.core.relative_permeability:g}",
        f"  core {s.core.shape}, A = {s.core.cross_section_m2:.4g} m^2 ({shape} "
        f"{w.core_width_m * 1e3:.3f} mm), length {s.core.length_m:g} m",
        f"  voltage (eq. 1)        {rep.voltage_V * 1e3:10.1f} mV RMS"
        + _vs_paper(rep.voltage_V * 1e3, s.paper_voltage_mV, s),
        f"  wire                   {w.wire_length_m:10.1f} m ({s.coil.turn_length}; "
        f"{w.layers} layers of {w.turns_per_layer} turns, build {w.build_m * 1e3:.2f} mm)",
        f"  resistance             {w.resistance_ohm:10.1f} ohm",
        f"  matched-load power     {rep.power_W * 1e3:10.4g} mW per harvester",
        f"  volume (Har_Vol)       {w.volume_m3 * 1e6:10.4g} cm^3 ({s.coil.volume})",
        f"  power density (eq. 2)  {rep.density_W_per_m3 * 1e-3:10.3f} mW/cm^3"
        + _vs_paper(rep.density_W_per_m3 * 1e-3, s.paper_density_mW_per_cm3, s),
        f"  inductance             {rep.inductance_H:10.3g} H (reactance {rep.reactance_ohm:.4g} "
        f"ohm: V^2/4R needs a tuned, conjugate-matched load)",
        f"  linear up to           {rep.max_linear_field_uT:10.1f} uT (core saturation "
        f"{s.core.saturation_flux_density_T:g} T)",
        "energy budget",
        f"  {s.count} harvesters           {rep.total_power_W * 1e3:10.4g} mW",
        f"  hover power            {rep.hover_power_W:10.1f} W ({a.mass_kg + a.payload_kg:g} kg, "
        f"{a.rotors} x {a.propeller_diameter_m:g} m rotors, FM {a.figure_of_merit:g}, "
        f"drive {a.drive_efficiency:g}; {rep.rotor_hover_thrust_kg:.2f} of "
        f"{a.rotor_max_thrust_kg:g} kg per rotor)",
        f"  harvest / hover        {rep.total_power_W / rep.hover_power_W:10.3g}",
        f"  batteries              {rep.energy_J / 3600.0:10.1f} Wh usable ({b.packs} x "
        f"{b.capacity_mAh:g} mAh {b.cells_in_series}S {b.cell_nominal_V:g} V/cell, "
        f"{b.usable_fraction:g} usable)",
        f"  hover time             {rep.flight_time_s:10.1f} s "
        f"({rep.flight_time_s / 60.0:.1f} min)",
        f"  flight time gained     {rep.flight_time_gain_s:10.3g} s (harvest at 100 % "
        f"conversion, field present all flight)",
        f"  net of their own mass  {rep.net_flight_time_gain_s:10.3g} s (coils + cores add "
        f"{s.count * (w.copper_mass_kg + w.core_mass_kg) * 1e3:.0f} g)",
    ]
    return "\n".join(lines)


# --------------------------------------------------------- reading the paper back


@dataclass(frozen=True)
class PaperCandidate:
    """One reading of the paper: A solved from the paper's voltage, then eq. 2."""

    frequency_Hz: float
    permeability: str  #: "relative" (mu_r) or "absolute" (mu_0 mu_r)
    shape: str
    turn_length: str
    volume: str
    cross_section_m2: float
    resistance_ohm: float
    volume_cm3: float
    density_mW_per_cm3: float


def paper_candidates(spec: HarvesterSpec) -> list[PaperCandidate]:
    """Every combination of the open choices, each forced to the paper's voltage.

    For each frequency (50, 60 Hz), permeability reading, core shape, wire-length
    and volume model, ``A`` is solved from ``spec.paper_voltage_mV`` and the power
    density follows; sorted by distance (log ratio) to ``spec.paper_density_mW_per_cm3``.
    """
    if spec.paper_voltage_mV is None or spec.paper_density_mW_per_cm3 is None:
        raise SpecError(f"{spec.source}: paper: voltage_mV and density_mW_per_cm3 needed")
    target_V = spec.paper_voltage_mV * 1e-3
    out = []
    for f in (50.0, 60.0):
        omega = float(angular_frequency_rad_s(f))
        for perm, mu in (
            ("relative", spec.core.relative_permeability),
            ("absolute", spec.core.relative_permeability * MU_0_H_PER_M),
        ):
            area = cross_section_for_voltage_m2(
                target_V,
                turns=spec.coil.turns,
                omega_rad_s=omega,
                flux_density_T=spec.flux_density_uT * 1e-6,
                relative_permeability=mu,
            )
            for shape in _SHAPES:
                core = replace(spec.core, shape=shape, cross_section_m2=area)
                for turn_length in _TURN_LENGTHS:
                    for volume in _VOLUMES:
                        coil = replace(spec.coil, turn_length=turn_length, volume=volume)
                        w = winding(core, coil)
                        d = float(power_density_W_per_m3(target_V, w.resistance_ohm, w.volume_m3))
                        out.append(
                            PaperCandidate(
                                f,
                                perm,
                                shape,
                                turn_length,
                                volume,
                                area,
                                w.resistance_ohm,
                                w.volume_m3 * 1e6,
                                d * 1e-3,
                            )
                        )
    target_D = spec.paper_density_mW_per_cm3
    out.sort(key=lambda c: abs(math.log(c.density_mW_per_cm3 / target_D)))
    return out
