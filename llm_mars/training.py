"""Training: dataset files, the base model, and the bt / qa LoRA adapters.

Each function has a fixed budget (max_minutes and max_steps, whichever comes
first) and writes a folder with a ``train_info.json`` holding its config, data
seed and sizes, steps, final loss and the hashes of what it started from. The
lead's CLI calls these (``llm-mars train dataset|base|bt|qa``).
"""
from __future__ import annotations

import json
import math
import random
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import torch
from tqdm import tqdm
from transformers import PreTrainedModel, PreTrainedTokenizerFast

from .dataset.bt_samples import DatasetConfig, generate_samples, read_jsonl, write_jsonl
from .dataset.qa_samples import QAConfig, generate_qa_samples
from .llm.model import (IGNORE_INDEX, ModelConfig, bt_prompt_ids, build_model, folder_hash, qa_prompt_ids,
                    target_ids)
from .llm.tokenizer import build_tokenizer, save_tokenizer
from .llm.vocab import new_rows

LORA_TARGETS: tuple[str, ...] = ("q_proj", "k_proj", "v_proj", "o_proj", "gate_proj", "up_proj", "down_proj")


@dataclass(frozen=True)
class BaseTrainConfig:
    out_dir: str
    data_seed: int = 0
    n_bt_samples: int = 120000  # fresh pool of the train split; the "dataset" files hold 7,500
    n_qa_samples: int = 6000  # QA-shaped text so the base has seen that layout too
    model: ModelConfig = field(default_factory=ModelConfig)
    batch_size: int = 32
    lr: float = 2e-3
    warmup_steps: int = 100
    max_steps: int = 20000
    max_minutes: float = 30.0
    seed: int = 0
    threads: int = 1
    checkpoint_minutes: float = 5.0


@dataclass(frozen=True)
class AdapterTrainConfig:
    base_dir: str
    out_dir: str
    kind: str  # "bt" | "qa"
    data_path: str | None = None  # JSONL; None: generate from data_seed
    data_seed: int = 1
    n_samples: int = 20000
    rank: int = 16
    alpha: int = 32
    batch_size: int = 32
    lr: float = 1e-3
    warmup_steps: int = 30
    max_steps: int = 5000
    max_minutes: float = 5.0
    seed: int = 0
    threads: int = 1
    init_adapter: str | None = None  # an adapter folder to continue from (same rank); None: fresh LoRA
    split: str | None = "train"  # qa samples of this split only (held-out families stay unseen); None: all
    min_lr_frac: float = 0.1  # the cosine ends at lr * this
    # Also learn the embedding rows a vocabulary extension added to the base (vocab.new_rows; peft's
    # trainable tokens: only those rows are stored in the adapter).
    new_token_rows: bool = False
    # bt: commands written by people (benchmark-format JSONL), cut into clause samples
    # (dataset/written_samples.py) and added to the generated ones, each ``written_repeat`` times.
    written: tuple[str, ...] = ()
    written_repeat: int = 3
    # with the written clauses that give no order, learnt as the program ``none`` (an aside)
    written_asides: bool = True


@dataclass(frozen=True)
class ContinueTrainConfig:
    """Warm start: more training of a finished base folder (its tokenizer and architecture kept).

    A fresh data pool (a data seed the parent did not use), a lower peak lr and a cosine
    decay to zero over the minute budget: the parent's schedule had ended at lr/10."""
    parent_dir: str
    out_dir: str
    data_seed: int = 2
    n_bt_samples: int = 120000
    n_qa_samples: int = 6000
    batch_size: int = 32
    lr: float = 8e-4
    warmup_steps: int = 30
    max_steps: int = 40000
    max_minutes: float = 25.0
    seed: int = 1
    threads: int = 1
    checkpoint_minutes: float = 5.0
    min_lr_frac: float = 0.0


Example = tuple[list[int], list[int]]  # (prompt ids, target ids)


