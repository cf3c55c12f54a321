"""The qa adapter without torch: the base with the qa LoRA merged, exported to ONNX, run by onnxruntime.

``llm-mars ask`` is a fresh process per question. Importing torch, transformers
and peft takes seconds, against a budget of 1 s for the whole answer;
onnxruntime and tokenizers load in a fraction of that. So the shipped
model folder carries ``qa.onnx``: the qa adapter merged into the base
(peft ``merge_and_unload``), exported once (``export_qa_onnx``, run when
weights are installed), with the hashes of the base and adapter it came from in
its metadata. ``OnnxQueryReader`` reads a question the way
``TreeGenerator.read_query`` does (same prompt, greedy over the continuations
that can still complete a query: the query grammar, as a trie of token ids) and
is used only when the hashes match the folders beside it; a test checks that
both readers choose the same queries.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..qa.query_text import QUERIES, parse_query
from ..qa.questions import Query, QuestionError

ONNX_NAME = "qa.onnx"


def merged_last_logits(generator: Any, adapter: str) -> Any:
    """The generator's base with ``adapter`` merged in (peft ``merge_and_unload``, on a copy), as a torch module
    from input_ids to the last position's logits: what the ONNX exports of both adapters trace."""
    import copy

    import torch

    from .model import is_word_level

    if adapter not in generator.adapters:
        raise ValueError(f"the model has no {adapter} adapter to export")
    if not is_word_level(generator.tok):
        raise ValueError(f"only our word-level model is exported (a generic model's {adapter} runs on torch)")
    model = copy.deepcopy(generator.model)
    model.set_adapter(adapter)
    merged = model.merge_and_unload(adapter_names=[adapter]).eval()

    class LastLogits(torch.nn.Module):
        def __init__(self, m: torch.nn.Module) -> None:
            super().__init__()
            self.m = m

        def forward(self, ids: torch.Tensor) -> torch.Tensor:
            # Explicit mask and positions: the default mask builder uses an op ONNX lacks (aten::diff).
            pos = torch.arange(ids.shape[1]).unsqueeze(0)
            return self.m(input_ids=ids, attention_mask=torch.ones_like(ids), position_ids=pos,
                          use_cache=False).logits[:, -1, :]

    return LastLogits(merged)


def export_qa_onnx(generator: Any, out_path: str | Path) -> Path:
    """Write the generator's base + qa adapter, merged, as an ONNX graph (input_ids -> last logits)."""
    import onnx
    import torch

    merged = merged_last_logits(generator, "qa")

    out = Path(out_path)
    example = torch.tensor([generator._qa_prompt("How many cherries does Orange Shogun hold?")])
    with torch.no_grad():
        torch.onnx.export(merged, (example,), str(out), input_names=["input_ids"],
                          output_names=["logits"], dynamic_axes={"input_ids": {1: "tokens"}}, opset_version=17,
                          dynamo=False)
    graph = onnx.load(str(out))
    meta = {"base_hash": generator.base_hash, "qa_adapter_hash": generator.adapters["qa"][1],
            "format": "qa-query-v1"}
    graph.metadata_props.add(key="llm_mars", value=json.dumps(meta, sort_keys=True))
    onnx.save(graph, str(out))
    return out


class OnnxQueryReader:
    """question -> Query with the exported qa graph (no torch)."""

    def __init__(self, onnx_path: str | Path, tokenizer_path: str | Path) -> None:
        import onnxruntime as ort
        from tokenizers import Tokenizer

        opts = ort.SessionOptions()
        opts.intra_op_num_threads = 1  # one question at a time; threads cost more than they give here
        self.session = ort.InferenceSession(str(onnx_path), opts, providers=["CPUExecutionProvider"])
        self.meta = dict(json.loads(self.session.get_modelmeta().custom_metadata_map.get("llm_mars", "{}")))
        self.tok = Tokenizer.from_file(str(tokenizer_path))
        ids = {t: self.tok.token_to_id(t) for t in ("<bos>", "<eos>", "<q>", "<ans>")}
        if any(v is None for v in ids.values()):
            raise ValueError(f"{tokenizer_path} is not the word-level tokenizer of this model")
        self.bos, self.eos, self.q, self.ans = ids["<bos>"], ids["<eos>"], ids["<q>"], ids["<ans>"]
        self.candidates = {tuple(self.tok.encode(text, add_special_tokens=False).ids) + (self.eos,): text
                           for text in QUERIES.values()}

    def prompt(self, question: str) -> list[int]:
        return [self.bos, self.q, *self.tok.encode(question, add_special_tokens=False).ids, self.ans]

    def __call__(self, question: str) -> Query:
        if not isinstance(question, str) or not question.strip():
            raise QuestionError("empty question")
        prompt = self.prompt(question)
        chosen: tuple[int, ...] = ()
        while chosen not in self.candidates:
            allowed = sorted({c[len(chosen)] for c in self.candidates if c[:len(chosen)] == chosen})
            ids = np.asarray([prompt + list(chosen)], dtype=np.int64)
            logits = self.session.run(None, {"input_ids": ids})[0][0]
            chosen += (allowed[int(np.argmax(logits[allowed]))],)
        return parse_query(self.candidates[chosen], question)


def shipped_reader(root: str | Path) -> tuple[OnnxQueryReader, str] | None:
    """The ONNX reader in the model folder ``root`` and its qa adapter's hash, when the export there was
    made from the base and qa folders beside it (None: no export, or one of other weights)."""
    from .hashing import folder_hash

    root = Path(root)
    path = root / ONNX_NAME
    if not path.is_file() or not (root / "qa").is_dir():
        return None
    reader = OnnxQueryReader(path, root / "base" / "tokenizer.json")
    qa_hash = folder_hash(root / "qa")
    if reader.meta.get("qa_adapter_hash") != qa_hash or reader.meta.get("base_hash") != folder_hash(root / "base"):
        return None  # an export of other weights: the torch path reads the folders themselves
    return reader, qa_hash
