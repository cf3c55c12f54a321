"""Deterministic consumers of the event log: pure folds over records.

A consumer turns recorded events into derived events (pose estimates, QA
contexts, grades). It runs live during a match and again offline over any
recorded log, with identical output. It does no I/O, reads no clock and uses no
global RNG: its generator comes from the run's seed
(``np.random.default_rng([seed, STAGE_ID])``).
"""
from __future__ import annotations

import re
from typing import Any, Callable, Iterable, Protocol

from .msgs.base import Event
from .msgs.run import RunStarted
from .record import Record

Emitted = list[tuple[Event, str | None]]  # derived events with the robot for their topic


class Consumer(Protocol):
    """``state = initial(run)``, then ``state, out = step(state, record)`` for every record in log-time order."""

    name: str
    derived_topics: tuple[str, ...]  # topic templates this consumer produces (what --verify compares)

    def initial(self, run: RunStarted) -> Any: ...

    def step(self, state: Any, record: Record) -> tuple[Any, Emitted]: ...


def topic_regex(templates: Iterable[str]) -> re.Pattern[str] | None:
    """One regex for topic templates (``/{robot}/odom``: any robot name); None for no templates."""
    parts = [re.escape(t).replace(re.escape("{robot}"), r"[a-z][a-z0-9_]*") for t in templates]
    return re.compile("^(?:" + "|".join(parts) + ")$") if parts else None


def reads_topic(consumer: Any) -> Callable[[str], bool]:
    """Whether ``consumer.step`` reads a topic: its ``input_topics`` if it declares them, else every topic.

    A consumer that declares them returns its state unchanged and emits nothing for any other topic,
    so those records need not reach it (a replay does not even decode them)."""
    templates = getattr(consumer, "input_topics", None)
    if templates is None:
        return lambda topic: True
    regex = topic_regex(templates)
    return (lambda topic: False) if regex is None else (lambda topic: regex.match(topic) is not None)


def fold(consumer: Consumer, run: RunStarted, records: list[Record] | Any) -> Emitted:
    """Run a consumer over records and collect everything it emitted, in order."""
    state = consumer.initial(run)
    out: Emitted = []
    for record in records:
        state, emitted = consumer.step(state, record)
        out.extend(emitted)
    return out
