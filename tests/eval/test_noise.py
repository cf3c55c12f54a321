"""Seeded typing noise: one typo per content word, the same for the same seed."""
from __future__ import annotations

from llm_mars.eval.noise import noisy


def test_each_content_word_gets_one_typo_and_the_rest_stays() -> None:
    said = "Black Samurai, build a legendary cake on plate 3 then collect 10 cherries from support_north."
    out = noisy(said, seed=1, index=0)
    assert out == noisy(said, seed=1, index=0) and out != noisy(said, seed=2, index=0)
    before, after = said.split(), out.split()
    assert len(before) == len(after)
    for a, b in zip(before, after):
        word = a.strip(",.")
        content = word.isalpha() and len(word) >= 4 and word.lower() not in ("then", "from")
        assert (a != b) == content, (a, b)
        if content:
            assert b[0] == a[0] and abs(len(a) - len(b)) <= 1
    assert "3" in after and "10" in after and "support_north." in after
