"""The Ray backend: each task of a batch job is one Ray task.

``RayBackend(address=None)`` starts a Ray instance on this machine (loopback only,
no dashboard) and stops it on ``close``; ``RayBackend(address="HOST:6379")``
joins a running cluster (``ray start --head`` on one machine, ``ray start
--address HOST:6379`` on the others) and leaves it running. Ray reuses a worker
process for many tasks, so what a worker caches (``batch.worker``: a model)
is loaded once per worker, not once per task.

Files: with ``shared_fs=False`` (the default) nothing assumes the workers see the
driver's disk: inputs travel as bytes with the tasks and logs come back as bytes
that the driver writes. ``shared_fs=True`` says every node mounts the driver's
paths (NFS, a cluster file system): workers then read and write in place.
"""
from __future__ import annotations

import collections
from typing import Any, Callable, Iterable, Iterator, TypeVar

from .backend import BatchError, BatchTaskError, _progress
from .worker import check_code, code_fingerprint

T = TypeVar("T")
R = TypeVar("R")

_REMOTE: Any = None  # the @ray.remote wrapper, made once per driver process


def _call(fn: Callable[[T], R], task: T, fingerprint: str) -> R:
    """What each Ray task runs: a module-level function on one task (both are pickled by Ray),
    after checking that this node runs the driver's code (``worker.check_code``, once per worker)."""
    check_code(fingerprint)
    return fn(task)


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise BatchError("--backend ray needs Ray: pip install 'llm-mars[ray]' (or pip install ray)"
                         ) from None
    return ray


class RayBackend:
    name = "ray"

    def __init__(self, address: str | None = None, *, num_cpus: int | None = None, shared_fs: bool = False,
                 progress: bool | None = None, runtime_env: dict[str, Any] | None = None,
                 max_in_flight: int | None = None) -> None:
        if address is not None and num_cpus is not None:
            raise BatchError("RayBackend: num_cpus sizes a Ray instance started here; a cluster at "
                             f"{address} has the CPUs its nodes declared (ray start --num-cpus)")
        if num_cpus is not None and (not isinstance(num_cpus, int) or num_cpus < 1):
            raise BatchError(f"RayBackend: num_cpus must be a positive integer, got {num_cpus!r}")
        self.address = address
        self.num_cpus = num_cpus
        self.shared_fs = shared_fs
        self._progress = progress
        self._runtime_env = runtime_env
        self._max_in_flight = max_in_flight
        self._ray: Any = None
        self._owns = False  # whether close() shuts Ray down (only what this backend started)

    def _connect(self) -> Any:
        global _REMOTE
        if self._ray is not None:
            return self._ray
        ray = _import_ray()
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                                      "configure_logging": False, "runtime_env": self._runtime_env}
            if self.address is None:
                # A private instance on loopback: nothing here listens beyond this machine.
                kwargs.update(num_cpus=self.num_cpus, _node_ip_address="127.0.0.1")
            try:
                ray.init(address=self.address, **kwargs)
            except ConnectionError as e:
                raise BatchError(f"cannot reach a Ray cluster at {self.address}: {e} "
                                 "(is `ray start --head` running there, and the port open?)") from None
            self._owns = True
        if _REMOTE is None:
            _REMOTE = ray.remote(_call)
        self._ray = ray
        return ray

    def workers(self) -> int:
        ray = self._connect()
        return max(1, int(ray.cluster_resources().get("CPU", 1)))

    def imap(self, fn: Callable[[T], R], tasks: Iterable[T], desc: str = "") -> Iterator[R]:
        ray = self._connect()
        tasks = list(tasks)
        # Results are taken in task order; a bounded window keeps logs-as-bytes from piling up.
        window = self._max_in_flight or 4 * self.workers()
        fingerprint = code_fingerprint()
        bar = _progress(len(tasks), desc, self._progress)
        pending: collections.deque[tuple[int, Any]] = collections.deque()
        it = iter(enumerate(tasks))
        try:
            while True:
                while len(pending) < window:
                    nxt = next(it, None)
                    if nxt is None:
                        break
                    pending.append((nxt[0], _REMOTE.remote(fn, nxt[1], fingerprint)))
                if not pending:
                    return
                i, ref = pending.popleft()
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayTaskError as e:
                    for _, r in pending:
                        ray.cancel(r)
                    cause = getattr(e, "cause", None)
                    raise BatchTaskError(desc or fn.__name__, i, cause if cause is not None else e) from e
                bar.update(1)
                yield result
        finally:
            bar.close()

    def map(self, fn: Callable[[T], R], tasks: Iterable[T], desc: str = "") -> list[R]:
        return list(self.imap(fn, tasks, desc))

    def close(self) -> None:
        if self._ray is not None and self._owns:
            self._ray.shutdown()
        self._ray, self._owns = None, False

    def __enter__(self) -> "RayBackend":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        where = self.address or f"local instance, {self.num_cpus or 'all'} CPUs"
        return f"RayBackend({where}, shared_fs={self.shared_fs})"


def ray_available() -> bool:
    """Whether Ray can be imported here (benchmarks skip the Ray figures without it)."""
    import importlib.util

    return importlib.util.find_spec("ray") is not None
