"""A recipe said by its layers: read by rule out of the sentence, given to the sentence's cakes, built by
the tree with the sorter set to it, and graded by the cake's layers."""
from __future__ import annotations

from llm_mars.llm.expand import expand_program
from llm_mars.llm.program import Program, Task, format_program, parse_program
from llm_mars.llm.recipes import Recipe, apply_recipes, cut_recipes
from llm_mars.llm.references import resolve_references


def test_a_recipe_by_layers_is_cut_out_with_the_plates_it_is_said_for():
    text, recipes = cut_recipes("Black Samurai, build cakes on plates 1 and 3, each with brown at the bottom and "
                                "yellow on top.")
    assert text == "Black Samurai, build cakes on plates 1 and 3."
    assert recipes == [Recipe(("brown", "yellow"), ("plate_1", "plate_3"))]
    # Positions win over the order said; "home" is the home plate.
    assert cut_recipes("put 3 layers on our home: yellow at the bottom, then brown, then pink on top.")[1] == \
        [Recipe(("yellow", "brown", "pink"), ("plate_5",))]
    assert cut_recipes("um samurai, 2 layers, pink top yellow bottom, on plate 2.")[1] == \
        [Recipe(("yellow", "pink"), ("plate_2",))]


def test_colours_of_stacks_to_take_and_a_cake_named_by_one_colour_are_no_recipe():
    for sentence in ("take the brown and yellow layers and build a cake on plate 3.",
                     "grab the pink stack and the yellow stack, then go home.",
                     "build a yellow cake on plate 2."):
        assert cut_recipes(sentence) == (sentence, [])


def test_the_recipe_goes_to_the_cakes_on_its_plates_only():
    prog = parse_program("black_samurai build_cake plate 1 any ; black_samurai build_cake plate 2 any ; "
                         "black_samurai take_layers pink")
    out = apply_recipes(prog, [Recipe(("brown", "pink"), ("plate_1",))])
    assert format_program(out) == ("black_samurai build_cake plate 1 layers brown pink ; "
                                   "black_samurai build_cake plate 2 any ; black_samurai take_layers pink")
    assert [t.as_eval() for t in out.tasks()][0]["layer_colors"] == ["brown", "pink"]
    legendary = apply_recipes(prog, [Recipe(("brown", "yellow", "pink"), ())])
    assert format_program(legendary).count("legendary") == 2


def test_a_recipe_cake_takes_each_colour_once_sorts_and_the_next_such_cake_is_only_placed():
    prog = Program((("black_samurai", Task("black_samurai", "build_cake", {"plate": "plate_2", "recipe": "any",
                                                                          "colors": "brown pink"})),
                    ("black_samurai", Task("black_samurai", "build_cake", {"plate": "plate_4", "recipe": "any",
                                                                          "colors": "brown pink"}))))
    doc = expand_program(prog).trees["black_samurai"]
    leaves = [line.strip() for line in doc.splitlines() if line.strip().startswith(("<TakeLayers", "<Restack",
                                                                                    "<PlaceCake"))]
    assert leaves == ['<TakeLayers color="brown"/>', '<TakeLayers color="pink"/>', '<Restack recipe="brown;pink"/>',
                      '<PlaceCake plate="plate_2" recipe="brown;pink"/>', '<PlaceCake plate="plate_4" recipe="brown;pink"/>']


def test_do_the_same_said_to_the_teammate_repeats_every_order_said_to_the_first_robot():
    text, _ = resolve_references("Samurai, legendary cake on plate 3. Then a cherry on it. Shogun, same again on "
                                 "plate 4. Then both of you home.")
    assert "Shogun, legendary cake on plate 4. Then a cherry on the cake on plate 4. Then both" in text
    text, _ = resolve_references("build a legendary cake on plate 5, then do the same on plate 3")
    assert text == "build a legendary cake on plate 5, then build a legendary cake on plate 3"


def test_a_recipe_said_from_the_top_down_is_read_bottom_up():
    for said in ("build a cake on plate 1 with pink over brown.", "build a cake on plate 1, pink on top of brown.",
                 "build a cake on plate 1, brown under pink."):
        assert cut_recipes(said)[1] == [Recipe(("brown", "pink"), ("plate_1",))], said


def test_a_recipe_cake_after_a_legendary_one_is_sorted_from_the_legendary_cakes_still_held():
    # A Restack of three stacks leaves three legendary cakes: after one is placed the grippers hold two
    # and have no room for more stacks, and those two hold a layer of each colour.
    prog = parse_program("black_samurai build_cake plate 2 legendary ; "
                         "black_samurai build_cake plate 1 layers yellow pink")
    doc = expand_program(prog).trees["black_samurai"]
    leaves = [line.strip() for line in doc.splitlines() if line.strip().startswith(("<TakeLayers", "<Restack",
                                                                                    "<PlaceCake"))]
    assert leaves == ['<TakeLayers color="brown"/>', '<TakeLayers color="yellow"/>', '<TakeLayers color="pink"/>',
                      '<Restack/>', '<PlaceCake plate="plate_2"/>', '<Restack recipe="yellow;pink"/>',
                      '<PlaceCake plate="plate_1" recipe="yellow;pink"/>']
    # The control: with no legendary cake held, the recipe's stacks are taken.
    alone = expand_program(parse_program("black_samurai build_cake plate 1 layers yellow pink")).trees["black_samurai"]
    assert '<TakeLayers color="yellow"/>' in alone and '<TakeLayers color="pink"/>' in alone
