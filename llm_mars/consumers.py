"""Deterministic consumers of the event log: pure folds over records.

A consumer turns recorded events into derived events (pose estimates, QA
contexts, grades). It runs live during a match and again offline over any
recorded log, with identical output. It does no I/O, reads no clock and uses no
global RNG: its generator comes from the run's seed
(``np.random.default_rng([seed, STAGE_ID])``).
"""
from __future__ import annotations

from typing import Any, Protocol

from .log.record import Record
from .msgs.base import Event
from .msgs.run import RunStarted

Emitted = list[tuple[Event, str | None]]  # derived events with the robot for their topic


class Consumer(Protocol):
    """``state = initial(run)``, then ``state, out = step(state, record)`` for every record in log-time order."""

    name: str
    derived_topics: tuple[str, ...]  # topic templates this consumer produces (what --verify compares)

    def initial(self, run: RunStarted) -> Any: ...

    def step(self, state: Any, record: Record) -> tuple[Any, Emitted]: ...


def fold(consumer: Consumer, run: RunStarted, records: list[Record] | Any) -> Emitted:
    """Run a consumer over records and collect everything it emitted, in order."""
    state = consumer.initial(run)
    out: Emitted = []
    for record in records:
        state, emitted = consumer.step(state, record)
        out.extend(emitted)
    return out
