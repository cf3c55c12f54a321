from __future__ import annotations

import json
from collections import Counter

import pytest

import numpy as np

from llm_mars.dataset.qa_samples import (
    ADDED_TYPES, COMPARE_WORDS, FAMILIES, QAConfig, blind_family, family_d, generate_qa_samples, make_sample,
    query_robot, samples_from_matches, write_jsonl,
)
from llm_mars.dataset.qa_paraphrase import KERNELS, ROUNDS
from llm_mars.qa.context import contexts_at
from llm_mars.qa.query_text import parse_query
from llm_mars.qa.grader import grade, truth
from llm_mars.qa.questions import QuestionError, parse_question
from llm_mars.qa.reference import answer_from_facts, answer_query
from llm_mars.synthetic.qa_match import synthetic_match
from tests.qa.records import S, hand_match


@pytest.fixture(scope="module")
def samples():
    return generate_qa_samples(QAConfig(n_samples=1500, synthetic_matches=4, seed=3))


def test_samples_have_the_training_format_and_every_kind(samples):
    keys = {"context", "question", "answer", "query", "kind", "family", "split", "subject", "robot", "at_s",
            "when_named", "match", "param", "new_wording"}
    assert all(set(s) == keys for s in samples)
    assert all(isinstance(s["context"], str) and s["context"].startswith("<qa>") for s in samples)
    kinds = Counter(s["kind"] for s in samples)
    assert set(kinds) == {"count", "state", "location", "why_failed", "doing", "score", "next", "compare"}
    assert min(kinds.values()) > 60  # kinds are drawn evenly (compare only in team contexts)


def test_held_out_split_is_by_paraphrase_family(samples):
    by_split: dict[str, set[str]] = {"train": set(), "test": set()}
    for s in samples:
        by_split[str(s["split"])].add(str(s["family"]))
    assert by_split["train"] and by_split["test"] and not (by_split["train"] & by_split["test"])
    assert all(f.endswith(".C") for f in by_split["test"])
    test_questions = {s["question"] for s in samples if s["split"] == "test"}
    train_questions = {s["question"] for s in samples if s["split"] == "train"}
    assert not (test_questions & train_questions)
    share = sum(s["split"] == "test" for s in samples) / len(samples)
    assert 0.07 < share < 0.2


def test_every_template_question_reads_back_and_the_answer_is_the_graded_truth(samples):
    # The keyword parser reads the fixed families; the engine's (P) and family T's wordings are for the model.
    fixed = [s for s in samples if str(s["family"])[-1] in "ABC"]
    assert len(fixed) > 500
    for s in fixed:
        q = parse_question(str(s["question"]))
        robot = query_robot(str(s["kind"]), str(s["subject"]), s["robot"], str(s["question"]))  # type: ignore
        assert (q.kind, q.subject, q.robot, q.param) == (s["kind"], s["subject"], robot, s["param"]), s["question"]
        assert answer_from_facts(str(s["context"]), str(s["question"])) == s["answer"]
        assert grade(str(s["answer"]), truth(q, str(s["context"])), str(s["context"])).correct


def test_generation_is_deterministic_and_writes_jsonl(tmp_path):
    cfg = QAConfig(n_samples=40, synthetic_matches=2, seed=5)
    a, b = generate_qa_samples(cfg), generate_qa_samples(cfg)
    assert a == b and a != generate_qa_samples(QAConfig(n_samples=40, synthetic_matches=2, seed=6))
    path = tmp_path / "qa.jsonl"
    assert write_jsonl(a, path) == 40
    assert [json.loads(line) for line in path.read_text().splitlines()] == a


def test_samples_from_given_records():
    out = samples_from_matches([("hand", hand_match())], 30, QAConfig(seed=1, points_per_match=6))
    assert {s["match"] for s in out} == {"hand"} and len(out) == 30
    held = [s for s in out if s["kind"] == "count" and s["subject"] == "cherries_collected" and s["robot"]]
    for s in held:
        assert s["answer"].rstrip(".").endswith(("0 cherries", "4 cherries"))


