# SPDX-License-Identifier: MIT
"""Where independent tasks run: a local process pool (the default) or a Dask cluster.

``--cluster`` takes ``local:N`` (:class:`LocalPool`: N worker processes of the standard
library's :class:`concurrent.futures.ProcessPoolExecutor`, no extra dependency) or
``tcp://HOST:PORT`` (:class:`DaskCluster`: the Dask distributed scheduler there, from the
optional extra ``pip install 'octofuzz[cluster]'``). Both give one call,
:meth:`Backend.map_unordered` ``(fn, items)``, yielding ``(item, fn(item))`` as tasks finish,
in any order, each item's result exactly once:

- a worker that dies (killed, out of memory) costs its task, not the run: the local pool is
  rebuilt and the unfinished tasks are submitted again (at most ``restarts`` times); Dask
  reschedules the tasks of a lost worker itself and ``retries`` more times on a task error;
- a task that raises ends the run with that exception (a bug or bad input is not retried
  locally).

``fn`` and the items must pickle (a module-level function and plain data); the tool
processes a task starts belong to :mod:`octofuzz.golden.child_process` (own process group,
killed with the task or its worker).
"""

from __future__ import annotations

import multiprocessing
import re
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from octofuzz.golden import child_process
from octofuzz.golden.errors import UserError

__all__ = [
    "MAX_LOCAL_WORKERS",
    "ClusterSpec",
    "Backend",
    "LocalPool",
    "DaskCluster",
    "WorkerLost",
    "parse_cluster",
    "open_backend",
]

#: Most worker processes ``local:N`` starts (as ``--jobs``).
MAX_LOCAL_WORKERS = 64
_FORMS = "local:N (N = 1..64 worker processes) or tcp://HOST:PORT (a Dask scheduler)"
_HOST = re.compile(r"^(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9]([A-Za-z0-9.-]{0,252}))$")


class WorkerLost(RuntimeError):
    """Workers kept dying: the run stops (the finished tasks are kept by the caller)."""


@dataclass(frozen=True)
class ClusterSpec:
    """A parsed ``--cluster`` value: ``kind`` ``"local"`` (``workers``) or ``"dask"``
    (``address``)."""

    kind: str
    workers: int = 0
    address: str = ""

    def __str__(self) -> str:
        return f"local:{self.workers}" if self.kind == "local" else self.address


def parse_cluster(text: str, *, field: str = "--cluster") -> ClusterSpec:
    """``local:N`` or ``tcp://HOST:PORT``; anything else is a :class:`UserError` naming
    ``field``."""
    text = str(text).strip()
    m = re.fullmatch(r"local:(\d{1,3})", text)
    if m:
        n = int(m.group(1))
        if not 1 <= n <= MAX_LOCAL_WORKERS:
            raise UserError(f"{field} {text}: worker count must be in [1, {MAX_LOCAL_WORKERS}]")
        return ClusterSpec("local", workers=n)
    m = re.fullmatch(r"tcp://(.+):(\d{1,5})", text)
    if m:
        host, port = m.group(1), int(m.group(2))
        if not _HOST.match(host):
            raise UserError(f"{field} {text}: {host!r} is not a host name or address")
        if not 1 <= port <= 65535:
            raise UserError(f"{field} {text}: port must be in [1, 65535]")
        return ClusterSpec("dask", address=text)
    raise UserError(f"{field} {text!r}: expected {_FORMS}")


class Backend:
    """Runs ``fn(item)`` for every item; see the module docstring."""

    #: how many tasks run at once (for messages and estimates)
    workers: int = 1

    def map_unordered(self, fn: Callable, items: Iterable) -> Iterator[tuple[object, object]]:
        raise NotImplementedError

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _worker_init() -> None:
    child_process.install_sigterm_handler(also_sigint=True)


class LocalPool(Backend):
    """``workers`` processes (``spawn``ed: no state copied from a threaded parent)."""

    def __init__(self, workers: int, *, restarts: int = 3):
        self.workers, self.restarts = int(workers), int(restarts)
        self._pool: ProcessPoolExecutor | None = None

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_worker_init,
        )

    def map_unordered(self, fn, items):
        pending = dict(enumerate(items))
        restarts = 0
        while pending:
            if self._pool is None:
                self._pool = self._new_pool()
            futures = {self._pool.submit(fn, item): k for k, item in pending.items()}
            broken = False
            try:
                while futures:
                    finished, _ = wait(futures, return_when=FIRST_COMPLETED)
                    for fut in finished:
                        k = futures.pop(fut)
                        try:
                            result = fut.result()
                        except BrokenProcessPool:
                            broken = True
                            continue
                        yield pending.pop(k), result
                    if broken:
                        break
            except BaseException:
                self.close()
                raise
            if broken:
                self.close()  # the executor cannot take work after a worker died
                restarts += 1
                if restarts > self.restarts:
                    raise WorkerLost(
                        f"local pool: a worker died {restarts} times; {len(pending)} tasks "
                        "left unfinished"
                    )

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskCluster(Backend):
    """A client of the Dask scheduler at ``address`` (``tcp://HOST:PORT``)."""

    def __init__(self, address: str, *, timeout_s: float = 5.0, retries: int = 2):
        try:
            from distributed import Client
        except ImportError:
            raise UserError(
                f"--cluster {address}: Dask distributed is not installed "
                "(pip install 'octofuzz[cluster]')"
            ) from None
        self.address, self.retries = address, int(retries)
        try:
            self._client = Client(address, timeout=timeout_s)
        except (OSError, TimeoutError) as exc:
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise UserError(
                f"--cluster {address}: no Dask scheduler answered within {timeout_s:g} s "
                f"({reason[:160]})"
            ) from None
        self.workers = max(1, sum(self._client.nthreads().values()))

    def map_unordered(self, fn, items):
        from distributed import as_completed

        items = list(items)
        futures = self._client.map(fn, items, retries=self.retries, pure=False)
        index = {f.key: k for k, f in enumerate(futures)}
        try:
            for fut in as_completed(futures):
                yield items[index[fut.key]], fut.result()
        except BaseException:
            self._client.cancel(futures)
            raise

    def close(self) -> None:
        self._client.close()


def open_backend(spec: ClusterSpec | str | None, *, default_workers: int = 2) -> Backend:
    """The backend of a ``--cluster`` value (``None``: ``local:<default_workers>``)."""
    if spec is None:
        spec = ClusterSpec("local", workers=default_workers)
    elif isinstance(spec, str):
        spec = parse_cluster(spec)
    if spec.kind == "local":
        return LocalPool(spec.workers)
    return DaskCluster(spec.address)
