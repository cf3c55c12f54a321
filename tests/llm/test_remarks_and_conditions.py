"""Remarks that give no order, a robot said to sit a match out, a wait on the teammate said with what it holds,
a drive said again after "no actually", a score said to the referee, "each of them" as the doers, an order
said again on another plate, both robots' own plates, and a layer count longer than the colours said. Each
rule beside a control."""
from llm_mars.llm.corrections import resolve_corrections
from llm_mars.llm.decompose import split_command
from llm_mars.llm.recipes import cut_recipes
from .said import norm, program


def test_a_remark_after_the_orders_is_no_order() -> None:
    assert split_command("Black Samurai, go home. Sneaky, I know, but it's all within the rules.") == \
        ["Black Samurai, go home."]
    assert split_command("shogun go to wp 2. ya i know its random, just trust the plan") == ["shogun go to wp 2."]
    assert split_command("Samurai, build a cake on plate 5. Nice and steady, it's our signature move.") == \
        ["Samurai, build a cake on plate 5."]
    # the controls: a statement that holds an order's verb is an order
    assert split_command("Samurai, build a cake on plate 2. I think you should also put a cherry on it.") == \
        ["Samurai, build a cake on plate 2.", "Black Samurai, i think you should also put a cherry on it."]
    assert split_command("Samurai, go home. It's time to build a cake on plate 2, Shogun.")[1:] == \
        ["Shogun, it's time to build a cake on plate 2."]


def test_what_the_speaker_thinks_after_an_order_is_dropped() -> None:
    assert split_command("samurai go home. shogun, say we got 80, i dunno which of u is closer to the mic") == \
        ["samurai go home.", "shogun, say we got 80."]
    # the control: "i think" with an order in it stays
    assert split_command("samurai go home. shogun build a cake on plate 2, i think you should go home after") == \
        ["samurai go home.", "shogun build a cake on plate 2, i think you should go home after."]


def test_a_robot_sitting_the_match_out_is_not_the_one_the_orders_are_for() -> None:
    said = "Okay Black Samurai, this one's all yours, Shogun is sitting it out. First take the brown layers."
    assert split_command(said) == ["Black Samurai, first take the brown layers."]
    assert split_command("Shogun takes a break this time. Samurai go home") == ["Samurai go home."]
    # the control: without the sit-out, the order after a named robot is that robot's
    assert split_command("Samurai, go home. Shogun is at plate 3. Take the brown layers.")[-1].startswith(
        "Orange Shogun,")


def test_a_wait_on_the_teammate_said_with_what_it_holds_keeps_the_order_with_its_robot() -> None:
    said = ("Samurai, build a legendary cake on plate 2. Orange Shogun, once Samurai has that cake on plate 2, put a "
            "cherry on top of it and then do your funny action.")
    assert program(said) == ("black_samurai build_cake plate 2 legendary ; orange_shogun cherry_on_cake plate 2 ; "
                             "orange_shogun funny_action")
    # the control: a robot named in the order itself still takes it
    assert program("Samurai, build a legendary cake on plate 2. Orange Shogun, go home, and Samurai, put a cherry "
                   "on it.").endswith("black_samurai cherry_on_cake plate 2")


def test_a_drive_said_again_after_a_marker_takes_the_first_back() -> None:
    assert resolve_corrections("shogun go to the center, wait no actually go to wp2, then do the funny thing.")[0] == \
        "shogun go to wp2, then do the funny thing."
    assert resolve_corrections("bs drive to wp3, no, drive to wp4 then go home")[0] == "bs drive to wp 4 then go home"
    assert resolve_corrections("samurai go to wp 1, no wait, go to waypoint 3")[0] == "samurai go to waypoint 3"
    # the control: an order said again "too" is one more
    assert resolve_corrections("samurai build a cake on plate 2, no wait, build one on plate 4 too")[1] == []


def test_a_score_said_to_the_referee_is_announced() -> None:
    assert "announce 80 points" in norm("whoever is free, say we got 80")
    assert norm("shogun tell the ref we have 65 pts") == "shogun announce 65 points"
    # the control: a count of cherries said is no score
    assert "announce" not in norm("bs say 3 cherries are left, then go home")


