"""Fixtures of the hardening tests: a short match log, a tree generator, the CLI run in-process."""
from __future__ import annotations

import contextlib
import io
import warnings
from dataclasses import dataclass
from pathlib import Path

import pytest

from llm_mars.match import MatchSpec, play_to_log
from llm_mars.replay.corpus import SHORT_TREE  # drive to wp_3, funny action: a match of about 3 s



@pytest.fixture(scope="session")
def short_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real match log of about 3 s of simulation (0.5 s of wall time), written once per session."""
    d = tmp_path_factory.mktemp("hardening_log")
    _, path = play_to_log(MatchSpec(seed=3, opponents="none"), {"black_samurai": SHORT_TREE}, out=d / "short.mcap")
    return path


@dataclass
class CliResult:
    code: int
    out: str
    err: str


def run_cli(argv: list[str]) -> CliResult:
    """``llm-mars ARGV`` in this process (fast), with its output captured."""
    from llm_mars.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as e:  # argparse's usage errors
            code = int(e.code or 0)
    return CliResult(code, out.getvalue(), err.getvalue())


@pytest.fixture(scope="session")
def tree_generator(tmp_path_factory: pytest.TempPathFactory):
    """The shipped model when its weights are in llm_mars/data/model, else a tiny one trained here.

    The tiny model (the recipe of tests/llm/conftest.py, bt adapter only) writes poor programs, but
    what the hardening tests check does not depend on quality: every output goes through the same
    grammar, expansion and validation as the shipped model's. Which one ran is printed and warned.
    """
    from llm_mars.llm.generate import TreeGenerator, default_model_dir, load_default_model

    if (default_model_dir() / "base" / "config.json").is_file():
        print(f"hardening: using the shipped model in {default_model_dir()}")
        return load_default_model()
    from llm_mars.llm.model import ModelConfig
    from llm_mars.training import BaseTrainConfig, train_base, train_bt

    reason = (f"no shipped weights in {default_model_dir()}: the hostile-command tests use a tiny model "
              "trained in-test (refusals and validation are checked as with the shipped one)")
    print("hardening: " + reason)
    warnings.warn(reason, stacklevel=1)
    root = tmp_path_factory.mktemp("hardening_lm")
    tiny = ModelConfig(hidden_size=32, num_layers=1, num_heads=2, intermediate_size=64, max_positions=256)
    train_base(BaseTrainConfig(out_dir=str(root / "base"), n_bt_samples=300, n_qa_samples=60, model=tiny,
                               max_steps=8, batch_size=8, warmup_steps=2))
    train_bt(str(root / "base"), str(root / "bt"), max_steps=3, n_samples=40, batch_size=8)
    return TreeGenerator(root / "base", bt_adapter=root / "bt")
