"""Consumer replay: re-run deterministic consumers over a recorded log, and check them against it.

The consumers see the log in log-time order, exactly as they would live: first
``initial(run)``, then ``step`` for every record. Records on the topics the
replayed consumers derive are *not* fed to them (those are what is being
re-derived); what a consumer emits is fed to the consumers after it in the
list, so list them in pipeline order. ``start_s``/``end_s`` select a window of
derived output: records before ``start_s`` are still folded (a fold cannot
start in the middle), records from ``end_s`` on are not read.

A consumer may declare ``input_topics`` (topic templates it reads); when every
replayed consumer does, only those topics are decoded, which is most of the
cost of a replay. Without it, every record is decoded and fed.

Neither changes what is derived: perception can work ahead in worker processes
(``replay.ahead``), and localization replayed alone folds each robot in a forked
process (``replay.split``); tests check both against the fold in line.

``verify=True`` compares, topic by topic, every derived event with the
recorded one at the same position, and reports the earliest divergence in
simulation time: a differing field, a missing event or an extra one.
"""
from __future__ import annotations

import gc
import hashlib
import os
import time
from collections import Counter, defaultdict
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

from ..consumers import topic_regex
from ..match.live import LiveConsumers
from ..log.codec import DecodeError, decode, encode
from ..log.errors import CorruptLogError
from ..log.gaps import LogGap
from ..log.reader import LogReader
from ..log.writer import LogWriter
from ..msgs.base import NS_PER_S, Event
from ..msgs.operator import CommandReceived
from ..msgs.run import RunStarted
from ..record import Record, make_record
from .ahead import MIN_RECORDS as AHEAD_MIN_RECORDS, AheadConsumer, runs_ahead
from .diff import first_difference, format_pair
from .registry import make_consumer
from .split import MIN_RECORDS as SPLIT_MIN_RECORDS, can_fork, parts_of, run_forked


class ReplayError(ValueError):
    """A log that cannot be replayed (no RunStarted, a bad window); the message says which and why."""


@dataclass(frozen=True)
class Divergence:
    topic: str
    t_ns: int
    index: int  # position of the event among the topic's events in the window
    kind: str  # "content", "missing" (recorded, not derived) or "extra" (derived, not recorded)
    field: str | None = None
    recorded: Any = None
    derived: Any = None
    recorded_count: int = 0
    derived_count: int = 0

    def message(self) -> str:
        where = f"{self.topic} at {self.t_ns / NS_PER_S:.3f} s (event #{self.index})"
        if self.kind == "content":
            a, b = format_pair(self.recorded, self.derived)
            return f"{where}: {self.field} {a} != {b} (recorded != replayed)"
        if self.kind == "missing":
            return (f"{where}: the log has this event and the replay did not derive it "
                    f"(recorded {self.recorded_count}, replayed {self.derived_count} on this topic)")
        return (f"{where}: the replay derived an event the log does not have "
                f"(recorded {self.recorded_count}, replayed {self.derived_count} on this topic)")


