"""Word-level tokenizer: a value is the same token in the command and the program.

Lower-cased; words, single digits and punctuation are tokens; underscores split
("stack_pink_2" -> stack _ pink _ 2) except in program keywords, which stay one
token. Words seen fewer than ``min_frequency`` times in the corpus map to
<unk>, so training already shows the model unknown words (typos, foreign words).
Saved as a PreTrainedTokenizerFast folder.
"""
from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Iterable

from tokenizers import AddedToken, Regex, Tokenizer, models, normalizers, pre_tokenizers
from transformers import PreTrainedTokenizerFast

from .program import PROGRAM_KEYWORDS, tokenize_words

SPECIAL_TOKENS: tuple[str, ...] = ("<pad>", "<unk>", "<bos>", "<eos>", "<team>", "<cmd>", "<out>", "<ctx>", "<q>",
                                   "<ans>")
PRE_TOKEN_PATTERN = r"[^\W\d_]+|\d|[^\w\s]|_"
# Always in the vocabulary, whatever the corpus: digits and the program's words (and the queries', below).
BASE_WORDS: tuple[str, ...] = tuple("0123456789") + tuple("()|:;,.!?'-#_+") + (
    "stack", "plate", "opponent", "support", "waypoint", "basket", "home", "center", "brown", "yellow", "pink",
    "blue", "green", "south", "north", "legendary", "any", "retry", "fallback", "green", "blue",
)


def query_words() -> tuple[str, ...]:
    """Every word of the qa queries (``qa.query_text.QUERIES``): the qa grammar can only be followed word
    by word if all of them are tokens, whatever a (small) corpus happened to contain."""
    from ..qa.query_text import QUERIES

    return tuple(dict.fromkeys(w for text in sorted(QUERIES.values()) for w in tokenize_words(text)))


def build_tokenizer(corpus: Iterable[str], min_frequency: int = 3) -> PreTrainedTokenizerFast:
    counts: Counter[str] = Counter()
    for text in corpus:
        counts.update(tokenize_words(text))
    vocab: dict[str, int] = {}
    for tok in SPECIAL_TOKENS + PROGRAM_KEYWORDS + BASE_WORDS + query_words():
        vocab.setdefault(tok, len(vocab))
    for word, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])):
        if n >= min_frequency and word not in vocab:
            vocab[word] = len(vocab)
    tok = Tokenizer(models.WordLevel(vocab=vocab, unk_token="<unk>"))
    tok.normalizer = normalizers.Sequence([normalizers.NFKC(), normalizers.Lowercase()])
    tok.pre_tokenizer = pre_tokenizers.Sequence([
        pre_tokenizers.WhitespaceSplit(),
        pre_tokenizers.Split(Regex(PRE_TOKEN_PATTERN), behavior="isolated"),
    ])
    # Program keywords ("take_layers", "black_samurai") are single tokens, also when typed in a command.
    tok.add_tokens([AddedToken(k, single_word=True, normalized=True) for k in PROGRAM_KEYWORDS])
    tok.add_special_tokens([AddedToken(s, special=True) for s in SPECIAL_TOKENS])
    fast = PreTrainedTokenizerFast(tokenizer_object=tok, unk_token="<unk>", pad_token="<pad>", bos_token="<bos>",
                                   eos_token="<eos>")
    return fast


def save_tokenizer(tok: PreTrainedTokenizerFast, path: str | Path) -> None:
    tok.save_pretrained(str(path))


def load_tokenizer(path: str | Path) -> PreTrainedTokenizerFast:
    return PreTrainedTokenizerFast.from_pretrained(str(path))
