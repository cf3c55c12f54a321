"""Execution backends for batch jobs: one match, one replay or one demo match per task.

A ``Backend`` maps a module-level function over picklable tasks and gives the
results back in task order, whichever worker finished first: the driver then
writes logs and reports in that order, so the output does not depend on the
backend or on the number of workers. ``LocalBackend`` is a process pool on this
machine; ``RayBackend`` (``batch.ray_backend``) runs each task as a Ray task on a
cluster (or a Ray instance it starts here).

Tasks must be cheap to pickle (a benchmark item, a log path, a seed): a model
is never sent with a task, workers load it once each (``batch.worker``).
"""
from __future__ import annotations

import collections
import multiprocessing as mp
import os
import sys
import threading
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any, Callable, Iterable, Iterator, Protocol, Sequence, TypeVar

from tqdm import tqdm

T = TypeVar("T")
R = TypeVar("R")

BACKENDS = ("local", "ray")


class BatchError(ValueError):
    """A backend that cannot be made as asked (unknown name, bad worker count, Ray missing)."""


class BatchTaskError(RuntimeError):
    """A task that raised in a worker; says which job and which task, the original is the cause."""

    def __init__(self, desc: str, index: int, error: BaseException) -> None:
        self.desc, self.index, self.error = desc, index, error
        super().__init__(f"{desc}: task {index} failed: {type(error).__name__}: {error}")


class Backend(Protocol):
    """Where a batch job's tasks run."""

    name: str
    #: True when workers see the driver's files at the same paths (same machine or a shared folder):
    #: they then read inputs and write logs in place; otherwise bytes travel with tasks and results.
    shared_fs: bool

    def workers(self) -> int:
        """How many tasks run at once."""
        ...

    def imap(self, fn: Callable[[T], R], tasks: Iterable[T], desc: str = "") -> Iterator[R]:
        """fn(task) for each task, yielded in task order; fn must be a module-level function."""
        ...

    def map(self, fn: Callable[[T], R], tasks: Iterable[T], desc: str = "") -> list[R]:
        ...

    def close(self) -> None:
        """Stop the workers (and what the backend started); the backend can be used again after."""
        ...

    def __enter__(self) -> "Backend":
        ...

    def __exit__(self, *exc: object) -> None:
        ...


def default_workers() -> int:
    """The CPUs this process may run on (cgroup/affinity aware where the OS says)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def _progress(total: int | None, desc: str, enabled: bool | None) -> tqdm:
    # None: a bar on a terminal only, so logs and pytest output stay clean.
    disable = not sys.stderr.isatty() if enabled is None else not enabled
    return tqdm(total=total, desc=desc or "tasks", unit="task", disable=disable, leave=False, file=sys.stderr)


def _init_worker(threads: int) -> None:
    """Each pool process computes on one thread: N workers x M BLAS threads would oversubscribe the CPUs."""
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(var, str(threads))
    if "torch" in sys.modules:
        sys.modules["torch"].set_num_threads(threads)


class LocalBackend:
    """A process pool on this machine (the default backend).

    ``workers=None`` uses every CPU this process may run on; ``workers=1`` runs the tasks in
    this process, one after another (no pickling, no start-up cost). Pool processes come from
    a fork server (``start_method="forkserver"``): forking a process that has torch loaded can
    deadlock in its thread pools, and a fork server is a fresh interpreter that forks cheaply.
    Workers live as long as the backend, so what a worker caches (a model) serves many tasks.
    """

    name = "local"
    shared_fs = True

    def __init__(self, workers: int | None = None, *, start_method: str = "forkserver",
                 progress: bool | None = None, max_in_flight: int | None = None) -> None:
        if workers is not None and (not isinstance(workers, int) or workers < 1):
            raise BatchError(f"LocalBackend: workers must be a positive integer, got {workers!r}")
        if start_method not in mp.get_all_start_methods():
            raise BatchError(f"LocalBackend: start method {start_method!r} is not available here "
                             f"(available: {', '.join(mp.get_all_start_methods())})")
        self._workers = workers or default_workers()
        self._start_method = start_method
        self._progress = progress
        # Results wait in order; bounding what is in flight bounds the memory of results (logs as bytes).
        self._max_in_flight = max_in_flight or 4 * self._workers
        self._pool: ProcessPoolExecutor | None = None

    def workers(self) -> int:
        return self._workers

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            ctx = mp.get_context(self._start_method)
            self._pool = ProcessPoolExecutor(self._workers, mp_context=ctx, initializer=_init_worker,
                                             initargs=(1,))
        return self._pool

    def imap(self, fn: Callable[[T], R], tasks: Iterable[T], desc: str = "") -> Iterator[R]:
        tasks = list(tasks)
        bar = _progress(len(tasks), desc, self._progress)
        try:
            if self._workers == 1:
                for i, task in enumerate(tasks):
                    try:
                        result = fn(task)
                    except Exception as e:
                        raise BatchTaskError(desc or fn.__name__, i, e) from e
                    bar.update(1)
                    yield result
                return
            pool = self._executor()
            lock = threading.Lock()

            def done(_: Future) -> None:
                with lock:
                    bar.update(1)

            pending: collections.deque[tuple[int, Future]] = collections.deque()
            it = iter(enumerate(tasks))
            exhausted = False
            while True:
                while not exhausted and len(pending) < self._max_in_flight:
                    nxt = next(it, None)
                    if nxt is None:
                        exhausted = True
                        break
                    fut = pool.submit(fn, nxt[1])
                    fut.add_done_callback(done)
                    pending.append((nxt[0], fut))
                if not pending:
                    return
                i, fut = pending.popleft()
                try:
                    result = fut.result()
                except Exception as e:
                    for _, f in pending:
                        f.cancel()
                    raise BatchTaskError(desc or fn.__name__, i, e) from e
                yield result
        finally:
            bar.close()

    def map(self, fn: Callable[[T], R], tasks: Iterable[T], desc: str = "") -> list[R]:
        return list(self.imap(fn, tasks, desc))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> "LocalBackend":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"LocalBackend(workers={self._workers}, start_method={self._start_method!r})"


def make_backend(name: str = "local", *, workers: int | None = None, address: str | None = None,
                 shared_fs: bool | None = None, progress: bool | None = None) -> Backend:
    """The backend the CLI names: ``local`` (``workers``) or ``ray`` (``address``; ``workers`` caps the
    CPUs of a Ray instance started here). ``shared_fs`` for Ray: workers see the driver's paths."""
    if name == "local":
        if address is not None:
            raise BatchError("--address is for --backend ray; the local backend runs on this machine")
        return LocalBackend(workers, progress=progress)
    if name == "ray":
        from .ray_backend import RayBackend

        return RayBackend(address=address, num_cpus=workers, shared_fs=bool(shared_fs), progress=progress)
    raise BatchError(f"unknown backend {name!r}; expected one of: {', '.join(BACKENDS)}")


def run_all(backend: Backend | None, fn: Callable[[T], R], tasks: Sequence[T], desc: str = "") -> Iterator[R]:
    """fn over tasks on ``backend``, or in this process, in order, when there is none."""
    if backend is None:
        return (fn(t) for t in tasks)
    return backend.imap(fn, tasks, desc)


def describe(backend: Backend | None) -> dict[str, Any]:
    """What ran a job (for reports): never part of what is compared between backends."""
    if backend is None:
        return {"name": "serial", "workers": 1}
    return {"name": backend.name, "workers": backend.workers(), "shared_fs": backend.shared_fs}
