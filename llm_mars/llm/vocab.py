"""Growing the word-level vocabulary of a base model without changing what it computes.

The shipped tokenizer is word-level (tokenizer.py): every word it was built from is one
token, any other word is ``<unk>``. It was built from the first datasets, and the question
wordings added since (the paraphrase engine, families T and U) use hundreds of words it
does not know: in 26k training questions 14.6k words were ``<unk>`` ("total", "much",
"coordinates", "behavior", ...), so the qa adapter could not tell "total points" from
"points" or "bumped" from "grabbed".

``extend_vocabulary`` appends words to the tokenizer and rows to the embedding (and the
tied output) matrix, each new row a copy of ``<unk>``'s. A text tokenizes to new ids
exactly where it had ``<unk>`` before, and each new id starts with ``<unk>``'s vector, so
the extended base computes what the old one did, for every adapter on it (the bt adapter's
programs are unchanged: a test checks it). An adapter then learns the new rows
(``AdapterTrainConfig.new_token_rows``: peft's trainable tokens, only those rows).
"""
from __future__ import annotations

import json
import shutil
from collections import Counter
from pathlib import Path

import numpy as np

from .hashing import folder_hash
from .program import tokenize_words

UNK = "<unk>"
_EMBEDDINGS = ("model.embed_tokens.weight", "lm_head.weight")


def vocabulary(base_dir: str | Path) -> dict[str, int]:
    return dict(json.loads((Path(base_dir) / "tokenizer.json").read_text())["model"]["vocab"])


def unknown_words(texts: list[str], vocab: dict[str, int], min_count: int = 3) -> list[str]:
    """Words of the texts the vocabulary lacks, seen at least ``min_count`` times: most frequent first."""
    counts = Counter(w for t in texts for w in tokenize_words(t) if w not in vocab and w.isalpha())
    return [w for w, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])) if n >= min_count]


def extend_vocabulary(base_dir: str | Path, out_dir: str | Path, words: list[str]) -> dict[str, object]:
    """A copy of the base folder whose tokenizer and embeddings also hold ``words`` (appended, in order)."""
    from safetensors.numpy import load_file, save_file

    src, out = Path(base_dir), Path(out_dir)
    tok = json.loads((src / "tokenizer.json").read_text())
    vocab: dict[str, int] = tok["model"]["vocab"]
    new = [w for w in dict.fromkeys(words) if w not in vocab]
    if not new:
        raise ValueError("extend_vocabulary: every word is already in the vocabulary")
    old_size = len(vocab)
    if sorted(vocab.values()) != list(range(old_size)):
        raise ValueError(f"{src / 'tokenizer.json'}: token ids are not 0..{old_size - 1}")
    out.mkdir(parents=True, exist_ok=True)
    for f in src.iterdir():
        if f.is_file() and f.name not in ("tokenizer.json", "config.json", "model.safetensors", "train_info.json"):
            shutil.copy2(f, out / f.name)
    for i, w in enumerate(new):
        vocab[w] = old_size + i
    (out / "tokenizer.json").write_text(json.dumps(tok, ensure_ascii=False))
    weights = load_file(str(src / "model.safetensors"))
    unk = vocab[UNK]
    for name in _EMBEDDINGS:
        if name in weights:
            w = weights[name]
            if w.shape[0] != old_size:
                raise ValueError(f"{name} has {w.shape[0]} rows; the tokenizer has {old_size} tokens")
            weights[name] = np.concatenate([w, np.repeat(w[unk:unk + 1], len(new), axis=0)])
    save_file(weights, str(out / "model.safetensors"), metadata={"format": "pt"})
    config = json.loads((src / "config.json").read_text())
    config["vocab_size"] = old_size + len(new)
    (out / "config.json").write_text(json.dumps(config, indent=2) + "\n")
    parent = json.loads((src / "train_info.json").read_text()) if (src / "train_info.json").exists() else {}
    info = {**{k: v for k, v in parent.items() if k not in ("hash", "parent", "measured")},
            "kind": "base", "vocab_size": old_size + len(new),
            "vocabulary_extension": {"parent_hash": folder_hash(src), "old_size": old_size, "added": new,
                                     "new_rows": "copies of <unk>'s"},
            "hash": folder_hash(out)}
    (out / "train_info.json").write_text(json.dumps(info, indent=2) + "\n")
    return info


def new_rows(base_dir: str | Path) -> list[int]:
    """The token ids a vocabulary extension added to this base (none for a base built whole)."""
    p = Path(base_dir) / "train_info.json"
    ext = json.loads(p.read_text()).get("vocabulary_extension") if p.exists() else None
    if not ext:
        return []
    return list(range(int(ext["old_size"]), int(ext["old_size"]) + len(ext["added"])))
