"""Places by compass and by what stands next to them, what a task is worth said in passing, the show and
the wait as operators name them, corrections said with their verb, and baskets of more than one load."""
from __future__ import annotations

from llm_mars.llm.expand import expand_program
from llm_mars.llm.grammar import ValueSet, program_ebnf
from llm_mars.llm.program import parse_program
from .said import norm


def test_a_quarter_of_the_table_is_its_waypoint():
    assert norm("go to the south-west quarter of the table") == "go to waypoint 1"
    assert norm("then the nw quarter") == "then waypoint 3"
    assert norm("drive out to the north-east quarter") == "drive out to waypoint 4"
    assert norm("a quarter of the cherries") == "a quarter of the cherries"


def test_a_stack_by_the_corner_it_is_nearest():
    assert norm("grab the south west yellow stack and the south west pink one") == \
        "grab the yellow stack 1 and the pink stack 1"
    assert norm("pick up the pink stack down in the south west corner") == "pick up the pink stack 1"
    assert norm("then the yellow south west, then the pink south west") == \
        "then the yellow stack 1, then the pink stack 1"
    # every brown stack is as near the middle: the corner said after it tells which
    assert norm("the brown stack near the middle, the north-west one") == "the brown stack 3"
    assert norm("the brown ones from the middle stack on the bottom left") == "the brown ones from the brown stack 1"
    # "on our side" is the west for blue, the east for green
    assert norm("the yellow stack up north on our side") == "the yellow stack 3"
    assert norm("the yellow stack up north on our side", "green") == "the yellow stack 4"
    assert norm("go to waypoint 4, then take the yellow layers from the yellow stack up there, and then") == \
        "go to waypoint 4, then take the yellow stack 4, and then"


def test_plates_by_corner_and_by_landmark():
    assert norm("build on the south east corner plate") == "build on our plate 2"
    # for green, that corner holds the opponents' plate
    assert norm("build on the south east corner plate", "green") == "build on their plate 2"
    assert norm("the corner plate at the bottom") == "our plate 2"
    assert norm("our plate in the nw corner") == "our plate 5"
    assert norm("bring it to our plate by the green dispenser") == "bring it to our plate 4"
    assert norm("build on the plate by the south dispenser") == "build on our plate 1"
    assert norm("the plate in the middle") == "the plate in the center"  # no plate there: left as said


def test_what_a_task_is_worth_said_in_passing_is_no_announcement():
    assert norm("shogun go park at home before 95s, thats 15 pts for free dont mess it up") == \
        "shogun go park at home before 95s dont mess it up"
    assert norm("steal their cake, thats like 20 pts sitting there. then go home") == "steal their cake. then go home"
    assert norm("fill the basket with five cherries; it is worth the 5 for the basket.") == \
        "fill the basket with 5 cherries."
    # said to be announced, it stays
    assert norm("samurai, announce that its 60 points") == "samurai, announce that its 60 points"


def test_the_show_and_the_wait_as_operators_name_them():
    assert norm("then do the wiggle dance") == "then do the funny action"
    assert norm("build a cake on plate 2, then dance") == "build a cake on plate 2, then do the funny action"
    assert norm("do your little dance") == "do your funny action"
    assert norm("the dance floor") == "the dance floor"
    assert norm("chill there 5 seconds") == "wait 5 seconds"
    assert norm("hang around like 3 sec") == "wait 3 sec"
    assert norm("hang the cherries") == "hang the cherries"
    assert norm("call out sixty five") == "announce 65 points"
    assert norm("shout out 55") == "announce 55 points"
    assert norm("call out 5 seconds later") == "call out 5 seconds later"


def test_corrections_said_with_their_verb_or_a_place_named_by_what_is_near():
    assert norm("take the yellow layers from stack 3 no actually stack 4, then announce 65") == \
        "take the yellow stack 4, then announce 65"
    assert norm("say sixty, no wait say seventy its gona be more") == "announce 70 points its gona be more"
    assert norm("the yellow stack on the bottom right, no the top right one") == "the yellow stack 4"
    assert norm("grab all 10 from the north dispenser. no wait scratch that, take them from the south one instead "
                "its closer") == "grab all 10 from the south support"
    # the value is a place named by its landmark: read once the place has its name
    assert norm("build a legendary cake on plate 5. Scratch that: on our plate by the blue dispenser.") == \
        "build a legendary cake on plate 3."
    assert norm("go to plate 2 and wait ten secs. no scratch the wait. then go home") == "go to plate 2. then go home"
    assert norm("grab 10 cherries, put them in the basket then go to plate 1.. scratch the last bit, just park at "
                "home") == "grab 10 cherries, put them in the basket then just park at home"


