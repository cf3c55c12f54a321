"""The golden corpus: pinned consumer outputs, checked by replay."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from llm_mars.replay import registry
from llm_mars.replay.golden import GoldenManifestError, load_manifest, record_golden, verify_golden
from llm_mars.synthetic.match_log import SyntheticMatchConfig, write_synthetic_match

REPO_REPLAY = Path(__file__).resolve().parents[2] / "replay"


@pytest.fixture
def corpus(tmp_path) -> Path:
    write_synthetic_match(tmp_path / "match.mcap", SyntheticMatchConfig(duration_s=3.0, seed=11))
    record_golden(tmp_path / "match.mcap", ["dead_reckoning"], tmp_path, note="synthetic")
    return tmp_path


def test_a_recorded_golden_log_verifies(corpus):
    entry = load_manifest(corpus)["logs"][0]
    assert entry["log"] == "match.mcap" and entry["consumers"] == ["dead_reckoning"]
    assert entry["outputs"]["/black_samurai/pose_estimate"]["count"] == 120
    results = verify_golden(corpus)
    assert [(r.log, r.ok, r.problems) for r in results] == [("match.mcap", True, [])]


def test_a_changed_consumer_fails_golden_and_names_the_divergence(corpus, monkeypatch):
    monkeypatch.setitem(registry.CONSUMERS, "dead_reckoning", registry.ConsumerSpec(
        "dead_reckoning", "tests.replay.test_replay", "TweakedDeadReckoning", "gain 1.001"))
    (result,) = verify_golden(corpus)
    assert result.ok is False
    assert "/black_samurai/pose_estimate: same count (120), different content" in result.problems
    assert result.problems[-1].startswith("first divergence from the log's recorded events: "
                                          "/black_samurai/pose_estimate at 0.025 s")


def test_a_changed_log_fails_golden(corpus):
    log = corpus / "match.mcap"
    write_synthetic_match(log, SyntheticMatchConfig(duration_s=3.0, seed=12))
    (result,) = verify_golden(corpus)
    assert not result.ok and result.problems[0].startswith("the log changed")


def test_a_malformed_manifest_is_named(tmp_path):
    (tmp_path / "manifest.json").write_text(json.dumps({"format": 1, "logs": [{"log": "x.mcap"}]}))
    with pytest.raises(GoldenManifestError, match=r"logs\[0\] lacks log_sha256, consumers, outputs"):
        verify_golden(tmp_path)


def test_the_repository_corpus_verifies():
    """The recorded golden matches in replay/ (llm_mars.replay.corpus): their consumers must reproduce them."""
    results = verify_golden(REPO_REPLAY)
    assert len(results) == len(load_manifest(REPO_REPLAY)["logs"]) >= 2
    if any(r.other_cpu for r in results):
        pytest.skip("the corpus was recorded on another CPU class (numpy SIMD targets): "
                    + next(p for r in results for p in r.problems if "SIMD" in p))
    assert all(r.ok for r in results), [r.problems for r in results if not r.ok]
