"""``llm-mars chat``: the operator talks to the team, line by line.

A chat match is played in segments. A command (an order) makes the model write new trees:
with no match in progress it starts one, else it continues the one in progress from where
it paused (same world, clock and log). Each segment plays until every tree is done, then
pauses, so the operator can ask questions about it; QuestionAsked / AnswerGiven land in
the same log. "End the match" (or quitting the chat) ends it and closes the log; a command
after a match ended starts a new one, in a new log.
"""
from __future__ import annotations

import sys
import traceback
from pathlib import Path
from typing import IO, Any, Callable

from ..log.writer import LogWriter
from ..record import ListSink, TeeSink
from .runner import MatchRunner, MatchSpec, run_id_for
from ..qa.answering import Answerer
from ..qa.chat import ChatSession, chat, is_quit

# command, team -> (robot -> tree XML, run_match's provenance keywords): commanding.generate_for_match
Generate = Callable[[str, str], tuple[dict[str, str], dict[str, Any]]]
_STOP_WORDS = ("stop", "abort", "now")  # "stop the match", "end it now": no playing out


class ChatRunner:
    """The chat's matches: at most one in progress, played a segment per command."""

    def __init__(self, seed: int = 0, opponents: str = "patrol", team: str = "blue", logs_dir: str = "logs",
                 generate: Generate | None = None, play_out_on_quit: bool = False,
                 answerer: Answerer | None = None, duration_s: float = 100.0,
                 clarify: Callable[[str, str], Any] | None = None) -> None:
        self.seed, self.opponents, self.team, self.logs_dir = seed, opponents, team, Path(logs_dir)
        self.duration_s = duration_s  # the rules' 100 s; shorter for smoke tests
        self.generate = generate  # None: the shipped model (commanding.generate_for_match)
        self.clarify = clarify  # (command, team) -> a Clarification to ask back, or None (llm/clarify.py)
        self._asked: tuple[str, Any] | None = None  # the command waiting for the answer to our question
        self.play_out_on_quit = play_out_on_quit
        self.session = ChatSession(records=[], sink=None, command_handler=self.command, end_handler=self.end,
                                   answerer=answerer)
        self.match: MatchRunner | None = None
        self._log: LogWriter | None = None
        self.log_paths: list[Path] = []
        self.matches = 0  # matches started (each new one takes the next seed)

    @property
    def in_progress(self) -> bool:
        return self.match is not None and not self.match.finished

    # --- the command path -------------------------------------------------------------------------
    def command(self, text: str) -> str:
        if self.clarify is not None:
            asked = self.clarify(text, self.team)
            if asked is not None:
                self._asked = (text, asked)
                return f"one question first: {asked.question} (answer it, or say 'go on' for my best guess)"
        return self._command(text)

    def _command(self, text: str) -> str:
        from ..llm.generate import CommandRefused

        try:
            trees, kwargs = self._generate(text)
        except CommandRefused as e:
            return f"refused: {e.reason}. {self.state()}"
        try:
            if self.in_progress:
                assert self.match is not None
                at_s = self.match.now_s
                self.match.replace_trees(trees, command=text, generation=kwargs.get("generation"))
                how = f"continued match {self.match.run_id} at {at_s:.1f} s"
            else:
                self._start(trees, text, kwargs)
                how = f"started match {self.match.run_id} at 0.0 s"  # type: ignore[union-attr]
        except ValueError as e:  # a tree that does not build: nothing was written or changed
            return f"refused: the trees do not build: {e}. {self.state()}"
        if kwargs.get("adapters"):
            self.session.adapter_hash = kwargs["adapters"][0].hash
        return f"{how} with new trees for {', '.join(trees)}; {self._play()}"

    def end(self, text: str = "end the match") -> str:
        """End the match in progress: play the rest out, or stop it now ("stop the match", "... now")."""
        if not self.in_progress:
            return "no match in progress: nothing to end. " + self.state()
        play_out = not any(w in text.lower().split() for w in _STOP_WORDS)
        return self._finish(play_out)

    def close(self, play_out: bool | None = None) -> str | None:
        """Quitting: the match in progress ends (stopped now, or played out) and its log is closed."""
        reply = None
        if self.in_progress:
            reply = self._finish(self.play_out_on_quit if play_out is None else play_out)
        if self._log is not None:
            self._log.close()
            self._log = None
        return reply

    def reply(self, line: str) -> str | None:
        if self._asked is not None and line.strip():
            from ..llm.clarify import apply_answer

            text, asked = self._asked
            self._asked = None
            return "[command] " + self._command(apply_answer(text, asked, line) or text)
        replies = chat([line], self.session)
        return replies[0] if replies else None

    # --- inside -----------------------------------------------------------------------------------
    def _generate(self, text: str) -> tuple[dict[str, str], dict[str, Any]]:
        if self.generate is not None:
            return self.generate(text, self.team)
        from .commanding import generate_for_match

        return generate_for_match(text, self.team)

    def _start(self, trees: dict[str, str], text: str, kwargs: dict[str, Any]) -> None:
        self.close()  # the last match has ended: its log is complete
        spec = MatchSpec(seed=self.seed + self.matches, team=self.team, opponents=self.opponents,
                         duration_s=self.duration_s)
        run_id = run_id_for(spec, trees, text)
        spec = MatchSpec(**{**spec.__dict__, "run_id": run_id})
        path = self.logs_dir / f"{run_id}.mcap"
        log = LogWriter(path)
        memory = ListSink()
        sink = TeeSink(memory, log)  # in memory for questions, in the log for keeps
        match = MatchRunner(spec, sink)
        try:
            match.start(trees, **kwargs)
        except ValueError:
            log.close()
            path.unlink(missing_ok=True)
            raise
        self.matches += 1
        self.match, self._log = match, log
        self.log_paths.append(path)
        self.session.records, self.session.sink = memory.records, sink

    def _play(self) -> str:
        match = self.match
        assert match is not None
        outcome = match.run_until_done()
        done = ", ".join(f"{robot} {status}" for robot, status in match.status.items())
        log = self.log_paths[-1]
        if outcome == "paused":
            return (f"played to {match.now_s:.1f} s, when the trees were done ({done}); paused, "
                    f"score so far {self._score()}; log {log}. Ask about it, give the next order, or say "
                    f"\"end the match\".")
        result = match.finish()
        return (f"played to {result.end_s:.1f} s: the match is over ({result.end_reason}; {done}), "
                f"final score {self._score()}; log {log}. The next order starts a new match.")

    def _finish(self, play_out: bool) -> str:
        match = self.match
        assert match is not None
        at_s = match.now_s
        result = match.finish(play_out)
        how = f"played the rest out from {at_s:.1f} s ({result.end_reason} at {result.end_s:.1f} s)" if play_out \
            else f"stopped at {at_s:.1f} s"
        return (f"match {result.run_id} ended: {how}, final score "
                f"{self._score()}; log {self.log_paths[-1]}. The next order starts a new match.")

    def _score(self) -> str:
        assert self.match is not None
        scores = self.match.scores()
        theirs = sum(v for team, v in scores.items() if team != self.team)
        return f"{scores[self.team]} points (opponents {theirs})"

    def state(self) -> str:
        """Where the chat's match stands, for a reply."""
        if self.match is None:
            return "No match was started."
        if self.match.finished:
            return f"Match {self.match.run_id} is over: final score {self._score()}."
        return f"Match {self.match.run_id} is as it was: paused at {self.match.now_s:.1f} s, score so far {self._score()}."


