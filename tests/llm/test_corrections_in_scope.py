"""Corrections said with what they correct: the robot, whose plate, the value taken back, the verb; said
sentences later; and orders repeated with a recipe of their own. Each rule beside a control."""
from llm_mars.llm.corrections import resolve_corrections
from .said import norm


def fixed(text: str) -> str:
    return resolve_corrections(text)[0]


def test_a_correction_that_names_a_robot_corrects_that_robots_order() -> None:
    assert fixed("bs steal a cake to our plate 2. os steal another, to plate 3. hmm no os plate 4. then home") == \
        "bs steal a cake to our plate 2. os steal another, to plate 4. then home"
    assert fixed("bs legendary on plate 3. os legendary on plate 4. no wait bs plate 1 instead.") == \
        "bs legendary on plate 1. os legendary on plate 4."
    assert fixed("Samurai, steal the cake on their plate 2 and put it on our plate 1. Shogun, steal the one on their "
                 "plate 4 and put it on our plate 3. No, wait, Shogun, put yours on plate 4.") == \
        ("Samurai, steal the cake on their plate 2 and put it on our plate 1. Shogun, steal the one on their "
         "plate 4 and put it on our plate 4.")
    # the control: a robot named with no value after it hands the order over, as before
    assert fixed("Samurai, go to plate 2. No, Shogun.") == "Shogun, go to plate 2."


def test_whose_plate_a_correction_says_picks_the_plate_it_corrects() -> None:
    # their plate: the source of the steal, not its target
    assert fixed("os steal the cake on their plate 1 to our plate 2, no wait their plate 4.") == \
        "os steal the cake on their plate 4 to our plate 2."
    assert fixed("os steal from their plate 2 to our plate 1.. wait no os from their plate 5.") == \
        "os steal from their plate 5 to our plate 1."
    # our plate: the target, said by its number alone before the references name it
    assert fixed("bs steal their plate 4 to our 4. no wait bs to our plate 2.") == \
        "bs steal their plate 4 to our plate 2."
    # the control: no side said, the last plate said
    assert fixed("steal from their plate 3 to plate 1, no, plate 2") == "steal from their plate 3 to plate 2"


def test_the_value_taken_back_and_the_verb_pick_the_plate() -> None:
    assert fixed("bs legendary on plate 3. os legendary on plate 4. no wait os do plate 2 not 4.") == \
        "bs legendary on plate 3. os legendary on plate 2."
    assert fixed("a legendary cake on plate 3. Then put a cherry on it. And, um, no, not plate 3, I meant plate 1. "
                 "Also go home.") == "a legendary cake on plate 1. Then put a cherry on it. Also go home."
    assert fixed("samurai put a cherry on the cake on plate 1 then go home.. wait no its on plate 2 not 1") == \
        "samurai put a cherry on the cake on plate 2 then go home"
    assert fixed("build a legendary cake on plate 1, then go to plate 3. Actually, no, build it on plate 2 instead.") \
        == "build a legendary cake on plate 2, then go to plate 3."
    assert fixed("their plate 1 -> our plate 4, cherry on it. then both home. uh wait, not plate 4, plate 2") == \
        "their plate 1 -> our plate 2, cherry on it. then both home"
    # the control: "wait" with no value after it is no correction
    assert fixed("go to plate 2, wait, not so fast") == "go to plate 2, wait, not so fast"


def test_a_correction_said_later_moves_the_cherry_on_that_cake_too() -> None:
    text = norm("Black Samurai, build a legendary cake on plate 1. Then put a cherry on it. Actually, no, build it "
                "on plate 2 instead; it's less crowded.")
    assert "plate 1" not in text and text.count("plate 2") == 2
    text = norm("We're green today. Black Samurai, steal a cake from the opponents and put it on our plate 4. Orange "
                "Shogun, put a cherry on it once it's there. Then both of you go home. Actually, Samurai, put it on "
                "plate 3 instead.", "green")
    assert "Orange Shogun, put a cherry on the cake on plate 3" in text and "plate 4" not in text


def test_why_a_value_is_meant_is_no_order() -> None:
    assert fixed("steal the cake from their plate 3 and bring it to our plate 1. No, wait, their plate 2 has the "
                 "better cake, take that one instead. And go home.") == \
        "steal the cake from their plate 2 and bring it to our plate 1. And go home."
    assert fixed("os steal cake from their plate 1 to our plate 1.. no their plate 3, same target. then home") == \
        "os steal cake from their plate 3 to our plate 1. then home"


