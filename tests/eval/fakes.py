"""Hand-made match events for grader tests, following the simulator's conventions
(llm_mars/sim/mechanisms.py): element ids ``layer_<colour>_<n>_<k>``, ``cherry_<support>_<k>``,
``layer_<colour>_pre_<n>_<k>`` for pre-placed opponent cakes; "taken" names the source place,
"placed"/"on_cake" the absolute plate with the cake's xy, "in_basket" the basket."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

from llm_mars.eval.bench_format import BenchItem
from llm_mars.eval.structural import flatten
from llm_mars.field import LEGENDARY_RECIPE, load_field
from llm_mars.msgs.bt import TreeGenerated
from llm_mars.msgs.bt import NodeTransitioned
from llm_mars.msgs.foxglove import Pose, Timestamp, TruthPose
from llm_mars.msgs.run import MatchEnded, RunStarted
from llm_mars.msgs.world import ActionOutcome, ElementChanged
from llm_mars.record import ListSink

S = 1_000_000_000


class Log:
    """A little builder of match records in time order."""

    def __init__(self, team: str = "blue") -> None:
        self.sink = ListSink()
        self.team = team
        self.f = load_field()

    @property
    def records(self):
        return self.sink.records

    def abs(self, name: str) -> str:
        return self.f.absolute_name(name, self.team)  # type: ignore[arg-type]

    def el(self, t: float, element_id: str, kind: str, change: str, place: str | None, robot: str | None,
           xy: tuple[float, float] = (0.0, 0.0)) -> None:
        holder = robot if change == "taken" else None
        self.sink.write(ElementChanged(t_ns=int(t * S), element_id=element_id, kind=kind, change=change,  # type: ignore[arg-type]
                                       place=place, holder=holder, x_m=xy[0], y_m=xy[1], robot=robot))

    def take_stack(self, t: float, robot: str, stack: str) -> list[str]:
        color, n = stack.split("_")[1], stack.split("_")[2]
        ids = [f"layer_{color}_{n}_{k}" for k in range(3)]
        for i in ids:
            self.el(t, i, "layer", "taken", stack, robot)
        return ids

    def place(self, t: float, robot: str, plate: str, layers: list[str], slot: tuple[float, float] = (0.0, 0.0)) -> None:
        p = self.abs(plate)
        x, y = self.f.plates[p]
        for i in layers:
            self.el(t, i, "layer", "placed", p, robot, (x + slot[0], y + slot[1]))

    def collect(self, t: float, robot: str, support: str, n: int) -> list[str]:
        name = support.split("_", 1)[1]
        ids = [f"cherry_{name}_{k}" for k in range(n)]
        for i in ids:
            self.el(t, i, "cherry", "taken", support, robot)
        return ids

    def basket(self, t: float, robot: str, cherries: list[str]) -> None:
        b = self.abs("basket")
        for c in cherries:
            self.el(t, c, "cherry", "in_basket", b, robot, tuple(self.f.baskets[b]["xy"]))  # type: ignore[arg-type]

    def cherry_on(self, t: float, robot: str, plate: str, cherry: str, slot: tuple[float, float] = (0.0, 0.0)) -> None:
        p = self.abs(plate)
        x, y = self.f.plates[p]
        self.el(t, cherry, "cherry", "on_cake", p, robot, (x + slot[0], y + slot[1]))

    def action(self, t0: float, t1: float, robot: str, action: str, ok: bool = True, **params: object) -> None:
        self.sink.write(ActionOutcome(t_ns=int(t0 * S), robot=robot, action=action, phase="started", params=params))
        self.sink.write(ActionOutcome(t_ns=int(t1 * S), robot=robot, action=action,
                                      phase="succeeded" if ok else "failed", params=params))

    def pose(self, t: float, robot: str, x: float, y: float) -> None:
        self.sink.write(TruthPose(timestamp=Timestamp.from_ns(int(t * S)), frame_id="field",
                                  pose=Pose.planar(x, y, 0.0)), robot)

    def at(self, t: float, robot: str, place: str) -> None:
        self.pose(t, robot, *self.f.position(place, self.team))  # type: ignore[arg-type]

    def stop(self, t0: float, t1: float, robot: str, x: float, y: float) -> None:
        """The robot stands still at (x, y) from t0 to t1: truth samples every 0.1 s."""
        t = t0
        while t <= t1 + 1e-9:
            self.pose(t, robot, x, y)
            t += 0.1

    def arrive(self, t: float, robot: str, place: str, node: str = "GoTo") -> None:
        """The robot reaches the place and its GoTo-type node succeeds there."""
        self.at(t, robot, place)
        self.sink.write(NodeTransitioned(t_ns=int(t * S), robot=robot, node_id="0/0", node_name=node,
                                         node_type=node, previous="RUNNING", status="SUCCESS"))

    def end(self, t: float = 100.0) -> None:
        self.sink.write(MatchEnded(t_ns=int(t * S), reason="time_up", scores={}, breakdown={}))


def run_started(item: BenchItem) -> RunStarted:
    return RunStarted(t_ns=0, run_id=item.id, seed=item.seed, team=item.team, opponents=item.opponents,
                      config={}, package_version="test")


def fake_match(item: BenchItem, trees: Mapping[str, str]) -> Log:
    """A toy 'simulation' that does exactly what each robot's tree says, one node per second, never failing.

    Good enough to check that a tree that passes structurally also passes on execution.
    """
    log = Log(item.team)
    f = log.f
    log.sink.write(run_started(item))
    for robot, xml in sorted(trees.items()):
        log.sink.write(TreeGenerated(t_ns=0, robot=robot, command_id=0, xml=xml, model_id="hand", base_hash="",
                                     adapter_id="", adapter_hash="", decoding={}))
    start = {r: f.plates[f.plate_name(item.team, f.raw["robots"][r]["start_plate"])] for r in trees}  # type: ignore[arg-type]
    for r, (x, y) in start.items():
        log.pose(0.0, r, x, y)
    cakes_on: dict[str, int] = {}
    opp_cakes = dict((item.setup.opponent_cakes if item.setup else {}))
    for robot, xml in sorted(trees.items()):
        t = 1.0
        held: list[list[str]] = []
        cherries: list[str] = []
        for step in flatten(xml, robot):
            p, n = step.ports, step.name
            if n == "TakeStack":
                log.at(t, robot, p["stack"])
                held.append(log.take_stack(t, robot, p["stack"]))
            elif n == "TakeLayers":
                stack = next(s for s, v in f.stacks.items() if v["color"] == p["color"])
                held.append(log.take_stack(t, robot, stack))
            elif n == "Restack":
                flat = [i for g in held for i in g]
                by = {c: [i for i in flat if i.split("_")[1] == c] for c in LEGENDARY_RECIPE}
                k = min(len(v) for v in by.values())
                held = [[by[c][j] for c in LEGENDARY_RECIPE] for j in range(k)]
            elif n in ("PlaceCake", "StealCake"):
                plate = p["plate"] if n == "PlaceCake" else p["to_plate"]
                if n == "StealCake":
                    src = p["from_plate"]
                    colors = opp_cakes.pop(src)
                    num = src.rsplit("_", 1)[1]
                    layers = [f"layer_{c}_pre_{num}_{k}" for k, c in enumerate(colors)]
                    for i in layers:
                        log.el(t, i, "layer", "taken", log.abs(src), robot)
                    held.append(layers)
                k = cakes_on.get(plate, 0)
                cakes_on[plate] = k + 1
                log.at(t, robot, plate)
                log.place(t, robot, plate, held.pop(0), (0.1 * k, 0.1 * k))
            elif n == "CollectCherries":
                log.at(t, robot, p["support"])
                got = log.collect(t, robot, p["support"], int(p.get("count", "10")))
                cherries += [c for c in got if c not in cherries]
            elif n == "DropCherry":
                log.at(t, robot, p["plate"])
                k = cakes_on.get(p["plate"], 1) - 1
                log.cherry_on(t, robot, p["plate"], cherries.pop(0), (0.1 * k, 0.1 * k))
            elif n == "FillBasket":
                log.at(t, robot, "basket")
                log.basket(t, robot, cherries)
                cherries = []
            elif n in ("GoTo", "ReturnHome"):
                log.arrive(t, robot, p.get("place", "home"), n)
            elif n == "FunnyAction":
                log.action(t, t + 1, robot, "funny_action")
            elif n == "AnnounceScore":
                log.action(t, t + 0.5, robot, "announce_score")
            elif n == "Wait":
                log.action(t, t + float(p["seconds"]), robot, "wait", seconds=float(p["seconds"]))
                t += float(p["seconds"])
            t += 1.0
    log.sink.records.sort(key=lambda r: r.log_time_ns)  # stable: a cake's layers stay bottom first
    log.end()
    return log


def fake_simulate(item: BenchItem, trees: Mapping[str, str], log_path: Path):
    """A Simulate for runner.evaluate: writes an MCAP log of the fake match and returns None (read it back)."""
    from llm_mars.log.writer import LogWriter

    log = fake_match(item, trees)
    with LogWriter(log_path) as w:
        for r in log.records:
            w.write(r.event, r.robot)
    return None
