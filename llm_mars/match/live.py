"""Run the deterministic consumers live, on the stream of events a match writes.

``LiveConsumers`` is an EventSink placed between the simulation and the log: every
event goes to the log and through the consumers (perception, then localization),
whose derived events go to the log too and are fed on to the other consumers.
An event a consumer stamps in the future (camera detections are published 100 ms
after exposure) waits until the stream reaches its time, so the log's order is
the order the consumers saw: replaying the log reproduces them exactly.
"""
from __future__ import annotations

from typing import Any, Callable

from ..consumers import Consumer, reads_topic
from ..msgs.base import Event
from ..msgs.run import RunStarted
from ..record import EventSink, Record, make_record


class LiveConsumers:
    def __init__(self, sink: EventSink, run: RunStarted, consumers: list[Consumer],
                 on_derived: Callable[[Record], None] | None = None) -> None:
        self.sink = sink
        self.consumers = consumers
        self.states: list[Any] = [c.initial(run) for c in consumers]
        self.on_derived = on_derived
        self._pending: list[Record] = []  # derived events stamped later than the stream's time
        # A sink that takes records saves making each derived event's record twice (the replay's does).
        self._sink_record: Callable[[Record], None] | None = getattr(sink, "write_record", None)
        # Each topic goes only to the consumers that read it (``consumers.reads_topic``): most of a
        # match's events are read by none, and a consumer's own estimates come back to it otherwise.
        self._reads = [reads_topic(c) for c in consumers]
        self._routes: dict[str, tuple[int, ...]] = {}

    def _to_sink(self, record: Record) -> None:
        if self._sink_record is not None:
            self._sink_record(record)
        else:
            self.sink.write(record.event, record.robot)

    def write(self, event: Event, robot: str | None = None) -> None:
        record = make_record(event, robot)
        self._release(record.log_time_ns)
        self.sink.write(event, robot)
        self._feed(record)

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
