"""The bt adapter without torch: the base with the bt LoRA merged, exported to ONNX, run by onnxruntime.

Importing torch, transformers and peft costs a fresh ``llm-mars generate`` far
more than decoding a program with a model of 2M parameters does. So the shipped
model folder carries ``bt.onnx`` beside ``qa.onnx``: the bt adapter merged into
the base (peft ``merge_and_unload``), exported once (``export_bt_onnx``;
``train.write_bt_onnx(folder)``, run beside the qa export when weights are
installed, or ``python -m llm_mars.llm.onnx_bt`` for the shipped folder), with
the hashes of the base and the adapter it came from in its metadata.

``OnnxTreeGenerator`` is a ``TreeGenerator`` whose model step runs that graph
(the whole sequence each step, no KV cache: the sequences of a program are
short) under a torch-free matcher of the same per-command grammar (ebnf.py,
with xgrammar's semantics) that also applies the same whole-word mask.
Everything else is ``TreeGenerator``'s own code: the greedy loop
(``TreeGenerator._greedy``) with its coverage guide (coverage.py works on numpy
arrays as on tensors), the prompt, the restarts after a stutter, reading the
numbers and the program. ``load_default_model`` uses it when the hashes
match the shipped folders; a user's own model or adapter stays on torch. A
test checks that both write the same programs for every benchmark command.
"""
from __future__ import annotations

import json
import re
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .ebnf import TokenMatcher
from .generate import DecodingConfig, TreeGenerator
from .hashing import folder_hash

BT_ONNX_NAME = "bt.onnx"
FORMAT = "bt-program-v1"


# ------------------------------------------------------------------ export
def export_bt_onnx(generator: Any, out_path: str | Path) -> Path:
    """Write the generator's base + bt adapter, merged, as an ONNX graph (input_ids -> last logits).

    Tensors whose values are exactly half-precision numbers (the embedding and the norms: the adapter
    does not touch them) are stored as such and widened in the graph, and the output projection, tied
    to the embedding, is the embedding transposed rather than a second copy: onnxruntime folds both
    at load, so the graph computes what it did with float32 copies, in a smaller file."""
    import torch

    from .onnx_qa import merged_last_logits

    merged = merged_last_logits(generator, "bt")

    out = Path(out_path)
    example = torch.tensor([generator._bt_prompt("Black Samurai, take stack pink 2, then go home.", "blue")])
    with torch.no_grad():
        torch.onnx.export(merged, (example,), str(out), input_names=["input_ids"],
                          output_names=["logits"], dynamic_axes={"input_ids": {1: "tokens"}}, opset_version=17,
                          dynamo=False)
    meta = {"base_hash": generator.base_hash, "bt_adapter_hash": generator.adapters["bt"][1], "format": FORMAT}
    _compact(out, meta)
    return out


def _compact(path: Path, meta: dict[str, str]) -> None:
    """Half-precision storage of exactly representable tensors, one copy of a transposed duplicate, and
    the metadata (see export_bt_onnx)."""
    import onnx
    from onnx import helper, numpy_helper

    graph = onnx.load(str(path))
    g = graph.graph
    arrays = {t.name: numpy_helper.to_array(t) for t in g.initializer}
    replace: dict[str, tuple[str, str]] = {}  # initializer -> (op, source initializer)
    for name, a in arrays.items():
        if a.ndim != 2 or a.dtype != np.float32 or any(src == name for _, src in replace.values()):
            continue
        twin = next((n for n, b in arrays.items() if n != name and n not in replace and b.shape == a.shape[::-1]
                     and np.array_equal(b.T, a)), None)
        if twin is not None and twin not in replace:
            replace[name] = ("Transpose", twin)
    keep = [t for t in g.initializer if t.name not in replace]
    nodes = []
    for t in keep:
        a = arrays[t.name]
        if a.dtype == np.float32 and a.size > 1 and np.array_equal(a.astype(np.float16).astype(np.float32), a):
            half = t.name + ".f16"
            t.CopyFrom(numpy_helper.from_array(a.astype(np.float16), half))
            nodes.append(helper.make_node("Cast", [half], [half[:-4]], to=onnx.TensorProto.FLOAT))
    for name, (op, src) in replace.items():
        nodes.append(helper.make_node(op, [src], [name], perm=[1, 0]))
    del g.initializer[:]
    g.initializer.extend(keep)
    for n in reversed(nodes):
        g.node.insert(0, n)
    onnx.checker.check_model(graph)
    graph.metadata_props.add(key="llm_mars", value=json.dumps(meta, sort_keys=True))
    onnx.save(graph, str(path))