def bt_examples(tok: PreTrainedTokenizerFast, samples: Sequence[dict[str, object]]) -> list[Example]:
    return [(bt_prompt_ids(tok, str(s["command"]), str(s.get("team", "blue"))), target_ids(tok, str(s["program"]), program=True))
            for s in samples]


def qa_examples(tok: PreTrainedTokenizerFast, samples: Sequence[dict[str, str]]) -> list[Example]:
    """question -> the query it asks (qa/query_text.py), spelled as the query grammar reads it."""
    return [(qa_prompt_ids(tok, s["question"]), target_ids(tok, s["query"], program=True)) for s in samples]


def collate(batch: Sequence[Example], pad_id: int, max_len: int) -> dict[str, torch.Tensor]:
    seqs = [(p + t)[:max_len] for p, t in batch]
    labels = [([IGNORE_INDEX] * len(p) + t)[:max_len] for p, t in batch]
    n = max(len(s) for s in seqs)
    ids = torch.full((len(seqs), n), pad_id, dtype=torch.long)  # (B, T)
    lab = torch.full((len(seqs), n), IGNORE_INDEX, dtype=torch.long)
    mask = torch.zeros((len(seqs), n), dtype=torch.long)
    for i, (s, y) in enumerate(zip(seqs, labels)):
        ids[i, : len(s)] = torch.tensor(s)
        lab[i, : len(y)] = torch.tensor(y)
        mask[i, : len(s)] = 1
    return {"input_ids": ids, "attention_mask": mask, "labels": lab}


def _bucketed_batches(examples: list[Example], batch_size: int, rnd: random.Random) -> list[list[int]]:
    """One epoch of batches of similar length (less padding: about a third fewer tokens to compute)."""
    idx = rnd.sample(range(len(examples)), len(examples))
    chunk = batch_size * 50
    batches: list[list[int]] = []
    for c in range(0, len(idx), chunk):
        part = sorted(idx[c:c + chunk], key=lambda i: len(examples[i][0]) + len(examples[i][1]))
        batches += [part[b:b + batch_size] for b in range(0, len(part), batch_size)]
    rnd.shuffle(batches)
    return batches


def _lr_at(step: int, total: int, warmup: int, lr: float, min_frac: float = 0.1) -> float:
    if step < warmup:
        return lr * (step + 1) / warmup
    frac = min(1.0, (step - warmup) / max(1, total - warmup))
    return lr * (min_frac + (1.0 - min_frac) * 0.5 * (1 + math.cos(math.pi * frac)))


def _train_loop(model: torch.nn.Module, examples: list[Example], pad_id: int, max_len: int, batch_size: int,
                lr: float, warmup: int, max_steps: int, max_minutes: float, seed: int, desc: str,
                on_checkpoint: Callable[[int, float], None] | None = None,
                checkpoint_minutes: float = 1e9, min_lr_frac: float = 0.1) -> dict[str, float]:
    params = [p for p in model.parameters() if p.requires_grad]
    opt = torch.optim.AdamW(params, lr=lr, weight_decay=0.01, betas=(0.9, 0.98))
    rnd = random.Random(seed)
    order: list[list[int]] = []
    start = time.monotonic()
    last_ckpt = start
    ema = float("nan")
    tokens = 0
    step = 0
    # The lr schedule assumes the step budget; with a time budget, estimate the steps after a warm-up.
    planned = max_steps
    bar = tqdm(total=max_steps, desc=desc, mininterval=20.0)
    model.train()
    while step < max_steps:
        elapsed_min = (time.monotonic() - start) / 60.0
        if elapsed_min >= max_minutes:
            break
        if step in (50, 500):
            # Re-estimated at 500: the first steps include warm-up costs and the load may change.
            per_step_min = elapsed_min / step
            planned = min(max_steps, int(max_minutes / max(per_step_min, 1e-9)))
        if not order:
            order = _bucketed_batches(examples, batch_size, rnd)
        idx = order.pop()
        batch = collate([examples[i] for i in idx], pad_id, max_len)
        for g in opt.param_groups:
            g["lr"] = _lr_at(step, planned, warmup, lr, min_lr_frac)
        loss = model(**batch).loss
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 1.0)
        opt.step()
        tokens += int(batch["attention_mask"].sum())
        value = loss.item()
        ema = value if math.isnan(ema) else 0.98 * ema + 0.02 * value
        step += 1
        if step % 10 == 0:  # the bar's total (so its ETA) is what the time budget allows at the pace so far
            bar.total = _steps_in_budget(step, (time.monotonic() - start) / 60.0, max_minutes, max_steps)
        bar.update(1)
        if step % 100 == 0:
            rate = tokens / max(1e-9, time.monotonic() - start)
            bar.set_postfix(loss=f"{ema:.4f}", tok_s=f"{rate:.0f}")
            print(f"[{desc}] step {step} loss {ema:.4f} tok/s {rate:.0f} min {elapsed_min:.1f}", flush=True)
        if on_checkpoint and (time.monotonic() - last_ckpt) / 60.0 >= checkpoint_minutes:
            on_checkpoint(step, ema)
            last_ckpt = time.monotonic()
    bar.total = step  # the budget ended it (or the steps did): the bar ends full
    bar.refresh()
    bar.close()
    minutes = (time.monotonic() - start) / 60.0
    return {"steps": step, "loss_ema": ema, "minutes": minutes, "tokens": tokens,
            "tokens_per_s": tokens / max(1e-9, minutes * 60)}


