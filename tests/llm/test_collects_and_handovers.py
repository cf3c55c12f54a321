"""Cherry collections said once for two robots or two supports, or clipped; recipes corrected by their colours, an order handed to the
other robot by its name, a cherry on the cake each robot brought, a steal from the plate of theirs a robot
drove to, and a support named in a question: each rule beside a control it must leave alone."""
from __future__ import annotations

from llm_mars.llm.clause_context import resolve_program_references
from llm_mars.llm.program import Program, format_program, parse_program
from llm_mars.llm.collect_orders import read_collect_orders
from .said import norm


def _resolved(*parts: tuple[str, str]) -> str:
    read = [(text, parse_program(program).items) for text, program in parts]
    return format_program(Program(tuple(it for items in resolve_program_references(read) for it in items)))


def test_one_collect_for_two_robots_is_said_for_each() -> None:
    assert norm("Both of you, collect five cherries each: Samurai from the south dispenser, Shogun from the north one.") \
        == "Samurai, collect 5 cherries from the south support. Shogun, collect 5 cherries from the north support."
    assert norm("bs 5 from the green rack os 5 from south. then basket") == \
        "bs, collect 5 cherries from the green support. os, collect 5 cherries from the south support. then basket"
    assert norm("bs n os both grab cherrys 4 each, bs from south os from north") == \
        "bs, collect 4 cherries from the south support. os, collect 4 cherries from the north support"
    # the control: one support for both is read as it is said
    text = "both of you collect 3 cherries, bs from the south support os from the south support"
    assert read_collect_orders(text) == (text, [])


def test_two_supports_of_one_robot_are_two_collects() -> None:
    assert norm("Shogun, collect five cherries from the north rack and five more from the south rack") == \
        "Shogun, collect 5 cherries from the north support, then collect 5 cherries from the south support"
    assert norm("shogun grab 5 frm the north one n 5 from the south one") == \
        "shogun grab 5 cherries from the north support, then grab 5 cherries from the south support"
    # the control: one support said twice is left to the model
    text = "collect 5 from the north support and 5 more from the north support"
    assert read_collect_orders(text)[1] == []


def test_an_order_with_no_verb_collects() -> None:
    assert norm("os 4 from north then basket too") == "os, collect 4 cherries from the north support then basket too"
    # the control: a number and a plate or stack is no collect
    assert read_collect_orders("bs 2 from the north stack")[1] == []
    assert read_collect_orders("bs 1 from south plate")[1] == []


def test_cherries_taken_where_the_robot_went_and_a_support_before_its_count() -> None:
    assert norm("shogun go to the north rack get 8 cherries") == \
        "shogun go to the north support and get 8 cherries from the north support"
    assert norm("os to green dispenser, take 10") == "os to green support, take 10 cherries from the green support"
    assert norm("then bs north rack 5, os south rack 5") == \
        "then bs, collect 5 cherries from the north support, os, collect 5 cherries from the south support"
    # the controls: a wait there, cherries said from elsewhere, seconds after a support
    assert read_collect_orders("go to the north support and wait 5 s")[1] == []
    assert read_collect_orders("go to the blue support and grab 5 from the south support")[1] == []
    assert read_collect_orders("bs north support 5 s")[1] == []


def test_a_recipe_corrected_by_its_colours_is_the_one_meant() -> None:
    assert norm("shogun build a cake on plate 2, brown then pink, um no, pink then yellow") == \
        "shogun build a cake on plate 2, pink then yellow"
    assert norm("cake on plate 1 pink bottom yellow top. wait no, yellow bottom pink top") == \
        "cake on plate 1 yellow bottom pink top"
    assert norm("Black Samurai, build a cake on plate 2 with two layers, pink at the bottom and brown on top. Um, no, "
                "brown at the bottom and pink on top.") == \
        "Black Samurai, build a cake on plate 2 with 2 layers, brown at the bottom and pink on top."
    # a legendary cake corrected by colours is a cake of those colours, on its plate
    assert norm("um ok bs legendary plate 2, os legendary plate 4. no wait os make it 2 layers brown then pink") == \
        "um ok bs legendary on plate 2. os cake on plate 4 brown then pink"
    # the controls: one colour corrected stays a colour; a correction with no cake said before is left
    assert norm("grab the pink stack, no wait, the yellow one") == "grab the yellow stack"
    assert "no wait" in norm("bs go to plate 2. no wait, brown then pink")


