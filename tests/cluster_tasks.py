# SPDX-License-Identifier: MIT
"""Shard tasks for tests/test_cluster.py, imported by the Dask workers the test starts
(``PYTHONPATH`` holds tests/): :func:`check_shard_killing_once` is the real shard check, except
that the first time it gets the shard starting at ``$OCTOFUZZ_TEST_KILL_START`` it starts a
stand-in tool process (``sleep``, through octofuzz.golden.child_process like the harness and
Yosys), writes its pid to ``$OCTOFUZZ_TEST_KILL_MARKER`` and SIGKILLs its own worker."""

from __future__ import annotations

import os
import signal
from pathlib import Path

from octofuzz.golden import child_process
from octofuzz.sim.shards import check_shard


def check_shard_killing_once(job):
    marker = Path(os.environ["OCTOFUZZ_TEST_KILL_MARKER"])
    if job.start == int(os.environ["OCTOFUZZ_TEST_KILL_START"]):
        try:
            fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            fd = None
        if fd is not None:
            tool = child_process.popen(["sleep", "600"])
            os.write(fd, f"{tool.pid}\n".encode())
            os.close(fd)
            os.kill(os.getpid(), signal.SIGKILL)
    return check_shard(job)
