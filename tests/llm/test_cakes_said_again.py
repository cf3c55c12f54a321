"""Cakes said again or once for several plates and robots, cherries on each of them, and the words around
them that are no order (a filler after a name, a question to a robot, a score's hedge). Each rule beside a
control."""
from llm_mars.llm.as_said import cakes_in_said_order
from llm_mars.llm.decompose import split_clauses, split_command
from llm_mars.llm.program import Program, Task, drop_repeated_takes
from llm_mars.llm.recipes import Recipe, cut_recipes
from .said import norm, program


def test_another_one_like_that_is_the_cake_before_again() -> None:
    assert norm("Black Samurai, build a two-layer cake on plate 2, then another one like that on plate 4.") == \
        "Black Samurai, build a two-layer cake on plate 2, then build a two-layer cake on plate 4."
    assert program("shogun 1 layer brown cake on plate 1, then another like it on plate 2") == \
        "orange_shogun build_cake plate 1 layers brown ; orange_shogun build_cake plate 2 layers brown"
    # a cherry's "one" on a cake said after is no cake again
    assert norm("os make a cake on plate 2. bs put a cherry on that once its done, and one on the cake on plate 5 "
                "too").endswith("and put a cherry on the cake on plate 5 too")
    # the control: "another cake" with no "like" is a cake of its own, said as it is
    assert norm("os build a cake on plate 2 then another cake on plate 4") == \
        "os build a cake on plate 2 then another cake on plate 4"


def test_a_cake_said_once_for_both_robots_then_each_robots_plates() -> None:
    assert norm("Both of you, build a legendary cake: Black Samurai on plate 5 and Orange Shogun on plate 3.") == \
        "Black Samurai, build a legendary cake on plate 5, and Orange Shogun, build a legendary cake on plate 3."
    assert norm("both of u build legendary cakes, samurai on p5 then p4, shogun on p3") == \
        ("samurai, build a legendary cake on plate 5, then build a legendary cake on plate 4, and shogun, build a "
         "legendary cake on plate 3")
    assert norm("u both build 2 layer cakes brown bottom pink top, samurai on plate 3 shogun on plate 4") == \
        ("samurai, build a 2 layer cake brown bottom pink top on plate 3, and shogun, build a 2 layer cake brown "
         "bottom pink top on plate 4")
    # said as one sentence: "before that" comes before both robots' cakes
    assert program("both of u build a cake, bs on plate 5 os on plate 3. before that tho bs grab the brown stack 3 "
                   "n os the brown stack 1").startswith("black_samurai take_layers stack brown 3 ; orange_shogun "
                                                        "take_layers stack brown 1 ;")
    # the control: one plate for both robots is not one cake each
    assert norm("both of you build a cake, samurai on plate 3 shogun on plate 3") == \
        "both of you build a cake, samurai on plate 3 shogun on plate 3"


def test_a_cherry_on_each_said_with_the_first_plate_is_each_in_the_order_said() -> None:
    said = ("Black Samurai, build a legendary cake on plate 1 first, then another on plate 2. Orange Shogun, once "
            "both cakes are finished, put a cherry on each of them, plate 1 first.")
    assert norm(said).endswith("put a cherry on each of them.")
    assert program(said).endswith("orange_shogun cherry_on_cake plate 1 ; orange_shogun cherry_on_cake plate 2")
    # the control: another plate said first is said as it is
    assert norm("bs build cakes on plates 1 and 2, then a cherry on each, plate 2 first").endswith("plate 2 first")


