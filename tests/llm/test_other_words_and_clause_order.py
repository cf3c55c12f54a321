"""Task words operators use that the model was not taught (a twirl, hang tight, empty a support, decorate a
cake with a cherry, the enemy's cake, a cake with all three layers, bottom layer brown), and orders whose
order a clause of time says ("go home after you put a cherry on it", "before you go home, dance"). Each rule
beside a control."""
from llm_mars.llm.clause_order import read_clause_order

from .said import norm, program


def test_a_little_show_said_other_ways_is_the_funny_action() -> None:
    for said in ("Samurai, do a twirl.", "Samurai, celebrate at the end.", "Samurai, spin around at the end.",
                 "Samurai, shimmy when you're done.", "Samurai, do a pirouette."):
        assert program(said) == "black_samurai funny_action", said
    # the control: "spin" alone names no show
    assert "dance" not in norm("samurai, spin the cake on plate 2")


def test_a_wait_said_as_hang_tight_give_it_or_after_some_seconds() -> None:
    assert program("Samurai, hang tight for 5 seconds.") == "black_samurai wait 5"
    assert program("Samurai, give it 5 seconds then go home.") == "black_samurai wait 5 ; black_samurai return_home"
    assert program("Samurai, after 5 seconds go home.") == "black_samurai wait 5 ; black_samurai return_home"
    # the control: "after that" is no wait
    assert norm("Samurai, after that go home.") == "Samurai, after that go home."


def test_cherries_taken_every_way_from_a_support() -> None:
    assert program("Samurai, empty the north support.") == "black_samurai collect_cherries support north"
    assert program("Samurai, take every cherry on the north support.") == "black_samurai collect_cherries support north"
    assert program("Samurai, harvest the cherries on the north support.") == \
        "black_samurai collect_cherries support north"
    assert program("Samurai, toss the cherries into the bucket.") == "black_samurai fill_basket"
    # the control: "empty" of anything but a support is left as said
    assert norm("samurai empty the basket") == "samurai empty the basket"


def test_a_cake_decorated_with_a_cherry_is_a_cherry_on_it() -> None:
    for verb in ("decorate", "garnish", "crown"):
        assert program(f"Samurai, {verb} the cake on plate 2 with a cherry.") == "black_samurai cherry_on_cake plate 2"
    # the control: a cake built and then topped is both
    assert program("Samurai, build a legendary cake on plate 1 and top it with a cherry.") == \
        "black_samurai build_cake plate 1 legendary ; black_samurai cherry_on_cake plate 1"


def test_the_enemy_and_the_rival_are_the_opponent() -> None:
    assert program("Shogun, steal the enemy cake on plate 3 and bring it to our plate 4.") == \
        "orange_shogun steal_cake opponent plate 3 plate 4"
    assert program("Shogun, steal from the rival's plate 3 to our plate 4.") == \
        "orange_shogun steal_cake opponent plate 3 plate 4"
    assert program("Shogun, move their cake from plate 3 over to our plate 4.") == \
        "orange_shogun steal_cake opponent plate 3 plate 4"
    assert program("Shogun, nick their cake on 3 and stick it on our 4.") == \
        "orange_shogun steal_cake opponent plate 3 plate 4"
    # the control: "our cake on 3" is no steal
    assert "their" not in norm("shogun put a cherry on our cake on plate 3")


def test_two_steals_said_by_both_cakes_or_plates_without_put() -> None:
    assert program("Samurai, steal two cakes and put them on plates 1 and 2.") == \
        "black_samurai steal_cake any plate 1 ; black_samurai steal_cake any plate 2"
    assert program("Samurai, steal both of their cakes, one onto plate 1, the other onto plate 2.") == \
        "black_samurai steal_cake any plate 1 ; black_samurai steal_cake any plate 2"
    assert program("Samurai, steal their cakes from plates 1 and 3 onto our plates 1 and 2.") == \
        "black_samurai steal_cake opponent plate 1 plate 1 ; black_samurai steal_cake opponent plate 3 plate 2"


def test_layers_said_by_their_place_first_or_with_a_hyphen() -> None:
    assert program("Samurai, build a cake on plate 4, bottom layer brown, top layer pink.") == \
        "black_samurai build_cake plate 4 layers brown pink"
    assert program("Samurai, make a pink-on-brown cake on plate 4.") == "black_samurai build_cake plate 4 layers brown pink"
    assert program("Samurai, make a cake with all three layers on plate 2.") == "black_samurai build_cake plate 2 any"
    # the control: said bottom up, the colours stay in their order
    assert program("Samurai, make a brown-and-pink cake on plate 4.") == "black_samurai build_cake plate 4 layers brown pink"


