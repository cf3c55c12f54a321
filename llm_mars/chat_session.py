"""``llm-mars chat``: the operator talks to the team, line by line.

A command (an order) makes the model write new trees and plays a match with them;
its log stays open while the operator asks questions about it, so the
conversation lands in the same log as QuestionAsked / AnswerGiven events.
"""
from __future__ import annotations

from pathlib import Path
from typing import IO

from .log.record import ListSink
from .log.writer import LogWriter
from .msgs.base import Event
from .qa.chat import ChatSession, chat


class _Tee:
    """The match's records in memory (for questions) and in its log (for keeps)."""

    def __init__(self, memory: ListSink, log: LogWriter) -> None:
        self.memory, self.log = memory, log

    def write(self, event: Event, robot: str | None = None) -> None:
        self.memory.write(event, robot)
        self.log.write(event, robot)


class ChatRunner:
    def __init__(self, seed: int = 0, opponents: str = "patrol", team: str = "blue", logs_dir: str = "logs") -> None:
        self.seed, self.opponents, self.team, self.logs_dir = seed, opponents, team, Path(logs_dir)
        self.session = ChatSession(records=[], sink=None, command_handler=self.command)
        self._log: LogWriter | None = None
        self.log_paths: list[Path] = []
        self.matches = 0

    def command(self, text: str) -> str:
        from .commanding import generate_for_match
        from .llm.generate import CommandRefused
        from .match import MatchSpec, run_id_for, run_match

        try:
            trees, kwargs = generate_for_match(text, self.team)
        except CommandRefused as e:
            return f"refused: {e.reason}"
        self.close()
        spec = MatchSpec(seed=self.seed + self.matches, team=self.team, opponents=self.opponents)
        self.matches += 1
        run_id = run_id_for(spec, trees, text)
        path = self.logs_dir / f"{run_id}.mcap"
        self._log = LogWriter(path)
        memory = ListSink()
        sink = _Tee(memory, self._log)
        result = run_match(MatchSpec(**{**spec.__dict__, "run_id": run_id}), trees, sink, **kwargs)
        self.session.records = memory.records
        self.session.sink = sink
        self.session.adapter_hash = kwargs["adapters"][0].hash if kwargs.get("adapters") else ""
        self.log_paths.append(path)
        ours = result.scores[self.team]
        return (f"new trees for {', '.join(trees)}; match {run_id} played: {ours} points "
                f"({result.end_reason} at {result.end_s:.1f} s); log {path}. Ask me about it.")

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None

    def reply(self, line: str) -> str | None:
        replies = chat([line], self.session)
        return replies[0] if replies else None


def run_chat(stdin: IO[str], stdout: IO[str], seed: int = 0, opponents: str = "patrol", team: str = "blue",
             logs_dir: str = "logs") -> int:
    runner = ChatRunner(seed, opponents, team, logs_dir)
    interactive = stdin.isatty()
    try:
        if interactive:
            stdout.write("LLM-MARS chat: give an order or ask a question (Ctrl-D to quit)\n> ")
            stdout.flush()
        for line in stdin:
            reply = runner.reply(line)
            if reply is not None:
                stdout.write(reply + "\n")
            if interactive:
                stdout.write("> ")
            stdout.flush()
    finally:
        runner.close()
    return 0
