"""Chat shorthand, orders said in few words, requests put as questions, stacks by the half of the table, and
a cherry collection written after the drive to its support: each rule beside a control it must leave alone."""
from __future__ import annotations

from llm_mars.llm.decompose import split_clauses, split_command
from llm_mars.llm.grounding import unsaid_dropped
from llm_mars.llm.program import Program, format_program, parse_program
from llm_mars.llm.recipes import Recipe
from .said import norm


def test_chat_shorthand_is_read_and_a_compass_letter_stays():
    assert norm("legendary on plate 3, also w cherry") == "legendary on plate 3, also with cherry"
    assert norm("grab ten n dump em in the basket").startswith("grab ten and dump them")
    assert norm("go home b4 95") == "go home before 95"
    assert norm("steal the cake on opp plate 1") == "steal the cake on their plate 1"
    assert "build a cake on plate 3" in norm("build smth on plate 3")
    # the controls: a letter that names a side or a support, a list of numbers
    assert norm("go to the n support") == "go to the n support"
    assert norm("plates 2 n 3") == "plates 2 and 3"  # a list: "n" is "and" there, not north
    assert "with side" not in norm("take cherries from the w side dispenser")


def test_a_basket_filled_from_a_support_collects_there_first():
    assert norm("fill the basket with five cherries from the south dispenser") == \
        "collect 5 cherries from the south support and put them in the basket"
    assert norm("bs fill the basket w ten from the blue support") == \
        "bs collect 10 cherries from the blue support and put them in the basket"
    assert norm("fill the basket with one from the north rack") == \
        "collect 1 cherry from the north support and put it in the basket"
    assert norm("fill the basket with 6 cherries") == "fill the basket with 6 cherries"  # no support said


def test_cherries_off_a_support_come_from_it_and_driving_off_a_plate_is_no_take():
    assert norm("grab four cherries off the south one") == "grab 4 cherries from the south support"
    assert norm("grab the cake off their plate 2") == "grab the cake from their plate 2"
    assert norm("drive off the plate and go home") == "drive off the plate and go home"


def test_a_score_said_shouted_or_yelled_is_announced_and_a_time_is_not():
    assert norm("then somebody say 60") == "then somebody announce 60 points"
    assert norm("bs shout 50 at some point") == "bs announce 50 points at some point"
    assert norm("say 5 seconds later") == "say 5 seconds later"


def test_a_robot_named_after_its_orders_gets_them():
    assert norm("Wait five seconds, then drive to waypoint 4. That one's for Black Samurai.") == \
        "Black Samurai, wait 5 seconds, then drive to waypoint 4."
    # the control: orders that name their robot keep it
    assert norm("Shogun, go home. That's for Black Samurai.") == "Shogun, go home. That's for Black Samurai."


def test_the_show_said_as_dancing_and_a_cake_said_as_something():
    assert norm("finish w both dancing") == "finish with both doing the funny action"
    assert norm("shogun build smth on plate 3, dont care which colours") == \
        "shogun build a cake on plate 3, any colours"
    assert norm("the dancing floor") == "the dancing floor"


def test_where_a_stolen_cake_goes_said_next_is_the_steals():
    assert norm("Could one of you steal the cake the other team has built? Put it on our plate 4.") == \
        "Could one of you steal the cake the other team has built and put it on our plate 4."
    assert norm("Steal their cake. Then go home.") == "Steal their cake. Then go home."


def test_a_request_asked_as_a_question_is_an_order_and_a_question_of_seeing_is_not():
    assert split_command("Could one of you steal their cake and bring it to our plate 4?") == \
        ["Could one of you steal their cake and bring it to our plate 4?"]
    parts = split_command("Can either of you see the opponent? Never mind. Samurai, go home.")
    assert parts == ["Samurai, go home."]


def test_but_first_comes_before_every_order_said_before_it():
    clauses = split_clauses("Orange Shogun, collect all 10 cherries from the green support and put 8 of them in "
                            "the basket, but first announce 60.")
    assert [c.split(", ", 1)[1] for c in clauses] == [
        "announce 60.", "collect all 10 cherries from the green support.", "put 8 of them in the basket."]


def test_a_stack_by_the_half_of_the_table_it_stands_on():
    assert norm("take the brown layers from the southern brown stack on our half") == "take the brown stack 1"
    assert norm("grab the brown stack on the north side of our half") == "grab the brown stack 3"
    assert norm("take the northern pink stack on their side") == "take the pink stack 4"
    assert norm("take the northern pink stack on our side", "green") == "take the pink stack 4"
    assert norm("take the brown layers from the centre stack on our half of the south side") == \
        "take the brown stack 1"
    assert norm("go to the south side") == "go to the south side"  # no stack


def test_a_stack_there_is_the_one_by_the_stack_said_before_and_there_is_no_number():
    assert norm("take the pink stack 3 and the yellow one there too") == "take the pink stack 3 and the yellow stack 3 too"
    assert norm("bs take the yellow one there too") == "bs take the yellow one there too"


