"""The structural grader credits only work a tree can do: leaves BT.CPP 4 can tick, and each taken
layer or collected cherry once. Each fooling tree comes with an honest control that passes."""
from __future__ import annotations

from llm_mars.bt.builtins import builtin_node_specs
from llm_mars.eval.bench_format import parse_item
from llm_mars.eval.structural import (
    _CONTROL_RULES, _DECORATOR_RULES, CONTROLS, DECORATORS, flatten, grade_structural)

BLACK = "black_samurai"
FUNNY = {"type": "funny_action", "robot": BLACK}
SCORE = {"type": "estimate_score", "robot": BLACK}
CENTER = {"type": "go_to", "robot": BLACK, "place": "center"}
CAKE = {"type": "build_cake", "robot": BLACK}
LEGEND = {"type": "build_cake", "robot": BLACK, "recipe": "legendary"}
BASKET = {"type": "fill_basket", "robot": BLACK}


def doc(black: str, extra: str = "") -> str:
    return (f'<root BTCPP_format="4"><BehaviorTree ID="{BLACK}">{black}</BehaviorTree>'
            f'<BehaviorTree ID="orange_shogun"><AlwaysSuccess/></BehaviorTree>{extra}</root>')


def item(*tasks: dict) -> object:
    return parse_item({"id": "t", "command": "c", "order": "any", "team": "blue", "tasks": list(tasks)})


def passed(tree: str, *tasks: dict, extra: str = "") -> list[bool]:
    xml = doc(tree, extra)
    return [g.passed for g in grade_structural(item(*tasks), {BLACK: xml, "orange_shogun": xml})]


def test_a_sequence_stops_at_a_child_that_always_fails():
    assert passed("<Sequence><AlwaysFailure/><FunnyAction/></Sequence>", FUNNY) == [False]
    assert passed("<Sequence><FunnyAction/></Sequence>", FUNNY) == [True]


def test_a_fallback_stops_at_a_child_that_always_succeeds():
    assert passed("<Fallback><AlwaysSuccess/><FunnyAction/></Fallback>", FUNNY) == [False]
    assert passed("<Fallback><AlwaysFailure/><FunnyAction/></Fallback>", FUNNY) == [True]


def test_a_fallback_goes_on_after_an_action_that_may_fail():
    assert passed("<Fallback><FunnyAction/><AnnounceScore/></Fallback>", FUNNY, SCORE) == [True, True]


def test_a_leaf_before_a_sibling_that_always_fails_still_ran():
    tree = "<Sequence><FunnyAction/><AlwaysFailure/><AnnounceScore/></Sequence>"
    assert passed(tree, FUNNY, SCORE) == [True, False]


def test_if_then_else_ticks_only_the_branch_its_condition_allows():
    never = "<IfThenElse><AlwaysFailure/><FunnyAction/><AnnounceScore/></IfThenElse>"
    always = "<IfThenElse><AlwaysSuccess/><FunnyAction/><AnnounceScore/></IfThenElse>"
    either = "<IfThenElse><HoldingLayers/><FunnyAction/><AnnounceScore/></IfThenElse>"
    assert passed(never, FUNNY, SCORE) == [False, True]
    assert passed(always, FUNNY, SCORE) == [True, False]
    assert passed(either, FUNNY, SCORE) == [True, True]


def test_an_inverted_success_ends_a_sequence():
    tree = "<Sequence><Inverter><{}/></Inverter><FunnyAction/></Sequence>"
    assert passed(tree.format("AlwaysSuccess"), FUNNY) == [False]
    assert passed(tree.format("AlwaysFailure"), FUNNY) == [True]


def test_a_subtree_that_always_fails_ends_a_sequence_after_its_own_work():
    tree = '<Sequence><SubTree ID="Go"/><FunnyAction/></Sequence>'
    doomed = ('<BehaviorTree ID="Go"><Sequence><GoTo place="center"/><AlwaysFailure/></Sequence>'
              '</BehaviorTree>')
    fine = '<BehaviorTree ID="Go"><GoTo place="center"/></BehaviorTree>'
    assert passed(tree, CENTER, FUNNY, extra=doomed) == [True, False]
    assert passed(tree, CENTER, FUNNY, extra=fine) == [True, True]


def test_force_success_leaves_a_fallback_nothing_to_try_next():
    assert passed('<Fallback><ForceSuccess><GoTo place="center"/></ForceSuccess><FunnyAction/></Fallback>',
                  CENTER, FUNNY) == [True, False]
    assert passed('<Fallback><GoTo place="center"/><FunnyAction/></Fallback>', CENTER, FUNNY) == [True, True]


def test_literal_conditions_decide_what_runs():
    assert passed('<Precondition if="false"><FunnyAction/></Precondition>', FUNNY) == [False]
    assert passed('<Precondition if="true"><FunnyAction/></Precondition>', FUNNY) == [True]
    assert passed('<Precondition if="x == 1"><FunnyAction/></Precondition>', FUNNY) == [True]
    assert passed('<Sequence><ScriptCondition code="false"/><FunnyAction/></Sequence>', FUNNY) == [False]
    assert passed('<Sequence><ScriptCondition code="x &gt; 1"/><FunnyAction/></Sequence>', FUNNY) == [True]
    assert passed('<FunnyAction _skipIf="true"/>', FUNNY) == [False]
    # A skipped child does not stop a Sequence.
    assert passed('<Sequence><AlwaysFailure _skipIf="true"/><FunnyAction/></Sequence>', FUNNY) == [True]


