from __future__ import annotations

import pytest
import xgrammar as xgr

from llm_mars.dataset.bt_samples import DatasetConfig, generate_samples
from llm_mars.llm.grammar import FULL, command_numbers, command_values, program_ebnf, program_model_text


def _accepts(ebnf: str, program: str) -> bool:
    return bool(xgr.testing._is_grammar_accept_string(xgr.Grammar.from_ebnf(ebnf), program_model_text(program)))


def test_grammar_admits_every_generated_program_full_and_per_command() -> None:
    full = program_ebnf(FULL)
    for s in generate_samples(DatasetConfig(n_samples=150, seed=9)):
        assert _accepts(full, str(s["program"])), s["program"]
        assert _accepts(program_ebnf(command_values(str(s["command"]))), str(s["program"])), s["command"]


@pytest.mark.parametrize("bad", [
    "black_samurai build_cake plate 6 any",  # no plate 6
    "black_samurai take_layers purple",  # no such colour
    "black_samurai dance",  # no such task
    "return_home",  # no assignee
    " ; ".join(["black_samurai return_home"] * 17),  # more than 16 items
    "black_samurai fallback ( return_home )",  # a fallback needs two alternatives
    "black_samurai take_layers stack pink 5",  # stacks 1..4
])
def test_grammar_rejects_invalid_programs(bad: str) -> None:
    assert not _accepts(program_ebnf(FULL), bad)


def test_per_command_grammar_admits_only_mentioned_values() -> None:
    values = command_values("Black Samurai, put a cake on plate two and grab the pink stack 3")
    assert values.numbers == frozenset({2, 3}) and values.colors == frozenset({"pink"})
    ebnf = program_ebnf(values)
    assert _accepts(ebnf, "black_samurai build_cake plate 2 any ; black_samurai take_layers stack pink 3")
    assert not _accepts(ebnf, "black_samurai build_cake plate 4 any ; black_samurai take_layers stack pink 3")
    assert not _accepts(ebnf, "black_samurai build_cake plate 2 any ; black_samurai take_layers stack brown 3")


def test_slots_fall_back_to_full_range_when_the_command_names_none() -> None:
    ebnf = program_ebnf(command_values("black samurai, wait a bit then go home"))
    assert _accepts(ebnf, "black_samurai wait 7 ; black_samurai return_home")


def test_number_words_and_compounds_are_read() -> None:
    assert command_numbers("twenty five seconds, then the second plate, twice, 12") >= {20, 25, 2, 12}


def test_longest_grammatical_program_parses_and_fits_the_token_budget() -> None:
    from llm_mars.llm.program import parse_program, tokenize_words

    item = ("orange_shogun retry 1 0 ( steal_cake opponent plate 1 plate 2 ; steal_cake opponent plate 1 plate 2 ; "
            "estimate_score 999 )")
    text = " ; ".join([item] * 16)
    assert _accepts(program_ebnf(FULL), text)
    assert len(parse_program(text).tasks()) == 48
    assert len(tokenize_words(text)) + 1 <= 640  # DecodingConfig's budget for the word-level tokenizer


def test_numbers_are_typed_by_the_words_around_them() -> None:
    from llm_mars.llm.grammar import typed_numbers

    typed = typed_numbers("Black Samurai: go to waypoint 1, take pink stack 1, wait two seconds, then plates 3 "
                          "and 4, at least six into the basket, retry 3 times, brown two, the fourth yellow stack")
    assert typed == {"waypoint": {1}, "stack": {1, 2, 4}, "sec": {2}, "plate": {3, 4}, "count": {6}, "retry": {3}}
    assert typed_numbers("wait 5 secnods") == {"sec": {5}}  # a typo in the unit


def test_a_slot_takes_its_own_numbers_and_untyped_ones_but_not_another_kinds() -> None:
    values = command_values("take pink stack 1, wait two seconds, then collect three from the south support")
    assert values.for_slot("sec") == {2, 3} and values.for_slot("stack") == {1, 3}
    ebnf = program_ebnf(values)
    assert _accepts(ebnf, "black_samurai take_layers stack pink 1 ; black_samurai wait 2")
    assert not _accepts(ebnf, "black_samurai take_layers stack pink 1 ; black_samurai wait 1")


