"""Execution grading: after the match, does each task's postcondition hold in the log?

A pure fold over a match's records. It keeps the facts the postconditions need
(who took which element from where, where every element rests, which actions
succeeded, where the robots truly went) and, at the end, turns them into
candidate occurrences per task with completion times, matched like the
structural measure (grades.assign). Events after MatchEnded are ignored: the
end state is the state at MatchEnded (or at the last record of a cut log).
How the simulator names things is in conventions.py.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Iterable

from ..field import LEGENDARY_RECIPE, Team, load_field, other_team
from ..msgs.bt import NodeTransitioned
from ..msgs.foxglove import TruthPose
from ..msgs.base import NS_PER_S
from ..msgs.run import MatchEnded, RunStarted
from ..msgs.world import ActionOutcome, ElementChanged
from ..names import OUR_ROBOTS
from ..record import Record
from . import conventions as cv
from .bench_format import BenchItem, TaskBase, Wait
from .grades import Constraints, Occurrence, TaskGrade, grades_and_assignment, precision_pct



@dataclass(frozen=True)
class Extra:
    """Work the robots did that the command did not ask for (or asked for and took back)."""

    type: str
    robot: str
    t_ns: int
    detail: str

    def to_json(self) -> dict[str, object]:
        return {"type": self.type, "robot": self.robot, "t_ns": self.t_ns, "detail": self.detail}


@dataclass(frozen=True)
class _Done:
    type: str
    robot: str
    order: int
    key: Any
    detail: str


@dataclass(frozen=True)
class ExecutionReport:
    grades: list[TaskGrade]
    extras: list[Extra]  # done, not asked for
    retracted: list[Extra]  # asked for, taken back, done all the same

    @property
    def precision_pct(self) -> float | None:
        return precision_pct(sum(g.passed for g in self.grades), len(self.extras) + len(self.retracted))


def setup_cakes(item: BenchItem) -> list[tuple[str, list[str], tuple[str, ...]]]:
    """(absolute plate, layer ids, colours) of each cake the item's setup stands on a plate at the start."""
    if item.setup is None:
        return []
    f = load_field()
    out = []
    for rel, colors in sorted(item.setup.opponent_cakes.items()):
        plate = f.absolute_name(rel, item.team)
        out.append((plate, cv.setup_layer_ids(plate, colors, ours=False), tuple(colors)))
    for rel, colors in sorted(item.setup.own_cakes.items()):
        plate = f.absolute_name(rel, item.team)
        out.append((plate, cv.setup_layer_ids(plate, colors, ours=True), tuple(colors)))
    return out


def cake_builds(cake: dict[str, Any], task: TaskBase) -> bool:
    """Whether a cake standing on a plate is the one a build_cake task asks for, counting only the layers
    our robots took from stacks and placed (a stolen cake, or one that stood there, is not a build)."""
    mine = [c for c, ok in zip(cake["layers"], cake["from_stacks"]) if ok]
    if len(mine) < (task.layers or 1):  # type: ignore[attr-defined]
        return False
    want = task.layer_colors  # type: ignore[attr-defined]
    if task.recipe == "legendary":  # type: ignore[attr-defined]
        want = LEGENDARY_RECIPE if want is None else want
    if want is None:
        return True
    n = len(want)
    return tuple(cake["layers"][:n]) == tuple(want) and all(cake["from_stacks"][:n])


@dataclass(frozen=True)
class ExecutionConfig:
    go_to_tolerance_m: float = 0.1  # the robot's true centre this close to the place: it went there
    # The home zone as the referee counts the end-zone points (sim.scoring.in_home_zone): the robot's
    # centre within the home plate's square widened by its radius, i.e. the robot stands on the plate.
    # Two robots parked side by side, clear of the borders, fit in no narrower square.
    home_half_size_m: float = 0.225 + 0.15
    wait_slack_s: float = 0.15  # a wait may end one tick (0.1 s) early
    # go_to: the robot stopped there. Passing through at speed is not going there; standing still this
    # long within the tolerance, with no mechanism at work, is (or a GoTo node succeeding there).
    dwell_s: float = 1.0
    at_rest_mps: float = 0.05


@dataclass
class _Rest:
    kind: str
    place: str | None
    x_m: float
    y_m: float
    t_ns: int
    seq: int
    robot: str | None