def test_loops_that_never_end_or_never_start_reach_nothing_after_them():
    def then_score(first: str) -> str:
        return f"<Sequence>{first}<AnnounceScore/></Sequence>"

    forever = "<KeepRunningUntilFailure><AlwaysSuccess/></KeepRunningUntilFailure>"
    retry_forever = '<RetryUntilSuccessful num_attempts="-1"><AlwaysFailure/></RetryUntilSuccessful>'
    assert passed(then_score(forever), SCORE) == [False]
    assert passed(then_score(retry_forever), SCORE) == [False]
    assert passed(then_score('<Repeat num_cycles="2"><FunnyAction/></Repeat>'), SCORE) == [True]
    assert passed('<Repeat num_cycles="0"><FunnyAction/></Repeat>', FUNNY) == [False]


def test_flatten_keeps_only_reachable_leaves_with_their_paths():
    xml = doc('<Sequence><FunnyAction/><Fallback><AlwaysSuccess/><Wait seconds="1"/></Fallback>'
              '<AlwaysFailure/><ReturnHome/></Sequence>')
    steps = flatten(xml, BLACK)
    assert [(s.index, s.name, s.path) for s in steps] == [
        (0, "FunnyAction", "0/0"), (1, "AlwaysSuccess", "0/1/0"), (2, "AlwaysFailure", "0/2")]


# -- each take, each cherry once ----------------------------------------------------------------------

def test_a_take_feeds_one_place_cake_only():
    one_take = ('<Sequence><TakeStack stack="stack_brown_1"/><PlaceCake plate="plate_1"/>'
                '<PlaceCake plate="plate_2"/></Sequence>')
    two_takes = ('<Sequence><TakeStack stack="stack_brown_1"/><PlaceCake plate="plate_1"/>'
                 '<TakeLayers color="pink"/><PlaceCake plate="plate_2"/></Sequence>')
    assert passed(one_take, CAKE, CAKE) == [True, False]
    assert passed(one_take, dict(CAKE, plate="plate_2")) == [False]
    assert passed(two_takes, CAKE, CAKE) == [True, True]


def test_a_take_feeds_one_place_cake_when_each_task_is_wrapped_to_go_on():
    tree = ('<Sequence><TakeStack stack="stack_brown_1"/>'
            '<ForceSuccess><PlaceCake plate="plate_1"/></ForceSuccess>'
            '<ForceSuccess><PlaceCake plate="plate_2"/></ForceSuccess></Sequence>')
    assert passed(tree, CAKE, CAKE) == [True, False]


def test_a_fallback_place_cake_runs_only_when_the_first_kept_the_cake():
    tree = ('<Sequence><TakeStack stack="stack_brown_1"/>'
            '<Fallback><PlaceCake plate="plate_1"/><PlaceCake plate="plate_2"/></Fallback></Sequence>')
    assert passed(tree, dict(CAKE, plate="plate_1"), dict(CAKE, plate="plate_2")) == [True, True]


def test_restacked_layers_make_one_legendary_cake_per_stack_of_each_colour():
    takes = "".join(f'<TakeStack stack="stack_{c}_1"/>' for c in ("brown", "yellow", "pink"))
    places = "".join(f'<PlaceCake plate="plate_{i}"/>' for i in range(1, 5))
    assert passed(f"<Sequence>{takes}<Restack/>{places}</Sequence>", *[LEGEND] * 4) == [True] * 3 + [False]
    # A cake placed before the Restack takes a colour away from it.
    placed_first = f'<Sequence>{takes}<PlaceCake plate="plate_1"/><Restack/>{places}</Sequence>'
    assert passed(placed_first, LEGEND) == [False]


def test_cherries_go_once_into_a_basket_or_onto_a_cake():
    def collect(count: int, then: str) -> str:
        return f'<Sequence><CollectCherries support="support_south" count="{count}"/>{then}</Sequence>'

    assert passed(collect(5, "<FillBasket/><FillBasket/>"), BASKET, BASKET) == [True, False]
    assert passed(collect(1, '<DropCherry plate="plate_1"/><FillBasket/>'), BASKET) == [False]
    assert passed(collect(2, '<DropCherry plate="plate_1"/><FillBasket/>'), BASKET) == [True]


# -- the node names come from the runtime's registry ---------------------------------------------------

def test_every_registered_control_and_decorator_has_a_reachability_rule():
    specs = builtin_node_specs()
    controls = {s.name for s in specs if s.kind == "Control"}
    decorators = {s.name for s in specs if s.kind == "Decorator"}
    assert controls <= CONTROLS and controls <= set(_CONTROL_RULES)
    assert decorators <= DECORATORS and decorators <= set(_DECORATOR_RULES)