def test_a_score_estimate_is_typed_and_not_left_out():
    from llm_mars.llm.coverage import CoverageGuide, command_cues
    from llm_mars.llm.grammar import typed_numbers

    assert typed_numbers("announce a score of 21, retry up to 5 times")["score"] == {21}
    assert typed_numbers("estimate the score as 84")["score"] == {84}
    assert typed_numbers("announce an estimate of 55 points")["score"] == {55}
    assert "score" not in typed_numbers("try up to 4 times to take brown stack 2")
    cues = command_cues("Black Samurai, announce a score of 21")
    assert cues.scores == {21}
    words = ["<eos>", ";", "black_samurai", "estimate_score", "1", "2"]
    guide = CoverageGuide(cues, words, eos_id=0)
    import torch

    logits = torch.tensor([5.0, 4.0, 0.0, 0.0, 1.0, 1.0])  # the model would stop after estimate_score
    out = guide.adjust(logits, [2, 3])
    assert torch.isinf(out[0]) and torch.isinf(out[1]) and not torch.isinf(out[4])  # a digit must follow
    assert guide._unused_score(["black_samurai", "estimate_score", "2", "1"]) is False


def test_the_basket_or_their_plate_as_a_destination_is_not_a_cue_to_fill_or_steal():
    from llm_mars.llm.coverage import command_cues

    assert command_cues("any robot, navigate to our basket!").task_types == frozenset()
    assert command_cues("bs, move to their plate one").task_types == frozenset()
    assert command_cues("go get cherries and go fill the basket").task_types == {"fill_basket"}
    assert command_cues("drive to the basket and drop the cherries in the basket").task_types == {"fill_basket"}
    assert command_cues("go take their cake on their plate 4 over to plate 2").task_types == {"steal_cake"}


def test_a_cherry_on_both_or_each_is_one_cherry_per_plate_named():
    from llm_mars.llm.coverage import command_cues, missing

    cues = command_cues("Build cakes on plates 2 and 4, and put a cherry on both of them.")
    assert cues.cherry_plates == {2, 4}
    assert command_cues("Build a legendary cake on plate 2 and another on plate 4, put a cherry on each").cherry_plates \
        == {2, 4}
    assert command_cues("build on plates 1 and 2 and put a cherry on the one on plate 1").cherry_plates == frozenset()
    words = "any build_cake plate 2 any ; any build_cake plate 4 any ; any cherry_on_cake plate 4".split()
    assert missing(cues, words)[1] == {"cherry_plate": {2}}
    assert "cherry_plate" not in missing(cues, words + "; any cherry_on_cake plate 2".split())[1]


def test_each_of_their_plates_named_is_a_steal_to_the_plate_of_ours_named():
    import torch

    from llm_mars.llm.coverage import CoverageGuide, command_cues, missing

    cues = command_cues("Steal both of their cakes, the ones on their plates 2 and 4, onto our plate 3.")
    assert (cues.steal_from, cues.steal_to) == ((2, 4), (3, 3))
    assert cues.numbers["plate"] == {3: 1}  # their plates are steals' to cover, not any task's
    paired = command_cues("the one on their plate 2 goes to our plate 1, the one on their plate 4 to our plate 3; "
                          "steal them")
    assert (paired.steal_from, paired.steal_to) == ((2, 4), (1, 3))
    assert command_cues("drive to their plate 2 and build on plate 1").steal_from == ()  # no steal: no cue
    # Where the cake goes is said right after their plate, "our" or not; a plate of another task is not it.
    moved = command_cues("move the cake from opponent's plate 1 to plate #1, while OS builds a cake on plate_5")
    assert (moved.steal_from, moved.steal_to, moved.numbers["plate"]) == ((1,), (1,), {1: 1, 5: 1})
    other = command_cues("OS tops the cake on our plate four with a cherry and steals the cake from the enemy "
                         "plate 5 and puts it on our first plate")
    assert (other.steal_from, other.steal_to) == ((5,), (1,))
    unsaid = command_cues("steal the cake from their plate 3, then build a cake on plate 2")
    assert (unsaid.steal_from, unsaid.steal_to) == ((3,), (None,))
    one = "any steal_cake opponent plate 2 plate 3".split()
    assert missing(cues, one)[1] == {"steal_from": {4}}
    assert "steal_from" not in missing(cues, one + "; any steal_cake opponent plate 4 plate 3".split())[1]

    words = ["<eos>", ";", "any", "steal_cake", "opponent", "plate"] + [str(d) for d in range(10)]
    ids = {w: i for i, w in enumerate(words)}
    so_far = [ids[w] for w in one[:3]] + [ids["plate"]]  # ... steal_cake opponent plate | ?
    logits = torch.zeros(len(words))
    logits[ids["4"]] = 5.0  # the model would steal from 4 first
    out = CoverageGuide(paired, words, eos_id=0).adjust(logits, so_far)
    assert int(torch.argmax(out)) == ids["2"] and torch.isinf(out[ids["4"]])  # the order said: 2 first
    so_far += [ids["2"], ids["plate"]]  # ... plate 2 plate | ?
    logits[ids["4"]], logits[ids["3"]] = 0.0, 5.0
    out = CoverageGuide(paired, words, eos_id=0).adjust(logits, so_far)
    assert int(torch.argmax(out)) == ids["1"]  # their 2 goes to our 1, as said