def test_a_recipe_corrected_for_one_robot_and_a_repeat_with_its_own_recipe() -> None:
    assert fixed("samurai cake on plate 1 brown yellow, os cake on plate 2 brown yellow too, wait no os do yellow "
                 "then pink. both home") == "samurai cake on plate 1 brown yellow, os cake on plate 2 yellow then " \
                                            "pink. both home"
    assert norm("Shogun, build a cake on plate three with yellow at the bottom and pink on top. Samurai, do the same "
                "on plate four, but brown then yellow.") == \
        ("Shogun, build a cake on plate 3 with yellow at the bottom and pink on top. Samurai, build a cake on plate 4 "
         "with brown then yellow.")
    assert "plate 4, 2 layers, brown and yellow" in norm(
        "samurai build a cake on plate 2, 2 layers, brown and yellow, then shogun does the same on plate 4")
    # the control: a repeat with no recipe after it keeps the recipe said
    assert norm("Shogun, build a cake on plate 3 with yellow at the bottom and pink on top. Samurai, do the same on "
                "plate 4.").endswith("Samurai, build a cake on plate 4 with yellow at the bottom and pink on top.")


def test_each_robot_its_own_cake() -> None:
    from llm_mars.batch.eval_jobs import ModelTrees

    trees = ModelTrees()
    for said in ("bs will build a legendary on plate 1, os a legendary on plate 3, then they each put a cherry on "
                 "their own cake", "bs legendary on plate 1. os legendary on plate 3. cherrys on both, each ur own"):
        trees(said, "blue")
        program = trees.last_program(said, "blue")
        assert "black_samurai cherry_on_cake plate 1" in program and "orange_shogun cherry_on_cake plate 3" in program
        assert "cherry_on_cake plate 3 ; black_samurai" not in program
    # the control: cherries on both with no "own" are both cakes, by whoever was told
    said = "bs legendary on plate 1. os legendary on plate 3. os cherries on both"
    trees(said, "blue")
    program = trees.last_program(said, "blue")
    assert "orange_shogun cherry_on_cake plate 1" in program and "orange_shogun cherry_on_cake plate 3" in program


def test_scratch_that_then_an_order_puts_the_new_order_in_the_place_of_the_old() -> None:
    assert fixed("Shogun, meanwhile, go to the north support. No, scratch that, be useful for once: go home "
                 "before 60 seconds.") == "Shogun, meanwhile, be useful for once: go home before 60 seconds."
    assert fixed("Black Samurai, be home before 90 seconds. No, scratch that, Samurai, be home before 85.") == \
        "Samurai, be home before 85."
    assert fixed("bs go to wp 2 then wait 5 s. scratch that, go to wp 3") == "bs go to wp 2 then go to wp 3"
    # a score said again corrects a score, not the plate said last
    assert fixed("bring it to our plate four. Orange Shogun, please do the funny action at the end. No, scratch that, "
                 "just announce ninety points.") == "bring it to our plate four. Orange Shogun, just announce ninety points."
    assert fixed("announce 80 points. no wait, say ninety") == "announce ninety points"
    assert fixed("shogun go to center. no scratch that, go to wp 4. then wait 3 s") == "shogun go to wp 4. then wait 3 s"
    assert fixed("Samurai, build a cake on plate 3 with 3 layers of anything. Actually, make it a legendary one. Go") \
        == "Samurai, build a legendary cake on plate 3. Go"
    # the controls: a value after it replaces the value; a handover hands the order over
    assert fixed("build a cake on plate 2, no scratch that, plate 4") == "build a cake on plate 4"
    assert fixed("Samurai, go home. No, scratch that, Shogun does it.") == "Shogun, go home."
    assert "make it plate 2" not in norm("Samurai, build a legendary cake on plate one. No, scratch that: make it plate two.")
    assert fixed("bs go home. no, legendary") == "bs go home. no, legendary"


def test_cakes_named_by_where_they_stand() -> None:
    assert norm("um shogun pls build smth on plate 5, 3 layers whatever, then cherry on it") == \
        "um shogun pls build a cake on plate 5, 3 layers whatever, then cherry on the cake on plate 5"
    assert norm("samurai put one on the cake already at 4") == "samurai put a cherry on the cake on plate 4"
    assert norm("bs put a cherry on the home cake") == "bs put a cherry on the cake on plate 5"
    assert norm("please collect two cherries from the green dispenser on our side", "green") == \
        "please collect 2 cherries from the support_green"
    # the control: a count after "at" is no plate
    assert "at 4 layers" in norm("build the cake at 4 layers")


def test_a_time_said_again_corrects_the_time_not_the_plate() -> None:
    assert norm("Samurai, wait ten seconds, then build a legendary cake on plate 2. Actually wait fifteen "
                "seconds, not ten.") == "Samurai, wait 15 seconds, then build a legendary cake on plate 2."
    assert fixed("bs build a cake on plate 2 then wait 5 s. no wait 8") == "bs build a cake on plate 2 then wait 8 s"
    # the number taken back said after the one meant
    assert fixed("os fill the basket with 6 cherries, no 8 not 6") == "os fill the basket with 8 cherries"
    # the control: a count said again with no time corrects the count said last
    assert fixed("samurai wait 10s, grab 4 cherries from the north support. actually 6 cherries") == \
        "samurai wait 10s, grab 6 cherries from the north support"