def test_each_of_them_before_a_verb_is_both_robots() -> None:
    said = ("Black Samurai takes five cherries from the south support and Orange Shogun takes five from the blue "
            "support; each of them then puts those five cherries in our basket and finishes with the funny action.")
    assert program(said) == ("black_samurai collect_cherries support south 5 ; orange_shogun collect_cherries support "
                             "blue 5 ; both fill_basket 5 ; both funny_action")
    # the control: "each of them" after a preposition is of the cakes
    assert "both robots" not in split_command("Samurai, cake on plate 2. Shogun, cake on plate 4. Put a cherry on "
                                              "each of them.")[-1]


def test_an_order_said_again_with_its_plate_alone() -> None:
    assert norm("samurai put a cherry on plate 1 then on plate 3 too, then go home") == \
        "samurai put a cherry on plate 1 then put a cherry on plate 3, then go home"
    assert norm("samurai build a legendary cake on plate 1, and on plate 2 too") == \
        "samurai build a legendary cake on plate 1, and build a legendary cake on plate 2"
    # the control: a place said after "and" without "then" or "too" is left to the model
    assert norm("samurai take the cake from their plate 2 and put it on plate 3") == \
        "samurai take the cake from their plate 2 and put it on plate 3"


def test_both_robots_on_their_own_plates() -> None:
    assert program("both of u build a cake on ur start plates, then a cherry on each") == (
        "black_samurai build_cake plate 5 any ; black_samurai cherry_on_cake plate 5 ; "
        "orange_shogun build_cake plate 3 any ; orange_shogun cherry_on_cake plate 3")
    # the control: one robot's own plate is left to the program's references
    assert norm("shogun build a cake on your start plate") == "shogun build a cake on your start plate"


def test_a_layer_count_longer_than_the_colours_said() -> None:
    _, (recipe,) = cut_recipes("build a three-layer cake on plate 2 with brown at the bottom and yellow in the middle")
    assert recipe.colours == ("brown", "yellow", "pink")
    _, (recipe,) = cut_recipes("samurai 3 layer cake on plate 1, pink bottom brown middle")
    assert recipe.colours == ("pink", "brown", "brown")
    # the controls: a top said, or no count, keeps the colours as said
    _, (recipe,) = cut_recipes("samurai 3 layer cake on plate 1, pink bottom brown top")
    assert recipe.colours == ("pink", "brown")
    _, (recipe,) = cut_recipes("samurai cake on plate 1, pink bottom brown middle")
    assert recipe.colours == ("pink", "brown")


def test_a_layer_count_said_again_corrects_the_count() -> None:
    assert resolve_corrections("samurai 2 layer cake on plate 1, no make it 3 layers")[0] == \
        "samurai 3 layer cake on plate 1"
    said = ("Samurai, build a cake on plate 3 with just two layers, brown at the bottom and then yellow. Actually, you "
            "know what, make it three layers.")
    assert program(said) == "black_samurai build_cake plate 3 legendary"
    # the controls: a count with no layers said before is left as it is; a wait said again is still a wait
    assert resolve_corrections("build a cake on plate 3, brown and yellow. actually make it three layers")[1] == []
    assert resolve_corrections("samurai wait 5 seconds, no make it 3")[0] == "samurai wait 3 seconds"


def test_a_drive_said_again_to_a_place_of_another_kind_takes_back_that_drive_only() -> None:
    said = "samurai go wp3, then wait 6s. shogun go to the center, wait no actually go to wp2, then do the funny thing"
    assert program(said) == ("black_samurai go_to waypoint 3 ; black_samurai wait 6 ; orange_shogun go_to waypoint 2 ; "
                             "orange_shogun funny_action")


