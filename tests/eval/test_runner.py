from __future__ import annotations

import json

import pytest

from llm_mars.app.eval_runner import (
    EvalInputError,
    check_reference_trees,
    evaluate,
    reference_tree_ids,
    reference_trees_dir,
    regrade_logs,
)
from llm_mars.app.eval_files import load_bench
from llm_mars.eval.bench_format import shipped_bench_path
from llm_mars.eval.report import SEED_AVERAGE_PCT

from .fakes import fake_simulate

NUMBERS = ("by_task_count", "average_1_6_pct", "overall_pct", "valid_tree_rate_pct", "tasks", "items")


def _bench(tmp_path, ids):
    wanted = set(ids)
    lines = [l for l in shipped_bench_path().read_text().splitlines() if json.loads(l)["id"] in wanted]
    p = tmp_path / "bench.jsonl"
    p.write_text("\n".join(lines) + "\n")
    return p


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref")
    return out, check_reference_trees(out, simulate=fake_simulate)


def test_reference_trees_reach_100_percent_on_both_measures_with_a_faithful_sim(reference_run):
    _, summary = reference_run
    assert summary["items"] == len(reference_tree_ids())
    assert summary["overall_pct"] == {"structural": 100.0, "execution": 100.0}
    assert summary["average_1_6_pct"] == {"structural": 100.0, "execution": 100.0}
    assert summary["valid_tree_rate_pct"] == 100.0


def test_one_call_writes_report_plot_json_and_logs(reference_run):
    out, summary = reference_run
    assert json.loads((out / "summary.json").read_text())["overall_pct"] == summary["overall_pct"]
    md = (out / "report.md").read_text()
    assert "| **average 1..6** | | **100.0%** | **100.0%** | 79.28% |" in md
    assert (out / "accuracy.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.stem for p in (out / "logs").glob("*.mcap")) == reference_tree_ids()
    assert summary["seed_average_pct"] == SEED_AVERAGE_PCT


def test_regrade_from_logs_alone_gives_the_same_numbers(reference_run, tmp_path):
    out, summary = reference_run
    again = regrade_logs(out / "logs", shipped_bench_path(), tmp_path, ids=reference_tree_ids())
    assert {k: again[k] for k in NUMBERS} == {k: summary[k] for k in NUMBERS}
    assert [i["structural"] for i in again["per_item"]] == [i["structural"] for i in summary["per_item"]]
    assert [i["execution"] for i in again["per_item"]] == [i["execution"] for i in summary["per_item"]]
    assert (tmp_path / "report.md").exists()


def test_a_tree_missing_a_task_lowers_both_measures_and_regrade_agrees(tmp_path):
    bench = _bench(tmp_path, ["t2_01", "t1_05"])
    trees = tmp_path / "trees"
    trees.mkdir()
    ref = reference_trees_dir()
    (trees / "t1_05.xml").write_text((ref / "t1_05.xml").read_text())
    (trees / "t2_01.xml").write_text((ref / "t2_01.xml").read_text().replace(
        '<RetryUntilSuccessful num_attempts="3"><GoTo place="wp_3"/></RetryUntilSuccessful>', ""))
    summary = evaluate(bench, tmp_path / "out", trees_dir=trees, simulate=fake_simulate)
    assert summary["by_task_count"]["2"]["structural"] == 50.0
    assert summary["by_task_count"]["2"]["execution"] == 50.0
    assert summary["by_task_count"]["1"]["execution"] == 100.0
    assert summary["average_1_6_pct"]["structural"] == 75.0  # mean of the counts present
    again = regrade_logs(tmp_path / "out" / "logs", bench)
    assert {k: again[k] for k in NUMBERS} == {k: summary[k] for k in NUMBERS}


def test_generator_latency_and_invalid_trees(tmp_path):
    bench = _bench(tmp_path, ["t1_05", "t1_06"])
    good = (reference_trees_dir() / "t1_05.xml").read_text()
    ticks = iter([0.0, 1.5, 10.0, 10.25])

    def generate(command: str, team: str) -> dict[str, str]:
        if "funny" in command:
            return {"black_samurai": good, "orange_shogun": good}
        return {"black_samurai": '<root BTCPP_format="4"><BehaviorTree ID="black_samurai"><Annonce/></BehaviorTree></root>'}

    summary = evaluate(bench, tmp_path / "out", generator=generate, simulate=fake_simulate, clock=lambda: next(ticks))
    assert summary["valid_tree_rate_pct"] == 50.0
    assert summary["latency_s"]["n"] == 2 and summary["latency_s"]["max"] == 1.5
    per = {i["id"]: i for i in summary["per_item"]}
    assert per["t1_05"]["execution_pct"] == 100.0 and per["t1_06"]["execution_pct"] == 0.0
    assert "unknown node 'Annonce'" in per["t1_06"]["problems"][0]
    assert not (tmp_path / "out" / "logs" / "t1_06.mcap").exists()
    again = regrade_logs(tmp_path / "out" / "logs", bench)
    assert {k: again[k] for k in NUMBERS + ("latency_s",)} == {k: summary[k] for k in NUMBERS + ("latency_s",)}


def test_structural_only_without_a_simulator_and_input_errors(tmp_path):
    bench = _bench(tmp_path, ["t1_05", "t1_06"])
    summary = evaluate(bench, tmp_path / "out", trees_dir=reference_trees_dir())
    assert summary["by_task_count"]["1"]["execution"] is None
    per = {i["id"]: i for i in summary["per_item"]}
    assert per["t1_06"]["problems"] == ["no tree file t1_06.xml"] and per["t1_05"]["structural_pct"] == 100.0
    with pytest.raises(EvalInputError, match="exactly one source"):
        evaluate(bench, tmp_path / "o2")
    with pytest.raises(EvalInputError, match="no benchmark items with id nope"):
        evaluate(bench, tmp_path / "o3", trees_dir=reference_trees_dir(), ids=["nope"])
    assert len(load_bench(bench)) == 2


def test_a_shipped_benchmark_is_named_by_its_place_in_the_package_not_the_machine():
    from llm_mars.app.eval_runner import shown_path
    from llm_mars.eval.bench_format import shipped_bench_path

    assert shown_path(shipped_bench_path()) == "llm_mars/data/bench/seed60.jsonl"
    assert shown_path("elsewhere/my_bench.jsonl") == "elsewhere/my_bench.jsonl"


def test_what_generate_would_ask_back_is_counted_by_kind(tmp_path):
    bench = _bench(tmp_path, ["t1_05", "t1_06"])
    good = (reference_trees_dir() / "t1_05.xml").read_text()

    class Asking:
        def __call__(self, command: str, team: str) -> dict[str, str]:
            return {"black_samurai": good, "orange_shogun": good}

        def would_ask(self, command: str, team: str) -> str | None:
            return "unknown_word" if "funny" in command else None

    summary = evaluate(bench, tmp_path / "out", generator=Asking())
    assert summary["clarification"] == {"would_ask": 1, "commands": 2, "would_ask_pct": 50.0,
                                        "by_kind": {"unknown_word": 1}}
    assert "would ask back before reading 1 of 2 commands (50.0%: unknown_word 1)" in \
        (tmp_path / "out" / "report.md").read_text()
    plain = evaluate(bench, tmp_path / "o2", generator=lambda c, t: {"black_samurai": good})
    assert plain["clarification"]["would_ask"] == 0 and plain["clarification"]["by_kind"] == {}