def test_the_same_again_repeats_the_last_plates_clause_only() -> None:
    assert program("Black Samurai, build legendary cakes: first on plate 1, then on plate 2, then on plate 3.") == \
        ("black_samurai build_cake plate 1 legendary ; black_samurai build_cake plate 2 legendary ; "
         "black_samurai build_cake plate 3 legendary")
    assert norm("ok samurai legendary on plate 4 then cherry, then do same on plate 2.") == \
        ("ok samurai legendary on plate 4 then put a cherry on the cake on plate 4, then legendary on plate 2 then "
         "put a cherry on the cake on plate 2.")
    assert norm("Orange Shogun, put a cherry on the one on plate 1 first and then on the one on plate 2.") == \
        "Orange Shogun, put a cherry on the one on plate 1 first and then put a cherry on the one on plate 2."
    # the control: an order with its cherry said again keeps both
    assert norm("bs build a cake on plate 2 and put a cherry on it, then do the same on plate 4") == \
        ("bs build a cake on plate 2 and put a cherry on the cake on plate 2, then build a cake on plate 4 and put "
         "a cherry on the cake on plate 4")


def test_a_wait_on_all_the_cakes_is_no_order() -> None:
    assert split_clauses("Orange Shogun, once all 3 cakes are done, put a cherry on the cake on plate 1.") == \
        ["Orange Shogun, put a cherry on the cake on plate 1."]
    assert split_clauses("Shogun, once all of them are done, go home") == ["Shogun, go home"]
    # the control: cakes to build are kept
    assert "cakes" in " ".join(split_clauses("Orange Shogun, build 3 cakes, then go home."))


def test_cakes_over_a_list_of_plates_are_built_in_its_order() -> None:
    def cake(robot: str, n: int) -> tuple[str, Task]:
        return robot, Task(robot, "build_cake", {"plate": f"plate_{n}", "recipe": "legendary"})

    said = "Black Samurai, build legendary cakes on plates 1, 2 and 4."
    written = (cake("black_samurai", 1), cake("black_samurai", 4), cake("black_samurai", 2))
    assert cakes_in_said_order(said, written) == (written[0], written[2], written[1])
    # the controls: cakes of two robots, and plates not the list's, stay as written
    two = (cake("black_samurai", 1), cake("orange_shogun", 4), cake("black_samurai", 2))
    assert cakes_in_said_order(said, two) == two
    other = (cake("black_samurai", 3), cake("black_samurai", 1))
    assert cakes_in_said_order(said, other) == other


def test_an_announcement_written_twice_keeps_the_number_said() -> None:
    def say(**params: object) -> tuple[str, Task]:
        return "orange_shogun", Task("orange_shogun", "estimate_score", dict(params))  # type: ignore[arg-type]

    assert drop_repeated_takes(Program((say(estimate=60), say()))).items == (say(estimate=60),)
    assert drop_repeated_takes(Program((say(), say(estimate=60)))).items == (say(estimate=60),)
    # the control: two numbers are two announcements
    assert len(drop_repeated_takes(Program((say(estimate=50), say(estimate=70)))).items) == 2
    assert norm("Shogun, tell us our estimated score, which should be about sixty.") == \
        "Shogun, tell us our estimated score, which should be about 60."


def test_words_around_an_order_that_are_none() -> None:
    # a filler between a robot and its verb: the robot's own order starts there
    assert program("shogun grab the pink layers from pink 1 n then the yellow from yellow 1, samurai uh collect 2 "
                   "cherries at south support") == ("orange_shogun take_layers stack pink 1 ; orange_shogun "
                                                   "take_layers stack yellow 1 ; black_samurai collect_cherries "
                                                   "support south 2")
    # a question to a robot: the orders after it are the one called's
    assert split_command("Orange Shogun, go to waypoint 3. Black Samurai, can you hear me? Build a legendary cake "
                         "on plate 5.")[-1] == "Black Samurai, build a legendary cake on plate 5."
    # the control: a question about a robot calls no one
    assert split_command("Orange Shogun, go to waypoint 3. Is Black Samurai ready? Build a legendary cake on "
                         "plate 5.")[-1] == "Orange Shogun, build a legendary cake on plate 5."


