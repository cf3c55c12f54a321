"""The one greedy loop of both backends (TreeGenerator._greedy) over a scripted model step: what it feeds
the model, where it stops, the probabilities it records and the grammar's say."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from llm_mars.llm.generate import CommandRefused, TreeGenerator

EOS = 0


class Scripted(TreeGenerator):
    """A generator whose model step puts the logit 2 on the script's next token and 0 elsewhere."""

    def __init__(self, script: list[int], vocab: int = 6, max_positions: int | None = None) -> None:
        self.script, self.vocab = script, vocab
        self.tok = SimpleNamespace(eos_token_id=EOS)
        self._max_positions = max_positions
        self.word_level = True
        self.fed: list[list[int]] = []

    def _model_step(self):  # type: ignore[no-untyped-def]
        def step(new: list[int]) -> np.ndarray:
            self.fed.append(list(new))
            logits = np.zeros(self.vocab, np.float32)
            logits[self.script[len(self.fed) - 1]] = 2.0
            return logits
        return step

    def _decode_words(self, ids: list[int]) -> list[str]:
        return [str(i) for i in ids]


class Only:
    """A grammar that allows one token at each step, then ends (or, ``ends=False``, allows nothing more)."""

    def __init__(self, tokens: list[int], ends: bool = True) -> None:
        self.tokens, self.done, self.ends = tokens, 0, ends

    def mask(self, logits: np.ndarray) -> np.ndarray:
        out = np.full_like(logits, -np.inf)
        if self.done < len(self.tokens):
            out[self.tokens[self.done]] = logits[self.tokens[self.done]]
        return out

    def accept(self, token: int) -> bool:
        ok = self.done < len(self.tokens) and token == self.tokens[self.done]
        self.done += ok
        return ok

    def is_terminated(self) -> bool:
        return self.ends and self.done == len(self.tokens)


def test_the_loop_feeds_the_prompt_then_each_token_and_stops_at_the_end_token() -> None:
    gen = Scripted([3, 4, EOS, 5])
    assert gen._greedy([1, 2], max_new=10, ebnf=None) == [3, 4]
    assert gen.fed == [[1, 2], [3], [4]]
    p = math.exp(2.0) / (math.exp(2.0) + 5.0)  # the chosen token's softmax among six
    assert gen.last_probs == pytest.approx([p, p, p])


def test_the_loop_stops_after_max_new_tokens_and_within_the_models_positions() -> None:
    assert Scripted([3, 4, 5, 1])._greedy([1], max_new=2, ebnf=None) == [3, 4]
    assert Scripted([3, 4, 5, 1], max_positions=3)._greedy([1], max_new=10, ebnf=None) == [3, 4]
    with pytest.raises(CommandRefused, match="the prompt is 3 tokens long; the model takes at most 3"):
        Scripted([3], max_positions=3)._greedy([1, 2, 3], max_new=10, ebnf=None)


def test_the_grammar_masks_the_model_and_ends_the_decoding() -> None:
    gen = Scripted([3, 3, 3, 3])
    gen._constraint = lambda ebnf: Only([5, 4])  # type: ignore[method-assign]
    assert gen._greedy([1], max_new=10, ebnf="root ::= ...") == [5, 4]  # the grammar's, not the model's
    assert gen.fed == [[1], [5]]  # terminated after the second: no model step for a third
    assert gen.last_probs == [1.0, 1.0]  # one token allowed: a certain choice


def test_a_grammar_that_allows_nothing_names_the_words_so_far() -> None:
    gen = Scripted([3, 3])
    gen._constraint = lambda ebnf: Only([3], ends=False)  # type: ignore[method-assign]
    with pytest.raises(RuntimeError, match=r"allows no token of this vocabulary after \['3'\]"):
        gen._greedy([1], max_new=10, ebnf="root ::= ...")


def test_both_backends_share_the_loop() -> None:
    pytest.importorskip("onnxruntime")
    from llm_mars.llm.onnx_bt import OnnxTreeGenerator

    assert OnnxTreeGenerator._greedy is TreeGenerator._greedy
    assert OnnxTreeGenerator._model_step is not TreeGenerator._model_step
