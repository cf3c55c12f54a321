from __future__ import annotations

import json
from collections import Counter

import pytest

from llm_mars.app.eval_files import load_bench
from llm_mars.eval.bench_format import TASK_TYPES, BenchFormatError, parse_item, shipped_bench_path
from llm_mars.field import load_field


def _write(tmp_path, lines):
    p = tmp_path / "b.jsonl"
    p.write_text("\n".join(l if isinstance(l, str) else json.dumps(l) for l in lines) + "\n")
    return p


GOOD = {"id": "a", "command": "Black Samurai, go to the centre.", "tasks": [{"type": "go_to", "robot": "black_samurai",
                                                                            "place": "center"}]}


def test_defaults_fill_in_team_opponents_seed_order_robot():
    item = parse_item({"id": "x", "command": "c", "tasks": [{"type": "funny_action"}]})
    assert (item.team, item.opponents, item.seed, item.order, item.tasks[0].robot) == ("blue", "none", 0, "any", "any")


def test_unknown_task_type_names_line_and_field(tmp_path):
    bad = dict(GOOD, id="b", tasks=[{"type": "fly_away"}])
    with pytest.raises(BenchFormatError) as e:
        load_bench(_write(tmp_path, [GOOD, "", bad]))
    assert e.value.line == 3 and e.value.where == "tasks[0].type"
    assert "fly_away" in str(e.value) and "b.jsonl:3" in str(e.value)


def test_unknown_parameter_is_an_error_naming_it(tmp_path):
    bad = dict(GOOD, tasks=[{"type": "take_layers", "colour": "brown"}])
    with pytest.raises(BenchFormatError) as e:
        load_bench(_write(tmp_path, [bad]))
    assert e.value.where == "tasks[0].colour" and e.value.line == 1


@pytest.mark.parametrize("task,where", [
    ({"type": "go_to", "place": "kitchen"}, "tasks[0].place"),
    ({"type": "build_cake", "plate": "opponent_plate_1"}, "tasks[0].plate"),
    ({"type": "steal_cake", "from_plate": "plate_1"}, "tasks[0].from_plate"),
    ({"type": "collect_cherries", "support": "support_east"}, "tasks[0].support"),
    ({"type": "take_layers", "stack": "stack_brown_9"}, "tasks[0].stack"),
    ({"type": "take_layers", "robot": "opponent_1"}, "tasks[0].robot"),
])
def test_places_are_checked_against_the_field_vocabulary(task, where):
    with pytest.raises(BenchFormatError) as e:
        parse_item(dict(GOOD, tasks=[task]), "f.jsonl", 7)
    assert e.value.where == where and e.value.line == 7


def test_inconsistent_stack_colour_and_bad_setup_are_errors():
    with pytest.raises(BenchFormatError, match="not brown"):
        parse_item(dict(GOOD, tasks=[{"type": "take_layers", "stack": "stack_pink_1", "color": "brown"}]))
    with pytest.raises(BenchFormatError) as e:
        parse_item(dict(GOOD, setup={"opponent_cakes": {"plate_1": ["brown"]}}))
    assert e.value.where == "setup.opponent_cakes"


def test_duplicate_ids_and_bad_json_report_lines(tmp_path):
    with pytest.raises(BenchFormatError, match="duplicate id 'a' \\(first on line 1\\)"):
        load_bench(_write(tmp_path, [GOOD, GOOD]))
    with pytest.raises(BenchFormatError) as e:
        load_bench(_write(tmp_path, [GOOD, "{not json"]))
    assert e.value.line == 2


def test_item_round_trips_through_its_json():
    item = load_bench(shipped_bench_path())[5]
    assert parse_item(item.to_json()) == item


# -- the shipped benchmark -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def bench():
    return load_bench(shipped_bench_path())


def test_shipped_bench_has_ten_commands_per_task_count(bench):
    assert len(bench) == 60
    assert Counter(i.n_tasks for i in bench) == {n: 10 for n in range(1, 7)}
    assert len({i.command for i in bench}) == 60


def test_shipped_bench_covers_robots_orders_opponents_teams_and_every_task_type(bench):
    robots = Counter(t.robot for i in bench for t in i.tasks)
    assert robots["black_samurai"] >= 20 and robots["orange_shogun"] >= 20 and robots["any"] >= 20
    assert Counter(i.order for i in bench)["sequence"] >= 10
    opp = Counter(i.opponents for i in bench)
    assert opp["patrol"] >= 5 and opp["contest"] >= 5
    assert Counter(i.team for i in bench)["green"] >= 5
    assert set(Counter(t.type for i in bench for t in i.tasks)) == set(TASK_TYPES)
    assert sum(any(t.type == "steal_cake" for t in i.tasks) for i in bench) >= 5


def test_every_steal_has_an_opponent_cake_to_steal(bench):
    for item in bench:
        for t in item.tasks:
            if t.type == "steal_cake":
                assert item.setup is not None and t.from_plate in item.setup.opponent_cakes, item.id


def test_shipped_tasks_fit_what_two_robots_can_do(bench):
    """No stack is asked for twice, no robot collects more than its collector holds, and no robot holds more
    than 3 stacks from explicit take tasks or builds more than 3 legendary cakes (one restack of 3 stacks)."""
    cap = load_field().robot["cherry_capacity"]
    for item in bench:
        stacks = [t.stack for t in item.tasks if t.type == "take_layers" and t.stack]
        assert len(stacks) == len(set(stacks)), item.id
        for robot in ("black_samurai", "orange_shogun"):
            mine = [t for t in item.tasks if t.robot == robot]
            assert sum(t.count or 1 for t in mine if t.type == "collect_cherries") <= cap, item.id
            assert sum(t.type == "take_layers" for t in mine) <= 3, item.id
            legendary = sum(t.type == "build_cake" and t.recipe == "legendary" for t in mine)
            assert legendary <= 3, item.id


def test_shipped_operator_orders_load_and_include_orders_to_take_a_stack_to_a_plate():
    items = load_bench(shipped_bench_path("operators"))
    assert len(items) == 37 and len({i.command for i in items}) == 37
    deliver = [i for i in items if [t.type for t in i.tasks][:2] == ["take_layers", "build_cake"]]
    assert len(deliver) >= 12
    assert sum(t.type == "go_to" for i in items for t in i.tasks) >= 12  # going to a stack is not taking it