def test_colours_said_twice_in_a_list_are_two_layers() -> None:
    assert cut_recipes("samurai build 3 layer cake on plate 5, brown brown pink")[1] == \
        [Recipe(("brown", "brown", "pink"), ("plate_5",))]
    # the controls: "a brown brown layer" (sponge named by its colour) is one layer, and so is each colour of a
    # recipe said with its layers' names
    assert cut_recipes("a legendary cake on plate 3: brown brown, yellow yellow and pink pink")[1] == \
        [Recipe(("brown", "yellow", "pink"), ("plate_3",))]
    assert cut_recipes("bs a cake on plate 2 with a brown brown layer and pink on top")[1] == \
        [Recipe(("brown", "pink"), ("plate_2",))]
    # one colour and size for every cake of the sentence
    assert cut_recipes("samurai: 2 cakes on plates 1 and 2, both 1 layer pink") == \
        ("samurai: 2 cakes on plates 1 and 2", [Recipe(("pink",), ())])
    assert norm("samurai: 2 cakes pls, plate 1 n plate 2") == "samurai: 2 cakes on plates 1 and 2"


def test_a_correction_said_with_i_meant_or_with_the_layers_of_a_cake() -> None:
    assert norm("bs build a cake on plate 2. I meant plate 4") == "bs build a cake on plate 4"
    assert norm("Orange Shogun, build a one-layer yellow cake on plate 4. No wait, make it two layers, yellow on "
                "the bottom and pink on top.") == \
        "Orange Shogun, build a cake on plate 4, yellow on the bottom and pink on top."
    # the control: "i mean it" with no value takes nothing back
    assert norm("i mean it, go home") == "i mean it, go home"


def test_two_steals_said_first_and_the_other_and_a_cherry_on_each_plate() -> None:
    said = ("shogun steal 2 cakes frm them, 1st onto p1 then the other onto p3. samurai take 6 cherries from south "
            "sup, put 4 in basket, then cherry on p1 and p3 after shogun drops each")
    assert program(said) == ("orange_shogun steal_cake any plate 1 ; orange_shogun steal_cake any plate 3 ; "
                             "black_samurai collect_cherries support south 6 ; black_samurai fill_basket 4 ; "
                             "black_samurai cherry_on_cake plate 1 ; black_samurai cherry_on_cake plate 3")
    # the controls: "the other one" before an order is the other robot; one plate said twice is one cherry
    assert split_command("bs go home. the other one, build a cake on plate 2")[-1] == \
        "Orange Shogun, build a cake on plate 2."
    assert norm("bs put a cherry on plate 1 and plate 1") == "bs put a cherry on plate 1 and plate 1"


def test_both_robots_collect_with_the_order_after_and_a_support_each() -> None:
    assert norm("both robots grab 4 cherries each then dump em in the basket, samurai from blue supp, shogun from "
                "the south one") == ("samurai, grab 4 cherries from blue support then dump them in the basket. "
                                     "shogun, grab 4 cherries from the south support then dump them in the basket")
    # the control: without an order after, each robot collects only
    assert norm("both of u grab 3 cherries: samurai from the north support, shogun from the south one") == \
        "samurai, grab 3 cherries from the north support. shogun, grab 3 cherries from the south support"


