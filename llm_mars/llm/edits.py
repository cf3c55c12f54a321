"""The one way the command rewrites (normalize, corrections, places, references) replace text and say so, and where
the sentence a match stands in starts."""
from __future__ import annotations

import re
from typing import Callable


def recorded(render: Callable[[re.Match[str]], str | None],
             changes: list[tuple[str, str]]) -> Callable[[re.Match[str]], str]:
    """A ``re.sub`` replacement: ``render`` gives a match's new text (None keeps it), and each change goes to
    ``changes`` as (what was said, what replaces it)."""
    def sub(m: re.Match[str]) -> str:
        out = render(m)
        if out is None:
            return m.group(0)
        changes.append((m.group(0), out))
        return out

    return sub


def sentence_start(text: str, at: int, marks: str = ".;!?") -> int:
    """Where the sentence (or the clause, with more marks) that holds position ``at`` starts."""
    return max(text.rfind(mark, 0, at) for mark in marks) + 1
