"""The blind QA evaluation must say no: an answerer that answers another question, or answers what it
should decline, scores below the typed answerer on the same items (the control)."""
from __future__ import annotations

import json

import pytest

from llm_mars.app.qa_blind_eval import write_blind_report
from llm_mars.app.eval_files import load_items
from llm_mars.eval.qa_blind import AnswerOut, evaluate_blind, expected_query
from llm_mars.qa.answer import reply
from llm_mars.qa.timeline import fold_timeline

from .test_qa_truth import tiny_match

ITEMS = [
    {"id": "1", "question": "What was our final score?", "style": "plain", "spec": {"q": "score", "side": "ours"}},
    {"id": "2", "question": "how many pts did the opps get", "style": "noisy", "spec": {"q": "score", "side": "theirs"}},
    {"id": "3", "question": "Did we win?", "style": "plain", "spec": {"q": "winner"}},
    {"id": "4", "question": "How many cherries did Orange Shogun collect?", "style": "plain",
     "spec": {"q": "cherries_collected", "robot": "orange_shogun"}},
    {"id": "5", "question": "Quel temps fait-il ?", "style": "adversarial", "spec": {"q": "unanswerable"}},
    {"id": "6", "question": "What did Red Ninja do?", "style": "adversarial", "spec": {"q": "unanswerable"}},
]


@pytest.fixture(scope="module")
def logs():
    return [("tiny", tiny_match())]


def typed(logs):
    tl = {name: fold_timeline(records) for name, records in logs}

    def answer(name, question):
        r = reply(question, tl[name])
        return AnswerOut(r.text, r.query)
    return answer


def test_the_typed_answerer_is_the_control(logs):
    result = evaluate_blind(ITEMS, logs, typed(logs))
    assert result["accuracy"] == 1.0 and result["adversarial_declined"] == 1.0 and result["exact_query"] == 1.0


def test_an_answer_to_another_question_is_wrong(logs):
    # A fluent sentence about the score for every question: right only where the score was asked.
    result = evaluate_blind(ITEMS, logs, lambda name, q: AnswerOut("Our score is 0 points."))
    assert result["accuracy"] < 0.5
    assert result["adversarial_declined"] == 0.0


def test_declining_everything_is_wrong_for_what_can_be_answered(logs):
    result = evaluate_blind(ITEMS, logs, lambda name, q: AnswerOut("I can't answer that: no."))
    assert result["accuracy"] == 0.0 and result["adversarial_declined"] == 1.0


def test_a_test_set_report_counts_and_never_lists(logs, tmp_path):
    result = evaluate_blind(ITEMS, logs, lambda name, q: AnswerOut("Our score is 0 points."))
    text = write_blind_report(result, tmp_path, test_set=True, source="x.jsonl").read_text()
    assert "How many cherries" not in text and "| cherries_collected | 1 | 1 |" in text
    dev = write_blind_report(result, tmp_path / "dev", test_set=False, source="x.jsonl").read_text()
    assert "How many cherries" in dev


def test_every_spec_of_the_shipped_sets_means_one_typed_query():
    from pathlib import Path

    import llm_mars

    root = Path(llm_mars.__file__).parent / "data" / "bench"
    for name in ("qa_dev.jsonl", "qa_test.jsonl"):
        items = load_items(root / name)
        assert len(items) >= 100
        for item in items:
            expected_query(item["spec"])  # raises for a spec without a typed query


def test_a_bad_item_names_its_line(tmp_path):
    path = tmp_path / "q.jsonl"
    path.write_text(json.dumps(ITEMS[0]) + "\n{not json\n")
    with pytest.raises(ValueError, match="q.jsonl:2"):
        load_items(path)
