"""The bt adapter's ONNX export writes the programs the torch model writes, and a fresh process that
generates trees never imports torch."""
from __future__ import annotations

import json
import random
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("onnxruntime")

from llm_mars.llm import default_model_dir  # noqa: E402
from llm_mars.llm.ebnf import TokenMatcher  # noqa: E402
from llm_mars.llm.generate import CommandRefused, TreeGenerator  # noqa: E402
from llm_mars.llm.grammar import FULL, command_values, program_ebnf  # noqa: E402
from llm_mars.llm.onnx_bt import (BT_ONNX_NAME, OnnxTreeGenerator, export_bt_onnx, shipped_generator,  # noqa: E402
                                  word_texts)
from llm_mars.qa.query_text import query_ebnf  # noqa: E402

BENCH = Path(__file__).resolve().parents[2] / "llm_mars" / "data" / "bench"
COMMANDS = ("Black Samurai, take stack pink 2, then go home.",
            "Orange Shogun, fill the basket with 6 cherries and wait 12 seconds",
            "both robots: build legendary cakes on plates 1 and 3, then announce a score of 84",
            "Black Samurai, steal the cake on their plate 2 and bring it to plate 4. Orange Shogun, go to waypoint 3",
            "retry 3 times: take brown 1; if it fails go to the center")
SHIPPED = (default_model_dir() / "base" / "config.json").is_file()


def _written(gen: TreeGenerator, command: str, team: str = "blue") -> object:
    """What a generator writes for a command (its confidence to two places: the graphs' float sums may
    differ in the last bits)."""
    try:
        g = gen.generate(command, team=team)  # type: ignore[arg-type]
    except CommandRefused as e:
        return ("refused", str(e))
    return (g.program, g.raw_output, g.tasks, g.decoding, g.n_tokens, g.document,
            [round(c, 2) for c in g.extras["parts_confidence"]])


@pytest.fixture(scope="module")
def exported(tiny_model: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> tuple[TreeGenerator, Path]:
    root = tmp_path_factory.mktemp("onnx_bt")
    for name in ("base", "bt"):
        shutil.copytree(tiny_model[name], root / name)
    gen = TreeGenerator(root / "base", root / "bt")
    export_bt_onnx(gen, root / BT_ONNX_NAME)
    return gen, root


def test_the_export_writes_the_torch_models_programs_and_only_for_its_own_weights(exported) -> None:
    gen, root = exported
    onnx = shipped_generator(root)
    assert isinstance(onnx, OnnxTreeGenerator)
    assert (onnx.base_hash, onnx.adapters["bt"][1]) == (gen.base_hash, gen.adapters["bt"][1])
    for command in COMMANDS:
        assert _written(onnx, command) == _written(gen, command), command
    assert _written(onnx, "Orange Shogun, go home", "green") == _written(gen, "Orange Shogun, go home", "green")
    config = root / "bt" / "adapter_config.json"
    config.write_text(config.read_text() + " ")
    assert shipped_generator(root) is None  # another adapter: the torch path reads the folders


def test_the_torch_free_matcher_admits_what_xgrammar_and_the_whole_word_mask_admit(exported) -> None:
    import numpy as np
    import torch
    import xgrammar as xgr

    gen, _ = exported
    eos = gen.tok.eos_token_id
    rng = random.Random(3)
    ebnfs = [program_ebnf(FULL), query_ebnf()] + [program_ebnf(command_values(c, "blue")) for c in COMMANDS]
    steps = 0
    for ebnf in ebnfs:
        texts = word_texts(ebnf, gen._id_words, eos)
        for _ in range(4):
            ours = TokenMatcher(ebnf, texts, eos)
            theirs = xgr.GrammarMatcher(gen._compiled(ebnf))
            bitmask = xgr.allocate_token_bitmask(1, gen._vocab_size)
            for _ in range(80):
                steps += 1
                theirs.fill_next_token_bitmask(bitmask)
                logits = torch.zeros(gen._vocab_size)
                xgr.apply_token_bitmask_inplace(logits, bitmask)
                logits[~gen._whole_words(ebnf)] = float("-inf")
                want = sorted(int(i) for i in np.flatnonzero(np.isfinite(logits.numpy())))
                assert sorted(ours.allowed()) == want
                if not want:
                    break
                # "none" ends a program at its first word: walks take it only where nothing else is allowed.
                token = rng.choice([t for t in want if gen._id_words[t] != "none"] or want)
                assert ours.accept(token) and theirs.accept_token(token)
                if token == eos:
                    break
    assert steps > 200  # walks that went somewhere


@pytest.mark.skipif(not SHIPPED, reason="no shipped weights in llm_mars/data/model")
def test_the_shipped_export_matches_its_folders() -> None:
    assert (default_model_dir() / BT_ONNX_NAME).is_file(), "no bt.onnx: python -m llm_mars.llm.onnx_bt"
    assert shipped_generator() is not None, \
        "bt.onnx was exported from other weights: re-export it with python -m llm_mars.llm.onnx_bt"


@pytest.mark.skipif(not SHIPPED, reason="no shipped weights in llm_mars/data/model")
def test_onnx_and_torch_write_identical_programs_for_every_benchmark_command() -> None:
    onnx = shipped_generator()
    if onnx is None:
        pytest.skip("bt.onnx missing or stale (test_the_shipped_export_matches_its_folders says which)")
    root = default_model_dir()
    torch_gen = TreeGenerator(root / "base", root / "bt", root / "qa")
    rows = [json.loads(line) for name in ("seed60", "operators")
            for line in (BENCH / f"{name}.jsonl").read_text().splitlines() if line.strip()]
    assert len(rows) >= 90
    differ = [r["command"] for r in rows if _written(onnx, r["command"], r.get("team", "blue")) !=
              _written(torch_gen, r["command"], r.get("team", "blue"))]
    assert differ == []


@pytest.mark.skipif(not SHIPPED, reason="no shipped weights in llm_mars/data/model")
def test_a_fresh_process_generates_trees_without_importing_torch() -> None:
    if shipped_generator() is None:
        pytest.skip("bt.onnx missing or stale")
    code = ("import io, sys, contextlib\n"
            "from llm_mars.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            "    rc = main(['generate', '--json', 'Black Samurai, build a legendary cake on plate 2'])\n"
            "from llm_mars.llm.generate import load_default_model\n"
            "g = load_default_model().generate('Orange Shogun, fill the basket and go home')\n"
            "import json\n"
            "print(json.dumps({'rc': rc, 'program': json.loads(out.getvalue())['program'], 'second': g.program,\n"
            "                  'loaded': sorted(m for m in ('torch', 'transformers', 'peft', 'xgrammar')\n"
            "                                   if m in sys.modules)}))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["rc"] == 0 and result["program"] == "black_samurai build_cake plate 2 legendary"
    assert result["second"].startswith("orange_shogun fill_basket")
    assert result["loaded"] == []
