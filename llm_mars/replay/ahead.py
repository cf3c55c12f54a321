"""A stateless consumer's steps, run ahead in worker processes during a replay.

Perception is a map, not a fold: a frame's detections depend on that frame alone
(its state is always None). A replay holds every input record before the fold
starts, so worker processes can work through the frames while this process folds
the other consumers (localization), and hand the results back in input order.
The fold then sees exactly what the consumer's own ``step`` returns, computed by
that same ``step`` in another process: the derived events are the same, and
``--verify`` checks it like any replay.

A consumer opts in with ``stateless = True`` (``initial`` returns None, ``step``
reads nothing but the record, and only records on its ``input_topics`` give
output). Live matches do not use this: there a frame's detections are needed
100 ms of simulation after it was taken, so a live match has one child draw and
read each frame within that time instead (``match/camera_ahead.py``).

The workers are ``python`` children running ``serve`` on pipes, not a
``multiprocessing`` pool: a spawned pool re-imports the caller's main module,
which breaks any script that calls ``replay_consumers`` without a
``__main__`` guard, and a forked one would copy OpenCV's running threads.
Records go to worker ``i % n``, results come back from it in the same order.
Each message is a 4-byte little-endian length and a pickle; a worker answers
``("ok", emitted)`` or ``("error", exception)`` (then ends), so an error is
raised here as the consumer raised it.
"""
from __future__ import annotations

import os
import pickle
import struct
import subprocess
import sys
import threading
import traceback
from collections import deque
from typing import IO, Any, Callable, Sequence

from .._child import child_env
from ..consumers import Consumer, Emitted
from ..msgs.run import RunStarted
from ..record import Record

# Fewer input records than this (13 s of camera frames): not worth starting workers (each imports the consumers).
MIN_RECORDS = 64

_LENGTH = struct.Struct("<I")


class AheadWorkerError(RuntimeError):
    """A worker ended without answering (killed, or a crash below Python)."""


def runs_ahead(consumer: Consumer) -> bool:
    return bool(getattr(consumer, "stateless", False)) and bool(getattr(consumer, "input_topics", None))


def send_message(pipe: IO[bytes], obj: Any) -> None:
    """One message: its pickle's length (4 bytes, little-endian), then the pickle. Nothing is written if
    ``obj`` does not pickle."""
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    pipe.write(_LENGTH.pack(len(data)))
    pipe.write(data)


def receive_message(pipe: IO[bytes]) -> Any | None:
    """The next message, or None at the end of the stream."""
    head = pipe.read(_LENGTH.size)
    if len(head) < _LENGTH.size:
        return None
    (size,) = _LENGTH.unpack(head)
    data = pipe.read(size)
    if len(data) < size:
        return None
    return pickle.loads(data)


class _Worker:
    def __init__(self, setup: tuple[str, RunStarted, list[Record]]) -> None:
        # One core's worth each: OpenBLAS on one thread (child_env), OpenCV too (_serve).
        self.proc = subprocess.Popen([sys.executable, "-c", f"from {__name__} import serve; serve()"],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=child_env())
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self._requests, self._answers = self.proc.stdin, self.proc.stdout
        self._setup = setup
        self._feeder: threading.Thread | None = None

    def feed(self, records: list[Record]) -> None:
        """Send the setup and the records from a thread: the pipe fills while results wait to be read."""
        def write() -> None:
            try:
                send_message(self._requests, self._setup)
                for record in records:
                    send_message(self._requests, record)
                self._requests.close()
            except (BrokenPipeError, ValueError):  # the worker ended (an error), or close() came first
                pass

        self._feeder = threading.Thread(target=write, name="replay-ahead-feeder", daemon=True)
        self._feeder.start()

    def result(self) -> Emitted:
        answer = receive_message(self._answers)
        if answer is None:
            code = self.proc.wait()
            raise AheadWorkerError(f"a replay worker ended (exit code {code}) before answering; "
                                   "its error, if any, is on stderr above")
        kind, value = answer
        if kind == "error":
            raise value
        return value

    def close(self) -> None:
        for pipe in (self._answers, self._requests):
            try:
                pipe.close()
            except (BrokenPipeError, OSError):
                pass
        try:
            self.proc.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        if self._feeder is not None:
            self._feeder.join()


class AheadConsumer:
    """Stands in for a stateless consumer in the fold: ``step`` returns the workers' result for the record.

    ``start`` it before the log is read, so that the workers' imports overlap the reading; then
    ``submit`` the records on the consumer's input topics, in fold order."""

    def __init__(self, name: str, consumer: Consumer, is_input: Callable[[str], bool], workers: int) -> None:
        self.name = consumer.name
        self.derived_topics = consumer.derived_topics
        self.input_topics = getattr(consumer, "input_topics")
        self.is_input = is_input
        self._registry_name = name
        self._n = workers
        self._workers: list[_Worker] = []
        self._pending: deque[tuple[str, int]] = deque()
        self._taken = 0

    def start(self, run: RunStarted, commands: list[Record]) -> None:
        self._workers = [_Worker((self._registry_name, run, commands)) for _ in range(self._n)]

    def submit(self, records: Sequence[Record]) -> None:
        assert self._workers, "start() first"
        self._pending.extend((r.topic, r.log_time_ns) for r in records)
        for i, worker in enumerate(self._workers):
            worker.feed(list(records[i :: len(self._workers)]))

    def close(self) -> None:
        for worker in self._workers:
            worker.close()
        self._workers = []

    def initial(self, run: RunStarted) -> None:
        return None

    def step(self, state: None, record: Record) -> tuple[None, Emitted]:
        if not self.is_input(record.topic):
            return state, []
        expected = self._pending.popleft() if self._pending else None
        if expected != (record.topic, record.log_time_ns):
            raise RuntimeError(f"{self.name} worked ahead on {expected} but the fold reached "
                               f"{(record.topic, record.log_time_ns)}: the records submitted are not its own")
        worker = self._workers[self._taken % len(self._workers)]
        self._taken += 1
        return state, worker.result()


def _serve(requests: IO[bytes], answers: IO[bytes]) -> None:
    """The worker's side: the setup, then one answer per record until the requests end."""
    setup = receive_message(requests)
    if setup is None:
        return
    from .registry import make_consumer

    name, run, commands = setup
    consumer = make_consumer(name, run, commands)
    cv2 = sys.modules.get("cv2")
    if cv2 is not None:
        cv2.setNumThreads(1)  # one core per worker; OpenCV's threads would contend with the others
    while (record := receive_message(requests)) is not None:
        try:
            _, out = consumer.step(None, record)
        except Exception as e:  # raised in the replay as the consumer raised it
            where = traceback.format_exc()
            try:
                send_message(answers, ("error", e))  # pickled before anything is written
            except Exception:  # an exception that does not pickle: its traceback instead
                send_message(answers, ("error", RuntimeError(where)))
            answers.flush()
            return
        send_message(answers, ("ok", out))
        answers.flush()


def serve() -> None:
    """A worker process's entry point (``_Worker`` starts it with ``python -c``: run as ``-m`` the module
    would be imported twice, once by the package and once as ``__main__``)."""
    # Answers go on a copy of stdout; anything a library prints goes to stderr instead of into them.
    answers = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    try:
        _serve(sys.stdin.buffer, answers)
    except BrokenPipeError:  # the replay stopped reading (it failed elsewhere, or was interrupted)
        os._exit(0)