def test_steals_said_by_their_source_place_and_one_a_robot() -> None:
    assert norm("shogun steal from their NE corner to our plate 4") == "shogun steal from their plate 5 to our plate 4"
    assert norm("Orange Shogun, steal the cake from the opponent's home and bring it to our plate 4.") == \
        "Orange Shogun, steal the cake from opponent plate 5 and bring it to our plate 4."
    assert norm("Black Samurai, steal the cakes from the opponent's two edge plates: take the one on the east edge to our "
                "plate 3 first").endswith("take the cake on their plate 3 to our plate 3 first")
    assert program("both of u steal a cake each, dont care from where. samurai to plate 1, shogun to plate 3") == \
        "black_samurai steal_cake any plate 1 ; orange_shogun steal_cake any plate 3"
    assert norm("samurai n shogun each steal one: samurai from their plate 4 to our 3, shogun whatever else u can "
                "reach to our plate 2") == ("samurai, steal a cake from their plate 4 to our plate 3. shogun, steal a "
                                            "cake to our plate 2")
    assert program("os steal 2 cakes from them, whichever u can reach, one to plate 1 one to plate 2") == \
        "orange_shogun steal_cake any plate 1 ; orange_shogun steal_cake any plate 2"
    # the controls: "the one on the east edge" of cherries is the support there; a steal's drop is no cake built
    assert norm("samurai grab cherries from the one on the east edge") == "samurai grab cherries from the green support"
    assert program("Black Samurai, steal the cakes from the opponent's two edge plates: take the one on the east edge "
                   "to our plate 3 first.") == "black_samurai steal_cake opponent plate 3 plate 3"


def test_cherries_on_the_cakes_said_before_by_which_and_whose() -> None:
    said = ("Orange Shogun, steal the cake on their plate 1 and put it on our plate 1, then steal the one on their plate "
            "3 and put it on our plate 2. Black Samurai, once both steals are done, put a cherry on each of those cakes.")
    assert program(said).endswith("black_samurai cherry_on_cake plate 1 ; black_samurai cherry_on_cake plate 2")
    assert norm("Samurai, build a legendary cake on plate 1 and then a cake on plate 2. Once the first one is finished, "
                "Shogun puts a cherry on it, and once the second one is finished, a cherry on that one too.").endswith(
        "Shogun puts a cherry on the cake on plate 1, and once the second one is finished, a cherry on the cake on plate "
        "2 too.")
    assert "put a cherry on the cake on plate 3, then put a cherry on the cake on plate 1" in norm(
        "Shogun, steal their plate 4 cake to our plate 3, then their plate 2 cake to our plate 1. Samurai, top both "
        "stolen cakes with them once they are in place.")
    assert program("samurai collect 3 cherries at blue dispenser, put em on the cakes already on plates 1 2 n 3, one "
                   "each") == ("black_samurai collect_cherries support blue 3 ; black_samurai cherry_on_cake plate 1 ; "
                               "black_samurai cherry_on_cake plate 2 ; black_samurai cherry_on_cake plate 3")
    assert program("Orange Shogun, collect ten cherries from the green support, then put one on the cake already "
                   "standing on our plate 4, and do the same for the cake on our plate 1.") == (
        "orange_shogun collect_cherries support green 10 ; orange_shogun cherry_on_cake plate 4 ; "
        "orange_shogun cherry_on_cake plate 1")
    # the control: a cherry on "the cake" with no plate after it is the cake of the plate said last
    assert norm("bs build a cake on plate 2, then a cherry on the cake") == \
        "bs build a cake on plate 2, then a cherry on the cake on plate 2"


def test_a_count_or_a_recipe_said_again_after_scratch_that_or_make_it() -> None:
    assert norm("shogun take 6 cherries frm north support, put 3 in basket, scratch that put 4 in, then go home.") == \
        "shogun take 6 cherries from the north support, put 4 in basket, then go home."
    assert norm("Orange Shogun, build a three-tier legendary cake on plate 1. No, make it a two-layer cake of brown and "
                "pink.") == "Orange Shogun, build a three-tier cake on plate 1 brown and pink."
    assert program("ok shogun legendry cake on plate 3 n after that estimate our score, call it 85").endswith(
        "orange_shogun estimate_score 85")
    # the control: "put them both in the basket" is what is carried, not both robots
    assert program("Orange Shogun, grab two cherries from the west-edge support, put them both in the basket") == \
        "orange_shogun collect_cherries support blue 2 ; orange_shogun fill_basket 2"