def test_a_stack_named_by_where_it_is() -> None:
    from llm_mars.llm.places import resolve_places

    def place(said: str, team: str = "blue") -> str:
        return resolve_places(said, team)[0]

    assert place("grab the pink stack up north by the east edge") == "grab the pink stack 4"
    assert place("take the brown stack just north-west of the center") == "take the brown stack 3"
    assert place("drive to the yellow stack on the west edge toward the south") == "drive to the yellow stack 1"
    assert place("take the brown stack just south-east of the center", "green") == "take the brown stack 2"
    assert place("shogun, take the pink stack on the west edge just south of your starting plate") == \
        "shogun, take the pink stack 1"
    # the controls: a description that leaves two stacks, or says nothing of where, names none
    assert place("take the brown stack near the north") == "take the brown stack near the north"
    assert place("take the pink stack on the west edge") == "take the pink stack on the west edge"


def test_an_order_given_to_both_then_to_each_is_each_robots_only() -> None:
    said = "samurai n shogun grab pink layers, samurai from pink 2 n shogun from pink 4. then both of u go home"
    assert program(said, "green") == ("black_samurai take_layers stack pink 2 ; orange_shogun take_layers stack pink 4 ; "
                                      "both return_home")
    said = "both of u grab 3 cherries: samurai from our dispenser, shogun from the south one. then each dump em in the basket"
    assert program(said, "green") == ("black_samurai collect_cherries support green 3 ; orange_shogun collect_cherries "
                                      "support south 3 ; both fill_basket")
    # the control: an order for both and one robot's same order with nothing more said stay both
    from llm_mars.llm.program import Program, Task, drop_summaries
    kept = Program((("both", Task("both", "return_home", {})), ("black_samurai", Task("black_samurai", "return_home", {}))))
    assert drop_summaries(kept) == kept


def test_words_around_an_order_that_name_no_task() -> None:
    assert program("both bots: steal time! shogun from their plate 1 to our 1, samurai from their plate 4 onto our "
                   "plate 3") == ("orange_shogun steal_cake opponent plate 1 plate 1 ; black_samurai steal_cake opponent "
                                  "plate 4 plate 3")
    assert norm("Black Samurai puts a cherry on the cake which stands on plate 2") == \
        "Black Samurai puts a cherry on the cake on plate 2"
    assert norm("Black Samurai, please announce our score estimation, sixty-five.") == \
        "Black Samurai, please announce 65 points."
    # the control: a time said for the whole match is not an aside
    assert split_command("samurai, go home. wait 10 s then it's show time") == \
        ["samurai, go home.", "Black Samurai, wait 10 s then it's show time."]


def test_a_teammate_finishing_its_cake_is_a_wait_not_the_robot_of_the_order() -> None:
    said = "shogun make a legendary cake on plate 3. samurai collect 3 cherries, then when shogun finish the cake put cherry on it"
    assert program(said).endswith("black_samurai cherry_on_cake plate 3")
    assert norm("bs legendary on p4. wait no do it on p2. then cherry on it.") == \
        "bs legendary on plate 2. then cherry on the cake on plate 2."


def test_layers_moved_by_a_correction() -> None:
    said = "build a cake on plate 1: brown, yellow, pink. Actually, no, put pink in the middle and yellow on top."
    assert resolve_corrections(said)[0] == "build a cake on plate 1: brown, pink, yellow."
    assert program("Samurai, " + said) == "black_samurai build_cake plate 1 layers brown pink yellow"
    # the control: a recipe said with places of its own is replaced by the one said now, as said
    assert resolve_corrections("a cake on plate 1, brown at the bottom, pink on top. no, pink at the bottom and "
                               "brown on top")[0] == "a cake on plate 1, pink at the bottom and brown on top"


def test_an_order_said_again_with_its_recipe_after_the_plate() -> None:
    said = "Black Samurai builds on plate 2 a cake with two layers, brown and pink, and then the same on plate 4."
    assert program(said, "green") == ("black_samurai build_cake plate 2 layers brown pink ; black_samurai build_cake "
                                      "plate 4 layers brown pink")
    assert program("Orange Shogun collects five cherries on the green support and puts all five in our basket.",
                   "green") == "orange_shogun collect_cherries support green 5 ; orange_shogun fill_basket 5"
    # the control: a cherry put on a cake is still one
    assert program("samurai put a cherry on the cake on plate 2") == "black_samurai cherry_on_cake plate 2"


