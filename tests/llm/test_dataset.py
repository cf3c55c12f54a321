from __future__ import annotations

from llm_mars.dataset.bt_samples import DatasetConfig, generate_samples, read_jsonl, write_jsonl
from llm_mars.dataset.paraphrase import family_split
from llm_mars.llm.program import parse_program


def test_generation_is_seeded_and_reproducible(tmp_path) -> None:
    a = generate_samples(DatasetConfig(n_samples=50, seed=3))
    b = generate_samples(DatasetConfig(n_samples=50, seed=3))
    c = generate_samples(DatasetConfig(n_samples=50, seed=4))
    assert a == b
    assert [s["command"] for s in a] != [s["command"] for s in c]
    path = write_jsonl(a, tmp_path / "d.jsonl")
    assert read_jsonl(path) == a


def test_samples_have_1_to_6_tasks_and_programs_that_parse() -> None:
    samples = generate_samples(DatasetConfig(n_samples=300, seed=1))
    counts = {s["n_tasks"] for s in samples}
    assert counts == {1, 2, 3, 4, 5, 6}
    for s in samples:
        prog = parse_program(str(s["program"]))
        assert len(prog.tasks()) == s["n_tasks"] == len(s["tasks"])  # type: ignore[arg-type]


def test_held_out_split_shares_no_phrasing_family_with_train() -> None:
    train = generate_samples(DatasetConfig(n_samples=400, seed=0, split="train"))
    test = generate_samples(DatasetConfig(n_samples=200, seed=0, split="test"))
    train_fams = {f for s in train for f in s["families"]}  # type: ignore[union-attr]
    test_fams = {f for s in test for f in s["families"]}  # type: ignore[union-attr]
    split_test_fams = {f for f in test_fams if not f.endswith("~shared")}
    assert len(split_test_fams) > 50  # the held-out phrasings are many and really used
    assert not split_test_fams & train_fams


def test_family_split_keeps_a_quarter_for_test() -> None:
    train, test = family_split("go_to", 12, seed=0)
    assert len(test) == 3 and len(train) == 9 and not set(train) & set(test)
    assert family_split("x", 2, seed=0) == ([0, 1], [])


def test_taking_layers_to_a_plate_is_said_as_one_phrase_or_with_it_and_means_take_then_place() -> None:
    """"put brown stack 1 on plate 3" / "take brown stack 1 and put it on plate 3": take_layers, then
    build_cake of any recipe on that plate (such orders were once read as a cherry or a go_to)."""
    samples = generate_samples(DatasetConfig(n_samples=600, seed=2))
    families = {f.split("#")[0] for s in samples for f in s["families"]}  # type: ignore[union-attr]
    assert {"deliver/stack", "deliver/color", "deliver_after_take"} <= families
    seen = 0
    for s in samples:
        if not any(f.startswith(("deliver/", "deliver_after_take")) for f in s["families"]):  # type: ignore[union-attr]
            continue
        tasks = s["tasks"]  # type: ignore[assignment]
        pairs = [(a, b) for a, b in zip(tasks, tasks[1:])  # type: ignore[arg-type]
                 if a["type"] == "take_layers" and b["type"] == "build_cake" and a["robot"] == b["robot"]
                 and b["params"]["recipe"] == "any"]
        assert pairs, s["command"]
        plate_said = [b["params"]["plate"].split("_")[1] for _, b in pairs]
        assert any(n in str(s["command"]) or w in str(s["command"]).lower()
                   for n in plate_said for w in ("one", "two", "three", "four", "five", "first", "second",
                                                 "third", "fourth", "fifth")), s["command"]
        seen += 1
    assert seen > 30


def test_a_stack_is_a_quarter_of_the_places_to_go_to() -> None:
    """Going to a stack is drawn twice as often as another place ("go to the brown stack 1" was
    read as taking it, next to the many take_layers orders that name a stack)."""
    samples = generate_samples(DatasetConfig(n_samples=1500, seed=5))
    places = [str(t["params"]["place"]) for s in samples for t in s["tasks"] if t["type"] == "go_to"]  # type: ignore
    share = sum(p.startswith("stack_") for p in places) / len(places)
    assert len(places) > 300 and 0.19 < share < 0.31
    kinds = {p.split("_")[0] for p in places}
    assert kinds == {"plate", "opponent", "stack", "support", "basket", "center", "wp"}
