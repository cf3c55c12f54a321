"""Cakes listed once and then shared out between the robots, a cherry on a cake said inside the build, a
clause that opens with a robot's name, cherries on "each of them" after both robots' cakes, and a cake said
to be legendary after its plate. Each rule beside a control."""
from llm_mars.llm.decompose import split_clauses
from llm_mars.llm.program import Program, Task, allocate_any
from llm_mars.llm.recipes import cut_recipes
from .said import norm, program


def test_cakes_on_a_plate_list_then_shared_out_by_plate() -> None:
    assert norm("build legendary cakes on plates 1 and 4, samurai does 1 shogun does 4") == \
        "samurai, build a legendary cake on plate 1. shogun, build a legendary cake on plate 4"
    assert norm("cakes on plates 1 and 2. os does 1, bs the other one") == \
        "os, build a cake on plate 1. bs, build a cake on plate 2"
    # the control: a list of cakes not shared out stays one order
    assert norm("build cakes on plates 1 and 2") == "build cakes on plates 1 and 2"


def test_a_cherry_said_inside_the_build_is_an_order_of_its_own() -> None:
    assert norm("samurai build a cake on plate 2 with a cherry on top") == \
        "samurai build a cake on plate 2 and put a cherry on the cake on plate 2"
    assert program("samurai build a cake on plate 2 with a cherry on top") == \
        "black_samurai build_cake plate 2 any ; black_samurai cherry_on_cake plate 2"


def test_a_clause_opening_with_a_robots_name_is_that_robots_own() -> None:
    # "there" refers back, but the clause is Shogun's: not merged into Samurai's
    assert split_clauses("Samurai, build a cake on plate 2, and Shogun, there is a cake on plate 4, put a cherry "
                         "on it") == ["Samurai, build a cake on plate 2.", "Shogun, there is a cake on plate 4.",
                                      "Orange Shogun, put a cherry on it."]
    # the control: a clause that refers back without naming a robot stays with the one before
    assert split_clauses("Shogun, go to their plate 1, and steal the cake there") == \
        ["Shogun, go to their plate 1, and steal the cake there"]


def test_cherries_on_each_of_both_robots_cakes_go_to_whoever_built_each() -> None:
    assert program("bs legendary on 5 n on 4, os legendary on 3. cherry on each one of them") == (
        "black_samurai build_cake plate 5 legendary ; black_samurai build_cake plate 4 legendary ; "
        "orange_shogun build_cake plate 3 legendary ; black_samurai cherry_on_cake plate 5 ; "
        "black_samurai cherry_on_cake plate 4 ; orange_shogun cherry_on_cake plate 3")
    # the controls: one robot's cakes keep that robot; a robot named for the cherries does them all
    assert program("bs build cakes on plates 3 and 4. then cherry on both") == (
        "black_samurai build_cake plate 3 any ; black_samurai build_cake plate 4 any ; "
        "black_samurai cherry_on_cake plate 3 ; black_samurai cherry_on_cake plate 4")
    assert program("Samurai, legendary on plate 2. Shogun, cake on plate 4. Then Shogun put a cherry on both.") == (
        "black_samurai build_cake plate 2 legendary ; orange_shogun build_cake plate 4 any ; "
        "orange_shogun cherry_on_cake plate 2 ; orange_shogun cherry_on_cake plate 4")


def test_a_cake_said_legendary_after_its_plate() -> None:
    assert program("make the cake of three floors on the plate 1, the legendary one") == \
        "any build_cake plate 1 legendary"
    # the control: a cake that is not legendary stays any
    assert program("make the cake of three floors on the plate 1") == "any build_cake plate 1 any"


def test_a_correction_of_a_destination_a_stack_or_an_order_said_again() -> None:
    assert norm("shogun steal the cake off their plate 2 onto our 3 - no wait, onto our 1") == \
        "shogun steal the cake from their plate 2 onto our plate 1"
    assert program("samurai grab yellow from stack 4 n pink from stack 2 - wait no, pink from stack 4") == \
        "black_samurai take_layers stack yellow 4 ; black_samurai take_layers stack pink 4"
    assert program("samurai take pink from stack 4, then dance. um no dont dance, just go to wp2") == \
        "black_samurai take_layers stack pink 4 ; black_samurai go_to waypoint 2"
    assert norm("Orange Shogun, build a legendary cake on our plate 3 and another one on plate 1; no, make the "
                "second one on plate 4 instead.") == \
        "Orange Shogun, build a legendary cake on our plate 3 and another one on plate 4."
    # the controls: "do not forget" keeps the order; a cake moved by "build it on" is the cake's own plate, not
    # the plate said last
    assert norm("go to plate 2. no, do not forget the cherry") == "go to plate 2. no, do not forget the cherry"
    assert norm("build a cake on plate 3 and go to plate 1. no, build it on plate 4") == \
        "build a cake on plate 4 and go to plate 1"