def test_the_same_on_the_start_plate_and_after_a_priority():
    assert norm("Samurai, legendary on plate 1. Shogun do the same on the plate u started on.") == \
        "Samurai, legendary on plate 1. Shogun legendary on plate 3."
    assert norm("priority one samurai legendary on plate 5. priority two shogun same thing on plate 3.") == \
        "priority one samurai legendary on plate 5. priority two shogun legendary on plate 3."


def test_cherries_counted_and_cakes_taken():
    assert norm("one goes on the cake on plate 1, the rest in the basket") == \
        "put a cherry on the cake on plate 1, put the rest in the basket"
    assert norm("take for cherries from the south support") == "take 4 cherries from the south support"
    assert norm("go for cherries") == "go for cherries"
    assert norm("take 5 cherry from the north support") == "take 5 cherries from the north support"
    assert norm("ok you two whoevers free, get twelve cherries in the basket") == \
        "ok whoevers free, get 12 cherries in the basket"
    assert norm("take whatever cake theyve managed to build and drag it to plate 4") == \
        "steal their cake and drag it to plate 4"


def test_a_compass_point_typed_in_a_hurry():
    assert norm("the sough-wesr quarter") == "waypoint 1"
    assert norm("notrh-eact quaretr") == "waypoint 4"
    assert norm("the north end") == "the north end"
    assert norm("legendaryest cake on plate 2") == "legendary cake on plate 2"


def test_a_basket_of_more_than_one_load():
    said = ValueSet(numbers=frozenset({12}), typed=(("count", frozenset({12})),))
    assert '" 1" " 2"' in program_ebnf(said)  # the grammar lets the program say 12
    program = parse_program("black_samurai fill_basket 12")
    xml = expand_program(program, "blue").trees["black_samurai"]
    # one load collected, the rest brought by FillBasket's trips
    assert 'count="10"' in xml and '<FillBasket count="12"' in xml


def test_any_layers_name_no_robot():
    from llm_mars.llm.decompose import split_command

    parts = split_command("shogun go to plate 2. then build a cake there any 2 layers.")
    assert parts[1].startswith("Orange Shogun, ")  # the sentence continues the shogun's orders
    assert split_command("shogun go to plate 2. then any of you build a cake.")[1].startswith("then any of you")


def test_one_colour_each_said_with_one():
    from llm_mars.llm.recipes import cut_recipes

    text, recipes = cut_recipes("cake on plate 5, one brown on the bottom one pink on top.")
    assert [r.colours for r in recipes] == [("brown", "pink")] and "pink" not in text


def test_a_show_written_twice_for_one_said_is_one():
    from llm_mars.llm.grounding import unsaid_dropped
    from llm_mars.llm.program import Task

    twice = [("orange_shogun", Task("orange_shogun", "funny_action", {}))] * 2
    assert len(unsaid_dropped("do your dance thing, the funny action", twice)) == 1
    assert len(unsaid_dropped("do the funny action, then again", twice)) == 2


def test_words_of_another_languages_build():
    assert norm("put the cherry over the cake on plate 5") == "put the cherry on the cake on plate 5"
    assert norm("pink over brown on plate 2") == "pink over brown on plate 2"  # a recipe, top down
    assert norm("you go until the middle of the table") == "you go to the center"
    assert norm("wait until the end") == "wait until the end"
    assert norm("make a cake of 3 floors on plate 5") == "make a cake of 3 layers on plate 5"
    assert norm("you make a legendary cake on the plate 5") == "you make a legendary cake on plate 5"
    assert norm("put one over the cake of Samurai when it is finished", "green") == \
        "put one on Samurai's cake when it is finished"
    assert norm("steal the cake of the green plate 2") == "steal the cake of their plate 2"
    assert norm("steal the cake of the green plate 2", "green") == "steal the cake of our plate 2"
    assert norm("go to the dispenser of the west") == "go to the blue support"
    assert norm("the distributor of the north") == "the north support"
    assert norm("go until the quarter north west of the table") == "go to waypoint 3"
    assert norm("grab the yellow layers from the south-west stack") == "grab the yellow stack 1"


