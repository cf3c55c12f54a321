"""An event sink that has camera frames drawn in a worker process while the match goes on.

For a sink whose events never steer the match (an MCAP log, a counter): it gets
every event with the same content and in the same order as without the pipeline,
only later. Events written after a frame wait in order behind it until the frame
is drawn, so a sink that feeds a controller (live consumers) must not sit behind
one: the Simulation draws frames itself unless its sink offers
``write_camera_shot``, which only this class does.

``with FramePipeline(sink) as out: ...``: the end of the block writes every frame
still being drawn (and what waits behind it), then ends the worker.
"""
from __future__ import annotations

from collections import deque

from ..log.record import EventSink
from ..msgs.base import Event
from .camera_worker import CameraWorker
from .sensors import CameraShot, camera_image

# Frames sent and not yet written before the match waits for the oldest: enough to play on through the
# worker's start-up (~0.4 s, some 100 frames of match), few enough to bound what waits in memory.
MAX_FRAMES_AHEAD = 256


class FramePipeline:
    """``sink`` behind a queue that holds events from the first frame not yet drawn (see the module)."""

    def __init__(self, sink: EventSink, max_frames_ahead: int = MAX_FRAMES_AHEAD) -> None:
        self.sink = sink
        self.max_frames_ahead = max_frames_ahead
        self._queue: deque[tuple[Event | CameraShot, str | None]] = deque()  # from the first frame not drawn
        self._shots = 0  # frames in the queue
        self._worker = CameraWorker()  # started now: it imports while the match sets up
        self._closed = False

    def write(self, event: Event, robot: str | None = None) -> None:
        if self._queue:
            self._queue.append((event, robot))
        else:
            self.sink.write(event, robot)

    def write_camera_shot(self, shot: CameraShot) -> None:
        """A frame to draw: written, drawn, in its place among the events."""
        if self._closed:
            raise ValueError("write to a closed FramePipeline")
        self._worker.send(shot.scene, shot.noise)
        self._queue.append((shot, None))
        self._shots += 1
        self._write_ready(wait_for=self._shots - self.max_frames_ahead)

    def close(self) -> None:
        """Write everything still queued (waiting for its frames), then end the worker."""
        if self._closed:
            return
        self._closed = True
        try:
            self._write_ready(wait_for=self._shots)
        finally:
            self._worker.close()

    def __enter__(self) -> FramePipeline:
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if exc_type is None:
            self.close()
            return
        try:
            self.close()  # the log keeps what came before the failure, as it would without the pipeline
        except Exception:
            pass  # the exception in flight stopped the match (often this same failure): it is the one to see

    def _write_ready(self, wait_for: int) -> None:
        """Write the queue's head up to the first frame not drawn yet, waiting for the first ``wait_for`` frames."""
        queue = self._queue
        while queue:
            item, robot = queue[0]
            if isinstance(item, CameraShot):
                if wait_for <= 0 and not self._worker.ready():
                    return
                item = camera_image(item.t_ns, self._worker.take())
                wait_for -= 1
                self._shots -= 1
            queue.popleft()
            self.sink.write(item, robot)