def test_recipes_joined_by_plus_or_said_as_one_layer_under_another() -> None:
    assert program("samurai: 2 layer cake brown+yellow on plate 1") == \
        "black_samurai build_cake plate 1 layers brown yellow"
    assert program("Black Samurai, build a cake on plate 1 with a brown layer under a yellow one") == \
        "black_samurai build_cake plate 1 layers brown yellow"
    # the controls: two colours to take are no recipe, joined by "+" or not
    assert cut_recipes("take the brown one and the yellow one") == ("take the brown one and the yellow one", [])
    assert cut_recipes("grab brown+yellow layers then build on plate 2") == \
        ("grab brown+yellow layers then build on plate 2", [])


def test_a_drive_to_a_corner_is_to_the_plate_there_ours_or_theirs() -> None:
    assert norm("shogun go to the se corner") == "shogun go to our plate 2"
    assert norm("shogun go to the se corner", "green") == "shogun go to their plate 2"
    assert norm("drive to the north-west corner") == "drive to our plate 5"
    # the control: a corner that is no drive's is left to the other readings
    assert norm("build a cake in the south-east corner") != "build a cake in our plate 2"


def test_short_names_and_words_said_loosely() -> None:
    assert norm("sam: say we got 75 points") == "samurai: announce 75 points"
    assert norm("osh make a legend cake on plate 2") == "shogun make a legendary cake on plate 2"
    assert norm("samurai call out our score first, ninety five, then go home") == \
        "samurai call out our score first, 95, then go home"
    assert norm("shogun grab cherries from south support, like four, put em in basket") == \
        "shogun grab cherries from the south support, like 4, put them in basket"
    assert norm("samurai go plate 3 then wp 2") == "samurai go to plate 3 then wp 2"
    # the controls: "same" is no name, "one of" no count, "go home" needs no "to"
    assert norm("shogun same thing") == "shogun same thing"
    assert norm("the score is one of the best") == "the score is one of the best"
    assert norm("shogun go home") == "shogun go home"


def test_a_cherry_on_the_number_one() -> None:
    assert program("samurai legendary on plate 5, shogun legendary on plate 3. then sam cherry on the 5 one, "
                   "sho cherry on the 3 one.") == (
        "black_samurai build_cake plate 5 legendary ; orange_shogun build_cake plate 3 legendary ; "
        "black_samurai cherry_on_cake plate 5 ; orange_shogun cherry_on_cake plate 3")


def test_a_clause_said_to_a_robot_is_that_robots() -> None:
    # the model gave "samurai announce 120" to Shogun, whose orders came just before
    assert program("shogun go to plate 1, wait five secs there then come home. samurai announce 120") == (
        "orange_shogun go_to plate 1 ; orange_shogun wait 5 ; orange_shogun return_home ; "
        "black_samurai estimate_score 120")
    # the control: a robot named late in a clause does not take the clause's first order
    assert program("Samurai, take the sponge layers from brown stack 1, then build a legendary cake on plate 1, "
                   "and Shogun will finish it off with a cherry on top.") == (
        "black_samurai take_layers stack brown 1 ; black_samurai build_cake plate 1 legendary ; "
        "orange_shogun cherry_on_cake plate 1")


def test_a_take_of_a_colour_is_from_the_one_stack_of_it_said() -> None:
    assert program("shogun brown layers from brown 2, yellow from yellow 2", "green") == \
        "orange_shogun take_layers stack brown 2 ; orange_shogun take_layers stack yellow 2"


def test_a_plate_alone_after_a_cake_is_another_cake() -> None:
    assert program("Black Samurai, build legendary cakes first on plate 1, then on plate 2, then on plate 4.") == (
        "black_samurai build_cake plate 1 legendary ; black_samurai build_cake plate 2 legendary ; "
        "black_samurai build_cake plate 4 legendary")
    # the control: after a drive, a plate alone is a drive
    assert program("shogun go to plate 1, then on plate 2") == "orange_shogun go_to plate 1 ; orange_shogun go_to plate 2"


def test_cherries_on_the_cakes_on_plates_build_no_cake() -> None:
    assert program("Orange Shogun, put a cherry on each of the cakes on plate 2 and plate 4.") == \
        "orange_shogun cherry_on_cake plate 2 ; orange_shogun cherry_on_cake plate 4"