@dataclass
class _Take:
    t_ns: int
    robot: str
    element_id: str
    kind: str
    source: str | None  # where it was taken from


@dataclass
class ExecState:
    """What the fold has seen so far (mutated in place by step; owned by one fold)."""

    team: Team
    seq: int = 0
    last_ns: int = 0
    ended_ns: int | None = None
    rest: dict[str, _Rest] = field(default_factory=dict)  # element -> where it lies (place None: held)
    takes: list[_Take] = field(default_factory=list)
    stolen: dict[str, tuple[str, str, int]] = field(default_factory=dict)  # layer -> (opp plate, robot, t)
    colors: dict[str, str] = field(default_factory=dict)  # layer -> colour (from its id or its stack)
    actions: list[ActionOutcome] = field(default_factory=list)
    wait_nodes: list[tuple[str, int, int]] = field(default_factory=list)  # (robot, start, end) from transitions
    _wait_open: dict[tuple[str, str], int] = field(default_factory=dict)
    poses: dict[str, tuple[float, float, int]] = field(default_factory=dict)
    visits: dict[tuple[str, str], list[int]] = field(default_factory=dict)  # (robot, place) -> times it stopped there
    home_since: dict[str, int | None] = field(default_factory=dict)
    left_home: dict[str, bool] = field(default_factory=dict)  # the robot was outside the home zone once
    # Where each layer came from: "stack:<name>" taken from a stack by our robot, "plate:<name>" taken
    # from a plate, "pre:<plate>" standing on a plate at the start.
    provenance: dict[str, str] = field(default_factory=dict)
    # One steal: (robot, opponent plate, t_ns) -> [layers taken, layers that stood there at the take]
    steal_takes: dict[tuple[str, str, int], list] = field(default_factory=dict)
    announced: list[tuple[str, int, int | None]] = field(default_factory=list)  # (robot, t_ns, value)
    mech_starts: dict[str, list[int]] = field(default_factory=dict)  # robot -> starts of mechanism actions
    stays: dict[tuple[str, str], list[int]] = field(default_factory=dict)  # (robot, place) -> [enter, rest_since]


