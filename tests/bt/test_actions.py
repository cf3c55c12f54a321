"""Robot node bindings on a fake robot context: drive, act, reasons, halts, team claims."""
from __future__ import annotations

import pytest

from llm_mars.bt.actions import TeamClaims

from .helpers import FakeRobot, robot_tree, run_robot


def doc(body: str) -> str:
    return f'<root BTCPP_format="4"><BehaviorTree ID="main">{body}</BehaviorTree></root>'


def test_take_stack_drives_to_the_stack_then_grips():
    ctx = FakeRobot()
    tree, rec = robot_tree(ctx, doc('<TakeStack stack="stack_brown_3"/>'))
    status, ticks = run_robot(ctx, tree)
    assert status == "SUCCESS"
    assert ctx.log == [("goal", (0.725, 1.875)), ("start", "take_stack")]
    assert ctx.grippers[0] == ["brown"] * 3 and ctx.stacks["stack_brown_3"] == 0
    assert ticks == 5  # 2 ticks driving, arrival + start in the 3rd, 2 polls of the mechanism
    assert ctx.claimed_by("stack_brown_3") is None  # released when done


def test_failure_reason_reaches_the_transition():
    ctx = FakeRobot()
    ctx.stacks["stack_brown_3"] = 0
    tree, rec = robot_tree(ctx, doc('<TakeStack stack="stack_brown_3"/>'))
    assert tree.tick_once() == "FAILURE"
    last = [t for t in rec.transitions if t.status == "FAILURE"][0]
    assert last.reason == "stack_brown_3 is empty" and ctx.log == []


def test_mechanism_and_navigation_failures_give_their_reasons():
    ctx = FakeRobot(fail_actions={"take_stack": "a layer slipped"})
    tree, rec = robot_tree(ctx, doc('<TakeStack stack="stack_pink_3"/>'))
    assert run_robot(ctx, tree)[0] == "FAILURE"
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == ["a layer slipped"]
    ctx = FakeRobot(fail_drive="blocked by opponent_1")
    tree, rec = robot_tree(ctx, doc('<TakeStack stack="stack_pink_3"/>'))
    assert run_robot(ctx, tree)[0] == "FAILURE"
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == ["blocked by opponent_1"]


def test_a_blocked_drive_is_planned_again_after_pauses_in_match_time_then_fails_with_its_reason():
    ctx = FakeRobot(fail_drive="goal occupied by robot at (1.00, 1.50)")
    tree, rec = robot_tree(ctx, doc('<GoTo place="center"/>'))
    statuses = []
    for _ in range(40):  # 0.5 s of match time a tick: pauses of 1, 2 and 4 s between the four tries
        statuses.append(tree.tick_once())
        ctx.step()
        ctx.time_left -= 0.5
        if statuses[-1] != "RUNNING":
            break
    assert statuses[-1] == "FAILURE"
    assert sum(1 for kind, _ in ctx.log if kind == "goal") == 4
    assert 14 <= len(statuses) <= 20  # 1 + 2 + 4 s of pauses at 0.5 s a tick, and the drives
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == [
        "goal occupied by robot at (1.00, 1.50) (4 tries)"]


def test_a_teammate_cannot_take_a_claimed_stack():
    claims = TeamClaims()
    a = FakeRobot("black_samurai", claims=claims)
    b = FakeRobot("orange_shogun", claims=claims)
    ta, _ = robot_tree(a, doc('<TakeStack stack="stack_yellow_3"/>'))
    tb, rb = robot_tree(b, doc('<Sequence><Inverter><ElementAvailable element="stack_yellow_3"/></Inverter>'
                               '<TakeStack stack="stack_yellow_3"/></Sequence>'))
    assert ta.tick_once() == "RUNNING" and claims.claimed_by("stack_yellow_3") == "black_samurai"
    assert tb.tick_once() == "FAILURE"  # the Inverter passed: the stack is claimed...
    reasons = [t.reason for t in rb.transitions if t.status == "FAILURE" and t.path == "0/1"]
    assert reasons == ["stack_yellow_3 is claimed by black_samurai"]  # ...and TakeStack refuses it


