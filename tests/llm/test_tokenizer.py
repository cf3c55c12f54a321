from __future__ import annotations

from llm_mars.llm.program import tokenize_words
from llm_mars.llm.tokenizer import build_tokenizer


def _tok():
    corpus = ["black samurai take stack pink 2 and put it on plate 3"] * 3 + [
        "black_samurai : take_layers stack pink 2 ; build_cake plate 3 any"] * 3
    return build_tokenizer(corpus, min_frequency=3)


def test_values_are_the_same_token_in_command_and_program() -> None:
    tok = _tok()
    cmd = tok.convert_ids_to_tokens(tok("Take stack_pink_2, then PLATE 3!", add_special_tokens=False)["input_ids"])
    prog = tok.convert_ids_to_tokens(tok("black_samurai : take_layers stack pink 2", add_special_tokens=False)["input_ids"])
    assert cmd == ["take", "stack", "_", "pink", "_", "2", ",", "<unk>", "plate", "3", "!"]
    assert prog == ["black_samurai", ":", "take_layers", "stack", "pink", "2"]


def test_unknown_words_map_to_unk_and_digits_split() -> None:
    tok = _tok()
    ids = tok("Schwarzer Samurai 15", add_special_tokens=False)["input_ids"]
    assert tok.convert_ids_to_tokens(ids) == ["<unk>", "samurai", "1", "5"]


def test_python_word_split_matches_the_tokenizer() -> None:
    tok = _tok()
    text = "black_samurai, take_layers stack_pink_2 (x3) don't"
    vocab = tok.get_vocab()
    expected = [w if w in vocab else "<unk>" for w in tokenize_words(text)]
    assert tok.convert_ids_to_tokens(tok(text, add_special_tokens=False)["input_ids"]) == expected


def test_every_query_word_is_a_token_whatever_the_corpus() -> None:
    """The qa grammar is followed word by word: a base built from a few samples must still spell every query."""
    from llm_mars.qa.query_text import QUERIES

    tok = build_tokenizer(["Black Samurai, take the brown stack 1."])
    unk = tok.unk_token_id
    for text in QUERIES.values():
        assert unk not in tok.encode(text, add_special_tokens=False), text
