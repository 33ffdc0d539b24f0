# SPDX-License-Identifier: MIT
"""RTL in the loop: the fuzzy core under Verilator as the controller, the plant in Python.

:func:`run_rtl_loop` emits the core for spec + fixed config (``hw/``), builds it once
through :func:`octofuzz.sim.runner.run_cocotb` (cached per RTL hash) and runs the cocotb test
:func:`closed_loop_with_rtl` of this module. That test is the same loop as
:func:`octofuzz.flight.closed_loop.run_closed_loop` with the same codec as the fixed-point loop
(:class:`octofuzz.flight.fixed_codec.FixedCodec`): each control step it quantises the
measurement, sends one word on the core's input stream (``i__valid`` / ``i__ready``,
``i__payload``), waits for the output word (``o__valid`` / ``o__ready``), decodes it
(payloads: :func:`octofuzz.golden.vectors.layout.fuzzy_layouts`) and applies it to the plant.
The trajectory and every raw word (inputs, outputs, flags) come back in an ``.npz``.

Environment of the cocotb test: ``OCTOFUZZ_CL_JOB`` = path of a JSON job file (spec,
fixed config, loop config as a dict, disturbance, seed, output path).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
from pathlib import Path

import numpy as np

from octofuzz.golden.atomic_write import atomic_path

__all__ = ["build_core", "run_rtl_loop", "closed_loop_with_rtl", "trace_to_npz", "trace_from_npz"]

_TRACE_ARRAYS = (
    "t_s",
    "theta_deg",
    "phi_deg",
    "q_deg_s",
    "p_deg_s",
    "eta_theta_deg",
    "eta_phi_deg",
    "drpm",
    "cmd_drpm",
)


def build_core(spec, fixed_config):
    """The Amaranth core for ``spec`` + config (:func:`octofuzz.hw.build.make_core`) and its
    constants."""
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.hw.build import make_core

    c = build_constants(spec, load_fixed_config(fixed_config, spec))
    return make_core(c), c


def trace_to_npz(path, trace, raw_columns, raw_rows) -> None:
    arrays = {k: getattr(trace, k) for k in _TRACE_ARRAYS}
    meta = {
        "control_period_s": trace.control_period_s,
        "onset_s": trace.onset_s,
        "disturbance": trace.disturbance,
        "raw_columns": list(raw_columns),
    }
    with atomic_path(path) as tmp:
        np.savez(tmp, raw_rows=raw_rows, meta=json.dumps(meta), **arrays)


def trace_from_npz(path):
    from octofuzz.flight.closed_loop import Trace

    with np.load(path) as z:
        meta = json.loads(str(z["meta"]))
        tr = Trace(
            **{k: z[k] for k in _TRACE_ARRAYS},
            control_period_s=meta["control_period_s"],
            onset_s=meta["onset_s"],
            disturbance=meta["disturbance"],
        )
        tr.controller_log = {"raw_columns": meta["raw_columns"], "raw_rows": z["raw_rows"]}
    return tr


@contextlib.contextmanager
def _quiet(log_path: Path):
    """Send the build's and the simulator's output (fd 1 and 2) to ``log_path``.

    ``OCTOFUZZ_VERBOSE=1`` keeps it on the terminal."""
    if os.environ.get("OCTOFUZZ_VERBOSE") == "1":
        yield
        return
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with open(log_path, "wb") as log:
        os.dup2(log.fileno(), 1)
        os.dup2(log.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])


def run_rtl_loop(
    *,
    spec_name: str,
    fixed_config: str,
    disturbance: str,
    cfg=None,
    seed: int = 0,
    work_dir: str | os.PathLike | None = None,
):
    """Run the loop with the RTL core as controller; returns a
    :class:`octofuzz.flight.closed_loop.Trace`.

    ``cfg`` is a :class:`octofuzz.flight.closed_loop.ClosedLoopConfig` (defaults if None)."""
    from octofuzz.flight.closed_loop import ClosedLoopConfig, config_to_dict
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.hw.emit import emit_sv
    from octofuzz.sim import runner

    cfg = cfg or ClosedLoopConfig()
    spec = load_spec(spec_name)
    core, constants = build_core(spec, fixed_config)
    tag = hashlib.sha256(f"{spec.source_sha256}|{constants.architecture}".encode()).hexdigest()
    name = f"cl_fuzzy_{constants.architecture}"
    work = Path(work_dir or runner.REPO_ROOT / "build" / "closed_loop" / "rtl") / tag[:12]
    work.mkdir(parents=True, exist_ok=True)
    sv = emit_sv(core, name=name, out_dir=work)
    out = work / f"run-{os.getpid()}-{disturbance}-{seed}.npz"

    def absolute(p):  # the simulator runs in its own directory
        return str(Path(p).resolve()) if p is not None and Path(p).exists() else p

    job = {
        "spec": absolute(spec_name),
        "fixed": absolute(str(fixed_config)),
        "config": config_to_dict(cfg),
        "disturbance": disturbance,
        "seed": seed,
        "out": str(out),
    }
    job_path = work / f"job-{os.getpid()}.json"
    job_path.write_text(json.dumps(job))
    log_path = work / f"sim-{os.getpid()}.log"
    try:
        with _quiet(log_path):
            runner.run_cocotb(
                name=name,
                sources=[sv],
                toplevel=name,
                test_module="octofuzz.flight.rtl",
                build_args=["--output-split", "0"],
                extra_env={"OCTOFUZZ_CL_JOB": str(job_path)},
                testcase="closed_loop_with_rtl",
            )
    except BaseException:
        tail = log_path.read_text(errors="replace").splitlines()[-40:]
        print("\n".join(tail), file=sys.stderr)
        raise
    tr = trace_from_npz(out)
    log_path.unlink()
    out.unlink()
    job_path.unlink()
    return tr


try:  # the cocotb test exists only when cocotb is importable (always, in this project)
    import cocotb
    from cocotb.clock import Clock
    from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge
except ImportError:  # pragma: no cover
    cocotb = None

if cocotb is not None:

    @cocotb.test()
    async def closed_loop_with_rtl(dut):
        """One closed-loop run, the DUT computing every control step."""
        from octofuzz.flight.closed_loop import ClosedLoop, config_from_dict
        from octofuzz.flight.controllers import FuzzyFixedController
        from octofuzz.golden.names import NO_RULE_FIRED, saturated_name
        from octofuzz.golden.spec_loader import load_spec
        from octofuzz.golden.vectors.layout import fuzzy_layouts

        job = json.loads(Path(os.environ["OCTOFUZZ_CL_JOB"]).read_text())
        cfg = config_from_dict(job["config"])
        spec = load_spec(job["spec"])
        ctrl = FuzzyFixedController(
            spec, job["fixed"], rate_gain_s=cfg.rate_gain_s, input_gain=cfg.input_gain
        )
        ctrl.reset(batch=1, period_s=cfg.control_period_s)
        c = ctrl.codec.constants
        in_layout, out_layout = fuzzy_layouts(c)

        dut.i__valid.value = 0
        dut.o__ready.value = 1
        dut.rst.value = 1
        Clock(dut.clk, 10, unit="ns").start(start_high=False)
        for _ in range(3):
            await RisingEdge(dut.clk)
        await FallingEdge(dut.clk)
        dut.rst.value = 0

        loop = ClosedLoop(cfg, job["disturbance"], seed=int(job["seed"]))
        while not loop.done:
            m = loop.measure()
            x_raw = ctrl.encode(m)
            await FallingEdge(dut.clk)
            values = dict(zip(c.input_names, x_raw[0].tolist(), strict=True))
            dut.i__payload.value = in_layout.pack_word(values)
            dut.i__valid.value = 1
            while True:  # the word transfers at the rising edge where i__ready is high
                await ReadOnly()
                accepted = int(dut.i__ready.value) == 1
                await RisingEdge(dut.clk)
                if accepted:
                    break
            await FallingEdge(dut.clk)
            dut.i__valid.value = 0
            for _ in range(100000):
                await ReadOnly()
                if int(dut.o__valid.value) == 1:
                    break
                await RisingEdge(dut.clk)
            else:
                raise AssertionError("core produced no output within 100000 clocks")
            out = out_layout.unpack_word(int(dut.o__payload.value))
            y_raw = np.array([[out[n] for n in c.output_names]], dtype=np.int64)
            sat = np.array([[out[saturated_name(n)] for n in c.input_names]], dtype=bool)
            nrf = np.array([out[NO_RULE_FIRED]], dtype=bool)
            flags = ctrl.codec.flags(sat, nrf)
            await RisingEdge(dut.clk)  # o__ready is high: the output word transfers here
            ctrl.record(m.t_s, x_raw, y_raw, flags)
            loop.apply(ctrl.decode(y_raw))
        log = ctrl.log()
        trace_to_npz(job["out"], loop.trace(), log["raw_columns"], log["raw_rows"])
