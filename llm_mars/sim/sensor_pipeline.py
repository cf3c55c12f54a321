"""An event sink that has camera frames drawn and LiDAR scans computed in a worker process while the match goes on.

For a sink whose events never steer the match (an MCAP log, a counter): it gets
every event with the same content and in the same order as without the pipeline,
only later. Events written after a shot wait in order behind it until it is
developed, so a sink that feeds a controller (live consumers) must not sit behind
one: the Simulation develops its shots itself unless its sink offers
``write_shot``, which only this class does.

``with SensorPipeline(sink) as out: ...``: the end of the block writes every shot
still being developed (and what waits behind it), then ends the worker.

At the end the two processes share what is left: the worker develops shots oldest
first, as always, and this process, with no match left to run, draws camera
frames newest first with the same ``frame_data``; the worker's copies of those are
dropped unread. (Scans stay with the worker: it draws their noise from its copy of
the LiDAR's generator, in order.) The match takes a frame about as fast as the
worker draws one, and the worker starts late by its imports, so a few hundred
frames can be waiting when the match ends.
"""
from __future__ import annotations

import traceback
from collections import deque

from ..msgs.base import Event
from ..record import EventSink
from .sensor_worker import SensorWorker, SensorWorkerError, answer_of
from .sensors import CameraShot, LidarShot

# Shots sent and not yet written before the match waits for the oldest: enough to play on through the
# worker's start-up (its imports, while the match makes many shots a simulated second), few enough to
# bound what waits in memory.
MAX_SHOTS_AHEAD = 1024


class SensorPipeline:
    """``sink`` behind a queue that holds events from the first shot not yet developed (see the module)."""

    def __init__(self, sink: EventSink, max_shots_ahead: int = MAX_SHOTS_AHEAD) -> None:
        self.sink = sink
        self.max_shots_ahead = max_shots_ahead
        self._queue: deque[tuple[Event | _Numbered, str | None]] = deque()  # from the first shot not developed
        self._shots = 0  # shots in the queue
        self._worker = SensorWorker()  # started now: it imports while the match sets up
        self._closed = False
        self._sent = 0  # shots sent to the worker (each shot's number is its place in this count)
        self._answered = 0  # answers taken from the worker: it answers in the order it was sent
        self._frames_left: deque[_Numbered] = deque()  # camera shots sent, not answered or drawn here (trimmed late)
        self._drawn_here: dict[int, bytes] = {}  # the frames this process drew at the end, by shot number
        self.frames_drawn_here = 0

    def write(self, event: Event, robot: str | None = None) -> None:
        if self._queue:
            self._queue.append((event, robot))
        else:
            self.sink.write(event, robot)

    def write_shot(self, shot: CameraShot | LidarShot) -> None:
        """A shot to develop: written, developed, in its place among the events."""
        if self._closed:
            raise ValueError("write to a closed SensorPipeline")
        self._worker.send(shot)
        numbered = _Numbered(shot, self._sent)
        self._sent += 1
        self._queue.append((numbered, None))
        if isinstance(shot, CameraShot):
            self._frames_left.append(numbered)
        self._shots += 1
        self._write_ready(wait_for=self._shots - self.max_shots_ahead)

    def close(self) -> None:
        """Write everything still queued (waiting for its shots), then end the worker."""
        if self._closed:
            return
        self._closed = True
        try:
            self._write_ready(wait_for=self._shots, share=True)
        finally:
            self._worker.close()  # it may be drawing a frame drawn here: it is not waited for

    def __enter__(self) -> SensorPipeline:
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if exc_type is None:
            self.close()
            return
        try:
            self.close()  # the log keeps what came before the failure, as it would without the pipeline
        except Exception:
            pass  # the exception in flight stopped the match (often this same failure): it is the one to see

    def _write_ready(self, wait_for: int, share: bool = False) -> None:
        """Write the queue's head up to the first shot not developed yet, waiting for the first ``wait_for``.

        ``share``: instead of waiting for the worker, draw the newest frame not drawn yet here."""
        queue = self._queue
        while queue:
            item, robot = queue[0]
            if isinstance(item, _Numbered):
                value = self._drawn_here.pop(item.number, None)
                if value is None:
                    if wait_for <= 0 and not self._worker.ready():
                        return
                    while share and not self._worker.ready() and self._draw_newest_here():
                        pass
                    value = self._drawn_here.pop(item.number, None)
                    if value is None:
                        value = answer_of(item.shot, self._take(item.number))
                wait_for -= 1
                self._shots -= 1
                queue.popleft()
                for event, event_robot in item.shot.events(value):  # type: ignore[arg-type]
                    self.sink.write(event, event_robot)
                continue
            queue.popleft()
            self.sink.write(item, robot)

    def _take(self, number: int) -> bytes:
        """The worker's answer to shot ``number``, dropping its answers to earlier shots (drawn here, written)."""
        while True:
            answer, answered = self._worker.take(), self._answered
            self._answered += 1
            while self._frames_left and self._frames_left[0].number < self._answered:
                self._frames_left.popleft()
            if answered == number:
                return answer

    def _draw_newest_here(self) -> bool:
        """Draw the newest frame that neither process has drawn; False if none is left."""
        if not self._frames_left or self._frames_left[-1].number < self._answered:
            return False
        item = self._frames_left.pop()
        try:
            self._drawn_here[item.number] = item.shot.develop()  # type: ignore[assignment]
        except Exception:
            raise SensorWorkerError("failed to develop a shot (a camera frame, in the match's process):\n"
                                    f"{traceback.format_exc()}") from None
        self.frames_drawn_here += 1
        return True


class _Numbered:
    """A queued shot with its number in the order sent to the worker."""

    __slots__ = ("shot", "number")

    def __init__(self, shot: CameraShot | LidarShot, number: int) -> None:
        self.shot, self.number = shot, number
