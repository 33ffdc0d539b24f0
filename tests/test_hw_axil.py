# SPDX-License-Identifier: MIT
"""AXI4-Lite wrapper (Amaranth simulator) and the register map rendered from one description."""

import re

import numpy as np
import pytest
from axil_sim import edge, read, reset, simulate, write
from hw_fixtures import constants_for, write_tiny

from octofuzz.golden.fixed import FixedModel
from octofuzz.hw.axil import AxiLiteFuzzy
from octofuzz.hw.build import make_core
from octofuzz.hw.plans import plan_for
from octofuzz.hw.regmap import (
    MAGIC,
    config_id,
    fuzzy_register_map,
    hash_word,
    render_c_header,
    render_markdown,
    version_word,
)


def make_map(c, schedule):
    return fuzzy_register_map(
        c,
        core="octofuzz_tiny",
        spec_sha256="ab" * 32,
        config_sha256="cd" * 32,
        latency=schedule.latency,
        ii=schedule.ii,
    )


def test_axil_inference_matches_golden(tmp_path):
    c = constants_for(*write_tiny(tmp_path, arch="wavg"))
    core = make_core(c)
    rmap = make_map(c, core)
    dut = AxiLiteFuzzy(core=core, regmap=rmap)
    off = {r.name: r.offset for r in rmap.registers}
    xs = [(-32, 31), (0, 0), (5, -9), (31, 31), (-17, 3)]
    want = FixedModel(c).infer_raw(np.array(xs))
    seen = {}

    async def axi_read(ctx, dut, addr):
        value, resp = await read(ctx, dut, addr)
        assert resp == 0
        return value

    async def axi_write(ctx, dut, addr, data, strb=0xF):
        assert await write(ctx, dut, addr, data, strb) == 0

    async def bench(ctx):
        await reset(ctx, dut)
        seen["magic"] = await axi_read(ctx, dut, off["MAGIC"])
        seen["id"] = await axi_read(ctx, dut, off["ID"])
        await axi_write(ctx, dut, off["SCRATCH"], 0x12345678)
        await axi_write(ctx, dut, off["SCRATCH"], 0xAB000000, strb=0b1000)
        seen["scratch"] = await axi_read(ctx, dut, off["SCRATCH"])
        seen["unmapped"] = await axi_read(ctx, dut, 0xFFC)
        await axi_write(ctx, dut, off["CTRL"], 0b10)  # IRQ_EN
        results = []
        for a, b in xs:
            await axi_write(ctx, dut, off["IN_A"], a)
            await axi_write(ctx, dut, off["IN_B"], b)
            await axi_write(ctx, dut, off["CTRL"], 0b11)  # START, keep IRQ_EN
            for _ in range(200):
                if ctx.get(dut.irq):
                    break
                await edge(ctx, dut)
            status = await axi_read(ctx, dut, off["STATUS"])
            out = await axi_read(ctx, dut, off["OUT_Y"])
            flags = await axi_read(ctx, dut, off["FLAGS"])
            await axi_write(ctx, dut, off["STATUS"], 0b10)  # clear DONE
            cleared = await axi_read(ctx, dut, off["STATUS"])
            results.append((status, out, flags, cleared, ctx.get(dut.irq)))
        seen["results"] = results

    simulate(dut, bench)
    assert seen["magic"] == MAGIC == 0x4F465A31
    assert seen["id"] == config_id("ab" * 32, "cd" * 32)
    assert seen["scratch"] == 0xAB345678
    assert seen["unmapped"] == 0
    for k, (status, out, flags, cleared, irq) in enumerate(seen["results"]):
        assert status == 0b10  # DONE, not BUSY
        signed_out = out - (1 << 32) if out & (1 << 31) else out  # sign-extended register
        assert signed_out == want.outputs_raw[k, 0]
        expect_flags = int(want.input_saturated[k, 0]) | int(want.input_saturated[k, 1]) << 1
        expect_flags |= int(want.no_rule_fired[k]) << 2
        assert flags == expect_flags
        assert cleared == 0 and irq == 0


def test_config_id_is_sha256_of_both_hashes():
    # known answers from coreutils: printf '%s%s' 000...0 fff...f | sha256sum (64 each)
    spec, cfg = "0" * 64, "f" * 64
    assert config_id(spec, cfg) == 0xE2BD2DCE
    assert config_id(cfg, spec) == 0x667DD4A3
    assert hash_word("b89a26836c318eae90526433c420730fd8da2300c202b9c3cdb24b858bb533b3") == (
        0xB89A2683
    )


def test_version_word_packs_major_minor_patch():
    assert version_word("0.1.0") == 0x000100
    assert version_word("2.15.3") == 0x020F03
    assert version_word("1.2") == 0x010200
    assert version_word("1.2.3rc1") == 0x010203
    assert version_word("300.1.1") == 0xFF0101


