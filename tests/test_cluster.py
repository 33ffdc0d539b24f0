# SPDX-License-Identifier: MIT
"""Sharded exhaustive cosimulation for real: a Dask scheduler and two workers on 127.0.0.1
(real TCP, started and stopped here, bounded in time), a worker killed mid-run, the local
pool, an interrupted run resumed (bad ``--range`` / ``--cluster`` values: tests/test_shards.py).

The 8-bit configs (2 x 8-bit inputs, 65,536 pairs) share the harness builds of
tests/test_cosim_fuzzy.py (content-keyed cache)."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from octofuzz.golden.fixed import build_constants, load_fixed_config
from octofuzz.golden.spec_loader import load_spec
from octofuzz.sim import shards as sh
from octofuzz.sim.backends import DaskCluster, LocalPool

# one xdist worker runs them all, one after another: one Dask cluster, no two pools at once
pytestmark = [pytest.mark.sim, pytest.mark.xdist_group("cluster")]

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "golden" / "configs"
TESTS = Path(__file__).resolve().parent
DASK = Path(sys.executable).with_name("dask")
#: how long starting the scheduler and the workers may take
START_S = 90


def _constants(name: str):
    spec = load_spec("paper")
    config = load_fixed_config(CONFIGS / f"{name}.toml", spec)
    return spec, config, build_constants(spec, config)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=15)


@contextlib.contextmanager
def dask_cluster(folder: Path, *, workers: int = 2, env: dict | None = None):
    """``dask scheduler`` + ``workers`` x ``dask worker`` (1 thread, no nanny) on 127.0.0.1;
    yields ``(address, worker processes)``; everything is stopped on the way out."""
    folder.mkdir(parents=True, exist_ok=True)
    sched_file = folder / "scheduler.json"
    penv = {**os.environ, **(env or {})}
    penv["PYTHONPATH"] = os.pathsep.join(filter(None, [str(TESTS), penv.get("PYTHONPATH")]))
    common = dict(env=penv, cwd=folder, start_new_session=True, stderr=subprocess.STDOUT)
    procs: list[subprocess.Popen] = []
    try:
        log = open(folder / "scheduler.log", "w")  # noqa: SIM115 - closed with the process
        procs.append(
            subprocess.Popen(
                [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"]
                + ["--scheduler-file", str(sched_file)],
                stdout=log,
                **common,
            )
        )
        deadline = time.monotonic() + START_S
        while not sched_file.is_file() or not sched_file.read_text().strip():
            assert time.monotonic() < deadline, (folder / "scheduler.log").read_text()
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written whole, but give it the moment
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        wprocs = []
        for k in range(workers):
            wlog = open(folder / f"worker{k}.log", "w")  # noqa: SIM115
            wprocs.append(
                subprocess.Popen(
                    [DASK, "worker", address, "--host", "127.0.0.1", "--nthreads", "1"]
                    + ["--no-nanny", "--no-dashboard", "--death-timeout", "60"]
                    + ["--local-directory", str(folder / f"w{k}")],
                    stdout=wlog,
                    **common,
                )
            )
        procs += wprocs
        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(workers, timeout=START_S)
        yield address, wprocs
    finally:
        for proc in reversed(procs):
            _stop(proc)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    with dask_cluster(tmp_path_factory.mktemp("dask")) as (address, _):
        yield address


def _octofuzz(*args, env=None):
    return subprocess.run(
        [sys.executable, "-m", "octofuzz", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=600,
        env={**os.environ, **(env or {})},
    )


#: most seconds one run on the cluster may take here (it takes seconds; a hang fails the test
#: and the fixture's teardown stops the cluster, which ends the client's wait)
RUN_S = 300


def _bounded(fn):
    """``fn()`` in a thread, failing the test if it has not returned within RUN_S."""
    out: dict = {}

    def target():
        try:
            out["value"] = fn()
        except BaseException as exc:  # re-raised in the test
            out["error"] = exc

    t = threading.Thread(target=target, daemon=True)
    t.start()
    t.join(RUN_S)
    if t.is_alive():
        pytest.fail(f"the cluster run did not end within {RUN_S} s")
    if "error" in out:
        raise out["error"]
    return out["value"]


def _ledger_entries(path: Path) -> list[dict]:
    lines = path.read_text().splitlines()
    return [json.loads(x) for x in lines[1:]]


def _covers_once(entries, total: int) -> bool:
    spans = sorted((e["start"], e["stop"]) for e in entries)
    at = 0
    for a, b in spans:
        if a != at:
            return False
        at = b
    return at == total


def test_tcp_cluster_exhaustive_8bit_no_mismatch(cluster, tmp_path):
    ledger = tmp_path / "q8.shards.jsonl"
    out = _octofuzz(
        "cosim",
        "--spec",
        "paper",
        "--fixed",
        str(CONFIGS / "paper-q8.toml"),
        "--exhaustive",
        "--cluster",
        cluster,
        "--ledger",
        str(ledger),
        env={"OCTOFUZZ_PROGRESS": "1"},
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "compared     65536 vectors" in out.stdout
    assert "mismatches   0" in out.stdout
    assert f"16 run now on {cluster}" in out.stdout
    assert "pairs/s" in out.stderr and "eta" in out.stderr  # the progress line
    entries = _ledger_entries(ledger)
    assert len(entries) == 16 and _covers_once(entries, 65536)
    assert sum(e["count"] for e in entries) == 65536
    assert all(e["mismatches"] == 0 for e in entries)


def test_tcp_cluster_finds_a_planted_lsb_in_its_shard(cluster, tmp_path):
    spec, config, c = _constants("paper-q8-wavg")
    plant = 40_000
    header = sh.ledger_header(
        c,
        spec_name=spec.name,
        config_name=config.name,
        size=4096,
        plant_lsb=False,
        plant_at=plant,
        idle_pct=20,
        backpressure_pct=30,
        seed=5,
    )
    ledger = sh.Ledger.open(tmp_path / "planted.jsonl", header)
    with DaskCluster(cluster) as backend:
        run = _bounded(
            lambda: sh.run_sharded(
                c,
                backend=backend,
                ledger=ledger,
                lo=0,
                hi=65536,
                plant_at=plant,
                idle_pct=20,
                backpressure_pct=30,
                seed=5,
            )
        )
    assert run.count == 65536 and run.mismatches == 1
    # pair 40000 = digits (156, 64) from the minimum raw word -128 of each sQ5.2 input: (28, -64)
    assert run.first[0]["index"] == plant
    assert run.first[0]["text"].startswith("#40000: dtheta=28 dphi=-64: ")
    bad = [e for e in _ledger_entries(ledger.path) if e["mismatches"]]
    assert [(e["start"], e["stop"], e["mismatches"]) for e in bad] == [(36864, 40960, 1)]


def test_explore_sweep_on_the_tcp_cluster_matches_the_serial_sweep(cluster, tmp_path):
    from octofuzz.explore import sweep as ex

    spec = load_spec("paper")
    base, _ = ex.load_base_doc("paper-q")
    combos = ex.combinations([ex.Axis("input.width", (8, 9, 10))])
    serial = ex.sweep(spec, base, combos, csv_path=tmp_path / "serial.csv", grid=5)
    with DaskCluster(cluster) as backend:
        rows = _bounded(
            lambda: ex.sweep(
                spec, base, combos, csv_path=tmp_path / "dask.csv", grid=5, backend=backend
            )
        )
    assert [r.params for r in rows] == combos
    assert [r.max_abs for r in rows] == [r.max_abs for r in serial]
    assert len((tmp_path / "dask.csv").read_text().splitlines()) == 1 + 3


def test_killed_worker_run_completes_each_shard_once(tmp_path):
    marker = tmp_path / "killed-tool.pid"
    env = {"OCTOFUZZ_TEST_KILL_MARKER": str(marker), "OCTOFUZZ_TEST_KILL_START": str(5 * 4096)}
    spec, config, c = _constants("paper-q8-wavg")
    header = sh.ledger_header(
        c,
        spec_name=spec.name,
        config_name=config.name,
        size=4096,
        plant_lsb=False,
        plant_at=None,
        idle_pct=0,
        backpressure_pct=0,
        seed=0,
    )
    import cluster_tasks

    ledger = sh.Ledger.open(tmp_path / "kill.jsonl", header)
    with dask_cluster(tmp_path / "dask", env=env) as (address, workers):
        with DaskCluster(address) as backend:
            run = _bounded(
                lambda: sh.run_sharded(
                    c,
                    backend=backend,
                    ledger=ledger,
                    lo=0,
                    hi=65536,
                    task=cluster_tasks.check_shard_killing_once,
                )
            )
        dead = [w for w in workers if w.poll() is not None]
        assert len(dead) == 1, "exactly one worker was killed"
    assert marker.is_file()
    tool = int(marker.read_text())
    deadline = time.monotonic() + 10
    while _alive(tool):
        assert time.monotonic() < deadline, f"the killed worker's tool process {tool} lives on"
        time.sleep(0.1)
    entries = _ledger_entries(ledger.path)
    assert len(entries) == 16 and _covers_once(entries, 65536)
    assert run.count == 65536 and run.mismatches == 0
    assert len({e["worker"] for e in entries}) <= 2


@pytest.mark.parametrize("config", ["paper-q8", "paper-q8-wavg"])
def test_local2_exhaustive_8bit(config, tmp_path):
    ledger = tmp_path / "l.jsonl"
    args = ["cosim", "--spec", "paper", "--fixed", str(CONFIGS / f"{config}.toml")]
    out = _octofuzz(*args, "--exhaustive", "--cluster", "local:2", "--ledger", str(ledger))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "compared     65536 vectors" in out.stdout
    assert "mismatches   0" in out.stdout
    entries = _ledger_entries(ledger)
    assert _covers_once(entries, 65536)
    # a finished run is not repeated
    again = _octofuzz(*args, "--exhaustive", "--cluster", "local:2", "--ledger", str(ledger))
    assert again.returncode == 0, again.stdout + again.stderr
    assert "shards       0 run now" in again.stdout and "16 from the ledger" in again.stdout
    assert len(_ledger_entries(ledger)) == 16


def test_interrupted_run_started_again_checks_only_the_missing_shards(tmp_path):
    spec, config, c = _constants("paper-q8-wavg")
    header = sh.ledger_header(
        c,
        spec_name=spec.name,
        config_name=config.name,
        size=4096,
        plant_lsb=False,
        plant_at=None,
        idle_pct=0,
        backpressure_pct=0,
        seed=0,
    )
    path = tmp_path / "resume.jsonl"
    seen = []

    def stop_after_five(done, todo, per_s):
        seen.append(done)
        if len(seen) == 5:
            raise KeyboardInterrupt

    led = sh.Ledger.open(path, header)
    with LocalPool(1) as pool, pytest.raises(KeyboardInterrupt):
        sh.run_sharded(c, backend=pool, ledger=led, lo=0, hi=65536, progress=stop_after_five)
    led.close()
    first = _ledger_entries(path)
    assert len(first) == 5
    out = _octofuzz(
        "cosim",
        "--spec",
        "paper",
        "--fixed",
        str(CONFIGS / "paper-q8-wavg.toml"),
        "--exhaustive",
        "--cluster",
        "local:2",
        "--shard-size",
        "4096",
        "--ledger",
        str(path),
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "shards       11 run now" in out.stdout and "5 from the ledger" in out.stdout
    assert "compared     65536 vectors" in out.stdout
    entries = _ledger_entries(path)
    assert entries[:5] == first  # the earlier shards are kept, not checked again
    assert len(entries) == 16 and _covers_once(entries, 65536)