def test_an_order_said_after_another_by_a_clause_of_time_comes_first() -> None:
    assert program("Samurai, go home after you put a cherry on the cake on plate 1.") == \
        "black_samurai cherry_on_cake plate 1 ; black_samurai return_home"
    assert program("Samurai, build a legendary cake on plate 1, but only after you've collected 5 cherries from "
                   "the north support.") == \
        "black_samurai collect_cherries support north 5 ; black_samurai build_cake plate 1 legendary"
    assert program("Samurai, before you go home, do a dance.") == "black_samurai funny_action ; black_samurai return_home"
    assert program("Samurai, before building a cake on plate 2, take the brown layers from brown stack 1.") == \
        "black_samurai take_layers stack brown 1 ; black_samurai build_cake plate 2 any"
    # the controls: "and after he ..." is "then", as some say it; "after that" and "after 5 seconds" are not
    # read here; said in the order done, nothing moves
    assert program("Black Samurai makes a legendary cake on plate 3 and after he puts one cherry on it.") == \
        "black_samurai build_cake plate 3 legendary ; black_samurai cherry_on_cake plate 3"
    for said in ("Samurai, build a cake on plate 1 after that.", "go home after 5 seconds",
                 "Samurai, after you take the pink layers from pink stack 1, build a cake on plate 2."):
        assert read_clause_order(said) == (said, [])


def test_amounts_said_in_words_that_are_no_number_words() -> None:
    assert program("Samurai, wait half a minute.") == "black_samurai wait 30"
    assert program("Samurai, wait for a quarter of a minute.") == "black_samurai wait 15"
    assert program("Samurai, collect half a dozen cherries from the south support.") == \
        "black_samurai collect_cherries support south 6"
    assert program("samurai fill the basket with a couple of cherries from the south support") == \
        "black_samurai collect_cherries support south 2 ; black_samurai fill_basket 2"
    # the control: "a minute" alone is left to the model
    assert norm("samurai wait a minute then go home") == "samurai wait a minute then go home"


def test_never_mind_with_instead_corrects_the_order_before() -> None:
    assert program("Samurai, go to plate 2. Never mind, go to plate 3 instead.") == "black_samurai go_to plate 3"
    assert program("Samurai, build a cake on plate 2. nvm, plate 3 instead.") == "black_samurai build_cake plate 3 any"
    # the control: "never mind" as an aside takes nothing back
    assert program("Samurai, go to plate 2. Never mind, it does not matter. Then wait 5 s.") == \
        "black_samurai go_to plate 2 ; black_samurai wait 5"


def test_the_first_or_last_of_the_cakes_said_and_the_same_again_for_the_other_robot() -> None:
    assert program("Samurai, build cakes on plates 1 and 2. Shogun, put a cherry on the first one.") == \
        ("black_samurai build_cake plate 1 any ; black_samurai build_cake plate 2 any ; "
         "orange_shogun cherry_on_cake plate 1")
    assert program("Samurai, build cakes on plates 1, 2 and 3. Shogun, put a cherry on the last one.").endswith(
        "orange_shogun cherry_on_cake plate 3")
    assert program("Samurai, build a legendary cake on plate 1. Shogun, you too, on plate 2.") == \
        "black_samurai build_cake plate 1 legendary ; orange_shogun build_cake plate 2 legendary"
    assert program("Samurai, build a legendary cake on plate 1. Shogun, same as Samurai but on plate 4.") == \
        "black_samurai build_cake plate 1 legendary ; orange_shogun build_cake plate 4 legendary"
    # the control: with one plate said, "the first one" names no plate of a list
    assert program("Samurai, build a cake on plate 1, then put a cherry on the first one you see.") == \
        "black_samurai build_cake plate 1 any ; black_samurai cherry_on_cake plate 1"


def test_how_to_go_about_an_order_and_places_to_keep_away_from_are_no_orders() -> None:
    assert program("Shogun, please try and collect 5 cherries from the north support.") == \
        "orange_shogun collect_cherries support north 5"
    assert program("Shogun, as fast as you can, collect 5 cherries from the north support.") == \
        "orange_shogun collect_cherries support north 5"
    assert program("Shogun, no rush, collect 5 cherries from the north support.") == \
        "orange_shogun collect_cherries support north 5"
    assert program("Shogun, go to plate 2 but avoid plate 3.") == "orange_shogun go_to plate 2"
    assert program("Samurai, go to plate 2 and don't go near their robot.") == "black_samurai go_to plate 2"
    # the control: "don't forget to go home" is an order
    assert program("Shogun, don't forget to go home at the end.") == "orange_shogun return_home"


def test_a_cake_said_layer_by_layer_or_its_recipe_after_it() -> None:
    assert program("Samurai, put a brown layer on plate 2, then a yellow one on it and a pink one on top.") == \
        "black_samurai build_cake plate 2 legendary"
    assert program("Samurai, place a brown layer on plate 2 and a pink layer on top.") == \
        "black_samurai build_cake plate 2 layers brown pink"
    assert program("Samurai, place a pink layer on plate 4.") == "black_samurai build_cake plate 4 layers pink"
    assert program("Samurai, pile up a brown and a pink layer on plate 2.") == \
        "black_samurai build_cake plate 2 layers brown pink"
    assert program("Samurai, build a cake on plate 2 - legendary please.") == "black_samurai build_cake plate 2 legendary"
    # the control: a layer put on a cake already there is no cake of its own
    assert "build a" not in norm("Samurai, put a pink layer on the cake on plate 2.")


