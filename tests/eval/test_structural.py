from __future__ import annotations

from collections import Counter

import pytest

from llm_mars.app.eval_runner import load_tree_file, reference_tree_ids, reference_trees_dir
from llm_mars.app.eval_files import load_bench
from llm_mars.eval.bench_format import parse_item, shipped_bench_path
from llm_mars.eval.structural import flatten, grade_structural, validate


def doc(black: str = "<AlwaysSuccess/>", orange: str = "<AlwaysSuccess/>", extra: str = "") -> str:
    return (f'<root BTCPP_format="4"><BehaviorTree ID="black_samurai">{black}</BehaviorTree>'
            f'<BehaviorTree ID="orange_shogun">{orange}</BehaviorTree>{extra}</root>')


def trees(xml: str) -> dict[str, str]:
    return {"black_samurai": xml, "orange_shogun": xml}


def item(tasks, order="any", team="blue"):
    return parse_item({"id": "t", "command": "c", "order": order, "team": team, "tasks": tasks})


def passed(it, xml):
    return [g.passed for g in grade_structural(it, trees(xml))]


TAKE_B = {"type": "take_layers", "robot": "black_samurai", "color": "brown"}


def test_task_in_the_tree_passes_and_missing_task_fails():
    it = item([TAKE_B, {"type": "funny_action", "robot": "black_samurai"}])
    assert passed(it, doc('<Sequence><TakeStack stack="stack_brown_3"/></Sequence>')) == [True, False]


def test_task_in_the_wrong_robots_tree_fails_and_any_accepts_either():
    xml = doc(orange='<TakeStack stack="stack_brown_1"/>')
    assert passed(item([TAKE_B]), xml) == [False]
    assert passed(item([dict(TAKE_B, robot="any")]), xml) == [True]


def test_wrong_parameters_fail():
    xml = doc('<Sequence><TakeStack stack="stack_pink_3"/><GoTo place="wp_1"/><Wait seconds="1"/></Sequence>')
    it = item([TAKE_B, {"type": "go_to", "robot": "black_samurai", "place": "wp_2"},
               {"type": "wait", "robot": "black_samurai", "seconds": 2}])
    assert passed(it, xml) == [False, False, False]


def test_sequence_order_is_checked_per_robot():
    tasks = [{"type": "go_to", "robot": "black_samurai", "place": "center"},
             {"type": "funny_action", "robot": "orange_shogun"},
             {"type": "return_home", "robot": "black_samurai"}]
    right = doc('<Sequence><GoTo place="center"/><ReturnHome/></Sequence>', "<FunnyAction/>")
    wrong = doc('<Sequence><ReturnHome/><GoTo place="center"/></Sequence>', "<FunnyAction/>")
    assert passed(item(tasks, "sequence"), right) == [True, True, True]
    assert passed(item(tasks, "any"), wrong) == [True, True, True]
    assert sum(passed(item(tasks, "sequence"), wrong)) == 2  # one of the two black tasks is out of order


def test_two_like_tasks_need_two_nodes():
    it = item([dict(TAKE_B, robot="any"), dict(TAKE_B, robot="any")])
    assert passed(it, doc('<TakeStack stack="stack_brown_3"/>')) == [True, False]
    assert passed(it, doc('<Sequence><TakeStack stack="stack_brown_3"/><TakeLayers color="brown"/></Sequence>')) == [True, True]


LEGEND = {"type": "build_cake", "robot": "orange_shogun", "plate": "plate_3", "recipe": "legendary"}


def test_legendary_cake_needs_three_colours_and_a_restack_before_placing():
    takes = '<TakeStack stack="stack_brown_1"/><TakeStack stack="stack_yellow_1"/><TakeLayers color="pink"/>'
    good = doc(orange=f'<Sequence>{takes}<Restack/><PlaceCake plate="plate_3"/></Sequence>')
    no_restack = doc(orange=f'<Sequence>{takes}<PlaceCake plate="plate_3"/></Sequence>')
    two_colours = doc(orange='<Sequence><TakeStack stack="stack_brown_1"/><TakeStack stack="stack_yellow_1"/>'
                             '<Restack/><PlaceCake plate="plate_3"/></Sequence>')
    wrong_plate = doc(orange=f'<Sequence>{takes}<Restack/><PlaceCake plate="plate_1"/></Sequence>')
    assert passed(item([LEGEND]), good) == [True]
    assert passed(item([LEGEND]), no_restack) == [False]
    assert passed(item([LEGEND]), two_colours) == [False]
    assert passed(item([LEGEND]), wrong_plate) == [False]
    assert passed(item([dict(LEGEND, recipe="any")]), no_restack) == [True]
    assert passed(item([dict(LEGEND, recipe="any")]), doc(orange='<PlaceCake plate="plate_3"/>')) == [False]