@dataclass
class ReplayResult:
    log_path: str
    consumers: tuple[str, ...]
    out_path: str | None
    records_in: int  # records fed to the consumers
    derived_counts: dict[str, int]  # topic -> events derived in the window
    derived_hashes: dict[str, str]  # topic -> sha256 over the derived events (golden corpus)
    sim_span_s: float  # simulation time covered by the records read
    wall_s: float  # replay time (reading included); for the real-time factor only, never logged
    verified: bool = False
    recorded_counts: dict[str, int] = field(default_factory=dict)  # topic -> recorded events (verify)
    divergence: Divergence | None = None
    outcomes: dict[str, Any] = field(default_factory=dict)  # consumer -> result(state), for those that have one
    records_in_by_topic: dict[str, int] = field(default_factory=dict)
    # A cut log (recovered): the time after which some topic's messages are missing, where the replay ended.
    cut_at_ns: int | None = None
    gaps: tuple[LogGap, ...] = ()  # stretches the log lacks (damaged chunks `log recover` skipped)

    @property
    def gap_explains(self) -> bool | None:
        """Whether the log's gaps explain the divergence: one starts at or before it (the replay had no
        input there, or the log has no record of what it derived). None: no divergence, or no gap."""
        if self.divergence is None or not self.gaps:
            return None
        return any(g.start_ns <= self.divergence.t_ns for g in self.gaps)

    def gap_line(self) -> str:
        spans = ", ".join(f"{g.span()} ({g.messages if g.messages is not None else 'unknown'} messages on "
                          f"{len(g.topics)} topics)" for g in self.gaps)
        assert self.divergence is not None
        at = f"{self.divergence.t_ns / NS_PER_S:.3f} s"
        if self.gap_explains:
            return (f"the log has gaps, lost with damaged chunks: {spans}; the divergence at {at} is in or after "
                    "one, which explains it: the replay had none of the gap's inputs, and the log none of what "
                    "was derived in it")
        return (f"the log has gaps, lost with damaged chunks: {spans}; all after the divergence at {at}, so they "
                "do not explain it")

    @property
    def ok(self) -> bool | None:
        """True: the replay matches the log; False: it diverges; None: not verified."""
        return None if not self.verified else self.divergence is None

    @property
    def realtime_factor(self) -> float:
        return self.sim_span_s / self.wall_s if self.wall_s > 0 else float("inf")

    def summary(self) -> str:
        derived = sum(self.derived_counts.values())
        head = (f"replayed {', '.join(self.consumers)} over {self.log_path}: {self.records_in} records in, "
                f"{derived} derived, {self.sim_span_s:.1f} s of match in {self.wall_s:.2f} s "
                f"({self.realtime_factor:.0f}x real time)")
        if self.cut_at_ns is not None:
            ended = "the replay and its check ended" if self.verified else "the replay ended"
            head += (f"\nthe log was cut (a crash, or a partial copy): every topic is complete up to "
                     f"{self.cut_at_ns / NS_PER_S:.3f} s, where {ended}")
        if not self.verified:
            return head
        if self.divergence is None:
            return head + f"\nverify: ok ({derived} events on {len(self.derived_counts)} topics match the log)"
        diverges = head + "\nverify: DIVERGES: " + self.divergence.message()
        return diverges + "\n" + self.gap_line() if self.gaps else diverges

    def count_lines(self) -> list[str]:
        """'topic: recorded N, replayed M' per derived topic (verify)."""
        topics = sorted(set(self.recorded_counts) | set(self.derived_counts))
        return [f"{t}: recorded {self.recorded_counts.get(t, 0)}, replayed {self.derived_counts.get(t, 0)}"
                for t in topics]

    def to_json(self) -> dict[str, Any]:
        d = self.divergence
        return {
            "log_path": self.log_path, "consumers": list(self.consumers), "out_path": self.out_path,
            "records_in": self.records_in, "records_in_by_topic": self.records_in_by_topic,
            "derived_counts": self.derived_counts, "derived_hashes": self.derived_hashes,
            "sim_span_s": self.sim_span_s, "wall_s": self.wall_s,
            "realtime_factor": self.realtime_factor, "verified": self.verified, "ok": self.ok,
            "recorded_counts": self.recorded_counts,
            "cut_at_s": None if self.cut_at_ns is None else self.cut_at_ns / NS_PER_S,
            "gaps": [g.model_dump() for g in self.gaps], "gap_explains": self.gap_explains,
            "divergence": None if d is None else {**d.__dict__, "message": d.message()},
        }


def _event_hash(topic: str, event: Event, stamp_ns: int) -> bytes:
    return b"%s\0%d\0%s\n" % (topic.encode(), stamp_ns, encode(event))


def _first_divergence(recorded: dict[str, list[Record]], derived: dict[str, list[Record]]) -> Divergence | None:
    found: list[Divergence] = []
    for topic in sorted(set(recorded) | set(derived)):
        rec, der = recorded.get(topic, []), derived.get(topic, [])
        counts = {"recorded_count": len(rec), "derived_count": len(der)}
        for i in range(max(len(rec), len(der))):
            if i >= len(der):
                found.append(Divergence(topic, rec[i].log_time_ns, i, "missing", **counts))
                break
            if i >= len(rec):
                found.append(Divergence(topic, der[i].log_time_ns, i, "extra", **counts))
                break
            a, b = rec[i], der[i]
            if a.log_time_ns == b.log_time_ns and encode(a.event) == encode(b.event):
                continue
            diff = first_difference({"log_time_ns": a.log_time_ns, **a.event.model_dump(mode="json")},
                                    {"log_time_ns": b.log_time_ns, **b.event.model_dump(mode="json")})
            path, va, vb = diff if diff is not None else ("<encoding>", encode(a.event), encode(b.event))
            found.append(Divergence(topic, min(a.log_time_ns, b.log_time_ns), i, "content", path, va, vb, **counts))
            break
    return min(found, key=lambda d: (d.t_ns, d.topic)) if found else None


