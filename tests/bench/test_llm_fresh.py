"""`bench llm` times a fresh `llm-mars generate` process beside the resident model."""
from __future__ import annotations

import pytest

from llm_mars.llm import default_model_available

pytestmark = pytest.mark.skipif(not default_model_available(), reason="no shipped weights in llm_mars/data/model")


def test_a_fresh_generate_is_timed_beside_the_resident_one_and_writes_the_same_program() -> None:
    from llm_mars.bench.llm import fresh_generate
    from llm_mars.llm.generate import load_default_model

    out = fresh_generate(load_default_model(), runs=1)
    assert out["fresh_command_runs"] == 1 and out["same_program_as_resident"] is True
    assert 0.0 < out["resident_median_s"] < out["fresh_command_median_s"] <= out["fresh_command_max_s"]