def test_a_place_said_loosely() -> None:
    from llm_mars.llm.places import resolve_places

    assert resolve_places("go sit by the little cherry holder up top")[0] == "go sit by the north support"
    assert resolve_places("grab the pink stack just below our home, then head home")[0] == \
        "grab the pink stack 3, then head home"
    # the control: below the home plate and far from it leaves two pink stacks: none is named
    assert resolve_places("grab the pink stack below plate 4")[0] == "grab the pink stack below plate 4"


def test_waits_on_the_teammate_said_in_many_ways() -> None:
    assert program("Black Samurai, go back home. Orange Shogun, wait until the Samurai is home, then do your little "
                   "dance.") == "black_samurai return_home ; orange_shogun funny_action"
    said = ("samurai go to wp 3 n wait there twenty secs. shogun, once samurai's done waiting, steal the cake on opp "
            "plate four to our plate 1. then give a score estimate, say ninety")
    assert program(said).endswith("orange_shogun steal_cake opponent plate 4 plate 1 ; orange_shogun estimate_score 90")
    said = ("shogun grab 6 cherries frm the south one, put a cherry on p1 after samurai drops that cake, then on p2 "
            "after that one lands")
    assert program(said) == ("orange_shogun collect_cherries support south 6 ; orange_shogun cherry_on_cake plate 1 ; "
                             "orange_shogun cherry_on_cake plate 2")
    # the control: a wait of its own is still a wait
    assert program("shogun wait 5 seconds, then do your little dance") == "orange_shogun wait 5 ; orange_shogun funny_action"


def test_a_cake_said_again_legendary_takes_no_recipe_said_before() -> None:
    assert program("samurai build a two layer cake on plate 2, brown n pink... actually make it three layers, "
                   "legendary") == "black_samurai build_cake plate 2 legendary"
    # the control: a legendary cake said as the next order leaves the recipe of the one before
    assert program("samurai build a cake on plate 2, brown and pink, then a legendary one on plate 3") == \
        "black_samurai build_cake plate 2 layers brown pink ; black_samurai build_cake plate 3 legendary"


def test_a_cherry_on_the_cake_waited_for() -> None:
    said = ("Orange Shogun builds a two-layer cake on plate 4, yellow under pink. Black Samurai builds a legendary cake "
            "on plate 5. Once Shogun's cake is ready, Samurai puts a cherry on it and then announces a score of 110.")
    assert program(said, "green").endswith("black_samurai cherry_on_cake plate 4 ; black_samurai estimate_score 110")
    said = ("Black Samurai, build a legendary cake on plate 1 and then do the same on plate 4. As soon as each one is "
            "finished, Orange Shogun puts a cherry on it.")
    assert program(said).endswith("orange_shogun cherry_on_cake plate 1 ; orange_shogun cherry_on_cake plate 4")
    # the control: with no wait said, "on it" is the cake said last
    assert program("Black Samurai builds a legendary cake on plate 5, then puts a cherry on it.") == \
        "black_samurai build_cake plate 5 legendary ; black_samurai cherry_on_cake plate 5"


def test_the_next_cake_said_by_its_plate_alone() -> None:
    assert program("ok shogun: grab 6 cherries from the blue support, cherry on the p3 cake then the p1 cake, rest (4) "
                   "in basket") == ("orange_shogun collect_cherries support blue 6 ; orange_shogun cherry_on_cake plate 3 ; "
                                    "orange_shogun cherry_on_cake plate 1 ; orange_shogun fill_basket 4")
    # the control: after a steal, "then the plate 3 cake" is no cherry
    assert "cherry" not in norm("samurai steal their cake from their plate 1 to our plate 2 then the plate 3 cake")


