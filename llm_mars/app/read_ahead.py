"""A fresh ``llm-mars ask``: the qa model reads the question in a forked child while the log is read.

In a new process, loading the model (onnxruntime, the qa graph, the tokenizer:
~0.3 s) and getting the context (the event models' import, the log's chunks:
~0.6 s) need nothing from each other until the answer, and a thread cannot run
them side by side (the import and the decoding hold the GIL, and onnxruntime
builds its session without releasing it). So the CLI forks before either starts:
the child loads the shipped model, reads the question into a query with it and
sends the query back through a pipe; the parent reads the log meanwhile. The
child runs the ONNX reader the parent would load (``ask.default_answerer``), so
the answer is the same one; where there is no fork (or the process is not fresh:
threads running, onnxruntime already loaded, as in a test run) nothing is
forked and the caller reads the question in-process.
"""
from __future__ import annotations

import os
import pickle
import signal
import sys
import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..qa.questions import Query
    from ..qa.reference import QueryAnswerer

# Modules whose threads or global state a forked child must not inherit half-way (a fresh CLI has none).
_NOT_FRESH = ("onnxruntime", "torch", "transformers")


@dataclass
class ReadAhead:
    """The child reading ``question``; ``answerer()`` waits for it."""

    question: str
    pid: int
    fd: int
    done: bool = False

    def answerer(self) -> QueryAnswerer | None:
        """The qa answerer with the child's reading of the question (None: the child could not load the
        shipped ONNX model; the caller loads what it can in-process)."""
        if self.done:
            raise RuntimeError("the read-ahead was already collected")
        self.done = True
        with os.fdopen(self.fd, "rb") as pipe:
            payload = pipe.read()
        os.waitpid(self.pid, 0)
        try:
            kind, value = pickle.loads(payload)
        except Exception:  # the child died before answering
            return None
        if kind != "query":
            return None
        from ..qa.reference import QueryAnswerer

        adapter_hash, query = value
        return QueryAnswerer("qa", _Read(self.question, query), adapter_hash)

    def close(self) -> None:
        """Stop a child whose answer was never collected."""
        if self.done:
            return
        self.done = True
        os.close(self.fd)
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        os.waitpid(self.pid, 0)


@dataclass(frozen=True)
class _Read:
    """A reader that already read its one question (None: the model could not tell its query)."""

    question: str
    query: Query | None

    def __call__(self, question: str) -> Query:
        from ..qa.questions import QuestionError

        if question != self.question:
            raise ValueError(f"read ahead for {self.question!r}, asked {question!r}")
        if self.query is None:
            raise QuestionError("the qa model could not read the question")
        return self.query


def start(question: str) -> ReadAhead | None:
    """Fork the child that reads ``question`` with the shipped qa model, or None where that is not safe."""
    if not hasattr(os, "fork") or not sys.platform.startswith("linux") or threading.active_count() > 1:
        return None
    if any(m in sys.modules for m in _NOT_FRESH):
        return None
    read_fd, write_fd = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: read the question, send the query, leave without the parent's exit handlers
        os.close(read_fd)
        code = 0
        try:
            payload = pickle.dumps(_read_in_child(question))
            with os.fdopen(write_fd, "wb") as pipe:
                pipe.write(payload)
        except BaseException:
            code = 1
        finally:
            os._exit(code)
    os.close(write_fd)
    return ReadAhead(question, pid, read_fd)


def _read_in_child(question: str) -> tuple[str, Any]:
    """("query", (qa adapter hash, the Query or None)), or ("unavailable", None) without a matching export.

    Only the ONNX reader and the query parser are imported here (not the event models, not ``ask``):
    the child is done before the parent has read the log."""
    from ..llm import default_model_available, default_model_dir
    from ..llm.onnx_qa import shipped_reader
    from ..qa.questions import QuestionError

    found = shipped_reader(default_model_dir()) if default_model_available() else None
    if found is None:
        return ("unavailable", None)
    reader, adapter_hash = found
    try:
        query = reader(question)
    except QuestionError:
        query = None
    return ("query", (adapter_hash, query))
