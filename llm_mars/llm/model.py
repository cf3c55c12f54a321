"""The small causal LM (a Llama) and the prompt layout it is trained on.

Prompts: ``<bos> <team> blue <cmd> ...command... <out>`` then the program and
``<eos>``; QA: ``<bos> <q> ...question... <ans>`` then the query the question
asks (qa/query_text.py: "count cherries collected") and ``<eos>``; the answer is
that query's truth over the context, so the context is not part of the prompt.
Loss is on what follows <out> / <ans> only.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # transformers (and torch) load only to build a model: the prompt builders need neither
    from transformers import LlamaForCausalLM, PreTrainedTokenizerFast

from .hashing import folder_hash  # noqa: F401  (re-exported: callers import it from here)

IGNORE_INDEX = -100


@dataclass(frozen=True)
class ModelConfig:
    hidden_size: int = 192
    num_layers: int = 4
    num_heads: int = 4
    intermediate_size: int = 512
    max_positions: int = 512  # longest prompt + output: commands of 6 tasks are ~160 tokens
    rope_theta: float = 10000.0


def build_model(cfg: ModelConfig, tok: PreTrainedTokenizerFast) -> LlamaForCausalLM:
    from transformers import LlamaConfig, LlamaForCausalLM

    conf = LlamaConfig(
        vocab_size=len(tok), hidden_size=cfg.hidden_size, intermediate_size=cfg.intermediate_size,
        num_hidden_layers=cfg.num_layers, num_attention_heads=cfg.num_heads, num_key_value_heads=cfg.num_heads,
        max_position_embeddings=cfg.max_positions, rope_theta=cfg.rope_theta, tie_word_embeddings=True,
        pad_token_id=tok.pad_token_id, bos_token_id=tok.bos_token_id, eos_token_id=tok.eos_token_id,
        attention_dropout=0.0,
    )
    return LlamaForCausalLM(conf)


def is_word_level(tok: PreTrainedTokenizerFast) -> bool:
    """Our own tokenizer (prompt markers are tokens) rather than a generic model's."""
    return "<out>" in tok.get_vocab()


def bt_prompt_ids(tok: PreTrainedTokenizerFast, command: str, team: str) -> list[int]:
    if not is_word_level(tok):
        # A generic Hugging Face model: a plain-text prompt; the program follows after a space.
        return list(tok(f"Team: {team}\nCommand: {command}\nProgram:")["input_ids"])
    ids = [tok.bos_token_id, tok.convert_tokens_to_ids("<team>")]
    ids += tok(team, add_special_tokens=False)["input_ids"]
    ids.append(tok.convert_tokens_to_ids("<cmd>"))
    ids += tok(command, add_special_tokens=False)["input_ids"]
    ids.append(tok.convert_tokens_to_ids("<out>"))
    return ids


def qa_prompt_ids(tok: PreTrainedTokenizerFast, question: str) -> list[int]:
    """The qa adapter's prompt: the question alone (what it writes is a query, answered from the context)."""
    if not is_word_level(tok):
        return list(tok(f"Question: {question}\nQuery:")["input_ids"])
    ids = [tok.bos_token_id, tok.convert_tokens_to_ids("<q>")]
    ids += tok(question, add_special_tokens=False)["input_ids"]
    ids.append(tok.convert_tokens_to_ids("<ans>"))
    return ids


def target_ids(tok: PreTrainedTokenizerFast, text: str, program: bool = False) -> list[int]:
    """Ids of what the model writes, then end-of-sequence.

    A program for a generic tokenizer is spelled as the grammar reads it: every word and
    digit after one space (" black_samurai take_layers stack pink 2").
    """
    if not is_word_level(tok):
        from .program import tokenize_words
        text = "".join(" " + w for w in tokenize_words(text)) if program else " " + text
    eos = tok.eos_token_id
    if eos is None:
        raise ValueError("the tokenizer has no eos token; generation could not stop")
    return list(tok(text, add_special_tokens=False)["input_ids"]) + [eos]