def test_a_verb_said_once_for_both_robots_and_dashes_around_a_correction() -> None:
    said = ("Both of you, build cakes: Black Samurai makes a legendary one on plate 4 and Orange Shogun a two-tier one "
            "on plate 3.")
    assert program(said) == "black_samurai build_cake plate 4 legendary ; orange_shogun build_cake plate 3 any"
    said = "shogun: yellow frm yellow 1 then pink frm pink 1, build em on plate 3 - no wait plate 1 - yellow bottom pink top"
    assert program(said).endswith("orange_shogun build_cake plate 1 layers yellow pink")
    assert program("samurai go home. shogun - whats the time btw? - just go park at wp4") == \
        "black_samurai return_home ; orange_shogun go_to waypoint 4"
    # the controls: a list of orders by dashes is still one order an item; a legendary cake said again drops its colours
    assert norm("- shogun: goto the middle - shogun: wait there") == "shogun: go to the center. shogun: wait there"
    assert program("samurai 2 layer cake plate 1 brown then yellow, um no make it legendary") == \
        "black_samurai build_cake plate 1 legendary"


def test_corrections_in_brackets_after_dots_and_of_a_wait() -> None:
    assert norm("shogun take yellow frm stk 4 (no wait, stk 2). after that both wait 2 s") == \
        "shogun take the yellow stack 2. after that both wait 2 s"
    assert norm("samurai wait 20s... no 30s") == "samurai wait 30s"
    assert program("samu grab cherries at north supp.. nah the green one", "green") == \
        "black_samurai collect_cherries support green"
    # the control: a bracket that takes nothing back stays
    assert "(" in norm("samurai go home (it's late)")


def test_the_robot_of_orders_said_before_its_name() -> None:
    assert program("Build a two-layer cake on plate 3, brown at the bottom and yellow on top. Do the same on plate 1. "
                   "That's all for you, Samurai.") == ("black_samurai build_cake plate 3 layers brown yellow ; "
                                                       "black_samurai build_cake plate 1 layers brown yellow")
    said = ("First pick up cherries at the south support, then take the brown layers from brown stack 2. Finish with a "
            "little dance, Samurai.")
    assert program(said, "green") == ("black_samurai collect_cherries support south ; black_samurai take_layers stack "
                                      "brown 2 ; black_samurai funny_action")
    assert program("black samurai build a 2 layer cake brown+yellow on plate 1, once thats done shogun puts a cherry "
                   "on it", "green") == "black_samurai build_cake plate 1 layers brown yellow ; orange_shogun cherry_on_cake plate 1"
    # the control: an order for anyone before a robot named at the end stays anyone's
    assert program("Someone go home. Build a cake on plate 2, Shogun.") == \
        "any return_home ; orange_shogun build_cake plate 2 any"


def test_cherries_on_several_cakes_in_the_order_said() -> None:
    assert program("Orange Shogun, put cherries on the cakes already standing on the south-east corner plate, on plate "
                   "1 and on our plate on the east edge.") == ("orange_shogun cherry_on_cake plate 2 ; orange_shogun "
                                                               "cherry_on_cake plate 1 ; orange_shogun cherry_on_cake plate 4")
    assert program("shogun grab 3 cherrys from the east dispenser n drop them on the cakes on plates 2, 3 and 4, one "
                   "each", "green") == ("orange_shogun collect_cherries support green 3 ; orange_shogun cherry_on_cake "
                                        "plate 2 ; orange_shogun cherry_on_cake plate 3 ; orange_shogun cherry_on_cake plate 4")
    said = ("samurai steal 2 cakes frm them, whatever plates, first onto our 1 then our 2. shogun grab 8 cherries frm "
            "south support then cherry on each once samurai drops em")
    assert program(said) == ("black_samurai steal_cake any plate 1 ; black_samurai steal_cake any plate 2 ; "
                             "orange_shogun collect_cherries support south 8 ; orange_shogun cherry_on_cake plate 1 ; "
                             "orange_shogun cherry_on_cake plate 2")
    # the control: "drop them on the cakes" with no cherries said drops no cherries
    assert "cherry" not in norm("samurai take the layers and drop them on the cakes on plates 2 and 3")


def test_a_place_alone_after_a_drive_is_the_next_drive() -> None:
    assert program("samu go to wp3 then pink stack 3, um no yellow stack 3") == \
        "black_samurai go_to waypoint 3 ; black_samurai go_to stack yellow 3"
    # the control: after a take, a stack alone is another take
    assert program("samurai take the brown stack 1, then the yellow stack 3") == \
        "black_samurai take_layers stack brown 1 ; black_samurai take_layers stack yellow 3"


