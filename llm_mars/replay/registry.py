"""Consumers by name, resolved lazily: a consumer whose module is missing gives a clear error, not an ImportError.

A factory builds the consumer for one log: most need nothing from it, the
execution grader needs the benchmark item the log's command came from.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable, Sequence

from ..consumers import Consumer
from ..msgs.operator import CommandReceived
from ..msgs.run import RunStarted
from ..record import Record


class ConsumerUnavailableError(LookupError, ValueError):  # ValueError: the CLI prints it as one line
    """A consumer whose module or class is not in this checkout (yet), or an unknown name."""


@dataclass(frozen=True)
class ConsumerSpec:
    name: str
    module: str
    attribute: str
    doc: str


# module, class: where each stage's owner puts its consumer.
CONSUMERS: dict[str, ConsumerSpec] = {
    spec.name: spec
    for spec in (
        ConsumerSpec("dead_reckoning", "llm_mars.localization.dead_reckoning", "DeadReckoningConsumer",
                     "odometry-only pose estimate (the baseline localization must beat)"),
        ConsumerSpec("perception", "llm_mars.perception.detect", "PerceptionConsumer",
                     "camera detections: ArUco robots, Hough cakes (/camera/detections)"),
        ConsumerSpec("localization", "llm_mars.localization.consumer", "LocalizationConsumer",
                     "particle filter pose estimates (/{robot}/pose_estimate, .../covariance)"),
        ConsumerSpec("qa_context", "llm_mars.qa.context", "QAContextBuilder",
                     "the facts QA contexts are built from (derives no events)"),
        ConsumerSpec("eval", "llm_mars.eval.execution", "ExecutionGrader",
                     "execution grades of the log's benchmark item (derives no events)"),
    )
}


def _load(spec: ConsumerSpec) -> type:
    try:
        module = importlib.import_module(spec.module)
    except ModuleNotFoundError as e:
        # Only the consumer's own module missing means "unavailable"; a missing dependency inside it is a bug.
        if e.name and (spec.module == e.name or spec.module.startswith(e.name + ".")):
            raise ConsumerUnavailableError(
                f"consumer {spec.name!r} is not available (module {spec.module} is not installed)"
            ) from None
        raise
    cls = getattr(module, spec.attribute, None)
    if cls is None:
        raise ConsumerUnavailableError(
            f"consumer {spec.name!r} is not available: {spec.module} has no {spec.attribute}"
        )
    return cls


def _benchmark_item(name: str, records: Sequence[Record]) -> object:
    from ..eval.bench_format import parse_item

    for record in records:
        if isinstance(record.event, CommandReceived) and record.event.benchmark_item is not None:
            return parse_item(record.event.benchmark_item, path=f"command {record.event.command_id}")
    raise ConsumerUnavailableError(
        f"consumer {name!r} grades a benchmark item, and this log has no CommandReceived with a benchmark_item"
    )


def make_consumer(name: str, run: RunStarted, records: Sequence[Record]) -> Consumer:
    """Build the named consumer for one log (its RunStarted and records)."""
    spec = CONSUMERS.get(name)
    if spec is None:
        raise ConsumerUnavailableError(f"unknown consumer {name!r}; known: {', '.join(sorted(CONSUMERS))}")
    cls = _load(spec)
    factory: Callable[..., Consumer] = cls
    if name == "eval":
        return factory(_benchmark_item(name, records))
    return factory()


def available_consumers() -> dict[str, str | None]:
    """name -> None if it loads, else why not."""
    out: dict[str, str | None] = {}
    for name, spec in CONSUMERS.items():
        try:
            _load(spec)
            out[name] = None
        except ConsumerUnavailableError as e:
            out[name] = str(e)
    return out