def test_templates_of_every_family_parse_with_their_slots():
    slots = {"robot": "Orange Shogun", "when": " at 12 s", "color": "pink", "part": "the basket", "opp": "opponent 2",
             "verb": "collected", "inf": "collect", "noun": "cherries", "a": "Black Samurai", "b": "Orange Shogun",
             "plate": "plate 4"}
    for (kind, subject), families in FAMILIES.items():
        for family in families:
            for template in family:
                q = parse_question(template.format(**slots))
                assert (q.kind, q.at_s) == (kind, 12.0), template
                if kind not in ("compare", "score") and subject != "opponent" and "{robot}" in template:
                    assert q.robot == "orange_shogun", template
                if subject == "plate":
                    assert q.param == "4", template
                assert q.subject == ("cherries_collected" if kind == "compare" else subject), template


def test_synthetic_matches_vary_with_the_seed():
    a, b = synthetic_match(0), synthetic_match(1)
    assert a == synthetic_match(0) and a != b
    trees = [{r.event.xml for r in m if r.topic.endswith("/bt/tree")} for m in (a, b)]
    assert trees[0] != trees[1]  # other stacks, plates and support


def test_the_query_of_every_sample_is_the_question_as_meant(samples):
    for s in samples:
        q = parse_query(str(s["query"]), str(s["question"]))
        robot = query_robot(str(s["kind"]), str(s["subject"]), s["robot"], str(s["question"]))  # type: ignore
        assert (q.kind, q.subject, q.robot, q.param) == (s["kind"], s["subject"], robot, s["param"]), s["question"]
        assert answer_query(q, str(s["context"])) == s["answer"]


def test_the_paraphrase_engine_varies_wordings_and_keeps_slots_filled(samples):
    engine = [str(s["question"]) for s in samples if str(s["family"]).endswith(".P")]
    assert len(engine) > 400 and len(set(engine)) > 0.9 * len(engine)
    assert not any("{" in q or "}" in q for q in engine)
    # Wordings the keyword parser does not read are there: the engine is not the parser's mirror.
    unread = 0
    for q in engine:
        try:
            parse_question(q)
        except QuestionError:
            unread += 1
    assert unread > 0


def test_blind_family_d_covers_every_question_type_and_is_only_drawn_on_request():
    d = family_d()
    keys = {f"{k}.{s}" for k, s in FAMILIES if k != "compare"} | {f"compare.{s}" for s in COMPARE_WORDS}
    assert set(d) == keys - ADDED_TYPES and all(len(v) >= 4 for v in d.values())
    rng = np.random.default_rng(0)
    records = synthetic_match(1)
    times = [5 * S, 20 * S]
    contexts = contexts_at(records, times)
    drawn = [make_sample(rng, contexts, times, "m", 0.5, family="D") for _ in range(60)]
    assert all(s["split"] == "test" and str(s["family"]).endswith(".D") for s in drawn)
    assert not any(f"{s['kind']}.{s['subject']}" in ADDED_TYPES for s in drawn)
    assert not any("{" in str(s["question"]) for s in drawn)


def test_no_engine_wording_is_a_held_out_template():
    blind = {t.lower().rstrip("?. ") for ts in family_d().values() for t in ts}
    for key in KERNELS:
        engine = {k for kernels in ROUNDS for form in kernels.get(key, ()) for k in form}
        assert not {t.lower().rstrip("?. ") for t in FAMILIES[key][2]} & {k.lower().rstrip("?. ") for k in engine}, key
        # The wordings added after the first evaluation on D must not be D's (the first set was written before),
        # and the fourth round's none of E's or F's either.
        added = {k.lower().rstrip("?. ") for kernels in ROUNDS[1:] for form in kernels.get(key, ()) for k in form}
        assert not blind & added, key
        later = {t.lower().rstrip("?. ") for letter in ("E", "F") for ts in blind_family(letter).values() for t in ts}
        fourth = {k.lower().rstrip("?. ") for form in ROUNDS[3].get(key, ()) for k in form}
        assert not later & fourth, key


@pytest.mark.parametrize("letter", ["T", "U"])
def test_training_file_families_cover_every_type_and_share_no_wording_with_a_held_out_family(letter):
    t = blind_family(letter)
    keys = {f"{k}.{s}" for k, s in FAMILIES if k != "compare"} | {f"compare.{s}" for s in COMPARE_WORDS}
    assert set(t) == keys - ADDED_TYPES and all(len(v) >= 4 for v in t.values())
    norm = lambda x: x.lower().rstrip("?. ")  # noqa: E731
    held_out = {norm(x) for fams in FAMILIES.values() for x in fams[2]}
    held_out |= {norm(x) for letter in ("D", "E", "F") for ts in blind_family(letter).values() for x in ts}
    assert not held_out & {norm(x) for ts in t.values() for x in ts}