def test_corrections_that_cancel_or_say_what_is_not_meant():
    assert norm("Samurai, you announce 45 points, no, wait, I cancel that, you announce sixty.") == \
        "Samurai, you announce 60 points."
    assert norm("go to plate 2, no wait sorry not plate 2, plate 1.") == "go to plate 1."
    assert norm("bring it on our plate 4, no, I prefer the plate 1, then") == "bring it on our plate 1, then"


def test_hedged_orders_and_orders_said_as_the_state_wanted():
    assert norm("then maybe announce a score of like fifty") == "then announce a score of like 50"
    assert norm("samurai just announce 30 i guess, sorry") == "samurai just announce 30, sorry"
    assert norm("maybe the robots are tired") == "maybe the robots are tired"
    assert norm("i think we win") == "i think we win"
    assert norm("our plate 3 should hold the cake from their plate 1") == \
        "steal the cake from their plate 1 and put it on our plate 3"
    assert norm("By the end, plate 2 should have their cake on it, and the cake on our plate 1 needs a cherry.") == \
        "steal their cake and put it on our plate 2, and put a cherry on the cake on our plate 1."
    assert norm("By sixty seconds I want a two-layer cake on plate 1") == "By 60 seconds build a two-layer cake on plate 1"
    assert norm("When time runs out, go home") == "go home"
    assert norm("at the end, go home") == "at the end, go home"  # an order said last stays last


def test_orders_handed_to_a_robot_after_they_were_said():
    from llm_mars.llm.decompose import split_command

    assert split_command(norm("By the end, plate 2 should have their cake on it. Samurai takes care of both. "
                              "Shogun, just be home before 90 seconds.")) == \
        ["Black Samurai, steal their cake and put it on our plate 2.", "Shogun, just be home before 90 seconds."]
    assert split_command("Build a cake on plate 1. Orange Shogun, all of that is yours, and announce 45 when you are "
                         "done.") == ["Orange Shogun, build a cake on plate 1.", "Orange Shogun, announce 45 when you are done."]
    # orders said to a robot already stay its own
    assert split_command("Samurai, build a cake on plate 1. Shogun takes care of that.")[0] == \
        "Samurai, build a cake on plate 1."


def test_waypoints_by_their_quarter_before_the_numbers():
    assert norm("drive to the north-east waypoint. Actually, make it the north-west one. Then go home.") == \
        "drive to waypoint 3. Then go home."
    # "for eight seconds" is how long, not waypoint four
    assert norm("go wait at the south-east waypoint for eight seconds") == "go wait at waypoint 2 for 8 seconds"
    assert norm("shogun drive to way point too") == "shogun drive to waypoint 2"


def test_scores_cherries_and_robots_said_in_passing():
    assert norm("then announce our score - say eighty. Does that sound doable?") == \
        "then announce 80 points. Does that sound doable?"
    assert norm("finish by announcing seventy-five.") == "finish by announcing 75."
    assert norm("announce that we are at eighty-five.") == "announce that we are at 85."
    assert norm("samurai: legendary on plate 5 + cherry. shogun") == \
        "samurai: legendary on plate 5 and put a cherry on the cake on plate 5. shogun"
    assert norm("os steal the cake off their plate 5 onto our 3 n cherry it too") == \
        "os steal the cake from their plate 5 onto our plate 3 and put a cherry on the cake on plate 3 too"
    assert norm("put it on our plate 1 and top it with a cherry.") == \
        "put it on our plate 1 and put a cherry on the cake on plate 1."
    assert norm("everybody home by 95 ok") == "both of you home by 95 ok"
    # a recipe of one colour twice is no slip
    assert norm("samurai build cake on plate 1 brown brown yellow") == "samurai build cake on plate 1 brown brown yellow"
    assert norm("the pink icing pile") == "the pink pile"


def test_that_is_all_for_you_hands_the_orders_over():
    from llm_mars.llm.decompose import split_command

    assert split_command("Take the yellow stack 3, build a cake with them on plate 5. That's all for you, Shogun.") == \
        ["Orange Shogun, take the yellow stack 3, build a cake with them on plate 5."]