def test_a_cherry_given_to_no_robot_goes_to_the_one_holding_cherries() -> None:
    prog = Program((("orange_shogun", Task("orange_shogun", "collect_cherries", {"support": "support_green", "count": 3})),
                    ("any", Task("any", "cherry_on_cake", {"plate": "plate_1"}))))
    assert [t.robot for t in allocate_any(prog).tasks()] == ["orange_shogun", "orange_shogun"]
    # the control: a cherry on a cake a robot builds is that robot's
    prog = Program((("orange_shogun", Task("orange_shogun", "collect_cherries", {"count": 3})),
                    ("black_samurai", Task("black_samurai", "build_cake", {"plate": "plate_1", "recipe": "any"})),
                    ("any", Task("any", "cherry_on_cake", {"plate": "plate_1"}))))
    assert [t.robot for t in allocate_any(prog).tasks()] == ["orange_shogun", "black_samurai", "black_samurai"]


def test_an_order_handed_over_after_it_is_said() -> None:
    assert split_clauses("cherries on both cakes, shogun does that, n the last one goes in the basket") == \
        ["Orange Shogun, cherries on both cakes.", "Orange Shogun, n the last one goes in the basket."]
    # the control: an order that names its robot first keeps it
    assert split_clauses("shogun go home, samurai wait 5 seconds") == \
        ["shogun go home.", "samurai wait 5 seconds."]


def test_the_same_thing_repeats_a_cherry_said_without_its_article() -> None:
    assert norm("shogun legendary cake on plate 2 n cherry on top, samurai same thing on plate 3") == (
        "shogun legendary cake on plate 2 and put a cherry on the cake on plate 2, samurai legendary cake on "
        "plate 3 and put a cherry on the cake on plate 3")


def test_a_cakes_layers_taken_in_its_clause_come_before_it() -> None:
    assert program("Samurai, build a two-layer cake on plate 4, brown at the bottom and pink on top, using brown "
                   "stack 4 for the sponge.") == \
        "black_samurai take_layers stack brown 4 ; black_samurai build_cake plate 4 layers brown pink"


def test_drives_to_waypoints_in_the_order_said() -> None:
    assert program("bs will do wp 1, wp 2, wp 3, wp 4 then home", "green") == (
        "black_samurai go_to waypoint 1 ; black_samurai go_to waypoint 2 ; black_samurai go_to waypoint 3 ; "
        "black_samurai go_to waypoint 4 ; black_samurai return_home")


def test_a_robots_cake_typed_without_its_apostrophe_and_the_opponents_home_plate() -> None:
    assert norm("samurai build a cake on plate 1. shogun after samurais cake put a cherry on it") == \
        "samurai build a cake on plate 1. shogun after samurai's cake put a cherry on the cake on plate 1"
    assert norm("steal the cake from the opponent's home plate") == "steal the cake from their plate 5"


def test_a_cherry_on_that_and_one_on_its_own_cake() -> None:
    assert norm("samurai build a cake on plate 2. shogun put a cherry on that once its done") == \
        "samurai build a cake on plate 2. shogun put a cherry on the cake on plate 2 once its done"
    assert program("Black Samurai, build a legendary cake on plate 5 while Orange Shogun builds one on plate 3. When "
                   "both cakes are finished, Orange Shogun puts a cherry on the plate 5 cake first and then one on "
                   "its own cake.").endswith("orange_shogun cherry_on_cake plate 5 ; orange_shogun cherry_on_cake plate 3")
    # the control: "that" before a noun of its own is no cake
    assert norm("shogun put a cherry on that plate 2 cake") != \
        "shogun put a cherry on the cake on plate 2 plate 2 cake"


def test_legendary_said_beside_a_plate_of_a_list() -> None:
    assert sorted(program("bs build 3 cakes: plate 1 legendary, plate 4 legendary, n plate 5 just brown n yellow")
                  .split(" ; ")) == ["black_samurai build_cake plate 1 legendary", "black_samurai build_cake plate 4 legendary",
                                     "black_samurai build_cake plate 5 layers brown yellow"]
    # the control: a cake of the list said without the word stays any
    assert program("bs build cakes on plate 1 and plate 2, legendary on plate 2") == \
        "black_samurai build_cake plate 1 any ; black_samurai build_cake plate 2 legendary"