def test_the_basket_filled_from_a_support_and_cherries_scored_in_it() -> None:
    for said in ("Shogun, fill our basket using cherries from the south support.",
                 "Shogun, fill the basket from the south support.",
                 "Shogun, fill the basket with the cherries from the south support."):
        assert program(said) == "orange_shogun collect_cherries support south ; orange_shogun fill_basket", said
    assert program("Shogun, collect 6 cherries from the north support and score them in the basket.") == \
        "orange_shogun collect_cherries support north 6 ; orange_shogun fill_basket 6"
    assert program("Shogun, collect the cherries on the support next to the basket.") == \
        "orange_shogun collect_cherries support north"
    # the control: a score announced is still a score
    assert program("Shogun, announce a score of 70.") == "orange_shogun estimate_score 70"


def test_what_is_done_at_a_place_said_after_it_comes_after_the_drive_there() -> None:
    assert program("Samurai, wait 5 seconds at the center.") == "black_samurai go_to center ; black_samurai wait 5"
    assert program("Samurai, dance in the middle of the field.") == "black_samurai go_to center ; black_samurai funny_action"
    assert program("Samurai, announce 60 points when you get home.") == \
        "black_samurai return_home ; black_samurai estimate_score 60"
    assert program("Samurai, let everyone know we expect 90.") == "black_samurai estimate_score 90"
    # the control: said in the order done, it stays so
    assert program("Samurai, go to the center and wait 5 seconds there.") == \
        "black_samurai go_to center ; black_samurai wait 5"


def test_cakes_of_one_colour_or_a_layer_said_twice_beside_other_cakes() -> None:
    assert program("Samurai, build one legendary cake on plate 2 and one plain brown cake on plate 4.") == \
        "black_samurai build_cake plate 2 legendary ; black_samurai build_cake plate 4 layers brown"
    assert program("Samurai, build a 1 layer brown cake on plate 1 and a 1 layer pink cake on plate 2.") == \
        "black_samurai build_cake plate 1 layers brown ; black_samurai build_cake plate 2 layers pink"
    assert program("Samurai, make a cake on plate 2 with two brown layers and a pink one on top.") == \
        "black_samurai build_cake plate 2 layers brown brown pink"
    assert program("Samurai, build an upside-down legendary cake on plate 2.") == \
        "black_samurai build_cake plate 2 layers pink yellow brown"
    assert program("Samurai, build a legendary cake but without the cream on plate 2.") == \
        "black_samurai build_cake plate 2 layers brown pink"
    assert program("Samurai, a legendary cake on plate 1 please, and Shogun a brown-pink one on plate 2.") == \
        "black_samurai build_cake plate 1 legendary ; orange_shogun build_cake plate 2 layers brown pink"
    assert program("Samurai and Shogun, each build a legendary cake: Samurai on 1, Shogun on 2.") == \
        "black_samurai build_cake plate 1 legendary ; orange_shogun build_cake plate 2 legendary"
    assert program("Samurai, build a brown cake with pink on top on plate 2.") == \
        "black_samurai build_cake plate 2 layers brown pink"
    # the control: colours said after the cake are its layers, not a cake of one colour
    assert program("Samurai, build a cake on plate 2, brown with pink on top.") == \
        "black_samurai build_cake plate 2 layers brown pink"


def test_steals_said_by_their_side_their_plates_in_a_list_or_a_cake_picked_up_there() -> None:
    assert program("Shogun, steal a cake from their side of the field to our plate 4.") == "orange_shogun steal_cake any plate 4"
    assert program("Shogun, steal a cake from the green side and put it on plate 2.") == \
        "orange_shogun steal_cake any plate 2"
    assert program("Shogun, steal their cake on the plate by the green support to our plate 4.") == \
        "orange_shogun steal_cake opponent plate 3 plate 4"
    assert program("Shogun, steal their cakes: plate 1 to our plate 1, plate 3 to our plate 2.") == \
        "orange_shogun steal_cake opponent plate 1 plate 1 ; orange_shogun steal_cake opponent plate 3 plate 2"
    assert program("Shogun, drive to their plate 1, pick up the cake and drop it on our plate 2.") == \
        "orange_shogun steal_cake opponent plate 1 plate 2"
    assert program("Samurai, build a cake with a sponge base, cream filling and icing on top on plate 2.") == \
        "black_samurai build_cake plate 2 legendary"
    # the control: the green side named for cherries is the green support's
    assert "plates" not in norm("Shogun, collect 4 cherries from the green side.")