def test_header_and_markdown_agree(tmp_path):
    c = constants_for(*write_tiny(tmp_path, arch="centroid"))
    plan = plan_for(c)  # only the schedule is needed: no core is built
    rmap = make_map(c, plan)
    header = render_c_header([rmap])
    table = render_markdown([rmap])
    offsets_h = dict(re.findall(r"#define OFZ_TINY_(\w+)_OFFSET 0x([0-9A-F]+)u", header))
    offsets_md = dict(
        (name, off) for off, name in re.findall(r"\| 0x([0-9A-F]+) \| `(\w+)` \|", table)
    )
    assert offsets_h == {k: v for k, v in offsets_md.items()}
    assert offsets_h["MAGIC"] == "000" and offsets_h["IN_A"] == "040"
    assert offsets_h["OUT_Y"] == "060"
    assert "#define OFZ_TINY_CTRL_START_MASK 0x00000001u" in header
    assert "#define OFZ_TINY_FLAGS_NO_RULE_FIRED_MASK 0x00000004u" in header
    info = 2 | 1 << 8 | 0 << 16  # two inputs, one output, centroid
    assert f"#define OFZ_TINY_INFO_VALUE 0x{info:08X}u" in header


def test_c_header_compiles_with_every_register(tmp_path):
    """The header is C: gcc -fsyntax-only -Wall -Werror accepts it and every macro is a constant.

    A description that holds ``*/`` (the STATUS text names ``OUT_*/FLAGS``) once ended its
    comment early; the check compiles a file that uses each ``_OFFSET`` macro.
    """
    import shutil
    import subprocess

    compiler = shutil.which("gcc") or shutil.which("cc")
    assert compiler, "a C compiler is needed (Verilator needs one too)"
    c = constants_for(*write_tiny(tmp_path, arch="wavg"))
    plan = plan_for(c)  # only the schedule is needed: no core is built
    header = render_c_header([make_map(c, plan)])
    assert "OUT_*/FLAGS" not in header
    (tmp_path / "octofuzz_regs.h").write_text(header)
    macros = re.findall(r"#define (OFZ_\w+_OFFSET) ", header)
    assert len(macros) >= 9
    body = "\n".join(f"unsigned v{i} = {m};" for i, m in enumerate(macros))
    (tmp_path / "use.c").write_text(f'#include "octofuzz_regs.h"\n{body}\n')
    run = subprocess.run(
        [compiler, "-std=c99", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "use.c"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr


def test_c_header_q_format_helpers_convert_like_golden(tmp_path):
    """The header's ``_FROM_REAL`` / ``_TO_REAL`` macros, compiled and run, against
    golden's QFormat (half-up on the magnitude, saturating) on both sides of each tie."""
    import shutil
    import subprocess
    from fractions import Fraction

    compiler = shutil.which("gcc") or shutil.which("cc")
    assert compiler
    c = constants_for(*write_tiny(tmp_path, arch="wavg"))
    plan = plan_for(c)  # only the schedule is needed: no core is built
    header = render_c_header([make_map(c, plan)])
    fmt_in, fmt_out = c.input_formats[0], c.output_formats[0]
    assert f"#define OFZ_TINY_IN_A_FRAC_BITS {fmt_in.frac_bits}u" in header
    assert f"#define OFZ_TINY_IN_A_SIGNED {int(fmt_in.signed)}" in header
    assert f"#define OFZ_TINY_OUT_Y_FRAC_BITS {fmt_out.frac_bits}u" in header
    lsb = 1.0 / (1 << fmt_in.frac_bits)
    xs = [0.0, lsb / 2, -lsb / 2, 1.5 * lsb, -1.5 * lsb, 0.49 * lsb, 3.3, -3.3, 1e9, -1e9]
    words = [0, 1, 0xFFFF_FFFF, 0xFFFF_FFF0, 0x7F, 0x80]
    body = ["#include <stdio.h>", '#include "octofuzz_regs.h"', "int main(void) {"]
    body += [f'    printf("%u\\n", (unsigned)OFZ_TINY_IN_A_FROM_REAL({x!r}));' for x in xs]
    body += [f'    printf("%.17g\\n", OFZ_TINY_OUT_Y_TO_REAL({w}u));' for w in words]
    body += ["    return 0;", "}"]
    (tmp_path / "octofuzz_regs.h").write_text(header)
    (tmp_path / "q.c").write_text("\n".join(body) + "\n")
    build = subprocess.run(
        [compiler, "-std=c99", "-Wall", "-Wextra", "-Werror", "q.c", "-o", "q"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stderr
    out = subprocess.run(["./q"], cwd=tmp_path, capture_output=True, text=True).stdout.split()
    mask = (1 << fmt_in.width) - 1
    want_in = [fmt_in.raw_from_fraction(Fraction(x), "half-up") & mask for x in xs]
    assert [int(v) for v in out[: len(xs)]] == want_in
    w = fmt_out.width
    for word, text in zip(words, out[len(xs) :], strict=True):
        raw = word & ((1 << w) - 1)
        if fmt_out.signed and raw >> (w - 1):
            raw -= 1 << w
        assert float(text) == raw / (1 << fmt_out.frac_bits)


@pytest.mark.filterwarnings("ignore:.*created but never used")
def test_bus_top_refuses_an_unknown_plant(tmp_path):
    c = constants_for(*write_tiny(tmp_path, arch="wavg"))
    core = make_core(c)
    rmap = make_map(c, core)
    with pytest.raises(ValueError, match=r"unknown plant \['typo'\] \(known: .*'busy_timeout'"):
        AxiLiteFuzzy(core=core, regmap=rmap, plant={"typo", "clear_wins"})
    AxiLiteFuzzy(core=core, regmap=rmap, plant={"busy_timeout", "clear_wins"})  # both known