@contextmanager
def _collector_paused():
    """No cyclic garbage collection during a replay.

    A replay holds tens of thousands of decoded records, and each collection of the oldest
    generation walks all of them: that was half of a qa_context replay. Records and the
    consumers' states form no reference cycles, so nothing is left for the collector to free."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def replay_consumers(
    log_path: str | os.PathLike[str],
    consumer_names: Sequence[str],
    start_s: float | None = None,
    end_s: float | None = None,
    topics: Iterable[str] | None = None,
    out_path: str | os.PathLike[str] | None = None,
    *,
    verify: bool = False,
    workers: int | None = None,
) -> ReplayResult:
    """Re-run the named consumers (registry.CONSUMERS) over a log; optionally write and verify their output.

    ``topics`` limits the recorded topics fed to the consumers (RunStarted is always fed); ``out_path``
    gets RunStarted and the derived events of the window. ``workers``: processes the replay may use
    (default: one per core; 1: none, all in this process): a stateless consumer (perception) works
    ahead in that many (``ahead``); a lone consumer made of per-robot parts (localization) folds each
    part in a forked child (``split``).
    """
    started = time.perf_counter()
    with _collector_paused():
        result = _replay(log_path, consumer_names, start_s, end_s, topics, out_path, verify, workers)
    result.wall_s = time.perf_counter() - started
    return result


def _replay(
    log_path: str | os.PathLike[str],
    consumer_names: Sequence[str],
    start_s: float | None,
    end_s: float | None,
    topics: Iterable[str] | None,
    out_path: str | os.PathLike[str] | None,
    verify: bool,
    workers: int | None,
) -> ReplayResult:
    if not consumer_names:
        raise ReplayError("no consumer named: give at least one (e.g. localization)")
    if start_s is not None and end_s is not None and end_s <= start_s:
        raise ReplayError(f"empty window: end_s {end_s} <= start_s {start_s}")
    start_ns = None if start_s is None else int(round(start_s * NS_PER_S))
    end_ns = None if end_s is None else int(round(end_s * NS_PER_S))
    reader = LogReader(log_path)
    # A cut log keeps, per chunk group, what was closed before the cut: past the earliest group's end some
    # topics go on and others do not (detections without their frames), so the replay ends there.
    cut_at_ns = reader.complete_until_ns()
    if cut_at_ns is not None and (end_ns is None or end_ns > cut_at_ns + 1):
        if start_ns is not None and start_ns > cut_at_ns:
            raise ReplayError(f"{log_path}: the log was cut; every topic is complete up to "
                              f"{cut_at_ns / NS_PER_S:.3f} s only, before the window's start ({start_s} s)")
        end_ns = cut_at_ns + 1
    else:
        cut_at_ns = None
    run = reader.run()
    if run is None:
        raise ReplayError(f"{log_path}: the log has no RunStarted (/run/started); consumers start from it")
    # The eval grader reads its benchmark item from the log's commands before the fold starts.
    commands = reader.records(topics=[CommandReceived.TOPIC])
    consumers: list[Any] = [make_consumer(name, run, commands) for name in consumer_names]
    # Stateless consumers (perception) work ahead in other processes; started now, their imports
    # overlap the reading of the log.
    ahead = _ahead(consumer_names, consumers, reader, workers)
    for i, a in ahead.items():
        a.start(run, commands)
        consumers[i] = a
    parts = [] if ahead or out_path is not None else _parts_to_split(consumers, reader, workers)
    try:
        if parts:
            result = _replay_split(log_path, run, consumer_names[0], consumers[0], parts, start_ns, end_ns,
                                   topics, verify)
        else:
            result = _replay_fold(log_path, reader, run, consumer_names, consumers, ahead, start_ns, end_ns,
                                  topics, out_path, verify)
        result.cut_at_ns = cut_at_ns
        result.gaps = reader.gaps()
        return result
    finally:
        for a in ahead.values():
            a.close()


def _input_count(reader: LogReader, consumer: Any) -> int:
    """How many records of the log are on the consumer's input topics (the summary's message counts)."""
    summary = reader.summary
    if summary is None or summary.statistics is None:
        return 0
    counts = summary.statistics.channel_message_counts
    is_input = topic_regex(consumer.input_topics).match
    return sum(counts.get(cid, 0) for cid, ch in summary.channels.items() if is_input(ch.topic))


def _parts_to_split(consumers: list[Any], reader: LogReader, workers: int | None) -> list[Any]:
    """A lone consumer's parts, to replay side by side in forked children (``replay.split``): when more
    than one process may be used and this one can fork, the consumer has parts and no ``result`` (a
    part's state stays in its child), and the log has enough records for it. An output log is
    written in line (its same-time events keep the fold's order)."""
    n = workers if workers is not None else (os.cpu_count() or 1)
    if n < 2 or len(consumers) != 1 or not can_fork() or callable(getattr(consumers[0], "result", None)):
        return []
    parts = parts_of(consumers[0])
    if not parts or _input_count(reader, consumers[0]) < SPLIT_MIN_RECORDS:
        return []
    return parts


def _replay_split(
    log_path: str | os.PathLike[str], run: RunStarted, name: str, consumer: Any, parts: list[Any],
    start_ns: int | None, end_ns: int | None, topics: Iterable[str] | None, verify: bool,
) -> ReplayResult:
    """``_replay_fold`` of each part in a forked child, merged: every derived topic is one part's."""
    warm_up = getattr(consumer, "warm_up", None)
    if callable(warm_up):
        warm_up()  # loaded here once, not in every child
    results: list[ReplayResult] = run_forked([
        lambda part=part: _replay_fold(log_path, LogReader(log_path), run, [name], [part], {}, start_ns, end_ns,
                                       topics, None, verify)
        for part in parts
    ])

    def union(field_name: str) -> dict[str, Any]:
        return dict(sorted({k: v for r in results for k, v in getattr(r, field_name).items()}.items()))

    by_topic = union("records_in_by_topic")  # a topic several parts read counts once
    merged = ReplayResult(
        log_path=str(log_path), consumers=(name,), out_path=None, records_in=sum(by_topic.values()),
        records_in_by_topic=by_topic, derived_counts=union("derived_counts"), derived_hashes=union("derived_hashes"),
        recorded_counts=union("recorded_counts"), sim_span_s=results[0].sim_span_s, wall_s=0.0,
    )
    if verify:
        merged.verified = True
        found = [r.divergence for r in results if r.divergence is not None]
        merged.divergence = min(found, key=lambda d: (d.t_ns, d.topic)) if found else None
    return merged


def _ahead(names: Sequence[str], consumers: list[Any], reader: LogReader,
           workers: int | None) -> dict[int, AheadConsumer]:
    """The consumers to run ahead in worker processes: stateless ones with enough input records (the
    summary's message counts say) when more than one process may be used, other consumers fold
    meanwhile, and none of them derives what they read. (Alone, perception in line already keeps
    every core busy with OpenCV's threads: workers only add their start.)"""
    n = workers if workers is not None else (os.cpu_count() or 1)
    if n < 2 or len(consumers) < 2:
        return {}
    out: dict[int, AheadConsumer] = {}
    for i, (name, consumer) in enumerate(zip(names, consumers)):
        if not runs_ahead(consumer):
            continue
        others = {t for j, c in enumerate(consumers) if j != i for t in c.derived_topics}
        if others & set(consumer.input_topics):
            continue
        if _input_count(reader, consumer) >= AHEAD_MIN_RECORDS:
            is_input = topic_regex(consumer.input_topics).match
            out[i] = AheadConsumer(name, consumer, lambda topic, m=is_input: m(topic) is not None, n)
    return out


class _DerivedCollector:
    """Where the consumers' derived events go: the window's are kept, hashed and counted.

    A module-level class, not one defined in the replay's function: a class is always in a
    reference cycle, and one whose methods closed over the derived records kept all of them
    alive after the replay until the cyclic collector walked them (a tenth of a replay)."""

    def __init__(self, start_ns: int | None, end_ns: int | None) -> None:
        self.start_ns, self.end_ns = start_ns, end_ns
        self.derived: dict[str, list[Record]] = defaultdict(list)
        self.hashes: dict[str, Any] = {}
        self.out: list[Record] = []

    def write(self, event: Event, robot: str | None = None) -> None:
        self.write_record(make_record(event, robot))

    def write_record(self, rec: Record) -> None:
        """``write`` of an event whose record the caller already made (``LiveConsumers``)."""
        t = rec.log_time_ns
        if (self.start_ns is None or t >= self.start_ns) and (self.end_ns is None or t < self.end_ns):
            self.derived[rec.topic].append(rec)
            h = self.hashes.get(rec.topic)
            if h is None:
                h = self.hashes[rec.topic] = hashlib.sha256()
            h.update(_event_hash(rec.topic, rec.event, t))  # a record's log time is its event's stamp
            self.out.append(rec)


def _replay_fold(
    log_path: str | os.PathLike[str],
    reader: LogReader,
    run: RunStarted,
    consumer_names: Sequence[str],
    consumers: list[Any],
    ahead: dict[int, AheadConsumer],
    start_ns: int | None,
    end_ns: int | None,
    topics: Iterable[str] | None,
    out_path: str | os.PathLike[str] | None,
    verify: bool,
) -> ReplayResult:
    derived_re = topic_regex(t for c in consumers for t in c.derived_topics)
    declared = [getattr(c, "input_topics", None) for c in consumers]
    input_re = None if any(d is None for d in declared) else topic_regex(t for d in declared for t in d)
    wanted = None if topics is None else set(topics)

    def is_derived(topic: str) -> bool:
        return derived_re is not None and derived_re.match(topic) is not None

    def is_input(topic: str) -> bool:
        if topic == RunStarted.TOPIC:
            return True
        if is_derived(topic) or (wanted is not None and topic not in wanted):
            return False
        return input_re is None or input_re.match(topic) is not None

    records, span = _read(reader, lambda t: is_input(t) or (verify and is_derived(t)), end_ns)
    input_topics = {t for t in {r.topic for r in records} if is_input(t)}
    inputs = [r for r in records if r.topic in input_topics]
    for a in ahead.values():
        a.submit([r for r in inputs if a.is_input(r.topic)])
    collected = _DerivedCollector(start_ns, end_ns)
    derived, hashes, out = collected.derived, collected.hashes, collected.out
    # The same mechanism as a live match (llm_mars.match.live): derived events go on to every consumer, and
    # one stamped in the future (camera detections) waits until the stream reaches its time.
    live = LiveConsumers(collected, run, consumers)
    for record in inputs:
        live.feed(record)
    live.flush()
    states = live.states
    outcomes: dict[str, Any] = {}
    for name, consumer, state in zip(consumer_names, consumers, states):
        result_fn = getattr(consumer, "result", None)
        if callable(result_fn):
            outcomes[name] = result_fn(state)
    if out_path is not None:
        _write(out_path, run, out)
    result = ReplayResult(
        log_path=str(log_path), consumers=tuple(consumer_names), out_path=None if out_path is None else str(out_path),
        records_in=len(inputs), records_in_by_topic=dict(sorted(Counter(r.topic for r in inputs).items())),
        derived_counts={t: len(v) for t, v in sorted(derived.items())},
        derived_hashes={t: h.hexdigest() for t, h in sorted(hashes.items())}, sim_span_s=span, wall_s=0.0,
    )
    if verify:
        recorded: dict[str, list[Record]] = defaultdict(list)
        for r in records:
            if is_derived(r.topic) and (start_ns is None or r.log_time_ns >= start_ns):  # end_ns: not read
                recorded[r.topic].append(r)
        result.verified = True
        result.recorded_counts = {t: len(v) for t, v in sorted(recorded.items())}
        result.divergence = _first_divergence(recorded, derived)
    result.outcomes = outcomes
    return result


def _read(reader: LogReader, keep: Callable[[str], bool], end_ns: int | None) -> tuple[list[Record], float]:
    """Decode the records on the kept topics before end_ns, in log-time order; and the span of the log read.

    The undecoded bulk read (log.bulk) costs a tenth of mcap's reader; decoding stays with the codec.
    Only the kept topics are walked, through each chunk's message index (a consumer reads a few of them).
    """
    summary = reader.summary
    wanted = None if summary is None else {c.topic for c in summary.channels.values() if keep(c.topic)}
    batch = reader.in_order(wanted)
    out: list[Record] = []
    first = last = None
    if summary is not None and summary.statistics is not None and summary.statistics.message_count:
        first, last = summary.statistics.message_start_time, summary.statistics.message_end_time
        if end_ns is not None:
            last = min(last, end_ns - 1)
    keep_topic: dict[str, bool] = {}
    for topic, t, data in zip(batch.topics, batch.log_times_ns, batch.data):
        if end_ns is not None and t >= end_ns:
            continue
        first = t if first is None or t < first else first
        last = t if last is None or t > last else last
        k = keep_topic.get(topic)
        if k is None:
            k = keep_topic[topic] = keep(topic)
        if k:
            try:
                out.append(Record(topic, t, decode(topic, data)))
            except DecodeError as e:
                raise CorruptLogError(str(reader.path), f"message at t={t} ns: {e}") from None
    return out, 0.0 if first is None or last is None else (last - first) / NS_PER_S


def _write(out_path: str | os.PathLike[str], run: RunStarted, derived: list[Record]) -> None:
    path = Path(out_path)
    with LogWriter(path) as log:
        log.write(run)
        for rec in sorted(derived, key=lambda r: r.log_time_ns):  # stable: same-time events keep their order
            log.write(rec.event, rec.robot)
