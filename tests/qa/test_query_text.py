"""The qa adapter's query language: closed, round-trips, spelled in the shipped tokenizer's words."""
from __future__ import annotations

import json
from importlib import resources

import pytest

from llm_mars.qa.query_text import QUERIES, parse_query, query_ebnf, query_text, query_words
from llm_mars.qa.questions import Query, QuestionError, parse_question


def test_every_query_round_trips_and_names_who_and_when_from_the_question():
    for (kind, subject, param), text in QUERIES.items():
        q = parse_query(text, "How is Orange Shogun doing at 40 s?")
        assert (q.kind, q.subject, q.param, q.at_s) == (kind, subject, param, 40.0)
        about_team = kind in ("score", "compare") or (kind, subject) == ("location", "opponent")
        assert q.robot == (None if about_team else "orange_shogun")
        assert query_text(kind, subject, param) == text
    assert len(set(QUERIES.values())) == len(QUERIES) == 42


def test_queries_agree_with_the_keyword_parser_on_plain_questions():
    cases = {
        "How many pink layers does the samurai hold?": "count layers pink",
        "Where was opponent 2 last seen at 12 s?": "location opponent 2",
        "Who collected more cherries, Black Samurai or Orange Shogun?": "compare cherries collected",
        "How many points come from the basket?": "score from basket",
        "Why did Orange Shogun stop at 40 s?": "why failed",
    }
    for question, text in cases.items():
        assert parse_query(text, question) == parse_question(question)


def test_a_text_that_is_no_query_is_refused_by_name():
    with pytest.raises(QuestionError, match="'count apples' is not a query"):
        parse_query("count apples", "How many apples?")
    with pytest.raises(QuestionError, match="no query for kind 'count'"):
        query_text("count", "apples")


def test_the_shipped_tokenizer_has_every_query_word():
    vocab = json.loads(resources.files("llm_mars.data").joinpath("model", "base", "tokenizer.json").read_text())
    assert set(query_words()) <= set(vocab["model"]["vocab"])


def test_the_grammar_admits_exactly_the_queries():
    xgr = pytest.importorskip("xgrammar")
    grammar = xgr.Grammar.from_ebnf(query_ebnf())
    words = query_words()
    vocab = [" " + w for w in words] + ["<eos>"]
    compiled = xgr.GrammarCompiler(xgr.TokenizerInfo(vocab, stop_token_ids=[len(words)])).compile_grammar(grammar)
    for text in list(QUERIES.values()) + ["count layers", "score from", "why"]:
        m = xgr.GrammarMatcher(compiled)
        ok = all(m.accept_token(words.index(w)) for w in text.split()) and m.accept_token(len(words))
        assert ok == (text in QUERIES.values()), text


def test_query_objects_are_answerable_by_kind():
    q = parse_query("state funny", "Did the shogun do the funny action?")
    assert q == Query("state", "funny_action", "orange_shogun", None, None)
