"""A small hand-built match as Records, for QA tests and the QA training data: every fact in it is known
by construction, and it costs no simulator run (``dataset.qa_samples`` samples it beside real matches).

Both robots run a Sequence tree; every action drives (PoseEstimated every 0.5 s
along a straight line), then acts (ActionOutcome, ElementChanged), and the tree
runtime's NodeTransitioned events bracket it. Seeded variations: timing, how
many cherries are collected, whether a stack take fails (then a Fallback takes
another stack), an opponent collision, camera sightings of the opponents.
Same seed => identical records.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..field import Field, load_field
from ..msgs.base import NS_PER_S
from ..msgs.bt import NodeTransitioned, TreeGenerated
from ..msgs.foxglove import Pose, PoseEstimated, Timestamp
from ..msgs.operator import CommandReceived
from ..msgs.perception import CameraDetections, MarkerDetection
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..record import Record, make_record
from ..sim.scoring import cake_parts
from .events import Timeline
from ..qa.context import start_pose

STAGE_ID = 801
SPEED_MPS = 0.5
POSE_PERIOD_NS = NS_PER_S // 2

# A plan step: (node type, key port, value, mechanism action, duration [s]); a pair of steps is a Fallback.
def plans(rng: np.random.Generator) -> dict[str, tuple]:
    """Both robots' plans, varied by the seed: which stacks, plates and support, what is announced."""
    k = [int(x) for x in rng.permutation(4) + 1]
    plate_bs, plate_os = (int(x) for x in rng.choice(5, 2, replace=False) + 1)
    support = str(rng.choice(["support_blue", "support_north", "support_south", "support_green"]))
    bs = [("TakeStack", "stack", f"stack_brown_{k[0]}", "take_stack", 1.5),
          (("TakeStack", "stack", f"stack_yellow_{k[1]}", "take_stack", 1.5),
           ("TakeStack", "stack", f"stack_yellow_{k[2]}", "take_stack", 1.5)),
          ("TakeStack", "stack", f"stack_pink_{k[3]}", "take_stack", 1.5),
          ("Restack", None, None, "restack", 3.0),
          ("PlaceCake", "plate", f"plate_{plate_bs}", "place_cake", 1.0),
          ("ReturnHome", None, None, None, 0.0)]
    os_ = [("CollectCherries", "support", support, "collect_cherries", 3.5),
           ("FillBasket", None, None, "fill_basket", 2.5),
           ("TakeStack", "stack", f"stack_pink_{k[0]}", "take_stack", 1.5),
           ("PlaceCake", "plate", f"plate_{plate_os}", "place_cake", 1.0)]
    if rng.random() < 0.6:
        os_.append(("FunnyAction", None, None, "funny_action", 1.0))
    os_.append(("AnnounceScore", None, None, "announce_score", 0.5))
    return {"black_samurai": tuple(bs), "orange_shogun": tuple(os_)}


_WHERE = {"FillBasket": "basket", "ReturnHome": "home"}


def _leaf_xml(leaf: tuple) -> str:
    node, port, value = leaf[0], leaf[1], leaf[2]
    return f'<{node} {port}="{value}"/>' if port else f"<{node}/>"


def tree_xml(plan: tuple) -> str:
    body = "".join(f"<Fallback>{_leaf_xml(s[0])}{_leaf_xml(s[1])}</Fallback>" if isinstance(s[0], tuple)
                   else _leaf_xml(s) for s in plan)
    return f'<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>{body}</Sequence></BehaviorTree></root>'


@dataclass
class _World:
    """Just enough bookkeeping to write consistent events: held elements, cakes, score."""

    team: str
    held: dict[str, list[str]] = field(default_factory=lambda: {"black_samurai": [], "orange_shogun": []})
    cakes: list[tuple[list[str], bool]] = field(default_factory=list)
    basket: int = 0
    funny: bool = False


