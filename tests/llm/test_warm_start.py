"""Warm start: a finished base trained further keeps its tokenizer and records where it came from."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from safetensors.torch import load_file

from llm_mars.llm.model import folder_hash
from llm_mars.training import ContinueTrainConfig, _lr_at, continue_base, continue_bt


@pytest.fixture(scope="module")
def warm(tiny_model: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("warm")
    continue_base(ContinueTrainConfig(parent_dir=str(tiny_model["base"]), out_dir=str(root / "base"), data_seed=5,
                                      n_bt_samples=120, n_qa_samples=40, batch_size=8, max_steps=4, warmup_steps=1))
    continue_bt(str(root / "base"), str(root / "bt"), init_adapter=str(tiny_model["bt"]), max_steps=2,
                n_samples=24, batch_size=8)
    return {"base": root / "base", "bt": root / "bt", "root": root}


def test_continued_base_keeps_tokenizer_and_records_its_parent(tiny_model: dict[str, Path],
                                                               warm: dict[str, Path]) -> None:
    info = json.loads((warm["base"] / "train_info.json").read_text())
    parent = json.loads((tiny_model["base"] / "train_info.json").read_text())
    assert info["parent"]["hash"] == folder_hash(tiny_model["base"]) and info["parent"]["steps"] == 8
    assert info["steps"] == 4 and info["total_steps"] == 12 and info["data_seeds"] == [0, 5]
    assert info["hash"] == folder_hash(warm["base"]) != parent["hash"]
    assert (warm["base"] / "tokenizer.json").read_bytes() == (tiny_model["base"] / "tokenizer.json").read_bytes()
    old, new = (load_file(str(d / "model.safetensors")) for d in (tiny_model["base"], warm["base"]))
    assert old.keys() == new.keys() and all(old[k].shape == new[k].shape for k in old)
    assert any(not (old[k] == new[k]).all() for k in old)  # trained, not copied
    assert all(v.dtype.itemsize == 2 for v in new.values())  # stored in fp16


def test_continued_adapter_records_the_adapter_it_started_from(tiny_model: dict[str, Path],
                                                               warm: dict[str, Path]) -> None:
    info = json.loads((warm["bt"] / "train_info.json").read_text())
    assert info["base_hash"] == folder_hash(warm["base"])
    assert info["parent"]["hash"] == folder_hash(tiny_model["bt"]) and info["total_steps"] == 3 + 2


def test_warm_start_refuses_a_used_data_seed_and_its_own_folder(tiny_model: dict[str, Path],
                                                                warm: dict[str, Path]) -> None:
    with pytest.raises(ValueError, match="data_seed 5 was already used"):
        continue_base(ContinueTrainConfig(parent_dir=str(warm["base"]), out_dir=str(warm["root"] / "again"),
                                          data_seed=5, max_steps=1))
    with pytest.raises(ValueError, match="out_dir must differ"):
        continue_base(ContinueTrainConfig(parent_dir=str(warm["base"]), out_dir=str(warm["base"]), data_seed=6))
    with pytest.raises(ValueError, match="not a base"):
        continue_base(ContinueTrainConfig(parent_dir=str(tiny_model["bt"]), out_dir=str(warm["root"] / "x")))


def test_warm_start_schedule_decays_to_zero() -> None:
    assert _lr_at(0, 100, 10, 1e-3, 0.0) == pytest.approx(1e-4)
    assert _lr_at(100, 100, 10, 1e-3, 0.0) == pytest.approx(0.0)
    assert _lr_at(100, 100, 10, 1e-3) == pytest.approx(1e-4)  # the default keeps a tenth


def test_averaged_adapter_is_the_mean_of_its_parents_and_refuses_a_mismatch(tiny_model: dict[str, Path],
                                                                         tmp_path: Path):
    import shutil

    import torch
    from safetensors.torch import save_file

    from llm_mars.training import average_adapters

    qa = tiny_model["qa"]
    tripled = tmp_path / "qa3"
    shutil.copytree(qa, tripled)
    t = load_file(qa / "adapter_model.safetensors")
    save_file({k: (v.float() * 3).to(v.dtype) for k, v in t.items()}, str(tripled / "adapter_model.safetensors"))
    info = average_adapters([qa, tripled], tmp_path / "avg")
    avg = load_file(tmp_path / "avg" / "adapter_model.safetensors")
    for k, v in t.items():
        torch.testing.assert_close(avg[k].float(), (v.float() * 2).to(v.dtype).float(), rtol=1e-3, atol=1e-3)
    assert info["kind"] == "qa" and [p["hash"] for p in info["averaged_from"]][0] == json.loads(
        (qa / "train_info.json").read_text())["hash"]
    assert json.loads((tmp_path / "avg" / "train_info.json").read_text())["hash"] == info["hash"]
    with pytest.raises(ValueError, match="differ in kind"):
        average_adapters([qa, tiny_model["bt"]], tmp_path / "bad")
    with pytest.raises(ValueError, match="at least two"):
        average_adapters([qa], tmp_path / "bad")


def test_bt_training_on_written_commands_records_their_alignment(tiny_model: dict[str, Path],
                                                                 tmp_path: Path) -> None:
    # The smoke test of `train bt --written`: two written commands, read by the adapter being continued.
    written = tmp_path / "w.jsonl"
    items = [{"id": "w_1_01", "command": "Samurai, go home.", "team": "blue", "opponents": "none", "seed": 1,
              "order": "any", "tasks": [{"type": "return_home", "robot": "black_samurai"}], "retracted": [],
              "setup": {}, "tags": ["plain"]},
             {"id": "w_1_02", "command": "Shogun, build a cake on plate 2.", "team": "green", "opponents": "none",
              "seed": 2, "order": "any", "tasks": [{"type": "build_cake", "robot": "orange_shogun",
                                                     "plate": "plate_2"}],
              "retracted": [], "setup": {}, "tags": ["plain"]}]
    written.write_text("".join(json.dumps(i) + "\n" for i in items))
    out = tmp_path / "bt"
    info = continue_bt(str(tiny_model["base"]), str(out), init_adapter=str(tiny_model["bt"]), max_steps=1,
                       n_samples=8, batch_size=4, written=(str(written),), written_repeat=2)
    assert info["written"]["commands"] == 2 and info["written"]["files"] == ["w.jsonl"]
    assert info["n_examples"] == 8 + 2 * info["written"]["samples"] + 2 * info["written"]["none_samples"]
    saved = json.loads((out / "train_info.json").read_text())
    assert saved["config"]["written"] == [str(written)] and saved["written"] == info["written"]