def test_a_one_layer_cake_is_a_cake_of_that_colour() -> None:
    assert program("samurai build a one-layer pink cake on plate 2") == "black_samurai build_cake plate 2 layers pink"
    assert program("shogun make 1 layer yellow cake on plate 1") == "orange_shogun build_cake plate 1 layers yellow"
    # the control: a count of layers of a colour above one is that many layers
    assert program("samurai a cake of two brown layers on plate 3") == "black_samurai build_cake plate 3 layers brown brown"


def test_a_plan_by_lines_and_a_drive_before_a_take() -> None:
    said = ("Orange Shogun:\n- first, take the yellow layers from yellow stack 2\n- then build a cake on plate 3\n"
            "Black Samurai:\n- collect five cherries from the green dispenser")
    assert program(said, "green") == ("orange_shogun take_layers stack yellow 2 ; orange_shogun build_cake plate 3 any ; "
                                      "black_samurai collect_cherries support green 5")
    assert program("shogun: go to yellow stack 1, take the yellow there, then dance") == \
        "orange_shogun go_to stack yellow 1 ; orange_shogun take_layers stack yellow 1 ; orange_shogun funny_action"
    assert program("shogun go to pink stack 1 n grab the pinks") == \
        "orange_shogun go_to stack pink 1 ; orange_shogun take_layers stack pink 1"
    assert program("Orange Shogun, first go to the south-east corner, then build a two-layer cake there, brown at the "
                   "bottom and pink on top.") == "orange_shogun go_to plate 2 ; orange_shogun build_cake plate 2 layers brown pink"
    assert program("samurai wait 10s, go 2 wp1, then home") == \
        "black_samurai wait 10 ; black_samurai go_to waypoint 1 ; black_samurai return_home"
    assert split_command("and samurai takes the lead! shogun, go home") == ["shogun, go home."]
    # the controls: a drive to a stack of another colour than the one taken keeps the colour's own take
    assert program("samurai go to the pink stack 1 then take the yellow layers") == \
        "black_samurai go_to stack pink 1 ; black_samurai take_layers yellow"


def test_a_layer_said_alone_a_count_in_pieces_and_the_corner_plate_by_them() -> None:
    assert program("Orange Shogun, take the pink layers from stack 2, then put a single pink layer on plate 2.") == \
        "orange_shogun take_layers stack pink 2 ; orange_shogun build_cake plate 2 layers pink"
    assert norm("collect cherries from the north support, 4 pcs") == "collect 4 cherries from the north support"
    assert norm("pick up the pink layers in the south-east corner and make a cake on the corner plate right next to "
                "them") == "pick up the pink stack 2 and make a cake on our plate 2"
    # the controls: a place alone after a drive read into other words is not a drive
    assert program("Black Samurai, take the brown layers from the centre, then the yellow layers from the pile beside "
                   "our home") .endswith("black_samurai take_layers stack yellow 3")


def test_two_stacks_of_one_colour_said_in_one_breath_are_two_takes() -> None:
    assert program("Orange Shogun, take the brown layers from stacks 1 and 2") == \
        "orange_shogun take_layers stack brown 1 ; orange_shogun take_layers stack brown 2"
    assert program("os take brown from stack 1 n stack 2") == \
        "orange_shogun take_layers stack brown 1 ; orange_shogun take_layers stack brown 2"
    # the control: a count after the stack is cherries, not a second stack
    assert program("Samurai, take brown stack 1 and 2 cherries from the south support") == \
        "black_samurai take_layers stack brown 1 ; black_samurai collect_cherries support south 2"


def test_say_before_a_duration_hedges_the_wait() -> None:
    assert program("Orange Shogun, take layers from brown pile number four and then wait, say, fifteen seconds.") == \
        "orange_shogun take_layers stack brown 4 ; orange_shogun wait 15"
    assert program("bs wait like 5 sec then go center") == "black_samurai wait 5 ; black_samurai go_to center"
    # the controls: "say" before points is a score told
    assert program("Samurai, say 15 points and wait 3 seconds") == \
        "black_samurai estimate_score 15 ; black_samurai wait 3"


