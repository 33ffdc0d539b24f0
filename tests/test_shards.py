# SPDX-License-Identifier: MIT
"""Shards, ledger, backends and tool process groups of the sharded cosimulation, without a
simulator: the flattened index order, shard planning, the ledger's resume / refuse rules, the
``--cluster`` forms, the local pool's retry on a dead worker, a tool process that dies with
the process that started it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from octofuzz.golden import child_process
from octofuzz.golden.errors import UserError
from octofuzz.golden.qformat import QFormat
from octofuzz.sim.backends import LocalPool, parse_cluster
from octofuzz.sim.fuzzy_vectors import exhaustive_rows
from octofuzz.sim.shards import Ledger, ShardResult, plan_shards, shard_size

ROOT = Path(__file__).resolve().parents[1]


def test_flattened_index_order_input0_most_significant_from_minimum():
    a = QFormat(signed=True, int_bits=2, frac_bits=0)  # sQ2.0: -4..3
    b = QFormat(signed=False, int_bits=2, frac_bits=0)  # uQ2.0: 0..3
    rows = exhaustive_rows([a, b], 0, 32)
    expected = [[-4 + (n >> 2), n & 3] for n in range(32)]
    assert rows.tolist() == expected
    assert exhaustive_rows([a, b], 13, 15).tolist() == expected[13:15]
    with pytest.raises(ValueError):
        exhaustive_rows([a, b], 30, 33)


def test_shard_size_and_plan():
    assert shard_size(1 << 16) == 1 << 12
    assert shard_size(1 << 24) == 1 << 18
    assert shard_size(1 << 32) == 1 << 20
    assert shard_size(100) == 1 << 12
    # cut at multiples of the size, the done intervals left out
    assert plan_shards(0, 20, 8, [(3, 5), (8, 16)]) == [(0, 3), (5, 8), (16, 20)]
    assert plan_shards(6, 18, 8, []) == [(6, 8), (8, 16), (16, 18)]
    assert plan_shards(0, 16, 8, [(0, 8), (8, 16)]) == []


def _header(**kw):
    h = {
        "kind": "octofuzz-cosim-shards",
        "version": 1,
        "config": "c",
        "total": 64,
        "shard_size": 16,
        "code": {"golden": "g" * 64, "hw": "h" * 64, "sim": "s" * 64},
    }
    h.update(kw)
    return h


def _result(a, b, mismatches=0):
    return ShardResult(a, b, b - a, mismatches, 10, 0.1, "host:1")


def test_ledger_resumes_drops_a_cut_line_and_refuses_other_code(tmp_path):
    path = tmp_path / "l.jsonl"
    led = Ledger.open(path, _header())
    led.add(_result(0, 16))
    led.add(_result(16, 32, mismatches=2))
    led.close()
    # a run killed while writing its third line
    with path.open("a") as fh:
        fh.write('{"start": 32, "stop": 4')
    again = Ledger.open(path, _header())
    assert again.done() == [(0, 16), (16, 32)]
    assert path.read_text().endswith("}\n")  # the cut line is gone; that shard runs again
    assert plan_shards(0, 64, 16, again.done()) == [(32, 48), (48, 64)]
    again.close()
    other = _header(code={"golden": "x" * 64, "hw": "h" * 64, "sim": "s" * 64})
    with pytest.raises(UserError, match=r"other golden/ code \(gggggggggggg, this is xxxxxx"):
        Ledger.open(path, other)
    with pytest.raises(UserError, match="holds another run \\(shard_size 16, this run 8\\)"):
        Ledger.open(path, _header(shard_size=8))
    assert Ledger.open(path, other, fresh=True).done() == []
    assert json.loads(path.read_text().splitlines()[0])["code"]["golden"] == "x" * 64


def test_ledger_drops_a_whole_last_line_without_its_newline_and_locks(tmp_path):
    path = tmp_path / "l.jsonl"
    led = Ledger.open(path, _header())
    led.add(_result(0, 16))
    led.close()
    text = path.read_text()
    path.write_text(text + json.dumps(_result(16, 32).line()))  # complete JSON, no newline
    again = Ledger.open(path, _header())
    assert again.done() == [(0, 16)] and path.read_text() == text
    with pytest.raises(UserError, match="another run is using it"):
        Ledger.open(path, _header())
    again.close()
    Ledger.open(path, _header()).close()


def test_ledger_refuses_a_file_that_is_not_one(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("my notes\n")
    with pytest.raises(UserError, match="not an octofuzz shard ledger"):
        Ledger.open(path, _header())
    assert path.read_text() == "my notes\n"


@pytest.mark.parametrize(
    "text, message",
    [
        ("local:0", "--cluster local:0: worker count must be in [1, 64]"),
        ("local:65", "--cluster local:65: worker count must be in [1, 64]"),
        ("local", "--cluster 'local': expected local:N"),
        ("http://127.0.0.1:8786", "--cluster 'http://127.0.0.1:8786': expected local:N"),
        ("tcp://127.0.0.1:0", "--cluster tcp://127.0.0.1:0: port must be in [1, 65535]"),
        ("tcp://bad host:8786", "--cluster tcp://bad host:8786: 'bad host' is not a host"),
    ],
)
def test_bad_cluster_values(text, message):
    with pytest.raises(UserError) as err:
        parse_cluster(text)
    assert str(err.value).startswith(message)


def test_good_cluster_values():
    assert parse_cluster("local:2").workers == 2
    assert parse_cluster("tcp://127.0.0.1:8786").address == "tcp://127.0.0.1:8786"
    assert parse_cluster("tcp://[::1]:8786").kind == "dask"


def die_once(item):
    """A pool task: the first time item 3 runs, its worker process kills itself."""
    value, marker = item
    if value == 3 and not os.path.exists(marker):
        Path(marker).write_text("killed\n")
        os.kill(os.getpid(), signal.SIGKILL)
    return value * value


@pytest.mark.slow
def test_local_pool_survives_a_killed_worker_and_gives_each_result_once(tmp_path):
    marker = str(tmp_path / "killed")
    items = [(k, marker) for k in range(8)]
    with LocalPool(2) as pool:
        got = list(pool.map_unordered(die_once, items))
    assert Path(marker).exists()  # a worker did die
    assert sorted(item[0] for item, _ in got) == list(range(8))
    assert sorted(r for _, r in got) == [k * k for k in range(8)]


def test_a_tool_process_dies_with_the_process_that_started_it(tmp_path):
    """The parent starts ``sleep`` through child_process.popen and is then SIGKILLed: the
    sleep (own process group) must not survive it."""
    pid_file = tmp_path / "pid"
    script = textwrap.dedent(
        f"""
        import time
        from octofuzz.golden import child_process
        p = child_process.popen(["sleep", "60"])
        open({str(pid_file)!r}, "w").write(str(p.pid))
        time.sleep(60)
        """
    )
    parent = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.monotonic() + 30
        while not pid_file.exists() or not pid_file.read_text():
            assert time.monotonic() < deadline, "the parent never started its tool"
            time.sleep(0.05)
        pid = int(pid_file.read_text())
        assert os.getpgid(pid) == pid  # its own process group
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        deadline = time.monotonic() + 10
        while _alive(pid):
            assert time.monotonic() < deadline, f"tool process {pid} outlived its parent"
            time.sleep(0.05)
    finally:
        if parent.poll() is None:
            parent.kill()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie waiting for init counts as gone
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def test_run_kills_the_group_when_interrupted():
    """child_process.run left by an exception (here a timeout) kills what it started."""
    with pytest.raises(subprocess.TimeoutExpired):
        child_process.run(["sleep", "30"], timeout=0.5)
    assert child_process.live_groups() == []


def test_worker_sigterm_handler_kills_running_groups(tmp_path):
    pid_file = tmp_path / "pid"
    script = textwrap.dedent(
        f"""
        import time
        from octofuzz.golden import child_process
        child_process.install_sigterm_handler()
        p = child_process.popen(["sleep", "60"])
        open({str(pid_file)!r}, "w").write(str(p.pid))
        time.sleep(60)
        """
    )
    parent = subprocess.Popen([sys.executable, "-c", script])
    deadline = time.monotonic() + 30
    while not pid_file.exists() or not pid_file.read_text():
        assert time.monotonic() < deadline
        time.sleep(0.05)
    pid = int(pid_file.read_text())
    parent.terminate()
    assert parent.wait(timeout=10) == 128 + signal.SIGTERM
    deadline = time.monotonic() + 10
    while _alive(pid):
        assert time.monotonic() < deadline, f"tool process {pid} outlived SIGTERM"
        time.sleep(0.05)


CFG = str(ROOT / "golden" / "configs" / "paper-q8-wavg.toml")


@pytest.mark.parametrize(
    "args, message",
    [
        (["--range", "5:3"], "--range: 5:3: START must be below STOP"),
        (["--range", "0:65537"], "--range 0:65537: beyond the input space of 65,536 pairs"),
        (["--range", "x:3"], "--range: 'x:3': expected START:STOP"),
        (["--exhaustive", "--cluster", "local:0"], "--cluster local:0: worker count must be"),
        (["--exhaustive", "--cluster", "udp://h:1"], "--cluster 'udp://h:1': expected local:N"),
        (["--cluster", "local:2"], "--cluster: only for --exhaustive or --range runs"),
        (["--range", "0:10", "--count", "5"], "--range: give it alone"),
        (["--range", "0:10", "--plant-lsb-at", "10"], "--plant-lsb-at 10: outside the range 0:10"),
        pytest.param(
            ["--exhaustive", "--cluster", "tcp://127.0.0.1:1"],
            "--cluster tcp://127.0.0.1:1: no Dask scheduler answered within 5 s",
            marks=pytest.mark.slow,
        ),
    ],
)
def test_cli_bad_range_and_cluster(args, message, tmp_path, capsys):
    """One line, exit 2, before any tool starts (the tool guard would fail the test) and
    without writing the ledger."""
    from octofuzz.cli import main

    ledger = tmp_path / "l.jsonl"
    assert main(["cosim", "--spec", "paper", "--fixed", CFG, "--ledger", str(ledger), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("octofuzz: error: " + message), err
    assert len(err.strip().splitlines()) == 1
    assert not ledger.exists()


class _OtherCodeBackend:
    """A backend whose 'worker' reports other golden/ code for every shard."""

    workers = 1

    def map_unordered(self, fn, items):
        for job in items:
            yield (
                job,
                ShardResult(
                    job.start,
                    job.stop,
                    job.stop - job.start,
                    0,
                    1,
                    0.1,
                    "elsewhere:7",
                    code={"golden": "0" * 64, "hw": "h" * 64, "sim": "s" * 64},
                ),
            )


def test_a_worker_on_other_code_is_refused_and_nothing_is_recorded(tmp_path):
    from octofuzz.golden.fixed import build_constants, load_fixed_config
    from octofuzz.golden.spec_loader import load_spec
    from octofuzz.sim import shards as sh

    spec = load_spec("paper")
    config = load_fixed_config(CFG, spec)
    c = build_constants(spec, config)
    header = sh.ledger_header(
        c,
        spec_name="paper",
        config_name=config.name,
        size=4096,
        plant_lsb=False,
        plant_at=None,
        idle_pct=0,
        backpressure_pct=0,
        seed=0,
    )
    led = Ledger.open(tmp_path / "l.jsonl", header)
    with pytest.raises(UserError, match=r"worker elsewhere:7 runs other golden/ code \(000000"):
        sh.run_sharded(c, backend=_OtherCodeBackend(), ledger=led, lo=0, hi=65536)
    assert led.done() == []
    assert len((tmp_path / "l.jsonl").read_text().splitlines()) == 1


def test_ledger_under_a_file_is_one_line_not_a_traceback(tmp_path):
    (tmp_path / "plain").write_text("x\n")
    with pytest.raises(UserError, match=r"--ledger .*plain/l.jsonl: cannot write: "):
        Ledger.open(tmp_path / "plain" / "l.jsonl", _header())
    assert (tmp_path / "plain").read_text() == "x\n"
