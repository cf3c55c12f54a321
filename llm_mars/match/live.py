"""Run the deterministic consumers live, on the stream of events a match writes.

``LiveConsumers`` is an EventSink placed between the simulation and the log: every
event goes to the log and through the consumers (perception, then localization),
whose derived events go to the log too and are fed on to the other consumers.
An event a consumer stamps in the future (camera detections are published 100 ms
after exposure) waits until the stream reaches its time, so the log's order is
the order the consumers saw: replaying the log reproduces them exactly.

With a camera child (``camera_ahead.CameraAhead``), a camera shot is handed over instead of its
frame: the frame's place in the log is held (every write after it waits behind it, in order: the
consumers' and the runner's, which write through ``log``), and perception's detections of it are a
placeholder among the pending events, at the time they will be stamped. When the stream reaches that
time the frame and its detections are taken, the log's writes go on, and the detections are released
where perception's own would have been: the log and the consumers get the same events in the same order.
"""
from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING, Any, Callable

from ..consumers import Consumer, reads_topic
from ..msgs.base import Event
from ..msgs.run import RunStarted
from ..record import EventSink, Record, make_record

if TYPE_CHECKING:
    from ..sim.sensors import CameraShot
    from .camera_ahead import CameraAhead, Ticket


class _Frame:
    """A camera frame being made elsewhere: its place in the log, and its detections' place among the
    pending events (``log_time_ns``, when they are stamped)."""

    __slots__ = ("ticket", "log_time_ns", "image", "derived")

    def __init__(self, ticket: Ticket, log_time_ns: int) -> None:
        self.ticket, self.log_time_ns = ticket, log_time_ns
        self.image: Event | None = None  # the frame's event, once taken
        self.derived: list[Record] = []  # perception's events of it, once taken


class HeldLog:
    """The sink behind a held frame: writes wait in order behind a frame not yet taken, then go on."""

    def __init__(self, sink: EventSink) -> None:
        self.sink = sink
        # A sink that takes records saves making each derived event's record twice (the replay's does).
        self._sink_record: Callable[[Record], None] | None = getattr(sink, "write_record", None)
        self._queue: deque[Any] = deque()  # from the first frame not taken: (event, robot), records, frames

    def write(self, event: Event, robot: str | None = None) -> None:
        if self._queue:
            self._queue.append((event, robot))
        else:
            self.sink.write(event, robot)

    def write_record(self, record: Record) -> None:
        if self._queue:
            self._queue.append(record)
        else:
            self._write_record_now(record)

    def hold(self, frame: _Frame) -> None:
        self._queue.append(frame)

    @property
    def held(self) -> list[_Frame]:
        return [item for item in self._queue if type(item) is _Frame]

    def go_on(self) -> None:
        """Write what waits, up to the first frame not yet taken."""
        queue = self._queue
        while queue:
            item = queue[0]
            if type(item) is _Frame:
                if item.image is None:
                    return
                queue.popleft()
                self.sink.write(item.image, None)
                continue
            queue.popleft()
            if type(item) is tuple:
                self.sink.write(*item)
            else:
                self._write_record_now(item)

    def _write_record_now(self, record: Record) -> None:
        if self._sink_record is not None:
            self._sink_record(record)
        else:
            self.sink.write(record.event, record.robot)


class LiveConsumers:
    def __init__(self, sink: EventSink, run: RunStarted, consumers: list[Consumer],
                 on_derived: Callable[[Record], None] | None = None, camera: CameraAhead | None = None) -> None:
        self.sink = sink
        self.log = HeldLog(sink)  # every write to the log goes through it (the runner's too: see the module)
        self.consumers = consumers
        self.states: list[Any] = [c.initial(run) for c in consumers]
        self.on_derived = on_derived
        self._pending: list[Any] = []  # derived events stamped later than the stream's time (and _Frames)
        # Each topic goes only to the consumers that read it (``consumers.reads_topic``): most of a
        # match's events are read by none, and a consumer's own estimates come back to it otherwise.
        self._reads = [reads_topic(c) for c in consumers]
        self._routes: dict[str, tuple[int, ...]] = {}
        self.camera = camera
        if camera is not None:
            readers = [self.consumers[i] for i in self._route(camera.topic)]
            if readers != [camera.perception]:
                raise ValueError(f"a camera child stands in for the one consumer that reads {camera.topic}; "
                                 f"here: {[c.name for c in readers]}")

    def _to_sink(self, record: Record) -> None:
        self.log.write_record(record)

    def write(self, event: Event, robot: str | None = None) -> None:
        record = make_record(event, robot)
        self._release(record.log_time_ns)
        self.log.write(event, robot)
        self._feed(record)

    def write_camera_shot(self, shot: CameraShot) -> None:
        """A camera shot at its time in the stream: made by the camera child (see the module)."""
        assert self.camera is not None, "write_camera_shot needs a camera child"
        self._release(shot.t_ns)
        frame = _Frame(self.camera.submit(shot), shot.t_ns + self.camera.latency_ns)
        self.log.hold(frame)
        self._pending.append(frame)
        self._pending.sort(key=lambda r: r.log_time_ns)

    def settle(self) -> None:
        """Take every frame held, so the log holds everything written so far (a pause; the end). Their
        detections stay pending until the stream reaches their time."""
        for frame in self.log.held:
            self._take(frame)

    def _take(self, frame: _Frame) -> None:
        if frame.image is not None:
            return
        assert self.camera is not None
        image, emitted = self.camera.result(frame.ticket)
        derived = [make_record(event, robot) for event, robot in emitted]
        if any(r.log_time_ns != frame.log_time_ns for r in derived):
            raise ValueError(f"perception stamped a frame's detections at {[r.log_time_ns for r in derived]} ns, "
                             f"not {frame.log_time_ns} ns (its latency_ns after the frame)")
        frame.image, frame.derived = image, derived
        self.log.go_on()

    def feed(self, record: Record) -> None:
        """An input that is already in a log (replay): through the consumers, not written again."""
        self._release(record.log_time_ns)
        self._feed(record)

    def flush(self) -> None:
        """Release every pending event (end of the match)."""
        self._release(None)

    def _release(self, now_ns: int | None) -> None:
        while self._pending and (now_ns is None or self._pending[0].log_time_ns <= now_ns):
            record = self._pending.pop(0)
            if type(record) is _Frame:  # the detections of a frame made elsewhere, in their place
                self._take(record)
                self._pending[0:0] = record.derived
                continue
            self._to_sink(record)
            # A derived event released late is still derived: the robots must see it (camera
            # detections are all stamped 100 ms after exposure, so they all come this way).
            if self.on_derived is not None:
                self.on_derived(record)
            self._feed(record)

    def _route(self, topic: str) -> tuple[int, ...]:
        route = self._routes.get(topic)
        if route is None:
            route = self._routes[topic] = tuple(i for i, reads in enumerate(self._reads) if reads(topic))
        return route

    def _feed(self, record: Record) -> None:
        for i in self._route(record.topic):
            self.states[i], out = self.consumers[i].step(self.states[i], record)
            for event, robot in out:
                derived = make_record(event, robot)
                if derived.log_time_ns > record.log_time_ns:
                    self._pending.append(derived)
                    self._pending.sort(key=lambda r: r.log_time_ns)
                    continue
                self._to_sink(derived)
                if self.on_derived is not None:
                    self.on_derived(derived)
                self._feed(derived)
