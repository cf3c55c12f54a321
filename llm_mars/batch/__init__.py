"""Batch jobs on a process pool or a Ray cluster: one match, one replay, one demo match per task.

- ``backend.Backend``: ``imap/map(fn, tasks, desc)`` -> results in task order; ``make_backend(name, ...)``
- ``backend.LocalBackend(workers=None)``: a process pool on this machine (the default)
- ``ray_backend.RayBackend(address=None, num_cpus=None, shared_fs=False)``: one Ray task per task
- ``worker.worker_cache(key, load)``: what a worker loads once (a model) and keeps for its tasks
- ``eval_jobs.ModelTrees / MatchSimulate``: picklable tree source and match for ``app.eval_runner.evaluate``
  (``eval_jobs.match_simulator``: the same match as a closure, for one process)

Jobs that take a backend: ``app.eval_runner.evaluate(..., backend=)``, ``replay.many.replay_many``,
``replay.many.replay_adapters_many``, ``dataset.qa_samples.generate_qa_dataset(..., backend=)``.
See README.md here for running on a Ray cluster.
"""
from __future__ import annotations

from .backend import (
    BACKENDS,
    Backend,
    BatchError,
    BatchTaskError,
    LocalBackend,
    default_workers,
    make_backend,
)
from .ray_backend import RayBackend, ray_available

__all__ = ["BACKENDS", "Backend", "BatchError", "BatchTaskError", "LocalBackend", "RayBackend",
           "default_workers", "make_backend", "ray_available"]