def test_a_cherry_on_the_cake_a_robot_stole_and_the_other_cherries_in_the_basket() -> None:
    said = ("shogun steal from their plate 4 onto our 3. samurai go 2 pink stack 3, grab a pink, then cherry on the "
            "cake shogun stole once its there")
    assert program(said, "green") == ("orange_shogun steal_cake opponent plate 4 plate 3 ; black_samurai go_to stack "
                                      "pink 3 ; black_samurai take_layers stack pink 3 ; black_samurai cherry_on_cake "
                                      "plate 3")
    assert norm("bs steal a cake to our plate 4. os 3 cherries from the green support, one on bs's stolen cake, other 2 "
                "in basket").endswith("put 2 cherries in the basket")
    # the control: "go 2" before a number is a drive to plate 2's number as said
    assert norm("go 2 then wait") == "go 2 then wait"


def test_the_words_at_the_end_of_the_last_order_are_no_trip_home() -> None:
    assert split_command("samurai go home. shogun go to wp 2. both wait 5 sec at the end")[-1] == "both wait 5 sec."
    assert program("samurai go home. shogun go to wp 2. both wait 5 sec at the end").endswith("both wait 5")
    # the control: a sentence of one order keeps its words
    assert split_command("both wait 5 sec at the end") == ["both wait 5 sec at the end"]


def test_cakes_and_scores_said_by_lists_places_and_hedges() -> None:
    assert program("Black Samurai, steal the cakes from the opponent's plates 1 and 3 and put them on our plates 1 and 2 "
                   "respectively", "green") == ("black_samurai steal_cake opponent plate 1 plate 1 ; black_samurai "
                                                "steal_cake opponent plate 3 plate 2")
    assert program("ok shogun announce we're at 85") == "orange_shogun estimate_score 85"
    assert norm("samurai put 1 on the cake in the se corner, 1 on plate 3s cake").endswith(
        "put a cherry on the cake on plate 3")
    assert norm("Black Samurai, put one on the cake already standing at home") == \
        "Black Samurai, put a cherry on the cake on plate 5"
    assert program("shogun goto plate 4, build a 1 layer yellow cake") == \
        "orange_shogun go_to plate 4 ; orange_shogun build_cake plate 4 layers yellow"
    assert program("then both steal a cake from them, sam onto our plate 2 n shogun onto plate 4") == \
        "black_samurai steal_cake any plate 2 ; orange_shogun steal_cake any plate 4"
    # the controls: a cake with its own plate after a drive keeps it; "home" as a trip is no plate
    assert program("shogun go to plate 4, build a cake on plate 2") == \
        "orange_shogun go_to plate 4 ; orange_shogun build_cake plate 2 any"
    assert "plate 5" not in norm("Black Samurai, put a cherry on the cake on plate 2, then go home")


def test_shares_counts_and_questions_said_in_passing() -> None:
    assert program("ok samurai: grab five cherries at the blue dispenser, one on the cake at plate 3, rest go in the "
                   "basket") == ("black_samurai collect_cherries support blue 5 ; black_samurai cherry_on_cake plate 3 ; "
                                 "black_samurai fill_basket")
    assert norm("samurai n shogun both grab cherries, samurai at blue support shogun at the south one, 8 each") == \
        "samurai, collect 8 cherries from the blue support. shogun, collect 8 cherries from the south support"
    assert program("Can you tell me how many cherries are left? Anyway, Shogun, collect four cherries from the green "
                   "support.") == "orange_shogun collect_cherries support green 4"
    assert norm("Orange Shogun builds a cake on plate 3. Black Samurai collects 3 cherries from the north support, and "
                "once Orange Shogun's cake is done, it puts a cherry on that cake.").endswith(
        "and it puts a cherry on the cake on plate 3.")
    # the controls: "one on" with no cherries said is no cherry; "can you tell them to ..." is an order
    assert "cherry" not in norm("samurai build a cake, one on plate 3")
    assert split_command("Shogun, go home. Samurai, can you tell me how many cherries are left? Build a cake on plate "
                         "2.")[-1] == "Black Samurai, build a cake on plate 2."
