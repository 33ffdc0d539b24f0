# SPDX-License-Identifier: MIT
"""Tool subprocesses (Verilator harness and builds, Yosys) that die with the task that started them.

A subprocess started by a pool or Dask task survives the death of its worker (it is orphaned
under PID 1, still computing). Every tool process of octofuzz is therefore started by
:func:`popen` / :func:`run`:

- in its own session and process group (``start_new_session=True``), so one ``killpg`` stops
  it and whatever it started (``make`` and its compilers);
- on Linux with ``PR_SET_PDEATHSIG = SIGKILL``: the kernel kills it when the thread that
  started it dies (a worker killed with SIGKILL, a crashed worker);
- registered while it runs: :func:`run` kills the group when the call is left by an exception
  (``KeyboardInterrupt``, a cancelled task), and :func:`kill_all` (a worker's SIGTERM handler,
  :func:`install_sigterm_handler`) kills every group this process still has running.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import subprocess
import sys
import threading

__all__ = [
    "popen",
    "run",
    "kill_group",
    "release",
    "kill_all",
    "live_groups",
    "install_sigterm_handler",
]

_LOCK = threading.Lock()
_LIVE: dict[int, subprocess.Popen] = {}

_PR_SET_PDEATHSIG = 1
_prctl = None
if sys.platform.startswith("linux"):  # resolved here, not in the child (no import after fork)
    try:
        _prctl = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True).prctl
    except (OSError, AttributeError):
        _prctl = None


def _die_with_parent() -> None:  # runs in the child between fork and exec
    if _prctl is not None:
        _prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)


def popen(cmd, **kwargs) -> subprocess.Popen:
    """:class:`subprocess.Popen` in a new process group that dies with its parent; registered
    until :func:`kill_group` or :func:`run` lets it go."""
    kwargs.setdefault("start_new_session", True)
    if _prctl is not None and "preexec_fn" not in kwargs:
        kwargs["preexec_fn"] = _die_with_parent
    proc = subprocess.Popen(cmd, **kwargs)
    with _LOCK:
        _LIVE[proc.pid] = proc
    return proc


def kill_group(proc: subprocess.Popen) -> None:
    """SIGKILL the process group of ``proc`` (if still there), reap it, unregister it."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        pass
    release(proc)


def release(proc: subprocess.Popen) -> None:
    """Forget ``proc`` (it has ended on its own)."""
    with _LOCK:
        _LIVE.pop(proc.pid, None)


def live_groups() -> list[int]:
    """Process-group ids of the tool processes this process has running."""
    with _LOCK:
        return sorted(_LIVE)


def kill_all() -> None:
    """Kill every registered group (a worker that is told to stop)."""
    with _LOCK:
        procs = list(_LIVE.values())
    for proc in procs:
        kill_group(proc)


def install_sigterm_handler(*, also_sigint: bool = False) -> None:
    """On SIGTERM (and SIGINT if ``also_sigint``): kill the registered groups, then exit
    (status 128 + the signal), for pool workers: a Ctrl-C stops their harness runs at once
    instead of letting them stream the rest of their shard."""

    def handler(signum, frame):
        kill_all()
        os._exit(128 + signum)

    signal.signal(signal.SIGTERM, handler)
    if also_sigint:
        signal.signal(signal.SIGINT, handler)


def run(cmd, *, input=None, timeout=None, check=False, **kwargs) -> subprocess.CompletedProcess:
    """:func:`subprocess.run` through :func:`popen`; leaving by any exception (a timeout, a
    ``KeyboardInterrupt``, a cancelled task) kills the whole group first."""
    if kwargs.pop("capture_output", False):
        kwargs["stdout"] = subprocess.PIPE
        kwargs["stderr"] = subprocess.PIPE
    if input is not None:
        kwargs["stdin"] = subprocess.PIPE
    proc = popen(cmd, **kwargs)
    try:
        out, err = proc.communicate(input, timeout=timeout)
    except BaseException:
        kill_group(proc)
        raise
    release(proc)
    result = subprocess.CompletedProcess(proc.args, proc.returncode, out, err)
    if check:
        result.check_returncode()
    return result
