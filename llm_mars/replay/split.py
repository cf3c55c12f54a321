"""A consumer that is one fold per robot, replayed as one forked process per robot.

Localization keeps a particle filter per robot, and each filter reads only its
robot's odometry and scans (and the camera's detections, for its own marker),
drawing from its own child of the run's generator: the fold over both robots is
two independent folds. A consumer says so with ``parts()``: consumers that
each fold a share of it, with concrete ``input_topics`` and ``derived_topics``
(``/black_samurai/odom``, not ``/{robot}/odom``), no two deriving the same
topic, such that the parts together derive what the whole does. A replay of
that consumer alone then replays each part in a child process, over its own
topics, exactly as it would replay it here (the same ``_replay_fold``: reading,
folding, hashing, verifying), and merges the children's results: each derived
topic comes from one part, so its count, hash and first divergence are that
part's. A test checks the merged result against the replay in line.

Forked, not spawned: a part's work is a fraction of a second, and a fresh
interpreter takes about that to import numpy, numba and the models. Forking is
only safe while no other thread runs (tqdm's monitor aside), so a replay splits
nothing when one does or when processes cannot fork. The consumer's ``warm_up()`` runs here first, so
that the compiled kernels are loaded once in this process rather than in every
child of every replay.

Each child sends back one message on a pipe (``replay.ahead``'s: a length and a
pickle), ``("ok", result)`` or ``("error", exception)`` (its traceback, if the
exception does not pickle), and ends with
``os._exit`` so that nothing of this process (buffers, atexit hooks) runs
twice. If several parts fail, the first part's error is raised.
"""
from __future__ import annotations

import os
import sys
import threading
import traceback
from typing import IO, Any, Callable, Sequence

from ..consumers import Consumer
from .ahead import receive_message, send_message

# Fewer input records than this (a few seconds of odometry): replayed in line, forking costs more.
MIN_RECORDS = 2000


class SplitWorkerError(RuntimeError):
    """A part's process ended without answering (killed, or a crash below Python)."""


def parts_of(consumer: Consumer) -> list[Consumer]:
    """The consumer's parts, if it has more than one and they derive disjoint, concrete topics."""
    make = getattr(consumer, "parts", None)
    parts = list(make()) if callable(make) else []
    topics = [t for p in parts for t in p.derived_topics]
    if len(parts) < 2 or len(set(topics)) < len(topics) or any("{" in t for t in topics):
        return []
    return parts


def _harmless(thread: threading.Thread) -> bool:
    """tqdm's monitor (any progress bar starts it): a daemon asleep on an Event, touching only tqdm's bars,
    which a child never uses."""
    kind = type(thread)
    return thread.daemon and kind.__name__ == "TMonitor" and kind.__module__.startswith("tqdm")


def can_fork() -> bool:
    """Whether forking this process is safe now: POSIX fork, and no other Python thread running (but
    tqdm's monitor)."""
    if not (hasattr(os, "fork") and sys.platform.startswith("linux")):
        return False
    me = threading.current_thread()
    return all(t is me or _harmless(t) for t in threading.enumerate())


def _child(task: Callable[[], Any], fd: int) -> None:
    with os.fdopen(fd, "wb") as pipe:
        try:
            answer: tuple[str, Any] = ("ok", task())
        except Exception as e:  # raised in the replay as the part raised it
            answer = ("error", e)
        try:
            send_message(pipe, answer)
        except Exception:  # an exception that does not pickle: its traceback instead
            send_message(pipe, ("error", RuntimeError(traceback.format_exc())))


def _reap(pid: int, pipe: IO[bytes], answered: bool) -> int:
    """Close the pipe and wait for the child: it has answered (it is exiting), or the replay stopped
    early (an interrupt) and it is killed first."""
    pipe.close()
    if not answered:
        try:
            os.kill(pid, 9)
        except ProcessLookupError:
            pass
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


def run_forked(tasks: Sequence[Callable[[], Any]]) -> list[Any]:
    """Each task's result, each computed in a forked child of this process (all at once)."""
    children: list[tuple[int, IO[bytes]]] = []
    answers: list[Any] = []  # the children's, in order, as far as read
    try:
        for task in tasks:
            read_fd, write_fd = os.pipe()
            pid = os.fork()
            if pid == 0:  # the child: nothing may escape into the caller's code
                code = 0
                try:
                    os.close(read_fd)
                    _child(task, write_fd)
                except BaseException:  # noqa: BLE001
                    code = 1
                finally:
                    os._exit(code)
            os.close(write_fd)
            children.append((pid, os.fdopen(read_fd, "rb")))
        for pid, pipe in children:
            answers.append(receive_message(pipe))  # None: the child ended without answering
    finally:
        statuses = [_reap(pid, pipe, answered=i < len(answers)) for i, (pid, pipe) in enumerate(children)]
    out = []
    for answer, status in zip(answers, statuses):
        if answer is None:
            raise SplitWorkerError(f"a replay's forked part ended (exit status {status}) before answering; "
                                   "its error, if any, is on stderr above")
        kind, value = answer
        if kind == "error":
            raise value
        out.append(value)
    return out
