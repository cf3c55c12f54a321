"""Replaying a recorded match through another adapter: new trees, a new log, a side-by-side comparison."""
from __future__ import annotations

from llm_mars.llm.generate import TreeGenerator
from llm_mars.log import LogReader, LogWriter, read_records
from llm_mars.match import Generation, MatchSpec, run_match
from llm_mars.msgs import AnswerGiven, QuestionAsked, TreeGenerated
from llm_mars.record import ListSink
from llm_mars.replay.adapters import replay_with_adapters

COMMAND = "Black Samurai, go to waypoint 3 and do the funny action."


def test_a_log_replayed_through_a_second_adapter_gives_a_new_log_and_a_comparison(tiny_model, tmp_path):
    gen = TreeGenerator(base_path=tiny_model["base"], bt_adapter=tiny_model["bt"], qa_adapter=tiny_model["qa"])
    g = gen.generate(COMMAND)
    memory = ListSink()
    prov = Generation(model_id=g.model_id, base_hash=g.base_hash, adapter_id="bt-old", adapter_hash="old",
                      decoding=dict(g.decoding))
    run_match(MatchSpec(seed=5, opponents="none", duration_s=3.0), dict(g.trees), memory, command=COMMAND,
              generation={r: prov for r in g.trees})
    end = memory.records[-1].log_time_ns
    recorded = tmp_path / "recorded.mcap"
    with LogWriter(recorded) as log:
        for r in memory.records:
            log.write(r.event, r.robot)
        log.write(QuestionAsked(t_ns=end, question_id=1, text="What is the score?", robot=None, at_ns=end))
        log.write(AnswerGiven(t_ns=end, question_id=1, text="old answer", adapter="qa", adapter_hash="old",
                              context_hash="x"))

    out = tmp_path / "replayed.mcap"
    report = replay_with_adapters(recorded, bt_adapter=str(tiny_model["bt"]), qa_adapter=str(tiny_model["qa"]),
                                  base_model=str(tiny_model["base"]), out=out)
    assert report.new is not None and LogReader(out).run().seed == 5  # re-simulated from the recorded seed
    new_trees = [r.event for r in read_records(out) if isinstance(r.event, TreeGenerated)]
    assert {t.robot for t in new_trees} == {"black_samurai", "orange_shogun"}
    assert all(t.adapter_hash == g.adapter_hash for t in new_trees)  # the replay's adapter is recorded
    assert set(report.tree_diffs) == {"black_samurai", "orange_shogun"}
    assert set(report.new.scores) == set(report.old.scores) == {"blue", "green"}
    assert [a["old"] for a in report.answers] == ["old answer"] and isinstance(report.answers[0]["new"], str)
    text = report.text()
    assert "recorded" in text and "replayed" in text and "Q: What is the score?" in text