# ------------------------------------------------------------------ tokenizer
class WordTokenizer:
    """The word-level tokenizer (tokenizer.json) through ``tokenizers`` alone, with the few calls of a
    Hugging Face tokenizer that prompts, decoding and clarification make."""

    def __init__(self, folder: str | Path) -> None:
        from tokenizers import Tokenizer

        folder = Path(folder)
        self._tok = Tokenizer.from_file(str(folder / "tokenizer.json"))
        config = json.loads((folder / "tokenizer_config.json").read_text())
        self._special = {k: config[k] for k in ("bos_token", "eos_token", "pad_token", "unk_token") if k in config}
        self.bos_token_id = self._tok.token_to_id(self._special.get("bos_token", "<bos>"))
        self.eos_token_id = self._tok.token_to_id(self._special.get("eos_token", "<eos>"))
        self.pad_token_id = self._tok.token_to_id(self._special.get("pad_token", "<pad>"))
        self._size = self._tok.get_vocab_size(with_added_tokens=True)
        self._words = [self._tok.id_to_token(i) for i in range(self._size)]

    def __len__(self) -> int:
        return self._size

    def __call__(self, text: str, add_special_tokens: bool = True) -> dict[str, list[int]]:
        return {"input_ids": list(self._tok.encode(text, add_special_tokens=add_special_tokens).ids)}

    def get_vocab(self) -> dict[str, int]:
        return self._tok.get_vocab(with_added_tokens=True)

    def convert_tokens_to_ids(self, token: str) -> int | None:
        return self._tok.token_to_id(token)

    def convert_ids_to_tokens(self, ids: list[int]) -> list[str]:
        return [self._words[i] for i in ids]

    @property
    def all_special_tokens(self) -> list[str]:
        return list(self._special.values())

    def decode(self, ids: list[int], skip_special_tokens: bool = False) -> str:
        return self._tok.decode(list(ids), skip_special_tokens=skip_special_tokens)


# ------------------------------------------------------------------ generator
def word_texts(ebnf: str, id_words: list[str], eos_id: int) -> dict[int, str]:
    """The tokens the whole-word mask of ``TreeGenerator._whole_words`` leaves (the grammar's words and
    the digits; the stop token aside), each spelt as xgrammar is given it (" word")."""
    words = set(re.findall(r'" ([^"\s]+)"', ebnf)) | {str(d) for d in range(10)}
    return {i: " " + w for i, w in enumerate(id_words) if w in words and i != eos_id}


class _WordMask:
    """The torch-free matcher as the greedy loop's constraint: xgrammar's mask and the whole-word mask at once
    (the grammar is asked only of whole words), on numpy logits."""

    def __init__(self, matcher: TokenMatcher) -> None:
        self._matcher = matcher

    def mask(self, logits: np.ndarray) -> np.ndarray:
        masked = np.full_like(logits, float("-inf"))
        allowed = self._matcher.allowed()
        masked[allowed] = logits[allowed]
        return masked

    def accept(self, token: int) -> bool:
        return self._matcher.accept(token)

    def is_terminated(self) -> bool:
        return self._matcher.is_terminated()