def _steps_in_budget(step: int, elapsed_min: float, max_minutes: float, max_steps: int) -> int:
    """The steps a run will make: the step budget, or fewer where the time budget ends it first at the pace
    of the ``step`` steps done in ``elapsed_min``."""
    if elapsed_min <= 0:
        return max_steps
    return max(step, min(max_steps, int(step * max_minutes / elapsed_min)))


def _write_info(path: Path, info: dict[str, object]) -> None:
    (path / "train_info.json").write_text(json.dumps(info, indent=1, sort_keys=True, default=str))


# ------------------------------------------------------------------ dataset

def build_dataset(out_dir: str | Path, n_train: int = 7500, n_test: int = 1000, seed: int = 0,
                  with_trees: bool = True) -> dict[str, object]:
    """Write train.jsonl (train families) and test.jsonl (held-out families) with programs and trees."""
    out = Path(out_dir)
    train = generate_samples(DatasetConfig(n_samples=n_train, seed=seed, split="train"), with_trees=with_trees)
    test = generate_samples(DatasetConfig(n_samples=n_test, seed=seed, split="test"), with_trees=with_trees)
    write_jsonl(train, out / "train.jsonl")
    write_jsonl(test, out / "test.jsonl")
    info = {"seed": seed, "n_train": n_train, "n_test": n_test, "generator": "llm_mars.dataset.bt_samples"}
    (out / "dataset_info.json").write_text(json.dumps(info, indent=1))
    return info


# ------------------------------------------------------------------ base