def test_cherries_collected_after_a_drive_to_a_support_come_from_it():
    prog = parse_program("black_samurai go_to support north ; black_samurai collect_cherries 5")
    out = unsaid_dropped("north support grab 5 cherries", prog.items)
    assert format_program(Program(out)) == "black_samurai collect_cherries support north 5"
    said = unsaid_dropped("go to the north support and grab 5 cherries", prog.items)
    assert format_program(Program(said)) == \
        "black_samurai go_to support north ; black_samurai collect_cherries support north 5"
    # the control: a collect that says its support keeps it
    other = parse_program("black_samurai go_to support north ; black_samurai collect_cherries support south 5")
    assert format_program(Program(unsaid_dropped("go to the north support, then 5 from the south one",
                                                 other.items))) == format_program(other)


def test_orders_joined_to_the_end_come_at_the_end_in_the_order_said():
    assert split_clauses("Both of you: at the end, come home and do the funny action.")[-2:] == [
        "Both robots, come home.", "Both robots, do the funny action."]
    # the control: an order joined to one said before the end stays before it
    assert split_clauses("Samurai, collect 5 cherries and fill the basket, and at the end go home.") == [
        "Samurai, collect 5 cherries.", "Black Samurai, fill the basket.", "Black Samurai, go home."]


def test_an_order_after_and_just_is_an_order_of_its_own():
    assert split_clauses("Orange Shogun, announce 80 and just wait 10 seconds.") == [
        "Orange Shogun, announce 80.", "Orange Shogun, wait 10 seconds."]


def test_one_cherry_on_the_cake_and_the_other_in_the_basket():
    assert norm("put 1 on the cake on plate 5 n the other in the basket") == \
        "put a cherry on the cake on plate 5 and put 1 in the basket"
    assert norm("grab a cherry from the north support and put it on ur cake") == \
        "grab a cherry from the north support and put a cherry on your cake"
    # the control: a stolen cake put on a plate stays a steal's
    assert norm("steal their cake and put it on our plate 2") == "steal their cake and put it on our plate 2"


def test_a_cake_on_each_of_the_plates_said():
    assert norm("Shogun, a legendary one on each of plates 1 and 3") == "Shogun, legendary cakes on plates 1 and 3"


def test_a_list_of_layers_from_the_bottom_or_from_the_top():
    assert norm("make a cake on plate 4: brown, yellow, pink from the bottom") == "make a legendary cake on plate 4"
    assert norm("make a cake on plate 4: pink, yellow, brown from the top") == "make a legendary cake on plate 4"
    assert norm("cake on plate 2 yellow and pink from the bottom up") == \
        "cake on plate 2 yellow at the bottom, pink on top"
    assert norm("a cake on plate 1, pink then brown, from the top of the cake") == \
        "a cake on plate 1, pink then brown, from the top of the cake"  # no direction of the list


def test_a_colour_named_then_placed_is_one_layer_and_two_said_are_two():
    from llm_mars.llm.recipes import cut_recipes

    assert cut_recipes("build a cake on plate 2 using the pink and brown layers, pink on the bottom")[1][0].colours == \
        ("pink", "brown")
    assert cut_recipes("a cake on plate 1 brown at the bottom, then brown, yellow on top")[1][0].colours == \
        ("brown", "brown", "yellow")


def test_steals_said_by_their_plates():
    assert norm("samurai nick their cake off plate two and bring it home to plate 5") == \
        "samurai steal the cake from their plate 2 and bring it to plate 5"
    assert norm("their plate 1 goes to our plate 2, their plate 4 goes to our plate 4") == \
        "steal the cake from their plate 1 and put it on our plate 2, steal the cake from their plate 4 and put it on " \
        "our plate 4"
    assert norm("Samurai, steal the cakes from their plate 1 and their plate 3 and put them on our plates 1 and 2, in "
                "that order.") == "Samurai, steal the cake from their plate 1 and put it on our plate 1, and steal the " \
                                  "cake from their plate 3 and put it on our plate 2."
    assert norm("Samurai, take the cake from their home plate and put it on ours") == \
        "Samurai, take the cake from opponent plate 5 and put it on our plate 5"
    assert norm("take the cake from plate 2") == "take the cake from plate 2"  # whose plate is not said


def test_a_cake_in_a_corner_is_on_the_plate_there_theirs_when_stolen():
    assert norm("Black Samurai, a legendary cake in the south-east corner") == \
        "Black Samurai, a legendary cake on our plate 2"
    assert norm("samurai nick their cake from the north east corner and put it on plate 4") == \
        "samurai steal their cake from their plate 5 and put it on plate 4"
    assert norm("Build any cake you like on the corner plate down south") == "Build any cake you like on our plate 2"


