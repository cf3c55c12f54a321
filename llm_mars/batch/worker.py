"""What a worker process keeps between tasks: models, loaded once per worker.

A task says which model it needs (a key such as the base and adapter paths);
``worker_cache(key, load)`` loads it the first time that key is asked for in this
process and hands back the same object afterwards. Pool processes and Ray
workers both live for many tasks, so a thousand matches on four workers load
the model four times, not a thousand.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any, Callable, Hashable, TypeVar

V = TypeVar("V")

_CACHE: dict[Hashable, Any] = {}
_LOADS: dict[Hashable, int] = {}


def worker_cache(key: Hashable, load: Callable[[], V]) -> V:
    """The object cached under ``key`` in this process, loading it with ``load()`` on first use."""
    if key not in _CACHE:
        _CACHE[key] = load()
        _LOADS[key] = _LOADS.get(key, 0) + 1
    return _CACHE[key]


def worker_cached(key: Hashable) -> bool:
    """Whether ``key`` is loaded in this process already."""
    return key in _CACHE


def worker_info(key: Hashable) -> dict[str, Any]:
    """This process's id and how many times it loaded ``key`` (a task can return it: how loads spread)."""
    return {"pid": os.getpid(), "loads": _LOADS.get(key, 0), "cached": key in _CACHE}


_FINGERPRINT: str | None = None
_CODE_SUFFIXES = (".py", ".json", ".jsonl", ".xml")  # code and the data it reads; not model weights


class CodeMismatchError(RuntimeError):
    """A worker runs other llm_mars code than the driver: its matches could differ from the driver's."""


def code_fingerprint() -> str:
    """sha256 (16 hex) over llm_mars's source and data files as this process sees them (computed once).

    Two machines with the same fingerprint run the same simulator, graders and consumers, so they
    write the same logs; a cluster node with another version or a local edit has another one.
    """
    global _FINGERPRINT
    if _FINGERPRINT is None:
        root = Path(__file__).resolve().parents[1]
        h = hashlib.sha256()
        for p in sorted(root.rglob("*")):
            if p.suffix in _CODE_SUFFIXES and p.is_file() and "__pycache__" not in p.parts:
                h.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
        _FINGERPRINT = h.hexdigest()[:16]
    return _FINGERPRINT


def check_code(driver_fingerprint: str) -> None:
    mine = code_fingerprint()
    if mine != driver_fingerprint:
        import socket

        raise CodeMismatchError(
            f"worker {socket.gethostname()} (pid {os.getpid()}) runs llm_mars code {mine}, "
            f"the driver {driver_fingerprint}: "
            "install the same llm-mars version on every node (results would not match the driver's)")