def test_an_order_handed_to_the_other_robot_by_its_name() -> None:
    assert norm("Samurai, steal the cake from their plate 5 and bring it to our plate 4. Actually, let Shogun do the "
                "steal.") == "Shogun, steal the cake from their plate 5 and bring it to our plate 4."
    # the control: the order said last is not the one named, so nothing is handed
    assert "let Shogun do the steal" in norm("Samurai, go home. Actually, let Shogun do the steal.")


def test_each_robot_puts_its_cherry_on_the_cake_it_brought() -> None:
    text = ("Samurai, steal the cake on their plate 2 and bring it to our plate 1. Shogun, steal the one on their "
            "plate 4 and bring it to our plate 2. Then each of you: a cherry on the cake you brought.")
    assert norm(text).endswith("Then each of you: a cherry on the cake you brought.")  # no plate put in
    assert _resolved(("Samurai, steal the cake on their plate 2 and bring it to our plate 1",
                      "black_samurai steal_cake opponent plate 2 plate 1"),
                     ("Shogun, steal the one on their plate 4 and bring it to our plate 2",
                      "orange_shogun steal_cake opponent plate 4 plate 2"),
                     ("Then each of you: a cherry on the cake you brought", "both cherry_on_cake plate 2")) == \
        ("black_samurai steal_cake opponent plate 2 plate 1 ; orange_shogun steal_cake opponent plate 4 plate 2 ; "
         "black_samurai cherry_on_cake plate 1 ; orange_shogun cherry_on_cake plate 2")
    # the control: "a cherry on the cake" after one cake is that cake's plate
    assert norm("Samurai, build a cake on plate 3. Then a cherry on the cake.") == \
        "Samurai, build a cake on plate 3. Then a cherry on the cake on plate 3."


def test_a_steal_after_driving_to_their_plate_takes_that_cake() -> None:
    assert _resolved(("os go to their plate 2", "orange_shogun go_to opponent plate 2"),
                     ("steal the cake there and bring it to our plate 1", "orange_shogun steal_cake opponent plate 1 plate 1")) \
        == "orange_shogun go_to opponent plate 2 ; orange_shogun steal_cake opponent plate 2 plate 1"
    assert _resolved(("go to their plate 5, wait 3, steal the cake to our plate 3",
                      "orange_shogun go_to opponent plate 5 ; orange_shogun wait 3 ; orange_shogun steal_cake any plate 3")) \
        == "orange_shogun go_to opponent plate 5 ; orange_shogun wait 3 ; orange_shogun steal_cake opponent plate 5 plate 3"
    # the controls: a steal that names another plate of theirs keeps it; another robot's steal is its own
    assert _resolved(("bs go to their plate 2, then steal the cake from their plate 4 to our plate 1",
                      "black_samurai go_to opponent plate 2 ; black_samurai steal_cake opponent plate 4 plate 1")) == \
        "black_samurai go_to opponent plate 2 ; black_samurai steal_cake opponent plate 4 plate 1"
    assert _resolved(("bs go to their plate 2", "black_samurai go_to opponent plate 2"),
                     ("os steal a cake to our plate 1", "orange_shogun steal_cake any plate 1")) == \
        "black_samurai go_to opponent plate 2 ; orange_shogun steal_cake any plate 1"


def test_a_support_a_question_was_about_is_where_the_cherries_come_from() -> None:
    assert norm("Is the rack at the centre of the south edge still full? Samurai, take five cherries from it.") == \
        "Is the south support still full? Samurai, take 5 cherries from the south support."
    assert norm("Do you two see the cherries on the south rack? Shogun, take two of them.") == \
        "Do you two see the cherries on the south support? Shogun, take 2 cherries from the south support."
    # the control: a question about two supports says none of them
    assert norm("Is the north rack fuller than the south rack? Samurai, take 3 from it.").endswith("take 3 from it.")


def test_the_same_cake_on_another_plate_is_that_cake_alone() -> None:
    assert norm("bs legendary cake on plate 2 then cherry on it n then home. os same cake on plate 1, no cherry.") \
        .endswith("os legendary cake on plate 1.")
    assert norm("os 3 layer cake any colors on plate 2, then on plate 3 same.") == \
        "os 3 layer cake any colors on plate 2, then 3 layer cake any colors on plate 3."
    # the control: "the same" said of a robot's orders repeats all of them for the teammate
    assert norm("Samurai, build a cake on plate 4, then put a cherry on it. Shogun, same again on plate 2.") == \
        ("Samurai, build a cake on plate 4, then put a cherry on the cake on plate 4. Shogun, build a cake on "
         "plate 2, then put a cherry on the cake on plate 2.")