def test_a_stack_said_by_its_corner_before_the_noun() -> None:
    assert program("bs go waypoint 2 b4 20 sec, then take yellow layers from the sw corner pile, then end at home") == \
        "black_samurai go_to waypoint 2 ; black_samurai take_layers stack yellow 1 ; black_samurai return_home"
    assert program("Samurai, take the pink layers from the north-west corner stack") == \
        "black_samurai take_layers stack pink 3"
    # the control: a corner plate is a plate, not a stack
    assert program("Samurai, take the yellow layers and build a cake on the se corner plate") == \
        "black_samurai take_layers yellow ; black_samurai build_cake plate 2 any"


def test_the_support_on_the_other_side_is_theirs() -> None:
    assert program("Shogun, collect two cherries from the support on the other side.", "green") == \
        "orange_shogun collect_cherries support blue 2"
    assert program("bs get 3 cherries from the rack on the far side", "blue") == \
        "black_samurai collect_cherries support green 3"
    # the control: our side is ours
    assert program("Shogun, collect two cherries from the support on our side.", "green") == \
        "orange_shogun collect_cherries support green 2"


def test_the_cherry_thing_is_a_support() -> None:
    assert program("orange one pls drive over to the cherry thingy on the south wall") == \
        "orange_shogun go_to support south"
    # the control: a cherry put on a cake stays a cherry
    assert program("Samurai, put a cherry thing on the cake on plate 2") == "black_samurai cherry_on_cake plate 2"


def test_the_plate_in_the_middle_of_a_side_is_ours_there() -> None:
    assert program("Black Samurai, drive to the plate in the middle of the left half of the table.") == \
        "black_samurai go_to plate 3"
    assert program("Orange Shogun, build a cake on the plate in the middle of the right half of the table", "green") == \
        "orange_shogun build_cake plate 3 any"
    # the control: the middle of the table is the centre
    assert program("Black Samurai, drive to the middle of the table.") == "black_samurai go_to center"


def test_an_items_number_before_its_robot_is_no_place() -> None:
    assert program("ok so. 1 bs: go wp2  2 bs: wait 6s  3 os: go wp4  4 os: wait 6s", "green") == \
        "black_samurai go_to waypoint 2 ; black_samurai wait 6 ; orange_shogun go_to waypoint 4 ; orange_shogun wait 6"
    # the control: a plate's number before a robot's words stays a plate
    assert program("Samurai, build a cake on plate 3. Shogun, go home") == \
        "black_samurai build_cake plate 3 any ; orange_shogun return_home"


def test_making_ones_way_is_a_drive_and_thats_all_is_no_order() -> None:
    assert program("Samurai, make your way to plate 4 and build a cake there") == \
        "black_samurai go_to plate 4 ; black_samurai build_cake plate 4 any"
    assert program("Black Samurai, go to the centre. That is all for now.") == "black_samurai go_to center"
    # the control: "make" a cake stays a build
    assert program("Samurai, make a cake on plate 4") == "black_samurai build_cake plate 4 any"


def test_a_plates_number_said_after_what_is_said_of_it() -> None:
    assert program("Could you build the legendary cake on the plate down at the bottom edge, the second one?") == \
        "any build_cake plate 2 legendary"
    # the control: "the first one" that goes on is no plate's number
    assert norm("Samurai, put a cherry on the cake on the plate, the first one you built") == \
        "Samurai, put a cherry on the cake on the plate, the first one you built"


def test_what_a_robot_is_gonna_do_is_an_order_to_it() -> None:
    assert program("the orange one's gonna wait 5 secs then roll to the center", "green") == \
        "orange_shogun wait 5 ; orange_shogun go_to center"
    assert program("Samurai, build a cake on plate 2 and Shogun will put a cherry on it") == \
        "black_samurai build_cake plate 2 any ; orange_shogun cherry_on_cake plate 2"
    # the control: what a robot will be is no order of its own
    assert norm("Samurai will be home before 90 s") == "Samurai will be home before 90 s"
    assert program("Both of our robots are going to finish the match in the home zone, but before that, Shogun will "
                   "announce a score estimate of sixty points.") == "orange_shogun estimate_score 60 ; both return_home"


