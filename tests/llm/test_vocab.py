"""Growing the vocabulary (llm/vocab.py): new words get ids, the base computes what it did, an adapter learns them."""
from __future__ import annotations

import json

import torch

from llm_mars.llm.generate import TreeGenerator
from llm_mars.training import AdapterTrainConfig, load_base, train_adapter
from llm_mars.llm.vocab import extend_vocabulary, new_rows, unknown_words, vocabulary


def test_unknown_words_are_the_frequent_words_the_vocabulary_lacks(tiny_model):
    vocab = vocabulary(tiny_model["base"])
    words = unknown_words(["zorblax quuxwing home", "zorblax quuxwing", "zorblax qwerty 42"], vocab, min_count=2)
    assert words == ["zorblax", "quuxwing"]  # most frequent first; "qwerty" once; "home" is known


def test_an_extended_base_computes_what_the_old_one_did(tiny_model, tmp_path):
    info = extend_vocabulary(tiny_model["base"], tmp_path / "base2", ["zorblax", "quuxwing"])
    old_model, old_tok = load_base(tiny_model["base"])
    new_model, new_tok = load_base(tmp_path / "base2")
    assert len(new_tok) == len(old_tok) + 2 and info["vocab_size"] == len(new_tok)
    assert new_rows(tmp_path / "base2") == [len(old_tok), len(old_tok) + 1] and new_rows(tiny_model["base"]) == []
    text = "black samurai zorblax go home quuxwing"
    old_ids, new_ids = old_tok.encode(text), new_tok.encode(text)
    assert old_ids.count(old_tok.unk_token_id) == 2 and new_tok.unk_token_id not in new_ids
    with torch.no_grad():
        a = old_model(torch.tensor([old_ids])).logits[0, :, : len(old_tok)]
        b = new_model(torch.tensor([new_ids])).logits[0, :, : len(old_tok)]
    assert torch.equal(a, b)  # new rows are <unk>'s: the same vectors, the same outputs
    assert json.loads((tmp_path / "base2" / "train_info.json").read_text())["vocabulary_extension"]["added"] == [
        "zorblax", "quuxwing"]


def test_a_qa_adapter_learns_the_new_rows_and_the_bt_adapter_is_untouched(tiny_model, tmp_path):
    extend_vocabulary(tiny_model["base"], tmp_path / "base2", ["zorblax"])
    train_adapter(AdapterTrainConfig(base_dir=str(tmp_path / "base2"), out_dir=str(tmp_path / "qa2"), kind="qa",
                                     init_adapter=str(tiny_model["qa"]), n_samples=40, max_steps=3, batch_size=8,
                                     new_token_rows=True))
    from safetensors.numpy import load_file

    rows = [k for k in load_file(str(tmp_path / "qa2" / "adapter_model.safetensors")) if "trainable_tokens" in k]
    assert rows  # only the new rows are stored
    old = TreeGenerator(tiny_model["base"], tiny_model["bt"], tiny_model["qa"])
    new = TreeGenerator(tmp_path / "base2", tiny_model["bt"], tmp_path / "qa2")
    command = "Black Samurai, zorblax take brown stack 1 and go home"
    new.read_query("how many zorblax cherries?")  # the qa adapter ran: bt must not see its rows
    assert new.generate(command).program == old.generate(command).program