def test_take_layers_picks_the_nearest_unclaimed_stack_of_the_colour():
    claims = TeamClaims()
    claims.claim("orange_shogun", "stack_pink_3")
    ctx = FakeRobot(claims=claims)  # at (0.2, 2.7): pink_3 is nearest but claimed
    tree, _ = robot_tree(ctx, doc('<TakeLayers color="pink"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log[0] == ("goal", (1.775, 2.425))  # stack_pink_4


def test_halt_while_driving_stops_and_releases_the_claim():
    ctx = FakeRobot(drive_ticks=10)
    tree, rec = robot_tree(ctx, doc('<TakeStack stack="stack_brown_1"/>'))
    tree.tick_once()
    assert ctx.claimed_by("stack_brown_1") == "black_samurai"
    tree.halt()
    assert ctx.log[-1] == ("stop", None) and ctx.claimed_by("stack_brown_1") is None
    assert rec.transitions[-1].reason == "halted"


def test_halt_while_acting_halts_the_mechanism():
    ctx = FakeRobot(drive_ticks=0, act_ticks=10)
    tree, _ = robot_tree(ctx, doc('<FunnyAction/>'))
    assert tree.tick_once() == "RUNNING"
    tree.halt()
    assert ctx.log == [("start", "funny_action"), ("halt", None)]


def test_steal_cake_goes_to_both_plates():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    tree, _ = robot_tree(ctx, doc('<StealCake from_plate="opponent_plate_2" to_plate="plate_4"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log == [("goal", (0.225, 0.225)), ("start", "steal_cake"), ("goal", (1.775, 1.875)),
                       ("start", "place_cake")]


def test_an_open_steal_takes_from_the_nearest_of_their_plates_where_the_camera_sees_a_cake():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)  # at (0.2, 2.7), near their plate 4 (0.225, 1.875)
    ctx.seen = [(0.23, 0.22), (0.21, 1.88), (1.0, 1.5)]  # on their plates 2 and 4, and one in the middle
    tree, _ = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log[:2] == [("goal", (0.225, 1.875)), ("start", "steal_cake")]


def test_an_open_steal_leaves_the_cake_a_teammate_went_for_and_takes_the_next_one():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)  # at (0.2, 2.7), near their plate 4 (0.225, 1.875)
    ctx.seen = [(0.23, 0.22), (0.21, 1.88)]  # on their plates 2 and 4
    ctx.claims.claim("orange_shogun", "plate_green_4")  # the teammate's open steal chose their plate 4
    tree, _ = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log[:2] == [("goal", (0.225, 0.225)), ("start", "steal_cake")]
    assert ctx.claimed_by("plate_green_2") is None  # released when done
    # the control: with every cake seen taken by the teammate, there is none to steal
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.seen = [(0.21, 1.88)]
    ctx.claims.claim("orange_shogun", "plate_green_4")
    tree, rec = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert tree.tick_once() == "FAILURE" and ctx.log == []
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == [
        "the cakes seen on their plates are a teammate's to steal (opponent_plate_4)"]


def test_an_open_steal_leaves_the_cake_a_steal_of_the_team_names():
    """The teammate's tree steals from their plate 4 by name: the open steal takes the cake on their plate 2,
    though plate 4's is nearer, and fails when plate 4's is the only one seen."""
    from llm_mars.bt.actions import steals_named

    ctx = FakeRobot(drive_ticks=0, act_ticks=1)  # at (0.2, 2.7), near their plate 4 (0.225, 1.875)
    ctx.seen = [(0.23, 0.22), (0.21, 1.88)]  # on their plates 2 and 4
    mate, _ = robot_tree(FakeRobot("orange_shogun"), doc('<StealCake from_plate="opponent_plate_4" to_plate="plate_3"/>'))
    ctx.team_link().steals_named["orange_shogun"] = steals_named(mate)
    assert ctx.team_link().steals_named["orange_shogun"] == {"opponent_plate_4"}
    tree, _ = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log[:2] == [("goal", (0.225, 0.225)), ("start", "steal_cake")]
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.seen = [(0.21, 1.88)]
    ctx.team_link().steals_named["orange_shogun"] = frozenset({"opponent_plate_4"})
    tree, rec = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert tree.tick_once() == "FAILURE" and ctx.log == []
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == [
        "the cakes seen on their plates are other steals' of the team (opponent_plate_4)"]
    # the control: an open steal of the teammate names no plate, and the nearest cake is taken
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.seen = [(0.23, 0.22), (0.21, 1.88)]
    open_mate, _ = robot_tree(FakeRobot("orange_shogun"), doc('<StealCake from_plate="any" to_plate="plate_3"/>'))
    ctx.team_link().steals_named["orange_shogun"] = steals_named(open_mate)
    tree, _ = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log[:2] == [("goal", (0.225, 1.875)), ("start", "steal_cake")]


def test_an_open_steal_fails_when_no_cake_is_seen_and_waits_for_a_first_frame():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    tree, rec = robot_tree(ctx, doc('<StealCake from_plate="any" to_plate="plate_1"/>'))
    assert tree.tick_once() == "RUNNING" and ctx.log == []  # no camera frame yet
    ctx.seen = [(1.0, 1.5)]  # a cake, but on none of their plates
    assert tree.tick_once() == "FAILURE"
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == ["no cake seen on their plates"]


def test_a_cherry_waits_for_the_teammates_cake_to_be_seen_on_the_plate():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries = 3
    ctx.seen = []  # the camera shows no cake on plate 2 yet
    tree, _ = robot_tree(ctx, doc('<DropCherry plate="plate_2"/>'))
    assert tree.tick_once() == "RUNNING" and tree.tick_once() == "RUNNING" and ctx.log == []
    ctx.seen = [(1.77, 0.23)]  # the teammate put it down
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.log == [("goal", (1.775, 0.225)), ("start", "drop_cherry")]


def test_a_robot_standing_at_the_plate_does_not_wait_for_a_cake_its_own_body_may_hide():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries, ctx.seen = 3, []
    px, py = ctx.field.position("plate_1", "blue")
    ctx.xy = (px + 0.08, py - 0.05)  # beside the south support, over plate 1's edge
    tree, _ = robot_tree(ctx, doc('<DropCherry plate="plate_1"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ("start", "drop_cherry") in ctx.log


def test_a_cherry_for_a_cake_that_never_comes_fails_after_the_patience():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries, ctx.seen = 3, []
    tree, rec = robot_tree(ctx, doc('<DropCherry plate="plate_2"/>'))
    assert tree.tick_once() == "RUNNING"
    ctx.time_left -= 46.0
    assert tree.tick_once() == "FAILURE"
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == ["no cake seen on plate_2 yet for 45 s"]


def test_conditions_read_the_robot_state():
    ctx = FakeRobot()
    ctx.grippers[0] = ["brown", "yellow"]
    ctx.time_left = 12.5
    ctx.cakes["plate_2"] = 1
    body = ('<Sequence><HoldingLayers min="2"/><Inverter><HoldingLayers min="3"/></Inverter>'
            '<Inverter><HoldingCherries/></Inverter><TimeLeft seconds="12"/><PlateFree plate="plate_1"/>'
            '<Inverter><PlateFree plate="plate_2"/></Inverter><Inverter><TimeLeft seconds="20"/></Inverter></Sequence>')
    tree, rec = robot_tree(ctx, doc(body))
    assert tree.tick_once() == "SUCCESS"
    reasons = {t.path: t.reason for t in rec.transitions if t.status == "FAILURE"}
    assert reasons == {"0/1/0": "holding 2 layers, want 3", "0/2/0": "holding 0 cherries, want 1",
                       "0/5/0": "1 cakes on plate_2", "0/6/0": "12.5 s left"}


def test_go_to_point_outside_the_field_fails():
    ctx = FakeRobot()
    tree, rec = robot_tree(ctx, doc('<GoToPoint x="2.5" y="1.0"/>'))
    assert tree.tick_once() == "FAILURE"
    assert rec.transitions[-2].reason == "(2.50, 1.00) is outside the field"


def test_two_robots_returning_home_park_on_separate_spots_that_both_fit_the_zone():
    from llm_mars.bt.actions import home_spots
    from llm_mars.sim.scoring import in_home_zone

    claims = TeamClaims()
    a = FakeRobot("black_samurai", claims=claims)
    b = FakeRobot("orange_shogun", claims=claims)
    ta, _ = robot_tree(a, doc("<ReturnHome/>"))
    tb, _ = robot_tree(b, doc("<ReturnHome/>"))
    assert run_robot(a, ta)[0] == "SUCCESS" and run_robot(b, tb)[0] == "SUCCESS"
    assert a.xy == pytest.approx((0.175, 2.825)) and b.xy == pytest.approx((0.425, 2.575))
    dist = ((a.xy[0] - b.xy[0]) ** 2 + (a.xy[1] - b.xy[1]) ** 2) ** 0.5
    assert dist >= 0.35  # both fit, with room for the navigator
    for r in (a, b):
        assert in_home_zone(a.field, "blue", *r.xy)
        assert abs(r.xy[0] - 0.225) <= 0.2 + 1e-9 and abs(r.xy[1] - 2.775) <= 0.2 + 1e-9  # 2.5 cm inside the square: the navigator stops within 2 cm
    # the spots stay claimed once parked; green's are mirrored about x = 1
    assert {claims.claimed_by("home_spot_a"), claims.claimed_by("home_spot_b")} == {"black_samurai", "orange_shogun"}
    green = home_spots(a.field, "green")
    assert green[0][1:] == pytest.approx((2.0 - home_spots(a.field, "blue")[0][1], home_spots(a.field, "blue")[0][2]))


def test_return_home_fails_with_a_reason_when_teammates_hold_the_spots():
    claims = TeamClaims()
    claims.claim("orange_shogun", "home_spot_a")
    claims.claim("opponent_1", "home_spot_c")  # (a third robot of ours, say) holds the other pair
    ctx = FakeRobot(claims=claims)
    ctx.other_robots = [(0.30, 2.50, 0.15)]  # ... and a fourth stands in the rest of the zone
    tree, rec = robot_tree(ctx, doc("<ReturnHome/>"))
    assert run_robot(ctx, tree)[0] == "FAILURE"
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == ["no free spot in the home zone"]


def test_return_home_parks_off_the_named_spots_when_a_robot_parked_beside_its_spot_leaves_none():
    """The teammate stands 5 cm off spot A toward spot B: B is too close to it, and so are C and D; a point
    deeper in the open side of the zone is free, and the end zone counts it."""
    import math

    from llm_mars.bt.actions import home_spots
    from llm_mars.sim.scoring import in_home_zone

    a = FakeRobot()
    _, ax, ay = home_spots(a.field, "blue")[0]
    a.other_robots = [(ax + 0.035, ay - 0.035, 0.15)]
    tree, _ = robot_tree(a, doc("<ReturnHome/>"))
    assert run_robot(a, tree)[0] == "SUCCESS"
    assert in_home_zone(a.field, "blue", *a.xy)
    assert math.hypot(a.xy[0] - ax - 0.035, a.xy[1] - ay + 0.035) >= 0.35


class MissingCollector(FakeRobot):
    """Its collector misses one cherry of each of the first ``misses`` collections."""

    def __init__(self, misses: int, **kw) -> None:
        super().__init__(**kw)
        self.misses = misses

    def _apply(self, h) -> None:
        super()._apply(h)
        if h.name == "collect_cherries" and self.misses > 0:
            self.misses -= 1
            self.cherries -= 1  # fell on the table
            h.reason = "one missed"


@pytest.mark.parametrize("misses, collections, held", [(0, 1, 6), (1, 2, 6), (2, 3, 6), (5, 3, 5)])
def test_collect_cherries_makes_up_for_missed_cherries_twice_at_most(misses, collections, held):
    ctx = MissingCollector(misses)
    tree, rec = robot_tree(ctx, doc('<CollectCherries support="support_north" count="6"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"  # a top-up that falls short does not fail the task
    assert [e for e in ctx.log if e[0] == "start"] == [("start", "collect_cherries")] * collections
    assert ctx.cherries == held
    reason = [t.reason for t in rec.transitions if t.status == "SUCCESS"][0]
    assert reason == (None if collections == 1 else f"{held} of 6 collected ({collections - 1} more "
                      f"{'try' if collections == 2 else 'tries'})")


class ToppingUpMisses(MissingCollector):
    """One cherry of the first collection misses, and then the whole of the first top-up (one cherry, missed:
    the mechanism fails "every cherry missed the collector")."""

    def _apply(self, h) -> None:
        first_top_up = h.name == "collect_cherries" and self.misses == 0 and not getattr(self, "_topped", False)
        super()._apply(h)
        if first_top_up and [e for e in self.log if e[0] == "start"].count(("start", "collect_cherries")) == 2:
            self._topped = True
            self.cherries -= int(h.params["count"])
            h.status, h.reason = "failed", "every cherry missed the collector"


def test_a_top_up_that_missed_whole_is_tried_again():
    ctx = ToppingUpMisses(1)
    tree, rec = robot_tree(ctx, doc('<CollectCherries support="support_north" count="8"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert [e for e in ctx.log if e[0] == "start"] == [("start", "collect_cherries")] * 3
    assert ctx.cherries == 8
    assert [t.reason for t in rec.transitions if t.status == "SUCCESS"][0] == "8 of 8 collected (2 more tries)"
    # the control: with no tries left (one top-up allowed), the failed top-up ends the task with what it holds
    ctx = ToppingUpMisses(1)
    tree, rec = robot_tree(ctx, doc('<CollectCherries support="support_north" count="8"/>'))
    from llm_mars.bt.actions import CollectCherries
    old, CollectCherries.TOP_UPS = CollectCherries.TOP_UPS, 1
    try:
        assert run_robot(ctx, tree)[0] == "SUCCESS"
    finally:
        CollectCherries.TOP_UPS = old
    assert ctx.cherries == 7
    assert [t.reason for t in rec.transitions if t.status == "SUCCESS"][0] == "7 of 8 collected (1 more try)"


def test_a_top_up_stops_at_the_collector_capacity():
    ctx = MissingCollector(1)
    ctx.cherries = 5  # 5 + 6 is more than the collector holds (10): one miss leaves it full, no top-up
    tree, _ = robot_tree(ctx, doc('<CollectCherries support="support_north" count="6"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.cherries == 10 and [e for e in ctx.log if e[0] == "start"] == [("start", "collect_cherries")]


def test_collect_cherries_waits_while_a_teammate_holds_the_support_then_collects():
    claims = TeamClaims()
    ctx = FakeRobot("orange_shogun", claims=claims)
    claims.claim("black_samurai", "support_south")
    tree, rec = robot_tree(ctx, doc('<CollectCherries support="support_south" count="3"/>'))
    for _ in range(5):
        assert tree.tick_once() == "RUNNING"  # waiting, not failing (a Retry would burn its tries)
    assert ctx.log == []
    claims.release("black_samurai")
    assert run_robot(ctx, tree)[0] == "SUCCESS" and ctx.cherries == 3


def test_it_gives_up_when_the_support_stays_claimed():
    claims = TeamClaims()
    ctx = FakeRobot("orange_shogun", claims=claims)
    claims.claim("black_samurai", "support_south")
    tree, rec = robot_tree(ctx, doc('<CollectCherries support="support_south" count="3"/>'))
    assert tree.tick_once() == "RUNNING"
    ctx.time_left -= 25.0
    assert tree.tick_once() == "FAILURE"
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == [
        "support_south is claimed by black_samurai for 20 s"]


def test_cherries_that_missed_the_basket_are_made_up_for_with_another_trip():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries, ctx.basket_misses = 10, 2  # two of the ten miss the basket
    tree, rec = robot_tree(ctx, doc('<FillBasket count="10"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    # 8, then the 2 short (3 collected: one more than short, another might miss; the spare stays held)
    assert ctx.basket == 10 and ctx.cherries == 1
    assert [a for kind, a in ctx.log if kind == "start"] == ["fill_basket", "collect_cherries", "fill_basket"]
    assert [t.reason for t in rec.transitions if t.status == "SUCCESS"] == ["10 of 10 in the basket (1 more trip)"]


def test_a_make_up_throw_that_misses_is_thrown_again_with_the_spare():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries, ctx.throw_misses = 10, [1, 1]  # 9 of 10 go in; the one short misses on the first make-up
    tree, rec = robot_tree(ctx, doc('<FillBasket count="10"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    # the trip collects two (one spare), the throw of one misses, the spare held is thrown from the basket
    assert ctx.basket == 10 and ctx.cherries == 0
    assert [a for kind, a in ctx.log if kind == "start"] == ["fill_basket", "collect_cherries", "fill_basket",
                                                            "fill_basket"]
    assert [t.reason for t in rec.transitions if t.status == "SUCCESS"] == ["10 of 10 in the basket (2 more trips)"]


def test_making_up_for_a_miss_keeps_the_cherries_held_for_later_tasks():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries, ctx.basket_misses = 8, 1  # six for the basket, two for cakes; one of the six misses
    tree, _ = robot_tree(ctx, doc('<FillBasket count="6"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.basket == 6 and ctx.cherries == 3  # the two for the cakes and the spare


def test_all_cherries_in_the_basket_need_no_other_trip():
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.cherries = 6
    tree, _ = robot_tree(ctx, doc('<FillBasket count="6"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.basket == 6 and [a for kind, a in ctx.log if kind == "start"] == ["fill_basket"]


def test_a_cake_the_robot_put_down_itself_needs_no_camera_to_take_a_cherry():
    # Standing over its own cake, the robot hides it from the camera: it remembers putting it there.
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.grippers[0] = ["brown"] * 3
    ctx.cherries, ctx.seen = 3, []
    tree, _ = robot_tree(ctx, doc('<Sequence><PlaceCake plate="plate_2"/><DropCherry plate="plate_2"/></Sequence>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert [a for kind, a in ctx.log if kind == "start"] == ["place_cake", "drop_cherry"]
    assert ctx.placed == ["plate_2"]


def test_the_announced_estimate_is_the_teams_own_ledger_not_the_referees_count():
    # A legendary cake set down with a cherry, 5 cherries counted into the basket, the funny action:
    # 3 layers + 4 legendary + 3 cherry, 5 basket + 5 cherries + 5 counter, 5 funny, 15 end zone = 45.
    ctx = FakeRobot()
    ctx.grippers = [["brown", "yellow", "pink"], [], []]
    ctx.cherries = 6
    body = ('<Sequence><PlaceCake plate="plate_1"/><DropCherry plate="plate_1"/><FillBasket count="5"/>'
            '<FunnyAction/><AnnounceScore estimate="-1"/></Sequence>')
    tree, _ = robot_tree(ctx, doc(body))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    book = ctx.ledger()
    assert book.cakes == {"plate_1": ["brown", "yellow", "pink"]} and book.cherries_on == {"plate_1"}
    assert book.basket == 5 and book.funny
    assert [p for n, p in ctx.log if n == "start" and p == "announce_score"]
    assert ctx.last_params("announce_score")["estimate"] == 45
    given = FakeRobot()
    tree, _ = robot_tree(given, doc('<AnnounceScore estimate="42"/>'))
    run_robot(given, tree)
    assert given.last_params("announce_score")["estimate"] == 42  # a value the operator gave stays


def test_return_home_skips_a_spot_a_robot_is_seen_standing_on():
    from llm_mars.bt.actions import home_spots

    ctx = FakeRobot()
    (_, ax, ay), (_, bx, by) = home_spots(ctx.field, "blue")[:2]
    ctx.other_robots = [(ax + 0.01, ay - 0.01, 0.15)]  # a teammate parked on the corner spot, its estimate a cm off
    tree, _ = robot_tree(ctx, doc("<ReturnHome/>"))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert ctx.xy == pytest.approx((bx, by))  # the open-side spot: the corner is taken
    free = FakeRobot()
    tree, _ = robot_tree(free, doc("<ReturnHome/>"))
    run_robot(free, tree)
    assert free.xy == pytest.approx((ax, ay))  # the control: nobody there, the corner first


class BlockedOnce(FakeRobot):
    """The first drive to ``blocked`` fails (a robot stands on the plate); match time passes each step."""

    blocked: tuple[float, float] = (0.0, 0.0)
    failed_once: bool = False

    def navigate_to(self, x_m: float, y_m: float, yaw_rad: float | None) -> tuple[str, str | None]:
        if (round(x_m, 3), round(y_m, 3)) == self.blocked and not self.failed_once:
            self.failed_once = True
            return "failed", "no path"
        return super().navigate_to(x_m, y_m, yaw_rad)

    def step(self) -> None:
        self.time_left -= 0.1
        super().step()


def test_a_stolen_cake_whose_way_home_was_blocked_is_delivered_not_stolen_again():
    ctx = BlockedOnce(drive_ticks=0, act_ticks=1)
    ctx.blocked = tuple(round(v, 3) for v in ctx.field.position("plate_5", "blue"))
    tree, rec = robot_tree(ctx, doc('<StealCake from_plate="opponent_plate_2" to_plate="plate_5"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert [a for kind, a in ctx.log if kind == "start"] == ["steal_cake", "place_cake"]


def test_a_robot_pausing_before_it_plans_a_blocked_drive_again_stands_by_for_its_teammate():
    # Stopped between tries, it may stand where the teammate must go (each one's goal the spot the other
    # holds): the team's link says it stands idle, so it makes way (match/make_way.py).
    ctx = FakeRobot(fail_drive="goal occupied by robot at (1.00, 1.50)")
    tree, _ = robot_tree(ctx, doc('<GoTo place="center"/>'))
    assert tree.tick_once() == "RUNNING"
    assert ctx.link.stands_idle("black_samurai")
    while tree.tick_once() == "RUNNING":
        ctx.time_left -= 0.5
    assert not ctx.link.stands_idle("black_samurai")  # failed for good: its tree goes on


def test_take_layers_tries_another_stack_of_the_colour_when_a_robot_holds_the_nearest():
    ctx = FakeRobot()  # at (0.2, 2.7): stack_pink_3 is the nearest pink stack
    pink_3 = tuple(round(v, 3) for v in ctx.field.stacks["stack_pink_3"]["xy"])
    ctx.unreachable.add(pink_3)
    tree, rec = robot_tree(ctx, doc('<RetryUntilSuccessful num_attempts="2"><TakeLayers color="pink"/>'
                                    '</RetryUntilSuccessful>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    assert [g for kind, g in ctx.log if kind == "goal"] == [pink_3, (1.775, 2.425)]  # then stack_pink_4
    assert ctx.stacks["stack_pink_4"] == 0 and ctx.stacks["stack_pink_3"] == 3
    # The control: reachable, the nearest is the one taken.
    ctx = FakeRobot()
    tree, _ = robot_tree(ctx, doc('<TakeLayers color="pink"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS" and ctx.log[0] == ("goal", pink_3)


def test_a_cherry_with_none_held_is_fetched_from_the_nearest_support_first():
    # The collect before it came up short (a cherry missed the collector, the support emptied).
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.placed = ["plate_5"]
    tree, _ = robot_tree(ctx, doc('<DropCherry plate="plate_5"/>'))
    assert run_robot(ctx, tree)[0] == "SUCCESS"
    north = tuple(round(v, 3) for v in ctx.field.position("support_north", "blue"))
    assert ctx.log == [("goal", north), ("start", "collect_cherries"), ("goal", (0.225, 2.775)),
                       ("start", "drop_cherry")]
    assert ctx.params_of["collect_cherries"] == {"support": "support_north", "count": 1}
    assert ctx.cherries == 0 and ctx.supports["support_north"] == 9
    # With every support empty there is none to fetch: it fails, saying so.
    ctx = FakeRobot(drive_ticks=0, act_ticks=1)
    ctx.placed, ctx.supports = ["plate_5"], {s: 0 for s in ctx.supports}
    tree, rec = robot_tree(ctx, doc('<DropCherry plate="plate_5"/>'))
    assert run_robot(ctx, tree)[0] == "FAILURE" and ctx.log == []
    assert [t.reason for t in rec.transitions if t.status == "FAILURE"] == ["no cherries held"]
