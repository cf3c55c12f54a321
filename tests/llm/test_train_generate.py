"""The training and generation path on a tiny model trained for a few steps (the path must not rot)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from llm_mars.bt.library import robot_library
from llm_mars.bt.validate import load_document
from llm_mars.llm.generate import CommandRefused, DecodingConfig, TreeGenerator
from llm_mars.llm.model import folder_hash


@pytest.fixture(scope="module")
def gen(tiny_model: dict[str, Path]) -> TreeGenerator:
    return TreeGenerator(tiny_model["base"], tiny_model["bt"], tiny_model["qa"])


def test_checkpoints_carry_config_and_provenance(tiny_model: dict[str, Path]) -> None:
    base = json.loads((tiny_model["base"] / "train_info.json").read_text())
    bt = json.loads((tiny_model["bt"] / "train_info.json").read_text())
    assert base["kind"] == "base" and base["steps"] == 8 and base["config"]["data_seed"] == 0
    assert base["config"]["model"]["hidden_size"] == 32 and base["hash"] == folder_hash(tiny_model["base"])
    assert bt["kind"] == "bt" and bt["base_hash"] == base["hash"] and bt["steps"] == 3
    for name in ("bt", "qa"):
        assert {"adapter_config.json", "adapter_model.safetensors"} <= {p.name for p in tiny_model[name].iterdir()}


def test_even_an_untrained_model_writes_valid_trees_under_the_grammar(gen: TreeGenerator) -> None:
    lib = robot_library()
    for cmd in ("Black Samurai, take the pink stack 2 and go home",
                "orange shogun: collect 5 cherries from the north support, then fill the basket"):
        out = gen.generate(cmd)
        assert set(out.trees) == {"black_samurai", "orange_shogun"}
        for robot, doc in out.trees.items():
            assert list(load_document(doc, lib).trees) == [robot]
        assert out.adapter_id == "bt" and out.adapter_hash == folder_hash(gen.adapters["bt"][0])
        assert out.base_hash == gen.base_hash and out.decoding["grammar"] == "per_command"
        assert out.n_tokens >= 3 and out.latency_s > 0  # at least an assignee, a task and <eos>


def test_per_command_grammar_keeps_values_to_those_mentioned(gen: TreeGenerator) -> None:
    out = gen.generate("black samurai, put a cake on plate 4")
    plates = {t["params"].get("plate") for t in out.tasks if "plate" in t["params"]}  # type: ignore[union-attr]
    assert plates <= {"plate_4"}


def test_adapters_switch_and_answer_returns_text(gen: TreeGenerator) -> None:
    assert gen.set_adapter("qa") < 0.05 and gen.active == "qa"
    assert isinstance(gen.answer("score = 42 ; time left = 10", "what is the score?"), str)
    gen.set_adapter("bt")
    with pytest.raises(KeyError, match="no adapter 'xx'"):
        gen.set_adapter("xx")


@pytest.mark.parametrize("bad", ["", "   ", b"\xff\xfe\x00\x01", "\x00\x01\x02\x03\x04", "hello how are you", 42])
def test_commands_without_any_task_are_refused(gen: TreeGenerator, bad: object) -> None:
    with pytest.raises(CommandRefused):
        gen.generate(bad)


def test_no_grammar_mode_reports_unparsable_output_as_refusal(tiny_model: dict[str, Path]) -> None:
    g = TreeGenerator(tiny_model["base"], tiny_model["bt"], None, decoding=DecodingConfig(grammar="none",
                                                                                        max_new_tokens=6))
    try:
        out = g.generate("black samurai go home")
        assert out.decoding["grammar"] == "none"
    except CommandRefused as e:
        assert "does not parse" in e.reason


def test_generation_becomes_one_tree_event_per_robot_with_provenance(gen: TreeGenerator) -> None:
    out = gen.generate("orange shogun, go home")
    events = out.events(command_id=3, t_ns=1_000)
    assert [e.robot for e in events] == ["black_samurai", "orange_shogun"]
    assert all(e.base_hash == gen.base_hash and e.adapter_id == "bt" and e.command_id == 3 for e in events)
    assert events[1].xml == out.trees["orange_shogun"] and events[0].decoding["strategy"] == "greedy"


def test_package_exports_the_public_api() -> None:
    import llm_mars.llm as llm

    assert llm.TreeGenerator is TreeGenerator and llm.CommandRefused is CommandRefused


def test_answers_are_detokenized() -> None:
    from llm_mars.llm.generate import detokenize

    assert detokenize("at 3 1 . 5 s , black samurai holds 1 0 cherries .".split()) == \
        "at 31.5 s, black samurai holds 10 cherries."


def test_clauses_read_as_none_add_no_task_and_a_command_of_none_is_refused(gen: TreeGenerator,
                                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    from llm_mars.llm.generate import _ReadProgram
    from llm_mars.llm.program import parse_program

    def read(text: str, team: str) -> _ReadProgram:
        prog = "none" if "radio" in text.lower() else "black_samurai return_home"
        return _ReadProgram(parse_program(prog), None, False, 0, 2, prog)

    monkeypatch.setattr(gen, "_read_program", read)
    out = gen.generate("Samurai, radio check. Samurai, go home.")
    assert out.program == "black_samurai return_home" and out.extras.get("parts") is None  # one part kept
    with pytest.raises(CommandRefused, match="no order"):
        gen.generate("Samurai, radio check.")
