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

from ..log.record import Record
from ..msgs.bt import NodeTransitioned
from ..msgs.foxglove import TruthPose
from ..msgs.run import MatchEnded, RunStarted
from ..msgs.world import ActionOutcome, ElementChanged
from ..sim.field import LEGENDARY_RECIPE, Team, load_field, other_team
from . import conventions as cv
from .bench_format import TEAM_ROBOTS, BenchItem, TaskBase
from .grades import Occurrence, TaskGrade, grades_from

NS_PER_S = 1_000_000_000


@dataclass(frozen=True)
class ExecutionConfig:
    go_to_tolerance_m: float = 0.1  # the robot's true centre this close to the place: it went there
    home_half_size_m: float = 0.225  # home zone: the home plate's square (450 mm)
    wait_slack_s: float = 0.15  # a wait may end one tick (0.1 s) early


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
    visits: dict[tuple[str, str], list[int]] = field(default_factory=dict)  # (robot, place) -> entry times
    _inside: dict[tuple[str, str], bool] = field(default_factory=dict)
    home_since: dict[str, int | None] = field(default_factory=dict)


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
        return ExecState(team=self.item.team)

    def step(self, state: ExecState, record: Record) -> tuple[ExecState, list]:
        if state.ended_ns is not None:
            return state, []
        ev = record.event
        state.seq += 1
        state.last_ns = max(state.last_ns, record.log_time_ns)
        if isinstance(ev, ElementChanged):
            self._element(state, ev)
        elif isinstance(ev, ActionOutcome):
            if ev.robot in TEAM_ROBOTS:
                state.actions.append(ev)
        elif isinstance(ev, TruthPose):
            robot = record.robot
            if robot in TEAM_ROBOTS:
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
            if ev.kind == "layer" and source in opp and who in TEAM_ROBOTS:
                s.stolen[ev.element_id] = (source, who, ev.t_ns)  # type: ignore[arg-type]
            elif ev.kind == "layer":
                s.stolen.pop(ev.element_id, None)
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
        s.poses[robot] = (x, y, t)
        for place, (px, py) in self._targets.items():
            inside = math.hypot(x - px, y - py) <= self.config.go_to_tolerance_m
            key = (robot, place)
            if inside and not s._inside.get(key, False):
                s.visits.setdefault(key, []).append(t)
            s._inside[key] = inside
        hx, hy = self._home
        h = self.config.home_half_size_m
        at_home = abs(x - hx) <= h and abs(y - hy) <= h
        if not at_home:
            s.home_since[robot] = None
        elif s.home_since.get(robot) is None:
            s.home_since[robot] = t

    def _transition(self, s: ExecState, ev: NodeTransitioned) -> None:
        if ev.robot not in TEAM_ROBOTS or not ({ev.node_name, ev.node_type} & cv.WAIT_NODE_NAMES):
            return
        key = (ev.robot, ev.node_id)
        if ev.status == "RUNNING" and key not in s._wait_open:
            s._wait_open[key] = ev.t_ns
        elif ev.status == "SUCCESS":
            start = s._wait_open.pop(key, ev.t_ns)
            s.wait_nodes.append((ev.robot, start, ev.t_ns))
        elif ev.status in ("FAILURE", "IDLE"):
            s._wait_open.pop(key, None)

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
                cakes.append({"plate": plate, "n": k, "layers": [s.colors.get(el, "?") for el, _ in c],
                              "elements": [el for el, _ in c], "robot": top.robot, "t_ns": top.t_ns,
                              "x_m": c[0][1].x_m, "y_m": c[0][1].y_m})
        return cakes

    def candidates(self, s: ExecState, task: TaskBase) -> list[Occurrence]:
        """Everything in the match that accomplishes the task, with who and when."""
        robots = TEAM_ROBOTS if task.robot == "any" else (task.robot,)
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
            ok = len(c["layers"]) >= (task.layers or 1)
            if task.recipe == "legendary":
                ok = ok and tuple(c["layers"][:3]) == LEGENDARY_RECIPE
            if ok and c["robot"] in robots:
                out.append(Occurrence(c["robot"], c["t_ns"], ("cake", c["plate"], c["n"]),
                                      f"{c['robot']} placed {'/'.join(c['layers'])} on {c['plate']}"))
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

    def _c_steal_cake(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        f = load_field()
        to = f.absolute_name(task.to_plate, s.team) if task.to_plate else None
        frm = f.absolute_name(task.from_plate, s.team) if task.from_plate else None
        groups: dict[tuple[str, str, str], list[int]] = {}
        for el, (src, robot, _) in s.stolen.items():
            r = s.rest.get(el)
            if r is None or r.place is None or not r.place.startswith(f"plate_{s.team}_"):
                continue
            if robot in robots and to in (None, r.place) and frm in (None, src):
                groups.setdefault((src, r.place, robot), []).append(r.t_ns)
        return [Occurrence(robot, max(ts), ("steal", src, dst), f"{robot} moved {len(ts)} layer(s) from {src} to {dst}")
                for (src, dst, robot), ts in groups.items()]

    def _c_go_to(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        return [Occurrence(robot, t_ns, ("visit", robot, task.place, k), f"{robot} reached {task.place}")
                for robot in robots for k, t_ns in enumerate(s.visits.get((robot, task.place), []))]

    def _c_return_home(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        return [Occurrence(robot, since, ("home", robot), f"{robot} home at the end", until=s.last_ns)
                for robot in robots if (since := s.home_since.get(robot)) is not None]

    def _succeeded(self, s: ExecState, name: str, robots: tuple[str, ...]) -> list[Occurrence]:
        return [Occurrence(a.robot, a.t_ns, ("action", k), f"{a.robot} {name} succeeded")
                for k, a in enumerate(s.actions) if a.action == name and a.phase == "succeeded" and a.robot in robots]

    def _c_funny_action(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        return self._succeeded(s, cv.ACTION_FUNNY, robots)

    def _c_estimate_score(self, s: ExecState, task: TaskBase, robots: tuple[str, ...]) -> list[Occurrence]:
        return self._succeeded(s, cv.ACTION_ANNOUNCE, robots)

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

    def result(self, state: ExecState) -> list[TaskGrade]:
        cands = [self.candidates(state, t) for t in self.item.tasks]
        why = [_why_not(t) for t in self.item.tasks]
        return grades_from([t.type for t in self.item.tasks], cands, self.item.order == "sequence", why)


def _why_not(task: TaskBase) -> str:
    who = "either robot" if task.robot == "any" else task.robot
    return {
        "take_layers": f"{who} took no layers from such a stack",
        "build_cake": "no such cake on the plate at the end" + ("" if task.robot == "any" else f" placed by {who}"),
        "cherry_on_cake": "no cake with a cherry on the plate at the end",
        "collect_cherries": f"{who} took too few cherries from such a support",
        "fill_basket": "too few cherries in the basket at the end",
        "steal_cake": "no opponent cake ended on such a plate of ours",
        "go_to": f"{who} never came within tolerance of the place",
        "return_home": f"{who} not in the home zone at the end",
        "funny_action": f"no funny action by {who} succeeded",
        "estimate_score": f"no score estimate by {who} was announced",
        "wait": f"{who} never waited that long",
    }[task.type]


def grade_execution(
    item: BenchItem, records: Iterable[Record], config: ExecutionConfig = ExecutionConfig()
) -> list[TaskGrade]:
    """Execution grade of each task from a match's records (in log-time order)."""
    grader = ExecutionGrader(item, config)
    state = grader.initial(None)
    for r in records:
        state, _ = grader.step(state, r)
    return grader.result(state)
