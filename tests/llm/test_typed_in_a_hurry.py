"""Orders typed in a hurry: shortened words, a place's number run into its noun, compass points cut short, an
ordinal said alone, "what" by ear, colours over one stack number, a collect said once for two robots and
"each" after it, two steals put one and the other, a plate said again by its corner. Each rule beside a
control."""
from .said import norm, program


def test_shortened_colours_and_the_centre() -> None:
    assert program("shogun grab yel from yel stk 2 n pnk from pnk stk 2", "green") == \
        "orange_shogun take_layers stack yellow 2 ; orange_shogun take_layers stack pink 2"
    assert program("samrai builds 2 tier on plate 1 brn+pnk") == "black_samurai build_cake plate 1 layers brown pink"
    assert program("shogun go to pink stack 2 then go ctr") == \
        "orange_shogun go_to stack pink 2 ; orange_shogun go_to center"
    # the control: "yell" is a word of its own, not a colour
    assert "yellow" not in norm("samurai yell out 50 points")


def test_a_number_run_into_its_noun_and_a_compass_point_cut_short() -> None:
    assert norm("shogun steal the cake off opp plate5 onto our plate 4", "green") == \
        "shogun steal the cake from their plate 5 onto our plate 4"
    assert norm("grab 4 cheries frm sth support") == "grab 4 cherries from the south support"
    assert program("samurai collect 3 at the nrth dispenser") == "black_samurai collect_cherries support north 3"
    # the controls: "sth" alone is "something", "est" before a number an estimate
    assert norm("build sth nice") == "build something nice"
    assert norm("est 60") == "estimate 60"


def test_an_ordinal_alone_orders_and_what_typed_by_ear() -> None:
    assert program("Orange Shogun: 1st go to wp2, then collect 5 cherries") == \
        "orange_shogun go_to waypoint 2 ; orange_shogun collect_cherries 5"
    assert norm("shogun go home. wat time is it lol") == "shogun go home. what time is it lol"
    assert norm("wats our score") == "what's our score"
    # the controls: "1st plate" is plate 1; "wat 5 sec" is a wait
    assert norm("samurai build a cake on the 1st plate") == "samurai build a cake on plate 1"
    assert program("samurai wat 5 sec") == "black_samurai wait 5"


def test_colours_over_one_stack_number_or_a_list_as_long() -> None:
    assert norm("samu grab brwn, yel n pink frm the #1 stacks") == \
        "samurai grab the brown stack 1, the yellow stack 1 and the pink stack 1"
    assert norm("samurai take brown and pink from stacks 1 and 2") == \
        "samurai take the brown stack 1 and the pink stack 2"
    # the control: a list of another length is left as said
    assert norm("samurai take brown and pink from stacks 1, 2 and 3") == \
        "samurai take brown and pink from stacks 1, 2 and 3"


def test_a_robot_after_a_comma_with_just_before_its_verb_takes_the_order() -> None:
    assert program("shogun take brwn frm brown stk 2 then go to opp plate 3, samurai jus head hoem") == \
        "orange_shogun take_layers stack brown 2 ; orange_shogun go_to opponent plate 3 ; black_samurai return_home"
    # the control: with no verb after it, the robot named last is the one the order is for
    assert program("go to plate 3 then wait 4 seconds, samurai") == \
        "black_samurai go_to plate 3 ; black_samurai wait 4"


def test_a_count_said_once_for_two_collects_and_each_after_them() -> None:
    assert program("Black Samurai collects four cherries from the blue support while Orange Shogun collects four "
                   "from the green one.") == \
        "black_samurai collect_cherries support blue 4 ; orange_shogun collect_cherries support green 4"
    assert program("u both go take 5 cherrys, sam frm green supp, shog frm nrth supp, each dump em in basket") == \
        ("black_samurai collect_cherries support green 5 ; orange_shogun collect_cherries support north 5 ; "
         "both fill_basket")
    # the control: "take 2 from the brown stack" is no collect of cherries
    assert "cherries" not in norm("samurai take 2 from the brown stack")


def test_two_steals_put_one_and_the_other() -> None:
    assert norm("samurai snag 2 cakes off opp plates, put 1 on plate 1 n the othr on plate 3") == \
        "samurai steal a cake off their plates onto our plate 1, then steal a cake onto our plate 3"
    # the control: one cake snagged is one steal, as said
    assert program("samurai snag a cake off their plate 2 onto our plate 4") == \
        "black_samurai steal_cake opponent plate 2 plate 4"


def test_a_plate_said_again_by_its_corner() -> None:
    assert program("samurai build on plate 4.. um actually the sw corner one", "green") == \
        "black_samurai build_cake plate 2 any"
    # the control: after a stack, "the nw corner one" is no plate
    assert "plate" not in norm("samurai take pink from stack 2.. actually the nw corner one", "green")


def test_the_next_robots_order_said_without_a_stop_and_supports_by_name_alone() -> None:
    assert program("samurai go home shogun go to center") == "black_samurai return_home ; orange_shogun go_to center"
    assert program("bs 10 cherries north, dump in basket, then dance") == \
        "black_samurai collect_cherries support north 10 ; black_samurai fill_basket 10 ; black_samurai funny_action"
    assert program("shogun >> 4 cherries south >> basket") == \
        "orange_shogun collect_cherries support south 4 ; orange_shogun fill_basket 4"
    # the controls: a robot after "then", or as the doer of "the cake ... builds", starts no order of its own
    assert norm("samurai build a cake on plate 2 then shogun put a cherry on it").count(".") == 0
    assert norm("put a cherry on the cake samurai builds") == "put a cherry on the cake samurai builds"