def test_back_to_a_place_is_a_drive_there() -> None:
    assert program("Samurai, put a cherry on the cake on plate 5, and then come back to the middle of the field.") == \
        "black_samurai cherry_on_cake plate 5 ; black_samurai go_to center"
    assert program("Samurai, go to plate 3 and then back to the center") == \
        "black_samurai go_to plate 3 ; black_samurai go_to center"
    # the control: back home is the way home
    assert program("Samurai, go to plate 3, then come back home") == \
        "black_samurai go_to plate 3 ; black_samurai return_home"


def test_the_support_on_the_opponents_side_is_theirs() -> None:
    assert program("Black Samurai, collect ten cherries from the dispenser on the opponents' side.") == \
        "black_samurai collect_cherries support green 10"
    # the control: the dispenser on our side
    assert program("Black Samurai, collect ten cherries from the dispenser on our side.") == \
        "black_samurai collect_cherries support blue 10"


def test_a_drive_and_the_order_after_it_said_without_and() -> None:
    assert program("shogun go to the blue dispenser take 2 cherries") == \
        "orange_shogun go_to support blue ; orange_shogun collect_cherries support blue 2"
    assert norm("os go support_green n grab 3").startswith("os go to support_green and grab 3")
    # the control: a drive with its own place name after it stays one drive
    assert program("samurai go to the center and wait 3 seconds") == \
        "black_samurai go_to center ; black_samurai wait 3"


def test_a_robot_after_a_comma_with_a_task_of_its_own_starts_its_order() -> None:
    assert program("os grab the layers from pink stack 4 n then the yellow ones from yellow stack 2, bs funny action at the end",
                   "green") == ("orange_shogun take_layers stack pink 4 ; orange_shogun take_layers stack yellow 2 ; "
                                "black_samurai funny_action")
    assert program("bs go center, wait 3s, then wp2, then home. fast") == \
        "black_samurai go_to center ; black_samurai wait 3 ; black_samurai go_to waypoint 2 ; black_samurai return_home"
    # the control: a robot named at the end of its own order stays that order's robot
    assert program("build a cake on plate 2, samurai") == "black_samurai build_cake plate 2 any"


def test_what_it_is_going_to_do_before_that_comes_first() -> None:
    assert program("At the end, Shogun will do the funny action, but before any of that it is going to announce "
                   "that we expect 55 points.") == "orange_shogun estimate_score 55 ; orange_shogun funny_action"
    # the control: what "it" will be is no order
    assert program("Samurai, go home, it will be fine") == "black_samurai return_home"


def test_an_order_handed_to_the_other_robot_in_more_words() -> None:
    assert program("shogun make cake on plate 5. actually no, let samurai build it instead.") == \
        "black_samurai build_cake plate 5 any"
    assert program("Samurai, take the pink layers from stack_pink_1. Actually, make it Shogun who does that, and "
                   "Samurai goes to wp_4 instead.", "green") == \
        "orange_shogun take_layers stack pink 1 ; black_samurai go_to waypoint 4"
    assert program("Samurai, build a legendary cake on plate three. Actually, hand that over to Shogun.") == \
        "orange_shogun build_cake plate 3 legendary"
    # the control: "make it" a value corrects the value, not the robot
    assert program("Samurai, build a cake on plate 3, no make it plate 4") == "black_samurai build_cake plate 4 any"


def test_the_stack_said_last_by_the_number_said_again() -> None:
    assert program("Orange Shogun, go to the centre first. Then take layers from the third sponge pile. Wait, no, "
                   "the second one.") == "orange_shogun go_to center ; orange_shogun take_layers stack brown 2"
    # the control: a plate said last is left to the plate's own reading
    assert "stack" not in norm("Shogun, build on plate 3. No, the second one.")


def test_a_robot_named_alone_after_the_orders_does_them() -> None:
    assert program("Ten cherries from our dispenser, then all of them in the basket. Shogun.") == \
        "orange_shogun collect_cherries support blue 10 ; orange_shogun fill_basket 10"
    # the control: orders that name their robot keep it
    assert program("Samurai, go home. Shogun.") == "black_samurai return_home"
