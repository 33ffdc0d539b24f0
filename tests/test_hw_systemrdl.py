# SPDX-License-Identifier: MIT
"""octofuzz.hw.systemrdl: the ``.rdl`` compiles with systemrdl-compiler and says what the register
map says (every address, width, access type, reset); the PeakRDL exporters run on it."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
from peakrdl_ipxact import IPXACTExporter
from peakrdl_markdown import MarkdownExporter
from systemrdl import RDLCompiler
from systemrdl.rdltypes import AccessType, OnWriteType

from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.hopfield_spec import load_hopfield_spec
from octofuzz.golden.spec_loader import load_spec
from octofuzz.hw.hopfield import core_layouts
from octofuzz.hw.hopfield_axil import hopfield_register_map
from octofuzz.hw.regmap import fuzzy_register_map
from octofuzz.hw.systemrdl import UDP_FRAC_BITS, UDP_SIGNED, render_systemrdl

#: What each access type of docs/hardware.md means in SystemRDL (sw access, onwrite, hwset,
#: singlepulse), written from the SystemRDL 2.0 standard, not read from hw/systemrdl.py.
SEMANTICS = {
    "ro": (AccessType.r, None, False, False),
    "rw": (AccessType.rw, None, False, False),
    "w1s": (AccessType.w, None, False, True),
    "w1c": (AccessType.rw, OnWriteType.woclr, True, False),
}


def _fuzzy_map(config: str):
    spec = load_spec("paper")
    cfg = load_fixed_config(config, spec)
    constants = build_constants(spec, cfg)
    name = "octofuzz_" + cfg.name.replace("-", "_")
    return fuzzy_register_map(
        constants,
        core=name,
        spec_sha256=spec.source_sha256,
        config_sha256=cfg.source_sha256,
        latency=7,
        ii=32,
    )


def _hopfield_map():
    spec = load_hopfield_spec("hopfield-paper")
    inputs, outputs = core_layouts(spec)
    return hopfield_register_map(
        spec, core="octofuzz_hopfield_paper", input_layout=inputs, output_layout=outputs
    )


MAPS = {
    "paper-q": lambda: _fuzzy_map("paper-q"),
    "paper-q-wavg": lambda: _fuzzy_map("paper-q-wavg"),
    "hopfield-paper": _hopfield_map,
}


def compile_rdl(path):
    rdlc = RDLCompiler()
    rdlc.compile_file(str(path))
    return rdlc.elaborate()


@pytest.fixture(scope="module", params=sorted(MAPS))
def compiled(request, tmp_path_factory):
    rmap = MAPS[request.param]()
    path = tmp_path_factory.mktemp("rdl") / f"{rmap.core}.rdl"
    path.write_text(render_systemrdl(rmap))
    return rmap, path, compile_rdl(path)


def test_every_register_and_field_matches_the_map(compiled):
    rmap, _path, root = compiled
    top = root.top
    assert top.inst_name == rmap.core
    regs = {r.inst_name: r for r in top.registers()}
    assert sorted(regs) == sorted(r.name for r in rmap.registers)
    for reg in rmap.registers:
        node = regs[reg.name]
        assert node.absolute_address == reg.offset, reg.name
        assert node.get_property("regwidth") == 32
        fields = {f.inst_name: f for f in node.fields()}
        assert sorted(fields) == sorted(f.name for f in reg.fields), reg.name
        for field in reg.fields:
            f = fields[field.name]
            where = f"{reg.name}.{field.name}"
            assert (f.lsb, f.width) == (field.lsb, field.width), where
            sw, onwrite, hwset, pulse = SEMANTICS[field.access]
            assert f.get_property("sw") == sw, where
            assert f.get_property("onwrite") == onwrite, where
            assert f.get_property("hwset") == hwset, where
            assert f.get_property("singlepulse") == pulse, where
            assert f.get_property("hwclr") == field.hw_clear, where
            if reg.value is not None:  # a constant: its bits are the reset value
                assert f.get_property("reset") == (reg.value >> field.lsb) & (
                    (1 << field.width) - 1
                ), where
            elif field.access == "ro":  # driven by the hardware: no reset
                assert f.get_property("reset") is None, where
            else:
                assert f.get_property("reset") == field.reset, where
            if field.irq_enable:
                enable = f.get_property("enable")
                assert enable.get_path().endswith(field.irq_enable), where
            if field.fmt is not None:
                assert f.get_property(UDP_FRAC_BITS) == field.fmt.frac_bits, where
                assert f.get_property(UDP_SIGNED) == field.fmt.signed, where


def test_magic_word_is_the_ascii_the_docs_give(compiled):
    rmap, _path, root = compiled
    magic = root.top.get_child_by_name("MAGIC").get_child_by_name("MAGIC")
    text = {"octofuzz_hopfield_paper": b"OFH1"}.get(rmap.core, b"OFZ1")
    assert magic.get_property("reset") == int.from_bytes(text, "big")


def test_a_changed_offset_is_caught(compiled, tmp_path):
    """The cross-check can fail: the same text with OUT_* one word further is not the map."""
    rmap, path, _root = compiled
    last = max(rmap.registers, key=lambda r: r.offset)
    at = f"}} {last.name} @ 0x"
    text = path.read_text().replace(f"{at}{last.offset:03X};", f"{at}{last.offset + 0x100:03X};")
    moved = tmp_path / "moved.rdl"
    moved.write_text(text)
    node = compile_rdl(moved).top.get_child_by_name(last.name)
    assert node.absolute_address != last.offset


def test_peakrdl_exporters_run(compiled, tmp_path):
    rmap, path, root = compiled
    xml = tmp_path / f"{rmap.core}.xml"
    IPXACTExporter().export(root.top, str(xml))
    ns = {"ipxact": "http://www.accellera.org/XMLSchema/IPXACT/1685-2014"}
    tree = ET.parse(xml)
    offsets = {
        r.findtext("ipxact:name", namespaces=ns): int(
            r.findtext("ipxact:addressOffset", namespaces=ns).replace("'h", "0x"), 0
        )
        for r in tree.iterfind(".//ipxact:register", ns)
    }
    assert offsets == {r.name: r.offset for r in rmap.registers}
    md = tmp_path / f"{rmap.core}.md"
    MarkdownExporter().export(root.top, str(md))
    text = md.read_text()
    for reg in rmap.registers:
        assert reg.name in text