def test_anyone_typed_with_a_digit_and_a_bare_hundred_are_no_other_numbers() -> None:
    assert norm("any1 estimate 50") == "anyone estimate 50"
    assert norm("os estimate score hundred n ten") == "os estimate score 110"
    # the controls: a number after "any" said apart is still that number; a hundred corrected is the new number
    assert norm("any 1 of you estimate 50") == "any 1 of you estimate 50"
    assert "90" in norm("Shogun, announce one hundred. Actually, make it ninety.")
    assert "110" not in norm("Shogun, announce one hundred. Actually, make it ninety.")


def test_a_cherry_on_the_cakes_of_a_list_of_plates_is_one_cherry_a_plate() -> None:
    assert norm("put cherries on the cakes on plates 1 and 4") == \
        "put a cherry on the cake on plate 1, then put a cherry on the cake on plate 4"
    assert norm("someone put a cherry on the cake on plate 2 and plate 3") == \
        "someone put a cherry on the cake on plate 2, then put a cherry on the cake on plate 3"
    # the control: a cake of layers on a plate is no second plate
    assert norm("a cherry on the cake on plate 2 and 3 layers on plate 4") == \
        "a cherry on the cake on plate 2 and 3 layers on plate 4"


def test_a_collect_repeated_for_the_other_robot_from_another_support() -> None:
    assert norm("samurai 4 cherrys from green side n basket em, same for shogun from south") == \
        ("samurai, collect 4 cherries from the green support and put them in the basket. shogun, collect 4 cherries "
         "from the south support and put them in the basket")
    assert norm("uh the black one take 3 cherrys from south, put em in basket. then the orange one do the same from "
                "the north one") == ("uh Black Samurai take 3 cherries from the south support, put them in basket. then Orange "
                                     "Shogun take 3 cherries from the north support, put them in basket")
    # the control: "the same" with nothing of a support or plate to change is left to the model
    assert "same" in norm("samurai go home, same for shogun")


def test_more_cherries_from_another_support_and_a_support_by_its_id() -> None:
    assert "then collect 5 cherries from the south support" in norm("shogun north rack 5 cherrys, basket. then 5 more "
                                                                    "from south, basket again")
    assert norm("shogun 8 from west rack, basket too") == "shogun, collect 8 cherries from the blue support, basket too"


def test_the_basket_takes_what_was_collected_unless_its_count_is_said() -> None:
    from llm_mars.batch.eval_jobs import ModelTrees

    trees = ModelTrees()
    for said, basket in (("samurai, collect 4 cherries from the green support and put them in the basket", "fill_basket 4"),
                         ("samurai, collect 4 cherries from the green support and put 3 in the basket", "fill_basket 3")):
        trees(said, "blue")
        assert basket in trees.last_program(said, "blue")


def test_a_score_said_with_the_words_around_it() -> None:
    assert "announce 55" in norm("Shogun will announce an estimate of fifty-five.")
    assert norm("bs announce we get like eighty") == "bs announce we get like 80"
    assert "score about 70" in norm("Then please announce that we'll score about seventy.")
    # the control: with no score verb the number stays a word
    assert "like eighty" in norm("we get like eighty, samurai go home")


def test_a_cake_order_for_both_robots_with_a_plate_each() -> None:
    assert norm("um both of u steal a cake each frm them n put em on plt 2 n plt 3") == \
        "um Black Samurai, steal a cake to our plate 2. Orange Shogun, steal a cake to our plate 3"
    assert norm("you two build a legendary cake each on plates one and four") == \
        "Black Samurai, build a legendary cake on plate 1. Orange Shogun, build a legendary cake on plate 4"
    assert norm("then u both build 2 layer cakes brown bottom pink top, samurai on plate 3 shogun on plate 4") == \
        ("then samurai, build a 2 layer cake brown bottom pink top on plate 3, and shogun, build a 2 layer cake brown "
         "bottom pink top on plate 4")
    # the controls: a cake for both with no "each" may be built together; one plate said twice is no split
    assert norm("both of you build a cake on plates 2 and 3") == "both of you build a cake on plates 2 and 3"
    assert "both of you" in norm("both of you build a cake each on plates 2 and 2")