class OnnxTreeGenerator(TreeGenerator):
    """The shipped base + bt adapter through onnxruntime: ``generate`` as ``TreeGenerator`` does, no torch.

    Questions go to the qa export (onnx_qa.py) when it matches, else to the torch model, loaded then."""

    def __init__(self, root: str | Path, decoding: DecodingConfig = DecodingConfig(), session: Any = None) -> None:
        import onnxruntime as ort

        root = Path(root)
        self.root = root
        self.base_path = root / "base"
        self.decoding = decoding
        self.tok = WordTokenizer(self.base_path)
        config = json.loads((self.base_path / "config.json").read_text())
        self.base_hash = folder_hash(self.base_path)
        self.model_id = f"{self.base_path.name}@{self.base_hash[:8]}"
        self.adapters: dict[str, tuple[str, str]] = {"bt": (str(root / "bt"), folder_hash(root / "bt"))}
        if (root / "qa").is_dir():
            self.adapters["qa"] = (str(root / "qa"), folder_hash(root / "qa"))
        if session is None:
            opts = ort.SessionOptions()
            opts.intra_op_num_threads = 1  # as torch runs with one thread: more only add synchronisation here
            session = ort.InferenceSession(str(root / BT_ONNX_NAME), opts, providers=["CPUExecutionProvider"])
        self.session = session
        self.model = None
        self.active: str | None = None
        self.word_level = True
        self._vocab_size = int(config["vocab_size"])
        self._max_positions: int | None = config.get("max_position_embeddings") or config.get("n_positions")
        self._compiler = None
        self._grammar_cache: dict[str, Any] = {}
        self._word_masks: dict[str, Any] = {}
        self._id_words = list(self.tok.convert_ids_to_tokens(list(range(len(self.tok)))))
        self._id_words += [""] * (self._vocab_size - len(self._id_words))
        self._qa: Any = None  # the qa reader: the ONNX one, or a torch TreeGenerator (loaded on first use)

    def set_adapter(self, name: str | None) -> float:
        """Both adapters are resident (two graphs): switching only chooses which one reads."""
        t0 = time.perf_counter()
        if name not in self.adapters:
            raise KeyError(f"no adapter {name!r}; loaded: {', '.join(self.adapters)} (the bare base runs on "
                           f"torch: TreeGenerator)")
        self.active = name
        return time.perf_counter() - t0

    def _model_step(self) -> Callable[[list[int]], np.ndarray]:
        """The graph's step: the whole sequence each time (no KV cache), the last position's logits."""
        if self.active != "bt":
            raise RuntimeError("the ONNX generator decodes programs with the bt adapter only")
        seq: list[int] = []

        def step(new: list[int]) -> np.ndarray:
            seq.extend(new)
            return self.session.run(None, {"input_ids": np.asarray([seq], dtype=np.int64)})[0][0]  # (V,)
        return step

    def _constraint(self, ebnf: str) -> _WordMask:
        return _WordMask(TokenMatcher(ebnf, self._token_texts(ebnf), self.tok.eos_token_id))

    def _token_texts(self, ebnf: str) -> dict[int, str]:
        hit = self._word_masks.get(ebnf)
        if hit is None:
            hit = word_texts(ebnf, self._id_words, self.tok.eos_token_id)
            if len(self._word_masks) >= 512:
                self._word_masks.clear()
            self._word_masks[ebnf] = hit
        return hit

    def read_query(self, question: str) -> Any:
        if self._qa is None:
            from .onnx_qa import shipped_reader

            found = shipped_reader(self.root) if "qa" in self.adapters else None
            self._qa = found[0] if found is not None else TreeGenerator(self.base_path, None, self.adapters.get(
                "qa", (None, ""))[0], self.decoding).read_query
        return self._qa(question)


def shipped_generator(root: str | Path | None = None, decoding: DecodingConfig = DecodingConfig()
                      ) -> OnnxTreeGenerator | None:
    """The ONNX generator of the model folder ``root`` (the shipped one by default), when its export was
    made from the base and bt folders beside it and onnxruntime is installed; else None (torch then)."""
    from . import default_model_dir

    root = Path(root) if root is not None else default_model_dir()
    path = root / BT_ONNX_NAME
    if not path.is_file() or not (root / "bt").is_dir() or not (root / "base" / "config.json").is_file():
        return None
    try:
        import onnxruntime  # noqa: F401
        import tokenizers  # noqa: F401
    except ImportError:
        return None
    meta = _session_meta(path)
    if meta[0].get("format") != FORMAT or meta[0].get("bt_adapter_hash") != folder_hash(root / "bt") or \
            meta[0].get("base_hash") != folder_hash(root / "base"):
        return None  # an export of other weights: the torch path reads the folders themselves
    return OnnxTreeGenerator(root, decoding, session=meta[1])


def _session_meta(path: Path) -> tuple[dict[str, str], Any]:
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    return dict(json.loads(sess.get_modelmeta().custom_metadata_map.get("llm_mars", "{}"))), sess