def test_plates_by_their_number_after_a_cake_and_each_one_is_no_count():
    assert norm("bs legendary on 5 n on 4, os legendary on 3. cherry on each one of them") == \
        "bs legendary on plate 5 and on plate 4. os legendary on plate 3. cherry on each one of them"
    assert norm("wait 3 and on 4 go home") == "wait 3 and on 4 go home"
    assert norm("bs: legendary on home, cherry on it") == "bs: legendary on plate 5, cherry on the cake on plate 5"


def test_a_robot_named_before_its_next_order_starts_a_clause_of_its_own():
    assert split_clauses("ok plan: bs legendary on plate 2, os legendary on plate 4.") == [
        "ok plan: bs legendary on plate 2.", "os legendary on plate 4."]


def test_a_cake_of_one_colour():
    from llm_mars.llm.recipes import cut_recipes

    assert cut_recipes("Shogun, build a cake of two brown layers on plate 3") == \
        ("Shogun, build a cake on plate 3", [Recipe(("brown", "brown"), ("plate_3",))])
    assert cut_recipes("another one, just 2 layers of pink, on plate 1")[1] == [Recipe(("pink", "pink"), ("plate_1",))]
    assert cut_recipes("samurai all-sponge cake on plate 2")[1] == [Recipe(("brown",) * 3, ("plate_2",))]
    assert cut_recipes("take the two brown layers from stack 1 and build a cake on plate 2")[1] == []


def test_a_layer_that_goes_on_top_is_placed():
    assert norm("make a cake on plate 1: sponge at the bottom, then the icing, and the cream goes on top") == \
        "make a cake on plate 1: brown at the bottom, then the pink, and the yellow goes on top"
    assert norm("make a cake on plate 1: sponge at the bottom, then cream, and the icing goes on top") == \
        "make a legendary cake on plate 1"


def test_before_that_said_with_a_filler_goes_first_and_a_reason_names_no_robot():
    assert split_command("Samurai, go home. Before that, though, collect 5 cherries.") == [
        "Black Samurai, before that, collect 5 cherries.", "Samurai, go home."]
    assert norm("Shogun, wait two seconds so Samurai can get out of your way, then go to waypoint 1") == \
        "Shogun, wait 2 seconds, then go to waypoint 1"
    assert norm("ummm so samurai get the brown stack 1") == "ummm so samurai get the brown stack 1"  # no reason


def test_stacks_up_there_our_south_stack_and_a_correction_of_a_support():
    assert norm("head to waypoint 4, then pick up the pink layers from the stack up there") == \
        "head to waypoint 4, then pick up the pink stack 4"
    assert norm("take the brown layers from our south brown stack") == "take the brown stack 1"
    assert norm("take 8 cherries from the green dispenser, no scratch that, from the south one") == \
        "take 8 cherries from the south support"


def test_orders_then_the_robot_they_are_for_and_cherries_that_go_in():
    assert norm("go to wp4 then over to plate 4. orange one thats for u") == \
        "Orange Shogun, go to wp4 then over to plate 4."
    assert norm("os takes 10 cherries from our dispenser, 7 go in the basket") == \
        "os takes 10 cherries from our support, put 7 in the basket"
    assert norm("a cake on plate 2 + a cherry on it") == "a cake on plate 2 and put a cherry on the cake on plate 2"
    assert norm("build a cake on plate 2 and put a cherry on it. then do the same on plate 4") == \
        "build a cake on plate 2 and put a cherry on the cake on plate 2. then build a cake on plate 4 and put a cherry " \
        "on the cake on plate 4"


def test_a_cherry_on_each_of_a_robots_cakes_and_finishing_with_the_show():
    assert norm("Orange Shogun, build a cake on plate 2. Then a cake on plate 1. Black Samurai, put a cherry on each of "
                "Shogun's cakes.") == "Orange Shogun, build a cake on plate 2. Then a cake on plate 1. Black Samurai, put a " \
                                     "cherry on the cake on plate 2, then put a cherry on the cake on plate 1."
    assert split_clauses("Then each of you puts a cherry on your own cake and finishes with the funny action.") == [
        "each of you puts a cherry on your own cake.", "Both robots, finishes with the funny action."]
    assert norm("Shogun, build a legendary cake on plate 1. Actually, no, not plate 1, make that plate 4.") == \
        "Shogun, build a legendary cake on plate 4."


def test_a_support_by_the_side_of_the_table_it_is_on_as_the_map_is_drawn():
    assert norm("take 5 cherries from the right-hand rack") == "take 5 cherries from the green support"
    assert norm("take cherries from the top dispenser") == "take cherries from the north support"
    assert norm("the rack on the left") == "the blue support"
    assert norm("the lower rack") == "the south support"
    assert norm("take the left one") == "take the left one"  # no support said
    assert norm("grab 3 cherries from the bottom one") == "grab 3 cherries from the south support"
    assert norm("grab the pink stack, the left one") == "grab the pink stack, the left one"


def test_a_plate_by_its_corner_without_the_word_corner():
    assert norm("build a cake on the bottom right plate") == "build a cake on our plate 2"
    assert norm("steal the cake from the top right plate") == "steal the cake from their plate 5"