def run_chat(stdin: IO[str], stdout: IO[str], seed: int = 0, opponents: str = "patrol", team: str = "blue",
             logs_dir: str = "logs", play_out_on_quit: bool = False, answerer: Answerer | None = None,
             generate: Generate | None = None, clarify: bool = True) -> int:
    """The chat loop. ``clarify``: with the shipped model, ask back about an unknown word or place."""
    def ask_back(text: str, team: str) -> Any:  # the model loads with the first command, not before
        from ..llm.generate import load_default_model

        return load_default_model().clarification(text, team)

    runner = ChatRunner(seed, opponents, team, logs_dir, generate=generate, play_out_on_quit=play_out_on_quit,
                        answerer=answerer, clarify=ask_back if clarify and generate is None else None)
    interactive = stdin.isatty()
    try:
        if interactive:
            stdout.write("LLM-MARS chat: give an order or ask a question; \"end the match\" ends it "
                         "(\"quit\" or Ctrl-D to quit)\n> ")
            stdout.flush()
        for line in stdin:
            if is_quit(line):  # as Ctrl-D: the match in progress ends as quitting says (below)
                break
            try:
                reply = runner.reply(line)
            except Exception as e:  # one line that breaks must not lose the match and its log
                traceback.print_exc(file=sys.stderr)
                reply = f"[error] that line failed ({type(e).__name__}: {e}); {runner.state()}"
            if reply is not None:
                stdout.write(reply + "\n")
            if interactive:
                stdout.write("> ")
            stdout.flush()
    finally:
        last = runner.close()
        if last is not None:
            stdout.write(f"[command] {last}\n")
            stdout.flush()
    return 0
