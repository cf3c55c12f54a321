"""Suite-wide options and fixtures: ``--runslow`` runs the long variants (tests marked ``slow``), skipped by
default; ``tiny_model`` is a base + bt + qa adapters trained for a few steps once per session (seconds)."""
from __future__ import annotations

import os

# The golden corpus (replay/) pins float64 results bit for bit, and numpy picks its vectorized maths by
# CPU class: AVX2 (X86_V3) and AVX-512 (X86_V4) machines differ in the last bit, which a particle filter
# carries on. The corpus is pinned on X86_V3 paths, so the suite runs on them everywhere; this must be
# set before numpy is first imported (a machine without AVX-512 is unaffected).
os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", "X86_V4 AVX512_ICL AVX512_SPR")

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

from llm_mars.llm.model import ModelConfig  # noqa: E402
from llm_mars.training import BaseTrainConfig, train_bt, train_base, train_qa  # noqa: E402


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--runslow", action="store_true", default=False,
                     help="also run the long variants (tests marked slow)")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="long variant: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


TINY = ModelConfig(hidden_size=32, num_layers=1, num_heads=2, intermediate_size=64, max_positions=256)


@pytest.fixture(scope="session")
def tiny_model(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("tiny_lm")
    base_info = train_base(BaseTrainConfig(out_dir=str(root / "base"), n_bt_samples=300, n_qa_samples=60,
                                           model=TINY, max_steps=8, batch_size=8, warmup_steps=2))
    bt_info = train_bt(str(root / "base"), str(root / "bt"), max_steps=3, n_samples=40, batch_size=8)
    qa_info = train_qa(str(root / "base"), str(root / "qa"), max_steps=3, n_samples=40, batch_size=8)
    return {"root": root, "base": root / "base", "bt": root / "bt", "qa": root / "qa",
            "infos": (base_info, bt_info, qa_info)}  # type: ignore[dict-item]