class ExecutionGrader:
    """Consumer (consumers.Consumer) grading one benchmark item; ``result(state)`` gives the grades.

    It derives no events of its own; grades are read with ``result`` after the fold.
    """

    name = "eval.execution"
    derived_topics: tuple[str, ...] = ()

    def __init__(self, item: BenchItem, config: ExecutionConfig = ExecutionConfig()) -> None:
        self.item = item
        self.config = config
        f = load_field()
        self._targets = {t.place: f.position(t.place, item.team) for t in item.tasks if t.type == "go_to"}
        self._home = f.plates[f.home_plate(item.team)]

    def initial(self, run: RunStarted | None = None) -> ExecState:
        s = ExecState(team=self.item.team)
        for plate, layer_ids, colors in setup_cakes(self.item):
            x, y = load_field().plates[plate]
            for el, c in zip(layer_ids, colors):
                s.seq += 1
                s.rest[el] = _Rest("layer", plate, x, y, 0, s.seq, None)
                s.colors[el] = c
                s.provenance[el] = "pre:" + plate
        return s

    def step(self, state: ExecState, record: Record) -> tuple[ExecState, list]:
        if state.ended_ns is not None:
            return state, []
        ev = record.event
        state.seq += 1
        state.last_ns = max(state.last_ns, record.log_time_ns)
        if isinstance(ev, ElementChanged):
            self._element(state, ev)
        elif isinstance(ev, ActionOutcome):
            if ev.robot in OUR_ROBOTS:
                state.actions.append(ev)
                if ev.phase == "started" and ev.action in cv.MECHANISM_ACTIONS:
                    state.mech_starts.setdefault(ev.robot, []).append(ev.t_ns)
                if ev.phase == "succeeded" and ev.action == cv.ACTION_ANNOUNCE:
                    state.announced.append((ev.robot, ev.t_ns, cv.announced_value(ev.params, ev.reason)))
        elif isinstance(ev, TruthPose):
            robot = record.robot
            if robot in OUR_ROBOTS:
                self._pose(state, robot, ev)
        elif isinstance(ev, NodeTransitioned):
            self._transition(state, ev)
        elif isinstance(ev, MatchEnded):
            state.ended_ns = ev.t_ns
        return state, []

    # -- fold steps ------------------------------------------------------------------------------
    def _element(self, s: ExecState, ev: ElementChanged) -> None:
        who = ev.robot or ev.holder
        prev = s.rest.get(ev.element_id)
        if ev.kind == "layer" and ev.element_id not in s.colors:
            c = cv.layer_color(ev.element_id)
            if c is None and cv.is_stack(ev.place):
                c = load_field().stacks.get(ev.place or "", {}).get("color")
            if c is not None:
                s.colors[ev.element_id] = c
        if ev.change in cv.TAKEN:
            # Where it came from: the place the event names, else where we last saw it lie.
            source = ev.place if ev.place is not None else (prev.place if prev else cv.home_of(ev.element_id))
            if who is not None:
                s.takes.append(_Take(ev.t_ns, who, ev.element_id, ev.kind, source))
            f = load_field()
            opp = {f.plate_name(other_team(s.team), i) for i in range(1, len(f.plates) // 2 + 1)}
            if ev.kind == "layer" and source in opp and who in OUR_ROBOTS:
                s.stolen[ev.element_id] = (source, who, ev.t_ns)  # type: ignore[arg-type]
                key = (who, source, ev.t_ns)
                if key not in s.steal_takes:  # what stood there when this steal began
                    there = sum(1 for r in s.rest.values() if r.kind == "layer" and r.place == source)
                    s.steal_takes[key] = [[], there]
                s.steal_takes[key][0].append(ev.element_id)
            elif ev.kind == "layer":
                s.stolen.pop(ev.element_id, None)
            if ev.kind == "layer" and who in OUR_ROBOTS and source is not None:
                if cv.is_stack(source):
                    s.provenance[ev.element_id] = "stack:" + source
                elif cv.is_plate(source) and not s.provenance.get(ev.element_id, "").startswith("stack:"):
                    s.provenance[ev.element_id] = "plate:" + source
            s.rest[ev.element_id] = _Rest(ev.kind, None, ev.x_m, ev.y_m, ev.t_ns, s.seq, who)
        elif ev.change in cv.PLACED or ev.change in cv.IN_BASKET or ev.change in cv.ON_CAKE:
            s.rest[ev.element_id] = _Rest(ev.kind, ev.place, ev.x_m, ev.y_m, ev.t_ns, s.seq, who)
            if ev.change in cv.ON_CAKE:
                s.rest[ev.element_id].place = "on_cake:" + (ev.place or "")
            elif ev.change in cv.IN_BASKET:
                s.rest[ev.element_id].place = "in_basket:" + (ev.place or "")
        elif ev.change in cv.DROPPED:
            s.rest[ev.element_id] = _Rest(ev.kind, "dropped", ev.x_m, ev.y_m, ev.t_ns, s.seq, who)
            s.stolen.pop(ev.element_id, None)

    def _pose(self, s: ExecState, robot: str, ev: TruthPose) -> None:
        x, y, _ = ev.xy_yaw()
        t = ev.stamp_ns()
        prev = s.poses.get(robot)
        speed = (math.hypot(x - prev[0], y - prev[1]) / ((t - prev[2]) / NS_PER_S)
                 if prev is not None and t > prev[2] else 0.0)
        s.poses[robot] = (x, y, t)
        for place, (px, py) in self._targets.items():
            inside = math.hypot(x - px, y - py) <= self.config.go_to_tolerance_m
            key = (robot, place)
            stay = s.stays.get(key)
            if not inside:
                s.stays.pop(key, None)
            elif stay is None:
                s.stays[key] = [t, t if speed <= self.config.at_rest_mps else -1]
            elif speed > self.config.at_rest_mps:
                stay[1] = -1
            elif stay[1] < 0:
                stay[1] = t
            stay = s.stays.get(key)
            if stay is not None and stay[1] >= 0 and t - stay[1] >= int(self.config.dwell_s * NS_PER_S):
                busy = any(stay[0] <= m <= t for m in s.mech_starts.get(robot, ()))
                visits = s.visits.setdefault(key, [])
                if not busy and (not visits or visits[-1] < stay[0]):
                    visits.append(stay[1])  # arrived and stayed: counts from when it came to rest
        hx, hy = self._home
        h = self.config.home_half_size_m
        at_home = abs(x - hx) <= h and abs(y - hy) <= h
        if not at_home:
            s.home_since[robot] = None
            s.left_home[robot] = True
        elif s.home_since.get(robot) is None:
            s.home_since[robot] = t

    def _transition(self, s: ExecState, ev: NodeTransitioned) -> None:
        if ev.robot in OUR_ROBOTS and ev.status == "SUCCESS" and ev.node_type in cv.GOTO_NODE_TYPES:
            self._arrived(s, ev.robot, ev.t_ns)
        if ev.robot not in OUR_ROBOTS or not ({ev.node_name, ev.node_type} & cv.WAIT_NODE_NAMES):
            return
        key = (ev.robot, ev.node_id)
        if ev.status == "RUNNING" and key not in s._wait_open:
            s._wait_open[key] = ev.t_ns
        elif ev.status == "SUCCESS":
            start = s._wait_open.pop(key, ev.t_ns)
            s.wait_nodes.append((ev.robot, start, ev.t_ns))
        elif ev.status in ("FAILURE", "IDLE"):
            s._wait_open.pop(key, None)

    def _arrived(self, s: ExecState, robot: str, t_ns: int) -> None:
        """A GoTo-type node succeeded: the robot went where it was sent; a visit of any target it stands at."""
        pose = s.poses.get(robot)
        if pose is None:
            return
        for place, (px, py) in self._targets.items():
            if math.hypot(pose[0] - px, pose[1] - py) <= self.config.go_to_tolerance_m:
                key = (robot, place)
                stay = s.stays.get(key)
                visits = s.visits.setdefault(key, [])
                if not visits or stay is None or visits[-1] < stay[0]:
                    visits.append(t_ns)

    # -- end of match: facts -> occurrences ------------------------------------------------------
    def cakes(self, s: ExecState) -> list[dict[str, Any]]:
        """Cakes standing on plates at the end: plate (absolute), layers bottom->top, who placed the top, when."""
        by_plate: dict[str, list[tuple[str, _Rest]]] = {}
        for el, r in s.rest.items():
            if r.kind == "layer" and cv.is_plate(r.place):
                by_plate.setdefault(r.place, []).append((el, r))  # type: ignore[arg-type]
        cakes = []
        for plate, layers in sorted(by_plate.items()):
            clusters: list[list[tuple[str, _Rest]]] = []
            for el, r in sorted(layers, key=lambda e: e[1].seq):
                for c in clusters:
                    if math.hypot(c[0][1].x_m - r.x_m, c[0][1].y_m - r.y_m) <= cv.SAME_CAKE_RADIUS_M:
                        c.append((el, r))
                        break
                else:
                    clusters.append([(el, r)])
            for k, c in enumerate(clusters):
                top = c[-1][1]
                built = [(el, r) for el, r in c if s.provenance.get(el, "").startswith("stack:")
                         and r.robot in OUR_ROBOTS]
                cakes.append({"plate": plate, "n": k, "layers": [s.colors.get(el, "?") for el, _ in c],
                              "elements": [el for el, _ in c], "robot": top.robot, "t_ns": top.t_ns,
                              "x_m": c[0][1].x_m, "y_m": c[0][1].y_m,
                              "from_stacks": [s.provenance.get(el, "").startswith("stack:") for el, _ in c],
                              "builder": built[-1][1].robot if built else None,
                              "built_ns": max(r.t_ns for _, r in built) if built else None})
        return cakes

    def candidates(self, s: ExecState, task: TaskBase) -> list[Occurrence]:
        """Everything in the match that accomplishes the task, with who and when."""
        robots = OUR_ROBOTS if task.robot == "any" else (task.robot,)
        check = getattr(self, f"_c_{task.type}", None)
        if check is None:
            raise ValueError(f"no execution check for task type {task.type!r}")
        return check(s, task, robots)

    def _c_take_layers(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        first: dict[tuple[str, str], int] = {}
        for tk in s.takes:
            if tk.kind == "layer" and tk.robot in robots and tk.source is not None and cv.is_stack(tk.source):
                first.setdefault((tk.robot, tk.source), tk.t_ns)
        out = []
        for (robot, stack), t_ns in first.items():
            color = load_field().stacks.get(stack, {}).get("color")
            if task.stack in (None, stack) and task.color in (None, color):
                out.append(Occurrence(robot, t_ns, ("take", robot, stack), f"{robot} took from {stack}"))
        return out

    def _our_cakes(self, s: ExecState, plate: str | None) -> list[dict[str, Any]]:
        f = load_field()
        ours = ({f.absolute_name(plate, s.team)} if plate
                else {f.plate_name(s.team, i) for i in range(1, len(f.plates) // 2 + 1)})
        return [c for c in self.cakes(s) if c["plate"] in ours]

    def _c_build_cake(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        out = []
        for c in self._our_cakes(s, task.plate):
            if cake_builds(c, task) and c["builder"] in robots:
                out.append(Occurrence(c["builder"], c["built_ns"], ("cake", c["plate"], c["n"]),
                                      f"{c['builder']} built {'/'.join(c['layers'])} on {c['plate']}"))
        return out

    def _c_cherry_on_cake(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        cakes = self._our_cakes(s, task.plate)
        out = []
        for el, r in s.rest.items():
            if r.place is None or not r.place.startswith("on_cake:") or r.robot not in robots:
                continue
            plate = r.place.split(":", 1)[1]
            for c in cakes:
                if c["plate"] == plate and math.hypot(c["x_m"] - r.x_m, c["y_m"] - r.y_m) <= cv.CHERRY_ON_CAKE_RADIUS_M:
                    out.append(Occurrence(r.robot, r.t_ns, ("cherry_on", c["plate"], c["n"]),
                                          f"{r.robot} put {el} on the cake on {plate}"))
                    break
        return out

    def _c_collect_cherries(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        times: dict[tuple[str, str], list[int]] = {}
        for tk in s.takes:
            if tk.kind == "cherry" and tk.robot in robots and tk.source is not None and cv.is_support(tk.source):
                if task.support in (None, tk.source):
                    times.setdefault((tk.robot, tk.source), []).append(tk.t_ns)
        need = task.count or 1
        return [Occurrence(robot, sorted(ts)[need - 1], ("collect", robot, support),
                           f"{robot} took {len(ts)} cherries from {support}")
                for (robot, support), ts in times.items() if len(ts) >= need]

    def _c_fill_basket(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        basket = load_field().absolute_name("basket", s.team)
        inside = sorted((r.t_ns, r.robot or "") for r in s.rest.values() if r.place == "in_basket:" + basket)
        need = task.count or 1
        out = []
        for robot in robots:
            # A robot's own count when the task names it; the basket's count (and whoever completed it) for "any".
            mine = [x for x in inside if task.robot == "any" or x[1] == robot]
            if len(mine) >= need and (task.robot != "any" or mine[need - 1][1] == robot):
                out.append(Occurrence(robot, mine[need - 1][0], ("basket", task.robot),
                                      f"{len(mine)} cherries in {basket}"))
        return out

    def steals(self, s: ExecState) -> list[dict[str, Any]]:
        """Whole cakes our robots moved from an opponent plate onto one cake on a plate of ours."""
        cake_of = {el: c for c in self.cakes(s) for el in c["elements"]}
        out = []
        for (robot, src, t0), (layers, there) in sorted(s.steal_takes.items(), key=lambda kv: kv[0][2]):
            ends = {id(cake_of[el]) if el in cake_of and s.stolen.get(el, ("",))[0] == src else None
                    for el in layers}
            whole = len(layers) >= there and len(ends) == 1 and None not in ends
            cake = cake_of.get(layers[0]) if whole else None
            if cake is not None and cake["plate"].startswith(f"plate_{s.team}_"):
                t = max(s.rest[el].t_ns for el in layers)
                out.append({"robot": robot, "from": src, "to": cake["plate"], "t_ns": t, "n": cake["n"],
                            "layers": len(layers)})
            else:
                out.append({"robot": robot, "from": src, "to": None, "t_ns": t0, "n": None, "layers": len(layers),
                            "of": there})
        return out

    def _c_steal_cake(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        f = load_field()
        to = f.absolute_name(task.to_plate, s.team) if task.to_plate else None
        frm = f.absolute_name(task.from_plate, s.team) if task.from_plate else None
        return [Occurrence(st["robot"], st["t_ns"], ("steal", st["from"], st["to"], st["n"]),
                           f"{st['robot']} moved the cake of {st['from']} to {st['to']}")
                for st in self.steals(s)
                if st["to"] is not None and st["robot"] in robots and to in (None, st["to"]) and frm in (None, st["from"])]

    def _c_go_to(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        return [Occurrence(robot, t_ns, ("visit", robot, task.place, k), f"{robot} reached {task.place}")
                for robot in robots for k, t_ns in enumerate(s.visits.get((robot, task.place), []))]

    def _c_return_home(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        # A robot that never left home did not return there: when the command sends it elsewhere too,
        # being home at the end is only the job once it came back, or once it did some of that work
        # (a place or a stack at the edge of the zone is reached without leaving it).
        out = []
        for robot in robots:
            since = s.home_since.get(robot)
            busy = any(t.robot == robot and t.type != "return_home" for t in self.item.tasks)
            worked = any(r == robot for r, _ in s.visits) or any(
                a.robot == robot and a.phase == "succeeded" for a in s.actions)
            if since is not None and (s.left_home.get(robot, False) or worked or not busy):
                out.append(Occurrence(robot, since, ("home", robot), f"{robot} home at the end", until=s.last_ns))
        return out

    def _succeeded(self, s: ExecState, name: str, robots: tuple[str, ...]) -> list[Occurrence]:
        return [Occurrence(a.robot, a.t_ns, ("action", k), f"{a.robot} {name} succeeded")
                for k, a in enumerate(s.actions) if a.action == name and a.phase == "succeeded" and a.robot in robots]

    def _c_funny_action(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        return self._succeeded(s, cv.ACTION_FUNNY, robots)

    def _c_estimate_score(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        want = getattr(task, "value", None)
        return [Occurrence(robot, t, ("announce", k), f"{robot} announced {v}")
                for k, (robot, t, v) in enumerate(s.announced) if robot in robots and want in (None, v)]

    def _c_wait(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        need_ns = int(((task.seconds or 0.0) - self.config.wait_slack_s) * NS_PER_S)
        spans: list[tuple[str, int, int, float | None]] = []
        started: dict[str, int] = {}
        for a in s.actions:
            if a.action != cv.ACTION_WAIT:
                continue
            if a.phase == "started":
                started[a.robot] = a.t_ns
            elif a.phase == "succeeded":
                asked = a.params.get(cv.WAIT_PARAM_SECONDS)
                spans.append((a.robot, started.pop(a.robot, a.t_ns), a.t_ns,
                               float(asked) if isinstance(asked, (int, float)) else None))
            else:
                started.pop(a.robot, None)
        if not any(a.action == cv.ACTION_WAIT for a in s.actions):
            spans = [(r, b, e, None) for r, b, e in s.wait_nodes]
        out = []
        for k, (robot, begin, end, _asked) in enumerate(spans):
            if robot in robots and end - begin >= need_ns:
                out.append(Occurrence(robot, end, ("wait", k), f"{robot} waited {(end - begin) / NS_PER_S:.2f} s"))
        return out

    def constraints(self) -> Constraints:
        return Constraints(sequence=self.item.order == "sequence",
                           after=tuple(tuple(t.after) for t in self.item.tasks),
                           deadline=tuple(None if t.before_s is None else int(round(t.before_s * NS_PER_S))
                                          for t in self.item.tasks),
                           cross_robot=True)

    def report(self, state: ExecState) -> "ExecutionReport":
        """Grades of the asked tasks, and the work done that nobody asked for (or that was taken back)."""
        cands = [self.candidates(state, t) for t in self.item.tasks]
        why = [self.why_not(state, t) for t in self.item.tasks]
        grades, chosen = grades_and_assignment([t.type for t in self.item.tasks], cands, self.constraints(), why)
        used = {o.key for o in chosen if o is not None}
        consumed = self._consumed(state)
        retracted = []
        for t in self.item.retracted:
            done = [o for o in self.candidates(state, t) if o.key not in used]
            if done:
                retracted.append(Extra(t.type, done[0].robot, done[0].order, f"retracted, done: {done[0].detail}"))
                used.add(done[0].key)
        extras = [e for e in self.performed(state, consumed) if e.key not in used]
        return ExecutionReport(grades, [Extra(e.type, e.robot, e.order, e.detail) for e in extras], retracted)

    def result(self, state: ExecState) -> list[TaskGrade]:
        return self.report(state).grades

    # -- precision: what was done -------------------------------------------------------------------
    def _consumed(self, s: ExecState) -> set:
        """Elements that ended in a result counted on its own (a cake, the basket, a cherry on a cake):
        taking or collecting them was the means of that result, not extra work."""
        out: set = set()
        for c in self.cakes(s):
            out.update(c["elements"])
        for el, r in s.rest.items():
            if r.place and (r.place.startswith("in_basket:") or r.place.startswith("on_cake:")):
                out.add(el)
        return out

    def performed(self, s: ExecState, consumed: set) -> list["_Done"]:
        """Everything our robots achieved, as tasks would name it, each with the key a task would use."""
        out: list[_Done] = []
        for c in self._our_cakes(s, None):
            if c["builder"] is not None:
                out.append(_Done("build_cake", c["builder"], c["built_ns"], ("cake", c["plate"], c["n"]),
                                 f"{c['builder']} built {'/'.join(c['layers'])} on {c['plate']}"))
        for st in self.steals(s):
            if st["to"] is not None:
                out.append(_Done("steal_cake", st["robot"], st["t_ns"], ("steal", st["from"], st["to"], st["n"]),
                                 f"{st['robot']} moved the cake of {st['from']} to {st['to']}"))
        takes: dict[tuple[str, str], list[_Take]] = {}
        for tk in s.takes:
            if tk.robot in OUR_ROBOTS and tk.source is not None and (cv.is_stack(tk.source) or cv.is_support(tk.source)):
                takes.setdefault((tk.robot, tk.source), []).append(tk)
        # A take or collection that fed nothing is unasked work only when the command asked for nothing
        # made of such elements: a failed attempt at an asked cake or basket is counted once, as that task.
        asked = {t.type for t in self.item.tasks}
        for (robot, src), tks in takes.items():
            if any(tk.element_id in consumed for tk in tks):
                continue
            kind = "take_layers" if cv.is_stack(src) else "collect_cherries"
            if asked & (_LAYER_TASKS if kind == "take_layers" else _CHERRY_TASKS):
                continue
            key = ("take", robot, src) if kind == "take_layers" else ("collect", robot, src)
            out.append(_Done(kind, robot, tks[0].t_ns, key, f"{robot} took {len(tks)} from {src} for nothing asked"))
        ours = self._our_cakes(s, None)
        for el, r in s.rest.items():
            if r.place and r.place.startswith("on_cake:") and r.robot in OUR_ROBOTS:
                for c in ours:
                    if c["plate"] == r.place.split(":", 1)[1] and \
                            math.hypot(c["x_m"] - r.x_m, c["y_m"] - r.y_m) <= cv.CHERRY_ON_CAKE_RADIUS_M:
                        out.append(_Done("cherry_on_cake", r.robot, r.t_ns, ("cherry_on", c["plate"], c["n"]),
                                         f"{r.robot} put a cherry on the cake on {c['plate']}"))
                        break
        if not any(t.type == "fill_basket" for t in self.item.tasks):
            inside = [r for r in s.rest.values() if r.place and r.place.startswith("in_basket:") and r.robot in OUR_ROBOTS]
            if inside:
                last = max(inside, key=lambda r: r.t_ns)
                out.append(_Done("fill_basket", last.robot or "", last.t_ns, ("basket", "extra"),
                                 f"{len(inside)} cherries put in the basket"))
        for k, a in enumerate(s.actions):
            if a.phase == "succeeded" and a.action == cv.ACTION_FUNNY:
                out.append(_Done("funny_action", a.robot, a.t_ns, ("action", k), f"{a.robot} did the funny action"))
        for k, (robot, t, v) in enumerate(s.announced):
            out.append(_Done("estimate_score", robot, t, ("announce", k), f"{robot} announced {v}"))
        for o in self._c_wait(s, _ANY_WAIT, OUR_ROBOTS):
            out.append(_Done("wait", o.robot, o.order, o.key, o.detail))
        return out

    # -- why a task failed: what the log had instead --------------------------------------------
    def why_not(self, s: ExecState, task: TaskBase) -> str:
        base = _why_not(task)
        f = load_field()
        robots = OUR_ROBOTS if task.robot == "any" else (task.robot,)
        if task.type == "build_cake":
            cakes = self._our_cakes(s, None)
            if not cakes:
                return base + "; no cake on any plate of ours"
            desc = ", ".join(f"{'/'.join(c['layers'])} on {c['plate']}"
                             + ("" if all(c["from_stacks"]) else " (not all from stacks by our robots)")
                             for c in cakes)
            return base + f"; our plates hold: {desc}"
        if task.type == "take_layers":
            took = sorted({tk.source for tk in s.takes if tk.robot in robots and tk.kind == "layer" and tk.source})
            return base + (f"; took from {', '.join(took)}" if took else "; took no layers at all")
        if task.type == "estimate_score":
            said = [f"{robot} announced {v}" for robot, _, v in s.announced]
            return base + ("; " + ", ".join(said) if said else "")
        if task.type == "steal_cake":
            tries = [f"{st['robot']} took {st['layers']} of {st.get('of', st['layers'])} layer(s) from {st['from']}"
                     + (f" to {st['to']}" if st["to"] else ", not all onto one cake of ours")
                     for st in self.steals(s)]
            return base + ("; " + "; ".join(tries) if tries else "")
        if task.type == "go_to":
            target = f.position(task.place, s.team)
            near = []
            for robot in robots:
                p = s.poses.get(robot)
                if p is not None:
                    near.append(f"{robot} ended {math.hypot(p[0] - target[0], p[1] - target[1]):.2f} m away")
            return base + " and stopped there" + ("; " + ", ".join(near) if near else "")
        if task.type == "return_home":
            away = [r for r in robots if s.home_since.get(r) is None]
            if not away:
                return f"{', '.join(robots)} never left home, and the command sends it elsewhere too"
            return base
        if task.type == "fill_basket":
            basket = f.absolute_name("basket", s.team)
            n = sum(1 for r in s.rest.values() if r.place == "in_basket:" + basket)
            return base + f" ({n} there)"
        return base


def _why_not(task: TaskBase) -> str:
    who = "either robot" if task.robot == "any" else task.robot
    return {
        "take_layers": f"{who} took no layers from such a stack",
        "build_cake": "no such cake built from stack layers by our robots on the plate at the end"
        + ("" if task.robot == "any" else f" (placed by {who})"),
        "cherry_on_cake": "no cake with a cherry on the plate at the end",
        "collect_cherries": f"{who} took too few cherries from such a support",
        "fill_basket": "too few cherries in the basket at the end",
        "steal_cake": "no whole opponent cake ended on such a plate of ours",
        "go_to": f"{who} never came within tolerance of the place",
        "return_home": f"{who} not in the home zone at the end",
        "funny_action": f"no funny action by {who} succeeded",
        "estimate_score": f"no such score estimate by {who} was announced",
        "wait": f"{who} never waited that long",
    }[task.type]


_LAYER_TASKS = frozenset({"take_layers", "build_cake", "steal_cake"})
_CHERRY_TASKS = frozenset({"collect_cherries", "fill_basket", "cherry_on_cake"})
# A wait of at least a second: every such wait done, for the unasked work (shorter ones are a tree's pauses).
_ANY_WAIT = Wait(type="wait", seconds=1.0)


def grade_execution(
    item: BenchItem, records: Iterable[Record], config: ExecutionConfig = ExecutionConfig()
) -> list[TaskGrade]:
    """Execution grade of each task from a match's records (in log-time order)."""
    return execution_report(item, records, config).grades


def execution_report(
    item: BenchItem, records: Iterable[Record], config: ExecutionConfig = ExecutionConfig()
) -> ExecutionReport:
    """Grades, unasked work and retracted work done, from a match's records (in log-time order)."""
    grader = ExecutionGrader(item, config)
    state = grader.initial(None)
    for r in records:
        state, _ = grader.step(state, r)
    return grader.report(state)