def train_base(cfg: BaseTrainConfig) -> dict[str, object]:
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    out = Path(cfg.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bt = generate_samples(DatasetConfig(n_samples=cfg.n_bt_samples, seed=cfg.data_seed, split="train"))
    qa = generate_qa_samples(QAConfig(n_samples=cfg.n_qa_samples, seed=cfg.data_seed))
    corpus = [str(s["command"]) for s in bt] + [str(s["program"]) for s in bt]
    corpus += [f"{q['context']} {q['question']} {q['answer']} {q['query']}" for q in qa]
    tok = build_tokenizer(corpus)
    model = build_model(cfg.model, tok)
    examples = bt_examples(tok, bt) + qa_examples(tok, qa)
    n_params = sum(p.numel() for p in model.parameters())
    print(f"[base] vocab {len(tok)} params {n_params} examples {len(examples)}", flush=True)

    def save(step: int, loss: float, final: bool = False) -> None:
        # fp16 copy on disk (half the shipped size); training goes on in fp32.
        half = {k: v.detach().half() for k, v in model.state_dict().items()}
        model.save_pretrained(str(out), state_dict=half, safe_serialization=True)
        save_tokenizer(tok, out)
        _write_info(out, {"kind": "base", "config": asdict(cfg), "step": step, "loss_ema": loss,
                          "final": final, "vocab_size": len(tok), "n_params": n_params})

    stats = _train_loop(model, examples, tok.pad_token_id, cfg.model.max_positions, cfg.batch_size, cfg.lr,
                        cfg.warmup_steps, cfg.max_steps, cfg.max_minutes, cfg.seed, "base",
                        on_checkpoint=save, checkpoint_minutes=cfg.checkpoint_minutes)
    save(int(stats["steps"]), float(stats["loss_ema"]), final=True)
    info = {"kind": "base", "config": asdict(cfg), **stats, "vocab_size": len(tok), "n_params": n_params,
            "hash": folder_hash(out)}
    _write_info(out, info)
    return info


def _read_info(folder: Path) -> dict[str, object]:
    f = folder / "train_info.json"
    if not f.exists():
        raise FileNotFoundError(f"{folder} is not a finished training folder (no train_info.json)")
    return dict(json.loads(f.read_text()))


def continue_base(cfg: ContinueTrainConfig) -> dict[str, object]:
    """Warm-start a base: load the parent's weights and tokenizer, train on a fresh pool, save a new folder.

    The parent's data seeds (its own and its ancestors') are refused so the pool is new; the
    train_info.json records the parent's hash, steps and minutes and the running totals."""
    import shutil

    from transformers import AutoTokenizer

    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    parent_dir = Path(cfg.parent_dir)
    parent = _read_info(parent_dir)
    if parent.get("kind") != "base":
        raise ValueError(f"{parent_dir} holds a {parent.get('kind')!r} folder, not a base")
    seeds = [int(x) for x in parent.get("data_seeds", [dict(parent["config"])["data_seed"]])]  # type: ignore[arg-type]
    if cfg.data_seed in seeds:
        raise ValueError(f"data_seed {cfg.data_seed} was already used by {parent_dir} (seeds {seeds})")
    out = Path(cfg.out_dir)
    if out.resolve() == parent_dir.resolve():
        raise ValueError("continue_base writes a new folder; out_dir must differ from parent_dir")
    out.mkdir(parents=True, exist_ok=True)
    model, _ = load_base(parent_dir)
    tok = AutoTokenizer.from_pretrained(str(parent_dir))
    bt = generate_samples(DatasetConfig(n_samples=cfg.n_bt_samples, seed=cfg.data_seed, split="train"))
    qa = [q for q in generate_qa_samples(QAConfig(n_samples=cfg.n_qa_samples, seed=cfg.data_seed))
          if q.get("split") == "train"]
    examples = bt_examples(tok, bt) + qa_examples(tok, [{k: str(v) for k, v in q.items()} for q in qa])
    n_params = sum(p.numel() for p in model.parameters())
    max_len = int(model.config.max_position_embeddings)
    parent_hash = folder_hash(parent_dir)
    provenance = {"parent": {"dir": str(parent_dir), "hash": parent_hash, "steps": parent.get("steps"),
                             "minutes": parent.get("minutes")},
                  "data_seeds": seeds + [cfg.data_seed]}
    print(f"[continue] parent {parent_hash} params {n_params} examples {len(examples)}", flush=True)

    def save(step: int, loss: float, final: bool = False) -> None:
        half = {k: v.detach().half() for k, v in model.state_dict().items()}
        model.save_pretrained(str(out), state_dict=half, safe_serialization=True)
        for name in ("tokenizer.json", "tokenizer_config.json", "special_tokens_map.json"):
            if (parent_dir / name).exists():
                shutil.copyfile(parent_dir / name, out / name)
        _write_info(out, {"kind": "base", "config": asdict(cfg), "step": step, "loss_ema": loss, "final": final,
                          **provenance})

    stats = _train_loop(model, examples, tok.pad_token_id, max_len, cfg.batch_size, cfg.lr, cfg.warmup_steps,
                        cfg.max_steps, cfg.max_minutes, cfg.seed, "continue", on_checkpoint=save,
                        checkpoint_minutes=cfg.checkpoint_minutes, min_lr_frac=cfg.min_lr_frac)
    save(int(stats["steps"]), float(stats["loss_ema"]), final=True)
    info = {"kind": "base", "config": asdict(cfg), **stats, **provenance, "vocab_size": len(tok),
            "n_params": n_params, "model": parent.get("config", {}).get("model"),  # type: ignore[union-attr]
            "total_steps": int(parent.get("total_steps", parent.get("steps", 0))) + int(stats["steps"]),  # type: ignore[arg-type]
            "total_minutes": float(parent.get("total_minutes", parent.get("minutes", 0.0))) + float(stats["minutes"]),  # type: ignore[arg-type]
            "hash": folder_hash(out)}
    _write_info(out, info)
    return info


# ------------------------------------------------------------------ adapters

def load_base(base_dir: str | Path) -> tuple[PreTrainedModel, PreTrainedTokenizerFast]:
    from transformers import AutoModelForCausalLM, AutoTokenizer

    model = AutoModelForCausalLM.from_pretrained(str(base_dir), dtype=torch.float32)
    return model, AutoTokenizer.from_pretrained(str(base_dir))


def train_adapter(cfg: AdapterTrainConfig) -> dict[str, object]:
    from peft import LoraConfig, get_peft_model

    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    model, tok = load_base(cfg.base_dir)
    written_stats: dict[str, object] = {}
    if cfg.kind == "bt":
        samples = (read_jsonl(cfg.data_path) if cfg.data_path else
                   generate_samples(DatasetConfig(n_samples=cfg.n_samples, seed=cfg.data_seed, split="train")))
        if cfg.written:
            clause_samples, written_stats = written_bt_samples(cfg.written, cfg.base_dir, cfg.init_adapter,
                                                               asides=cfg.written_asides)
            samples = list(samples) + clause_samples * cfg.written_repeat
        examples = bt_examples(tok, samples)
    elif cfg.kind == "qa":
        raw = (read_jsonl(cfg.data_path) if cfg.data_path else
               generate_qa_samples(QAConfig(n_samples=cfg.n_samples, seed=cfg.data_seed)))
        qa = [{k: str(v) for k, v in s.items()} for s in raw if cfg.split is None or s.get("split") == cfg.split]
        examples = qa_examples(tok, qa)
    else:
        raise ValueError(f"adapter kind must be 'bt' or 'qa', got {cfg.kind!r}")
    # Llama-style projections when the model has them; else peft's defaults for its architecture.
    names = {n.rsplit(".", 1)[-1] for n, _ in model.named_modules()}
    targets = [t for t in LORA_TARGETS if t in names] or None
    rows = new_rows(cfg.base_dir) if cfg.new_token_rows else []
    if cfg.new_token_rows and not rows:
        raise ValueError(f"new_token_rows: the base {cfg.base_dir} has no vocabulary extension")
    if rows:
        pm = _lora_with_new_rows(model, cfg, targets, rows)
    elif cfg.init_adapter is not None:
        from peft import PeftModel

        pm = PeftModel.from_pretrained(model, cfg.init_adapter, is_trainable=True)
    else:
        lcfg = LoraConfig(r=cfg.rank, lora_alpha=cfg.alpha, target_modules=targets, lora_dropout=0.0,
                          task_type="CAUSAL_LM")
        pm = get_peft_model(model, lcfg)
    pad = tok.pad_token_id if tok.pad_token_id is not None else tok.eos_token_id
    max_len = int(getattr(model.config, "max_position_embeddings", 512) or 512)
    stats = _train_loop(pm, examples, pad, max_len, cfg.batch_size,
                        cfg.lr, cfg.warmup_steps, cfg.max_steps, cfg.max_minutes, cfg.seed, cfg.kind,
                        min_lr_frac=cfg.min_lr_frac)
    out = Path(cfg.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    pm.save_pretrained(str(out), safe_serialization=True)
    _fp16_adapter(out)
    if written_stats:
        stats = {**stats, "written": written_stats}  # type: ignore[dict-item]
    info: dict[str, object] = {"kind": cfg.kind, "config": asdict(cfg), **stats,
                               "base_hash": folder_hash(cfg.base_dir), "n_examples": len(examples),
                               "hash": folder_hash(out)}
    if cfg.init_adapter is not None:
        parent = _read_info(Path(cfg.init_adapter))
        info["parent"] = {"hash": folder_hash(cfg.init_adapter), "base_hash": parent.get("base_hash"),
                          "steps": parent.get("steps"), "minutes": parent.get("minutes"),
                          "data_seed": dict(parent.get("config", {})).get("data_seed")}  # type: ignore[arg-type]
        info["total_steps"] = int(parent.get("total_steps", parent.get("steps", 0))) + int(stats["steps"])  # type: ignore[arg-type]
        info["total_minutes"] = float(parent.get("total_minutes", parent.get("minutes", 0.0))) + float(stats["minutes"])  # type: ignore[arg-type]
    _write_info(out, info)
    return info


def written_bt_samples(paths: Sequence[str], base_dir: str, adapter: str | None, asides: bool = True
                       ) -> tuple[list[dict[str, object]], dict[str, object]]:
    """Clause samples of the benchmark-format files ``paths``, aligned with the guesses of the bt adapter
    being continued (``adapter`` on ``base_dir``; the shipped model when None), and the alignment's counts."""
    from dataclasses import asdict as as_dict

    from .dataset.written_samples import Stats, written_samples
    from .eval.bench_format import parse_bench
    from .llm.generate import TreeGenerator, load_default_model

    # Read through the benchmark format: a malformed file is refused here, with its line and field.
    items = [item.model_dump(mode="json", exclude_none=True) for path in paths
             for item in parse_bench(Path(path).read_text(encoding="utf-8"), str(Path(path)))]
    reader = TreeGenerator(base_dir, adapter) if adapter is not None else load_default_model()
    reader._use("bt")
    stats = Stats()
    samples = written_samples(items, lambda clause, team: reader._read_program(clause, team).program, stats,
                              asides=asides)
    return samples, {"files": [Path(p).name for p in paths], **as_dict(stats)}


def _lora_with_new_rows(model: PreTrainedModel, cfg: AdapterTrainConfig, targets: list[str] | None,
                        rows: list[int]) -> torch.nn.Module:
    """A LoRA (the init adapter's rank, targets and weights, if given) that also trains embedding ``rows``."""
    from peft import LoraConfig, get_peft_model, get_peft_model_state_dict, set_peft_model_state_dict
    from safetensors.torch import load_file

    rank, alpha = cfg.rank, cfg.alpha
    if cfg.init_adapter is not None:
        init = json.loads((Path(cfg.init_adapter) / "adapter_config.json").read_text())
        rank, alpha, targets = int(init["r"]), int(init["lora_alpha"]), sorted(init["target_modules"])
    lcfg = LoraConfig(r=rank, lora_alpha=alpha, target_modules=targets, lora_dropout=0.0, task_type="CAUSAL_LM",
                      trainable_token_indices={"embed_tokens": rows})
    pm = get_peft_model(model, lcfg)
    if cfg.init_adapter is not None:
        state = {k: v.float() for k, v in load_file(str(Path(cfg.init_adapter) / "adapter_model.safetensors")).items()}
        # The init adapter has no rows of its own: they start as the base has them (<unk>'s copies).
        state = {**get_peft_model_state_dict(pm), **state}
        result = set_peft_model_state_dict(pm, state)
        if result.unexpected_keys:
            raise ValueError(f"init adapter {cfg.init_adapter}: keys this LoRA does not have: "
                             f"{result.unexpected_keys[:3]}")
    return pm


def _fp16_adapter(folder: Path) -> None:
    """Store the adapter weights in fp16 (half the size; peft loads them into the fp32 model)."""
    from safetensors.torch import load_file, save_file

    f = folder / "adapter_model.safetensors"
    tensors = {k: v.half().contiguous() for k, v in load_file(str(f)).items()}
    save_file(tensors, str(f), metadata={"format": "pt"})


def train_bt(base_dir: str, out_dir: str, max_minutes: float = 5.0, **kw: object) -> dict[str, object]:
    return train_adapter(AdapterTrainConfig(base_dir=base_dir, out_dir=out_dir, kind="bt", max_minutes=max_minutes,
                                            **kw))  # type: ignore[arg-type]


def train_qa(base_dir: str, out_dir: str, data_path: str | None = None, max_minutes: float = 5.0,
             **kw: object) -> dict[str, object]:
    return train_adapter(AdapterTrainConfig(base_dir=base_dir, out_dir=out_dir, kind="qa", data_path=data_path,
                                            max_minutes=max_minutes, **kw))  # type: ignore[arg-type]


def continue_bt(base_dir: str, out_dir: str, init_adapter: str | None = None, max_minutes: float = 5.0,
                **kw: object) -> dict[str, object]:
    """The bt adapter on a (warm-started) base: fresh LoRA, or continued from ``init_adapter``."""
    return train_adapter(AdapterTrainConfig(base_dir=base_dir, out_dir=out_dir, kind="bt", init_adapter=init_adapter,
                                            max_minutes=max_minutes, **kw))  # type: ignore[arg-type]


def average_adapters(folders: Sequence[str | Path], out_dir: str | Path) -> dict[str, object]:
    """An adapter whose every tensor is the mean of the same tensor of ``folders`` (a "model soup",
    Wortsman et al. 2022): for a continuation and its parent, often better than either.

    The adapters must be of one kind, on one base, with the same tensors (names, shapes, dtypes) and
    the same adapter_config.json. Not peft's ``add_weighted_adapter``: it combines LoRA matrices only,
    and these adapters also carry trained embedding rows (``new_token_rows``). Mean in float32, stored
    in the adapters' dtype."""
    import shutil

    from safetensors.torch import load_file, save_file

    roots = [Path(f) for f in folders]
    if len(roots) < 2:
        raise ValueError(f"average_adapters: give at least two adapter folders, got {len(roots)}")
    infos = [_read_info(r) for r in roots]
    for key in ("kind", "base_hash"):
        values = {str(i.get(key)) for i in infos}
        if len(values) != 1:
            raise ValueError(f"average_adapters: the adapters differ in {key} ({sorted(values)}): {roots}")
    def config_key(root: Path) -> str:  # peft writes target_modules from a set: their order varies
        raw = json.loads((root / "adapter_config.json").read_text())
        return json.dumps({k: sorted(v) if isinstance(v, list) and all(isinstance(x, str) for x in v) else v
                           for k, v in raw.items()}, sort_keys=True)

    configs = {config_key(r) for r in roots}
    if len(configs) != 1:
        raise ValueError(f"average_adapters: the adapters' adapter_config.json differ: {roots}")
    tensors = [load_file(r / "adapter_model.safetensors") for r in roots]
    first = tensors[0]
    for r, t in zip(roots[1:], tensors[1:]):
        if t.keys() != first.keys() or any(t[k].shape != first[k].shape or t[k].dtype != first[k].dtype for k in t):
            raise ValueError(f"average_adapters: {r} does not have {roots[0]}'s tensors (names, shapes, dtypes)")
    mean = {k: (sum(t[k].float() for t in tensors) / len(tensors)).to(first[k].dtype) for k in first}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    save_file(mean, str(out / "adapter_model.safetensors"), metadata={"format": "pt"})
    shutil.copy(roots[0] / "adapter_config.json", out / "adapter_config.json")
    # Totals: the largest of the parents' (a continuation's own totals already cover its parent's training).
    totals = {k: max(float(i.get(k, i.get(k.removeprefix("total_"), 0.0))) for i in infos)  # type: ignore[arg-type]
              for k in ("total_steps", "total_minutes")}
    info = {"kind": infos[0]["kind"], "base_hash": infos[0]["base_hash"], "averaged_from": infos,
            "total_steps": int(totals["total_steps"]), "total_minutes": totals["total_minutes"],
            "hash": folder_hash(out)}
    _write_info(out, info)
    return info


def install_weights(run_dir: str | Path, target: str | Path | None = None) -> dict[str, str]:
    """Copy a run's base/, bt/, qa/ into the package's shipped model folder; returns their hashes."""
    import shutil

    from .llm.generate import default_model_dir

    dest = Path(target) if target is not None else default_model_dir()
    hashes = {}
    for name in ("base", "bt", "qa"):
        src = Path(run_dir) / name
        if not (src / "train_info.json").exists():
            raise FileNotFoundError(f"{src} is not a finished training folder (no train_info.json)")
        if (dest / name).exists():
            shutil.rmtree(dest / name)
        shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("README.md"))
        hashes[name] = folder_hash(dest / name)
    write_qa_onnx(dest)
    write_bt_onnx(dest)
    return hashes


def write_qa_onnx(model_root: str | Path) -> Path:
    """Export the qa adapter of a model folder (base/, bt/, qa/) to model_root/qa.onnx (see onnx_qa.py)."""
    from .llm.generate import TreeGenerator
    from .llm.onnx_qa import ONNX_NAME, export_qa_onnx

    root = Path(model_root)
    return export_qa_onnx(TreeGenerator(root / "base", root / "bt", root / "qa"), root / ONNX_NAME)


def write_bt_onnx(model_root: str | Path) -> Path:
    """Export the bt adapter of a model folder (base/, bt/) to model_root/bt.onnx (see onnx_bt.py): what
    ``load_default_model`` runs without torch while its hashes match the folders."""
    from .llm.generate import TreeGenerator
    from .llm.onnx_bt import BT_ONNX_NAME, export_bt_onnx

    root = Path(model_root)
    return export_bt_onnx(TreeGenerator(root / "base", root / "bt"), root / BT_ONNX_NAME)


def main_default(out_root: str = "out/lm_run", base_minutes: float = 30.0, bt_minutes: float = 6.0,
                 qa_minutes: float = 4.0) -> None:
    """The run that made the shipped weights (see llm_mars/data/model/*/train_info.json)."""
    root = Path(out_root)
    print(train_base(BaseTrainConfig(out_dir=str(root / "base"), max_minutes=base_minutes)), flush=True)
    print(train_bt(str(root / "base"), str(root / "bt"), max_minutes=bt_minutes, n_samples=40000, lr=2e-3), flush=True)
    print(train_qa(str(root / "base"), str(root / "qa"), max_minutes=qa_minutes, n_samples=6000, lr=2e-3), flush=True)


def _main(argv: list[str] | None = None) -> None:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m llm_mars.training",
                                     description="the run that made the shipped weights, or both ONNX exports again")
    sub = parser.add_subparsers(dest="action")
    run = sub.add_parser("run", help="train the base and both adapters into OUT_ROOT")
    run.add_argument("out_root", nargs="?", default="out/lm_run")
    run.add_argument("--base-minutes", type=float, default=30.0)
    run.add_argument("--bt-minutes", type=float, default=6.0)
    run.add_argument("--qa-minutes", type=float, default=4.0)
    onnx = sub.add_parser("onnx", help="export bt.onnx and qa.onnx of a model folder again")
    onnx.add_argument("model_dir", nargs="?", default=None)
    args = parser.parse_args(argv)
    if args.action == "onnx":
        from .llm import default_model_dir

        folder = args.model_dir or default_model_dir()
        print(write_bt_onnx(folder), write_qa_onnx(folder))
    elif args.action == "run":
        main_default(args.out_root, args.base_minutes, args.bt_minutes, args.qa_minutes)
    else:
        parser.print_help()


if __name__ == "__main__":
    _main()