def test_cherries_need_collecting_before_dropping_or_filling():
    tasks = [{"type": "cherry_on_cake", "plate": "plate_1"}, {"type": "fill_basket", "count": 5},
             {"type": "collect_cherries", "support": "support_south", "count": 6}]
    assert passed(item(tasks), doc('<Sequence><DropCherry plate="plate_1"/><FillBasket/></Sequence>')) == [False] * 3
    ok = doc('<Sequence><CollectCherries support="support_south"/><DropCherry plate="plate_1"/><FillBasket/></Sequence>')
    assert passed(item(tasks), ok) == [True] * 3
    few = doc('<Sequence><CollectCherries support="support_south" count="4"/><FillBasket/></Sequence>')
    assert passed(item(tasks[1:]), few) == [False, False]


def test_subtree_with_remapped_ports_and_literal_repeat_are_expanded():
    sub = '<BehaviorTree ID="Grab"><TakeStack stack="{s}"/></BehaviorTree>'
    xml = doc('<Sequence><SubTree ID="Grab" s="stack_brown_3"/><Repeat num_cycles="2"><TakeLayers color="pink"/>'
              '</Repeat></Sequence>', extra=sub)
    steps = flatten(xml, "black_samurai")
    assert [(s.name, s.ports) for s in steps] == [("TakeStack", {"stack": "stack_brown_3"}),
                                                 ("TakeLayers", {"color": "pink"}), ("TakeLayers", {"color": "pink"})]
    pink = {"type": "take_layers", "robot": "black_samurai", "color": "pink"}
    assert passed(item([{**TAKE_B, "stack": "stack_brown_3"}, pink, pink]), xml) == [True, True, True]


def test_goto_point_near_a_place_counts_and_home_is_team_relative():
    xml = doc('<Sequence><GoToPoint x="1.0" y="1.52"/><GoTo place="plate_5"/></Sequence>')
    tasks = [{"type": "go_to", "robot": "black_samurai", "place": "center"},
             {"type": "return_home", "robot": "black_samurai"}]
    assert passed(item(tasks), xml) == [True, True]
    assert passed(item(tasks, team="green"), xml) == [True, True]  # plate_5 is home for either team


def test_unreadable_tree_fails_every_task_and_is_invalid():
    it = item([TAKE_B])
    assert passed(it, "<root><BehaviorTree") == [False]
    assert validate("<root><BehaviorTree")


def test_validate_names_unknown_nodes_and_missing_ports():
    bad = doc('<Sequence><TakeStak stack="stack_brown_1"/><GoTo/></Sequence>')
    problems = validate(bad)
    assert len(problems) == 2 and any("TakeStak" in p for p in problems) and any("place" in p for p in problems)
    assert validate(doc()) == []


# -- reference trees ------------------------------------------------------------------------------

def test_reference_trees_cover_two_items_per_task_count():
    items = {i.id: i for i in load_bench(shipped_bench_path())}
    ids = reference_tree_ids()
    assert len(ids) >= 12
    assert all(c >= 2 for c in Counter(items[i].n_tasks for i in ids).values())
    assert set(Counter(items[i].n_tasks for i in ids)) == {1, 2, 3, 4, 5, 6}


@pytest.mark.parametrize("item_id", reference_tree_ids())
def test_reference_tree_is_valid_and_reaches_100_percent_structurally(item_id):
    it = {i.id: i for i in load_bench(shipped_bench_path())}[item_id]
    path = reference_trees_dir() / f"{item_id}.xml"
    assert validate(path.read_text()) == []
    grades = grade_structural(it, load_tree_file(path))
    assert [g.detail for g in grades if not g.passed] == []