def test_an_entry_written_twice_is_a_stutter_unless_the_command_says_it_twice():
    import torch

    from llm_mars.llm.coverage import CoverageGuide, Stutter, command_cues

    words = ["<eos>", ";", "black_samurai", "go_to", "center", "basket", "wait"]
    ids = {w: i for i, w in enumerate(words)}
    program = [ids[w] for w in ("black_samurai", "go_to", "center", ";", "black_samurai", "go_to", "center")]

    def run(command: str, bans=None) -> None:
        guide = CoverageGuide(command_cues(command), words, eos_id=0, bans=bans)
        for k in range(len(program) + 1):
            logits = torch.full((len(words),), float("-inf"))
            if k == len(program):
                logits[[ids[";"], 0]] = torch.tensor([2.0, 1.0])  # the entry ends here
            else:
                logits[program[k]] = 1.0
                if words[program[k]] == "center":
                    logits[ids["basket"]] = 0.5  # the grammar allows another place here
            guide.adjust(logits, program[:k])

    with pytest.raises(Stutter) as caught:
        run("black samurai, go to the centre and then the basket")
    assert caught.value.prefix == tuple(program[:-1]) and caught.value.token == ids["center"]
    run("black samurai, go to the centre, and the centre again")  # said twice: no stutter
    run("black samurai, go to the center and then the centre")
    guide = CoverageGuide(command_cues("go to the centre and the basket"), words, 0,
                          bans={tuple(program[:-1]): {ids["center"]}})
    logits = torch.full((len(words),), float("-inf"))
    logits[ids["center"]], logits[ids["basket"]] = 1.0, 0.5
    assert int(torch.argmax(guide.adjust(logits, program[:-1]))) == ids["basket"]  # its next-best there


def test_no_count_is_written_where_the_command_says_no_number_a_count_can_be():
    values = command_values("pause there 49 seconds, then grab cherries at the south side")
    ebnf = program_ebnf(values)
    assert _accepts(ebnf, "black_samurai wait 4 9 ; black_samurai collect_cherries support south")
    assert not _accepts(ebnf, "black_samurai wait 4 9 ; black_samurai collect_cherries support south 9")
    assert _accepts(program_ebnf(command_values("grab 4 cherries")), "any collect_cherries 4")
    assert _accepts(program_ebnf(FULL), "any fill_basket 7")


def test_the_stack_by_home_is_the_teams_and_one_after_another_is_no_number():
    from llm_mars.llm.grammar import command_numbers, command_values

    cmd = "Black Samurai, take the yellow stack by home"
    assert command_values(cmd, "blue").for_slot("stack") == {3}
    assert command_values(cmd, "green").for_slot("stack") == {4}
    assert command_values(cmd).for_slot("stack") == {3, 4}  # team unknown: either home's
    assert command_numbers("one after another: waypoint 3, then plate 4") == {3, 4}
    assert command_numbers("one of you, take one brown stack") == {1}  # the second "one" is a number


def test_their_plates_and_the_basket_on_a_route_are_places_driven_to():
    from llm_mars.llm.coverage import command_cues

    route = command_cues("orange_shogun will travel to the fourth brown stack, to center and then their plate 5, "
                         "then brown three")
    assert "steal_cake" not in route.task_types and route.numbers["plate"] == {}
    assert "fill_basket" not in command_cues("BS will drive over to the plate 3 and after that center and then to "
                                             "basket and after that our fourth plate").task_types
    assert "steal_cake" not in command_cues("bs, to the enemy plate five, then wait there 3 s").task_types
    assert "steal_cake" not in command_cues("then naviagte to the opponent's plate one").task_types  # a typo
    # Acting on what is there is not driving to it; "their cake" is never a place.
    assert "steal_cake" in command_cues("the black robot moves their cake from opponent's plate 3 to plate_five"
                                        ).task_types
    assert "steal_cake" in command_cues("drive home, then the orange shogun steals the cake on the enemy plate 3"
                                        ).task_types
    assert "fill_basket" in command_cues("go to the support and bring the cherries to the basket").task_types


