"""Any Hugging Face causal LM from a local folder: a tiny GPT-2 with a byte-level BPE tokenizer."""
from __future__ import annotations

from pathlib import Path

import pytest
import torch
from tokenizers import Tokenizer, decoders, models, pre_tokenizers, trainers
from transformers import GPT2Config, GPT2LMHeadModel, PreTrainedTokenizerFast

from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document
from llm_mars.dataset.bt_samples import DatasetConfig, generate_samples
from llm_mars.llm.generate import TreeGenerator
from llm_mars.training import train_bt


@pytest.fixture(scope="module")
def gpt2_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("gpt2")
    samples = generate_samples(DatasetConfig(n_samples=100, seed=5))
    bpe = Tokenizer(models.BPE())
    bpe.pre_tokenizer = pre_tokenizers.ByteLevel(add_prefix_space=False)
    bpe.decoder = decoders.ByteLevel()
    bpe.train_from_iterator([str(s["command"]) + " " + str(s["program"]) for s in samples],
                            trainers.BpeTrainer(vocab_size=400, special_tokens=["<|endoftext|>"],
                                                initial_alphabet=pre_tokenizers.ByteLevel.alphabet()))
    tok = PreTrainedTokenizerFast(tokenizer_object=bpe, eos_token="<|endoftext|>", pad_token="<|endoftext|>")
    tok.save_pretrained(str(root / "base"))
    torch.manual_seed(0)  # the untrained model's weights, whatever the tests before drew from torch's generator
    model = GPT2LMHeadModel(GPT2Config(vocab_size=len(tok), n_embd=32, n_layer=1, n_head=2, n_positions=256,
                                       eos_token_id=tok.eos_token_id, bos_token_id=tok.eos_token_id))
    model.save_pretrained(str(root / "base"))
    train_bt(str(root / "base"), str(root / "bt"), max_steps=2, n_samples=30, batch_size=4)
    return root


def test_generic_model_with_adapter_writes_valid_trees(gpt2_folder: Path) -> None:
    gen = TreeGenerator(gpt2_folder / "base", gpt2_folder / "bt", None)
    assert not gen.word_level
    out = gen.generate("Black Samurai, take the pink stack 2 and go home")
    for robot, doc in out.trees.items():
        assert list(load_document(doc, robot_library()).trees) == [robot]
    assert out.adapter_id == "bt" and out.program.split(" ")[0] in ("black_samurai", "orange_shogun", "any", "both")


def test_generation_stops_at_the_models_last_position_with_a_clear_error(gpt2_folder: Path) -> None:
    from llm_mars.llm.generate import CommandRefused

    gen = TreeGenerator(gpt2_folder / "base", gpt2_folder / "bt", None)
    assert gen._max_positions == 256
    command = "Black Samurai, take the pink stack 2 and go home"
    gen._max_positions = len(gen._bt_prompt(command, "blue")) + 2  # room for two tokens: no program fits
    with pytest.raises(CommandRefused, match="does not parse"):
        gen.generate(command)
    gen._max_positions = 5
    with pytest.raises(CommandRefused, match="the model takes at most 5"):
        gen.generate(command)