def test_a_cake_said_by_its_layers_needs_those_layers_from_the_bottom():
    task = {"type": "build_cake", "robot": "orange_shogun", "plate": "plate_3", "layer_colors": ["brown", "pink"]}
    takes = '<TakeLayers color="brown"/><TakeLayers color="pink"/>'
    sorted_ = doc(orange=f'<Sequence>{takes}<Restack recipe="brown;pink"/><PlaceCake plate="plate_3"/></Sequence>')
    one_colour = doc(orange='<Sequence><TakeLayers color="brown"/><PlaceCake plate="plate_3"/></Sequence>')
    unsorted = doc(orange=f'<Sequence>{takes}<PlaceCake plate="plate_3"/></Sequence>')
    upside_down = doc(orange=f'<Sequence>{takes}<Restack recipe="pink;brown"/><PlaceCake plate="plate_3"/></Sequence>')
    assert passed(item([task]), sorted_) == [True]
    assert passed(item([task]), one_colour) == [False]
    assert passed(item([task]), unsorted) == [False]
    assert passed(item([task]), upside_down) == [False]


def test_an_asked_score_is_the_one_announced():
    said = item([{"type": "estimate_score", "robot": "black_samurai", "value": 42}])
    assert passed(said, doc('<AnnounceScore estimate="42"/>')) == [True]
    assert passed(said, doc('<AnnounceScore estimate="20"/>')) == [False]
    assert passed(said, doc("<AnnounceScore/>")) == [False]  # the team's own estimate, not 42
    # No value asked: any announcement.
    assert passed(item([{"type": "estimate_score", "robot": "black_samurai"}]), doc("<AnnounceScore/>")) == [True]


def test_a_task_said_to_follow_another_comes_after_it_in_the_robots_tree():
    # "Park in the middle, but first grab the yellow layers": the go_to follows the take.
    it = item([{"type": "take_layers", "robot": "orange_shogun", "color": "yellow"},
               {"type": "go_to", "robot": "orange_shogun", "place": "center", "after": [0]}])
    first = '<Sequence><TakeStack stack="stack_yellow_3"/><GoTo place="center"/></Sequence>'
    assert passed(it, doc(orange=first)) == [True, True]
    backwards = '<Sequence><GoTo place="center"/><TakeStack stack="stack_yellow_3"/></Sequence>'
    assert passed(it, doc(orange=backwards)) == [True, False]
    # Two robots' trees do not order each other: the grade leaves that to the match.
    other = item([{"type": "take_layers", "robot": "orange_shogun", "color": "yellow"},
                  {"type": "go_to", "robot": "black_samurai", "place": "center", "after": [0]}])
    assert passed(other, doc(black='<GoTo place="center"/>', orange='<TakeStack stack="stack_yellow_3"/>')) == [True, True]


def test_a_basket_count_past_one_load_is_made_up_by_the_fill_basket_trips():
    tasks = [{"type": "fill_basket", "count": 12}]
    trips = doc('<Sequence><CollectCherries support="support_south"/><FillBasket count="12"/></Sequence>')
    assert passed(item(tasks), trips) == [True]
    # the controls: nothing collected first, or more than its trips can bring
    assert passed(item(tasks), doc('<Sequence><FillBasket count="12"/></Sequence>')) == [False]
    far = doc('<Sequence><CollectCherries support="support_south"/><FillBasket count="35"/></Sequence>')
    assert passed(item([{"type": "fill_basket", "count": 35}]), far) == [False]


def test_go_home_is_done_by_return_home_and_no_other_place_is():
    xml = doc('<Sequence><GoTo place="wp_1"/><ReturnHome/></Sequence>')
    home = {"type": "go_to", "robot": "black_samurai", "place": "home"}
    assert passed(item([home]), xml) == [True]
    assert passed(item([dict(home, place="plate_5")]), xml) == [True]  # blue's home plate
    # the controls: a plate that is not home, and green's plate 5 read for blue's home elsewhere
    assert passed(item([dict(home, place="plate_3")]), xml) == [False]
    assert passed(item([dict(home, place="opponent_plate_5")]), xml) == [False]