def test_a_count_is_written_only_where_the_command_says_a_number_a_count_can_be():
    from llm_mars.llm.grammar import command_values, program_ebnf

    def has_count(command: str) -> bool:
        return '" fill_basket" nbasket?' in program_ebnf(command_values(command))

    assert not has_count("go to their plate 5, then brown three next, put all cherries into the basket")
    assert has_count("put 4 cherries into the basket")
    assert has_count("orange shogun, 4 in the basket and build on plate number 4")  # 4 said once as no kind
    assert has_count("put 15 cherries into the basket")  # more than one load: FillBasket's trips bring the rest


def test_a_stack_number_is_one_the_command_says_with_that_colour():
    from llm_mars.llm.grammar import command_values, program_ebnf, stack_numbers

    command = ("load stack_brown_1, the pink layers, the layers of stack_yellow_1 and pink 2 and the brown stack 1, "
               "the fourth brown stack")
    assert stack_numbers(command) == {"brown": {1, 4}, "yellow": {1}, "pink": {2}}
    stack_rule = next(l for l in program_ebnf(command_values(command)).splitlines() if l.startswith("stack "))
    assert stack_rule == 'stack ::= " stack" (" brown" (" 1" | " 4") | " pink" (" 2") | " yellow" (" 1"))'
    # Named by relation or in the plural: its numbers are not all written out, so the colour is left free.
    assert stack_numbers("the yellow stack by home, then yellow 2, and the brown stacks 1") == {}
    assert stack_numbers("take pink stack number three") == {"pink": {3}}


def test_a_repeated_amount_is_a_stutter_unless_the_amount_is_said_twice():
    from llm_mars.llm.coverage import _said_twice, command_cues

    entry = ["any", "wait", "2", "0"]
    assert not _said_twice(command_cues("travel to way point 4 and wait there for 8 s and somebody will hold on "
                                        "for twenty seconds"), entry)
    assert _said_twice(command_cues("wait there 20 seconds, then hold still for twenty seconds"), entry)


def test_a_task_type_the_command_gives_no_word_for_is_left_out_of_its_grammar() -> None:
    ebnf = program_ebnf(command_values("Black Samurai, while everyone else is busy, collect 10 cherries and go home"))
    assert _accepts(ebnf, "black_samurai collect_cherries 10 ; black_samurai return_home")  # the control
    assert not _accepts(ebnf, "black_samurai collect_cherries 10 ; black_samurai funny_action")
    assert not _accepts(ebnf, "black_samurai fallback ( collect_cherries 10 ; return_home )")
    steal = program_ebnf(command_values("Orange Shogun, steal the cake from their plate 2 and bring it to plate 3"))
    assert _accepts(steal, "orange_shogun steal_cake opponent plate 2 plate 3")
    assert not _accepts(steal, "orange_shogun steal_cake opponent plate 2 plate 3 ; orange_shogun build_cake plate 3 any")


def test_a_cherry_only_counted_is_no_cherry_on_a_cake():
    from llm_mars.llm.grammar import task_types

    for said in ("fill the basket with ten cherries", "collect 5 cherries from the north support"):
        assert "cherry_on_cake" not in task_types(said)[0]
    for said in ("then put a cherry on it", "a cherry on the cake on plate 2", "cherries onto plates 1 and 3",
                 "top it with a cherry", "build a cake with a cherry"):
        assert "cherry_on_cake" in task_types(said)[0], said


def test_a_take_of_layers_needs_a_colour_or_a_stack_said():
    from llm_mars.llm.grammar import task_types

    for said in ("get 5 cherries from the north support", "take a cake from their plates and bring it to plate 2"):
        assert "take_layers" not in task_types(said)[0], said
    for said in ("grab the pink ones", "take stack 2", "pick up the layers by home"):
        assert "take_layers" in task_types(said)[0], said


def test_none_is_barred_where_the_clause_plainly_asks_for_a_task():
    import numpy as np

    from llm_mars.llm.coverage import CoverageGuide, command_cues

    words = ["<eos>", ";", "black_samurai", "none", "fill_basket"]
    logits = np.array([0.0, 0.0, 1.0, 5.0, 0.0])  # the model would write "none"
    asks = CoverageGuide(command_cues("Samurai, into the basket with them"), words, eos_id=0).adjust(logits, [])
    assert np.isinf(asks[3]) and int(asks.argmax()) == 2
    aside = CoverageGuide(command_cues("Samurai, radio check"), words, eos_id=0).adjust(logits, [])
    assert int(aside.argmax()) == 3  # no cue: an aside may be "none"
