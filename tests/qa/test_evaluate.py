"""The QA evaluation: held-out wordings over logs, graded against the log's truth."""
from __future__ import annotations

import json

import pytest

from llm_mars.app.qa_eval import QAEvalConfig, evaluate_qa, write_report
from llm_mars.log import LogWriter
from llm_mars.log.errors import NotALogError
from llm_mars.qa.questions import Query
from llm_mars.qa.reference import REFERENCE, QueryAnswerer
from llm_mars.synthetic.qa_match import synthetic_match
from tests.qa.records import hand_match


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    root = tmp_path_factory.mktemp("qa-eval")
    paths = []
    for name, records in (("hand", hand_match()), ("synthetic", synthetic_match(2))):
        path = root / f"{name}.mcap"
        with LogWriter(path) as w:
            for r in records:
                w.write(r.event, r.robot)
        paths.append(path)
    return paths


def test_the_reference_reads_its_own_held_out_family_right(logs):
    result = evaluate_qa(REFERENCE, logs, QAEvalConfig(n_questions=80, families=("C",)))
    assert result["questions"] == 80 and result["answerer"] == "reference"
    assert result["accuracy"] == 1.0 and result["answers_with_invented_facts"] == 0
    assert set(result["by_kind"]) == {"count", "state", "location", "why_failed", "doing", "score", "next",
                                      "compare"}


def test_a_reader_that_gets_questions_wrong_is_graded_wrong(logs):
    always_failures = QueryAnswerer("wrong", lambda q: Query("count", "failures"))
    result = evaluate_qa(always_failures, logs, QAEvalConfig(n_questions=80))
    assert result["accuracy"] < 0.3
    assert result["errors"] and all(e["expected"] != e["got"] or e["missing"] or e["wrong"]
                                    for e in result["errors"])
    assert {"C", "D", "E"} <= set(result["by_family"])


def test_the_same_seed_asks_the_same_questions_and_the_report_is_written(logs, tmp_path):
    cfg = QAEvalConfig(n_questions=30, seed=4)
    a, b = evaluate_qa(REFERENCE, logs, cfg), evaluate_qa(REFERENCE, logs, cfg)
    strip = lambda r: {k: v for k, v in r.items() if k != "seconds_per_question"}  # noqa: E731
    assert strip(a) == strip(b)
    report = write_report(a, tmp_path)
    assert "| **all** | 30 |" in report.read_text()
    assert json.loads((tmp_path / "summary.json").read_text())["questions"] == 30


def test_a_file_that_is_no_match_log_is_named(tmp_path):
    bad = tmp_path / "empty.mcap"
    with LogWriter(bad):
        pass
    with pytest.raises(NotALogError, match="no RunStarted"):
        evaluate_qa(REFERENCE, [bad])


def test_the_final_test_family_wrong_answers_are_counted_not_written(tmp_path):
    import json

    from llm_mars.app.qa_eval import write_report

    err = {"question": "Q?", "expected": "a", "got": "b"}
    result = {"answerer": "qa", "questions": 2, "families": ["E", "F"], "logs": [], "by_kind": {},
              "accuracy": 0.0, "by_family": {}, "exact_sentence": 0.0, "answers_with_invented_facts": 0,
              "seconds_per_question": 0.0,
              "errors": [{**err, "question": "secret F wording?", "family": "count.failures.F"},
                         {**err, "question": "open E wording?", "family": "count.failures.E"}]}
    report = write_report(result, tmp_path).read_text()
    assert "secret F wording" not in report and "open E wording" in report
    assert "not listed: 1, kept blind" in report
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert [e["family"] for e in summary["errors"]] == ["count.failures.E"]
    assert summary["final_test_errors_not_listed"] == 1