class _Writer:
    def __init__(self, sink: Timeline, world: _World, rng: np.random.Generator) -> None:
        self.sink, self.world, self.rng = sink, world, rng
        self.field = load_field()

    def drive(self, robot: str, start: tuple[float, float], goal: tuple[float, float], t_ns: int) -> int:
        d = math.hypot(goal[0] - start[0], goal[1] - start[1])
        dur_ns = int(d / SPEED_MPS * NS_PER_S)
        n = max(1, dur_ns // POSE_PERIOD_NS)
        for k in range(1, n + 1):
            f = k / n
            x = start[0] + f * (goal[0] - start[0]) + float(self.rng.normal(0, 0.01))
            y = start[1] + f * (goal[1] - start[1]) + float(self.rng.normal(0, 0.01))
            t = t_ns + k * dur_ns // n
            self.sink.write(PoseEstimated(timestamp=Timestamp.from_ns(t), frame_id="field",
                                          pose=Pose.planar(x, y, 0.0)), robot)
        return t_ns + dur_ns


def synthetic_match(seed: int = 0, team: str = "blue", duration_s: float = 100.0) -> list[Record]:
    """Records of a small match in log-time order (ties in write order)."""
    rng = np.random.default_rng([seed, STAGE_ID])
    sink = Timeline()
    world = _World(team)
    w = _Writer(sink, world, rng)
    f = w.field
    # "qa.synthetic": the driver's name in its records, kept so that they stay the same.
    sink.write(RunStarted(t_ns=0, run_id=f"synthetic-{seed}", seed=seed, team=team, opponents="patrol",  # type: ignore[arg-type]
                          config={"driver": "qa.synthetic"}, package_version="0"))
    sink.write(CommandReceived(t_ns=0, command_id=1, text="Black Samurai, build a legendary cake on plate 3; "
                               "Orange Shogun, collect the north cherries and fill the basket"))
    plan_of = plans(rng)
    for robot, plan in plan_of.items():
        sink.write(TreeGenerated(t_ns=0, robot=robot, command_id=1, xml=tree_xml(plan), model_id="hand",
                                 base_hash="", adapter_id="", adapter_hash="", decoding={}))
    fail_first_yellow = bool(rng.random() < 0.5)  # then the Fallback takes the other yellow stack
    fail_pink = bool(rng.random() < 0.2)  # then orange_shogun's Sequence fails there
    announce = int(rng.integers(20, 90))
    n_cherries = int(rng.integers(6, 11))
    collide_at_s = float(rng.uniform(8.0, 30.0))
    ends: dict[str, int] = {}
    for robot, plan in plan_of.items():
        t = int(rng.integers(1, 5)) * NS_PER_S // 10
        pos = start_pose(robot, team)[:2]
        nt = _Transitions(sink, robot)
        nt.write(t, "0", "Sequence", "IDLE", "RUNNING")
        ok_all = True
        for i, step in enumerate(plan):
            leaves = [(f"0/{i}/0", step[0]), (f"0/{i}/1", step[1])] if isinstance(step[0], tuple) else [(f"0/{i}", step)]
            if len(leaves) == 2:
                nt.write(t, f"0/{i}", "Fallback", "IDLE", "RUNNING")
            ok = False
            for node_id, leaf in leaves:
                node, _, value, action, dur_s = leaf
                nt.write(t, node_id, node, "IDLE", "RUNNING")
                where = value if value and not value.startswith(("brown", "yellow", "pink")) else _WHERE.get(node)
                if where is not None and node != "Restack":
                    goal = f.position(where, team)  # type: ignore[arg-type]
                    t = w.drive(robot, pos, goal, t)
                    pos = goal
                reason = None
                if action is not None:
                    sink.write(ActionOutcome(t_ns=t, robot=robot, action=action, phase="started",
                                             params={"stack": value} if node == "TakeStack" else {}))
                    t += int((dur_s + float(rng.uniform(0, 0.5))) * NS_PER_S)
                    fail = node == "TakeStack" and (
                        (node_id.endswith("/0") and len(leaves) == 2 and fail_first_yellow)
                        or (robot == "orange_shogun" and fail_pink))
                    ok, reason = _apply(w, robot, node, value, t, n_cherries, announce, fail)
                    sink.write(ActionOutcome(t_ns=t, robot=robot, action=action,
                                             phase="succeeded" if ok else "failed", reason=reason))
                else:
                    ok = True
                t += NS_PER_S // 10  # the next tick sees the outcome
                nt.write(t, node_id, node, "RUNNING", "SUCCESS" if ok else "FAILURE")
                if ok:
                    break
            if len(leaves) == 2:
                nt.write(t, f"0/{i}", "Fallback", "RUNNING", "SUCCESS" if ok else "FAILURE")
            if not ok:
                ok_all = False
                break
        nt.write(t, "0", "Sequence", "RUNNING", "SUCCESS" if ok_all else "FAILURE")
        ends[robot] = t
    t_col = int(collide_at_s * NS_PER_S)
    for a, b in (("orange_shogun", "opponent_1"), ("opponent_1", "orange_shogun")):
        sink.write(CollisionDetected(t_ns=t_col, robot=a, other=b, x_m=1.0, y_m=2.0))
    for k in range(1, int(duration_s) // 5):
        t = k * 5 * NS_PER_S
        y = 1.5 + 0.8 * math.sin(k / 3.0)
        markers = [MarkerDetection(marker_id=6, robot="opponent_1", x_m=1.4, y_m=y, yaw_rad=0.0)]
        if k % 2 == 0:
            markers.append(MarkerDetection(marker_id=7, robot="opponent_2", x_m=1.77, y_m=1.12, yaw_rad=3.1))
        sink.write(CameraDetections(t_ns=t, frame_t_ns=t - NS_PER_S // 10, markers=markers, cakes=[]))
    records, final = _with_scores(sink.records(), team, f)
    end_ns = int(duration_s * NS_PER_S)
    records.append(make_record(MatchEnded(t_ns=end_ns, reason="time_up", scores={team: sum(final.values())},
                                          breakdown={team: final})))
    return records


def _with_scores(records: list[Record], team: str, f: Field) -> tuple[list[Record], dict[str, int]]:
    """Insert a ScoreChanged after every record that changes the score, replaying in time order."""
    cakes: dict[tuple[str, int], list[str]] = {}  # (plate, t_ns) -> layer colours
    basket, funny = 0, False
    out: list[Record] = []
    points: dict[str, int] = {}

    def breakdown() -> dict[str, int]:
        parts = [cake_parts(f, colors, False) for colors in cakes.values()]
        return {"cake_layers": sum(p[0] for p in parts), "legendary": sum(p[1] for p in parts),
                "cake_cherries": sum(p[2] for p in parts), "basket": 5 + basket + (5 if basket else 0),
                "end_zone": 0, "funny_action": 5 if funny else 0, "estimate": 0}

    for rec in records:
        out.append(rec)
        ev = rec.event
        if isinstance(ev, ElementChanged) and ev.change == "placed":
            cakes.setdefault((ev.place or "", ev.t_ns), []).append(ev.element_id.split("_")[1])
        elif isinstance(ev, ElementChanged) and ev.change == "in_basket":
            basket += 1
        elif isinstance(ev, ActionOutcome) and ev.action == "funny_action" and ev.phase == "succeeded":
            funny = True
        now = breakdown()
        if now != points:
            points = now
            out.append(make_record(ScoreChanged(t_ns=rec.log_time_ns, team=team, total=sum(now.values()),  # type: ignore[arg-type]
                                                breakdown=now)))
    return out, points


class _Transitions:
    def __init__(self, sink: Timeline, robot: str) -> None:
        self.sink, self.robot = sink, robot

    def write(self, t_ns: int, node_id: str, node: str, previous: str, status: str) -> None:
        self.sink.write(NodeTransitioned(t_ns=t_ns, robot=self.robot, node_id=node_id, node_name=node,
                                         node_type=node, previous=previous, status=status))  # type: ignore[arg-type]


def _apply(w: _Writer, robot: str, node: str, value: str | None, t_ns: int, n_cherries: int, announce: int,
           fail: bool) -> tuple[bool, str | None]:
    """The element changes of one mechanism action; (succeeded, reason)."""
    sink, world, f = w.sink, w.world, w.field
    held = world.held[robot]
    x, y = 0.0, 0.0
    if node == "TakeStack":
        if fail:
            return False, f"{value} is empty" if robot == "black_samurai" else "a layer slipped"
        color, n = value.split("_")[1], value.split("_")[2]  # type: ignore[union-attr]
        for k in range(3):
            lid = f"layer_{color}_{n}_{k}"
            held.append(lid)
            sink.write(ElementChanged(t_ns=t_ns, element_id=lid, kind="layer", change="taken", place=value,
                                      holder=robot, x_m=x, y_m=y, robot=robot))
        return True, None
    if node == "Restack":
        return True, f"{min(sum(1 for h in held if c in h) for c in ('brown', 'yellow', 'pink'))} legendary"
    if node == "PlaceCake":
        plate = f.absolute_name(value or "", world.team)  # type: ignore[arg-type]
        px, py = f.plates[plate]
        by_color = {c: [h for h in held if h.split("_")[1] == c] for c in ("brown", "yellow", "pink")}
        cake = ([by_color[c][0] for c in ("brown", "yellow", "pink")] if all(by_color.values())
                else held[:3])
        for lid in cake:
            held.remove(lid)
            sink.write(ElementChanged(t_ns=t_ns, element_id=lid, kind="layer", change="placed", place=plate,
                                      holder=None, x_m=px, y_m=py, robot=robot))
        world.cakes.append((cake, False))
        return True, None
    if node == "CollectCherries":
        for k in range(n_cherries):
            cid = f"cherry_{(value or '').split('_')[1]}_{k}"
            held.append(cid)
            sink.write(ElementChanged(t_ns=t_ns, element_id=cid, kind="cherry", change="taken", place=value,
                                      holder=robot, x_m=x, y_m=y, robot=robot))
        return True, f"{n_cherries} of 10 collected"
    if node == "FillBasket":
        cherries = [h for h in held if h.startswith("cherry")]
        for cid in cherries:
            held.remove(cid)
            sink.write(ElementChanged(t_ns=t_ns, element_id=cid, kind="cherry", change="in_basket",
                                      place=f"basket_{world.team}", holder=None, x_m=x, y_m=y, robot=robot))
        world.basket += len(cherries)
        return True, f"{len(cherries)} of {len(cherries)} in the basket"
    if node == "FunnyAction":
        world.funny = True
        return True, None
    if node == "AnnounceScore":
        return True, f"announced {announce}"
    return True, None