def test_a_plate_by_its_letter_and_layers_both_of_a_colour() -> None:
    assert norm("shogun steal a cake from them onto our p2") == "shogun steal a cake from their plates onto our plate 2"
    assert program("samurai take pink stack 3. then cake on plate 5 with 2 layer, both pink") == \
        "black_samurai take_layers stack pink 3 ; black_samurai build_cake plate 5 any"
    # the control: "both" before an order is both robots
    assert program("samurai build a cake on plate 5. then both go home") == \
        "black_samurai build_cake plate 5 any ; both return_home"


def test_three_typed_as_there_before_seconds() -> None:
    assert norm("shogun wait there seconds") == "shogun wait 3 seconds"
    # the control: "there" as a place stays
    assert norm("shogun go to plate 2 and wait there 5 seconds") == "shogun go to plate 2 and wait there 5 seconds"


def test_typos_that_are_words_of_their_own() -> None:
    assert norm("samuraai wit fiive sec then do ur lil dane") == "samurai wait 5 sec then do your funny action"
    assert norm("then just hant there fivd ses") == "then just wait 5 sec"
    assert norm("byild legrnd cakee on plae 1") == "build legendary cake on plate 1"
    # the control: "wit" that is no wait stays
    assert norm("a wit of a robot") == "a wit of a robot"


def test_a_letter_held_down() -> None:
    assert norm("samuraiiii put a cherry on the cake on plate 3") == "samurai put a cherry on the cake on plate 3"
    assert norm("gooooo home shogunnnn") == "go home shogun"
    # the control: a word with a letter doubled is left as it is
    assert norm("shogun wait 3 seconds") == "shogun wait 3 seconds"


def test_a_wait_on_the_teammates_cake_is_no_order_of_its_own() -> None:
    assert program("Orange Shogun, steal the cake from the opponent's plate 4 onto our plate 1. Black Samurai, once "
                   "that stolen cake is there, put a cherry on it", "green") == \
        "orange_shogun steal_cake opponent plate 4 plate 1 ; black_samurai cherry_on_cake plate 1"
    assert split_clauses("Orange Shogun, put a cherry on the cake on plate 3, and after Samurai's cake on plate 1 is "
                         "finished, put a cherry on the cake on plate 1 too") == \
        ["Orange Shogun, put a cherry on the cake on plate 3.", "Orange Shogun, put a cherry on the cake on plate 1 too."]


def test_a_command_that_names_one_robot_and_says_you_is_that_robots() -> None:
    assert program("Could you perhaps go to the south-west quarter first? Then maybe take the pink layers from pink "
                   "stack 1. And, if possible, come home at the end, Shogun.") == \
        "orange_shogun go_to waypoint 1 ; orange_shogun take_layers stack pink 1 ; orange_shogun return_home"
    assert program("ok um could you maybe do the little dance thing at the end?? sorry if thats a weird ask. i mean "
                   "the black one, sorry") == "black_samurai funny_action"
    # the control: a command that says no "you" leaves its unnamed orders to either robot
    assert program("build a cake on plate 2. Samurai, go home.") == "any build_cake plate 2 any ; black_samurai return_home"


def test_there_after_its_place_in_the_clause_and_a_robot_after_also() -> None:
    assert program("orange bot hang on 3 sec then go to the south west quarter, need u there before 20s") == \
        "orange_shogun wait 3 ; orange_shogun go_to waypoint 1"
    assert program("bs make a cake on plate 4 and also os announce 70 points") == \
        "black_samurai build_cake plate 4 any ; orange_shogun estimate_score 70"


def test_first_said_twice_is_one_first() -> None:
    assert split_clauses("Orange Shogun, make a cake on plate 3, but first, before anything else, go get the pink "
                         "stack 1") == ["Orange Shogun, go get the pink stack 1.", "Orange Shogun, make a cake on plate 3."]


def test_cakes_shared_out_with_you_take_and_plate_numbers_as_words() -> None:
    assert norm("legendary cakes on plates 3 and 5!! samurai u take five, shogun three.") == \
        "samurai, build a legendary cake on plate 5. shogun, build a legendary cake on plate 3."
    # the control: plates not among the cakes said leave the order as said
    assert norm("legendary cakes on plates 3 and 5, samurai u take one, shogun two") == \
        "legendary cakes on plates 3 and 5, samurai u take one, shogun two"


def test_one_on_a_plates_cake_is_a_cherry() -> None:
    assert program("bs gonna take 2 cherrys from north, put 1 on the plate 1 cake n 1 on the plate 2 cake (theyre "
                   "already there), then go home") == (
        "black_samurai collect_cherries support north 2 ; black_samurai cherry_on_cake plate 1 ; "
        "black_samurai cherry_on_cake plate 2 ; black_samurai return_home")
