"""A match played by behaviour trees: simulation, live perception and localization, navigation.

The robots act on what they estimate, never on ground truth: each robot's pose
comes from the live localization consumer (wheel odometry, LiDAR beacons, camera
markers), and the navigators avoid the opponents where the camera last saw them.
Everything is written to one event sink (usually the MCAP LogWriter).

``MatchRunner`` plays a match in segments (the chat's commands): trees until they are done, a
pause, new trees from that moment in the same world and log. ``run_match`` is one segment to the end.
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..bt.observe import EventEmitter
from .robot_context import NAV_STAGE_ID, TICK_PERIOD_NS, ElementMemory, SimRobotContext
from ..bt.actions import TeamLedger, TeamLink, cakes_planned, robot_factory, steals_named
from ..bt.runtime import Tree
from ..bt.xml import parse_document
from .camera_ahead import take_or_start, worth_it
from .live import LiveConsumers
from ..localization.consumer import LocalizationConsumer
from ..msgs.bt import TreeGenerated
from ..msgs.foxglove import PathPlanned, Pose, PoseEstimated, Timestamp
from ..msgs.operator import CommandReceived
from ..msgs.perception import CameraDetections
from ..msgs.run import ModelRef, RunStarted
from ..names import OUR_ROBOTS
from .make_way import MakeWay
from ..navigation.navigator import Navigator, NavigatorConfig
from ..perception.detect import PerceptionConsumer
from ..record import EventSink, Record
from ..sim import scoring
from ..sim.config import SimConfig
from ..sim.simulation import Simulation

OPPONENT_MEMORY_NS = 1_000_000_000  # an opponent not seen for this long is no longer avoided
SETTLE_NS = 500_000_000  # after every tree is done, let the world settle before ending early


@dataclass(frozen=True)
class Generation:
    """Where a robot's tree came from (recorded in its TreeGenerated event)."""

    model_id: str = "hand"
    base_hash: str = ""
    adapter_id: str = ""
    adapter_hash: str = ""
    decoding: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class MatchSpec:
    seed: int = 0
    team: str = "blue"
    opponents: str = "patrol"
    opponent_cakes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    # True ends a match without opponents once every tree is done (opponents keep playing, so a match
    # with them always runs its 100 s). `llm-mars match` and `llm-mars eval` pass False unless
    # --until-done: every match they play lasts the rules' 100 s, so "home at the end" means one thing.
    end_when_done: bool = True
    run_id: str | None = None
    duration_s: float = 100.0  # the rules' 100 s; shorter for golden logs and smoke tests
    own_cakes: dict[str, tuple[str, ...]] = field(default_factory=dict)


@dataclass
class MatchResult:
    run_id: str
    scores: dict[str, int]
    end_reason: str
    end_s: float
    tree_status: dict[str, str]


def run_id_for(spec: MatchSpec, trees: dict[str, str], command: str | None) -> str:
    """Deterministic: the same seed, setup, trees and command give the same run id."""
    blob = json.dumps({"spec": [spec.seed, spec.team, spec.opponents, sorted(spec.opponent_cakes.items()),
                                *([spec.duration_s] if spec.duration_s != 100.0 else []),
                                *([sorted(spec.own_cakes.items())] if spec.own_cakes else [])],
                       "trees": sorted(trees.items()), "command": command}, sort_keys=True, default=list)
    return f"run-{spec.seed}-{hashlib.sha256(blob.encode()).hexdigest()[:10]}"


def sim_config(spec: MatchSpec) -> SimConfig:
    return SimConfig(seed=spec.seed, team=spec.team, opponents=spec.opponents,  # type: ignore[arg-type]
                     opponent_cakes={k: tuple(v) for k, v in spec.opponent_cakes.items()},
                     own_cakes={k: tuple(v) for k, v in spec.own_cakes.items()},
                     match_duration_s=spec.duration_s)


# A camera sighting is 100..300 ms old when the robots use it (5 Hz, published 100 ms after
# exposure), and an opponent covers up to 0.15 m in that time. So each opponent is extrapolated
# with the velocity of its last two sightings (a sighting's noise is ~1 cm, so over 0.2 s the
# velocity is good to ~0.1 m/s), at most EXTRAPOLATE_MAX_NS ahead, and its disc is grown by what
# it may have moved meanwhile beyond that guess.
EXTRAPOLATE_MAX_NS = 400_000_000
OPPONENT_SPEED_MARGIN = 0.15  # extra radius per m/s of the opponent's seen speed, per s of age [m]
OPPONENT_RADIUS_PAD_M = 0.02  # a sighting's noise and the marker's offset from the robot's centre


class _Perceived:
    """What our robots know of the world from the live consumers: own estimates, opponents seen."""

    def __init__(self, start: dict[str, tuple[float, float, float]]) -> None:
        self.pose = dict(start)
        self.opponents: dict[str, tuple[int, float, float]] = {}  # robot -> (t_ns, x, y)
        self.velocity: dict[str, tuple[float, float]] = {}  # robot -> (vx, vy) from the last two sightings
        self.cakes: list[tuple[float, float]] | None = None  # cakes in the camera's last frame (None: no frame)

    def __call__(self, record: Record) -> None:
        event = record.event
        if isinstance(event, PoseEstimated) and record.robot in self.pose:
            self.pose[record.robot] = event.xy_yaw()  # type: ignore[index]
        elif isinstance(event, CameraDetections):
            self.cakes = [(c.x_m, c.y_m) for c in event.cakes]
            for m in event.markers:
                if m.robot is not None and m.robot not in self.pose:
                    prev = self.opponents.get(m.robot)
                    t = event.frame_t_ns
                    if prev is not None and 0 < t - prev[0] <= 2 * EXTRAPOLATE_MAX_NS:
                        dt = (t - prev[0]) / 1e9
                        self.velocity[m.robot] = ((m.x_m - prev[1]) / dt, (m.y_m - prev[2]) / dt)
                    else:
                        self.velocity[m.robot] = (0.0, 0.0)
                    self.opponents[m.robot] = (t, m.x_m, m.y_m)

    def others(self, robot: str, now_ns: int, radius_m: float) -> list[tuple[float, float, float]]:
        near = [(p[0], p[1], radius_m) for name, p in self.pose.items() if name != robot]
        for name, (t, x, y) in self.opponents.items():
            age_ns = now_ns - t
            if age_ns > OPPONENT_MEMORY_NS:
                continue
            vx, vy = self.velocity.get(name, (0.0, 0.0))
            ahead_s = min(max(age_ns, 0), EXTRAPOLATE_MAX_NS) / 1e9
            pad = OPPONENT_RADIUS_PAD_M + OPPONENT_SPEED_MARGIN * math.hypot(vx, vy) * ahead_s
            near.append((x + vx * ahead_s, y + vy * ahead_s, radius_m + pad))
        return near


class MatchRunner:
    """One match played in segments: start with trees, play until they are done, give new trees, go on.

    The simulation, the live consumers, the navigators and the opponents live as long as the match,
    so a later segment continues the same world, clock, RNG streams and log. ``run_match`` is the
    one-segment case: start, play to the end, finish.
    """

    def __init__(self, spec: MatchSpec, sink: EventSink, nav_config: NavigatorConfig = NavigatorConfig(),
                 camera_ahead: bool | None = None) -> None:
        self.spec = spec
        self.sink = sink
        self.nav_config = nav_config
        # Camera frames drawn and read in a child process (camera_ahead.py); None: where it pays. The log
        # is the same either way.
        self.camera_ahead = camera_ahead
        self.run_id = ""
        self.commands = 0  # CommandReceived events written so far (the last one's command_id)
        self.sim: Simulation | None = None
        self.status: dict[str, str] = {}  # robot -> its current tree's last status
        self._bt: dict[str, Tree] = {}
        self._contexts: dict[str, SimRobotContext] = {}
        self._live: LiveConsumers | None = None
        self._make_way: MakeWay | None = None
        self._link = TeamLink()
        self._last_path: dict[str, list] = {}
        self._next_tick_ns = 0
        self._done_since: int | None = None
        self._flushed = False

    # --- the segments -----------------------------------------------------------------------------
    def start(self, trees: dict[str, str], *, command: str | None = None,
              generation: dict[str, Generation] | None = None, benchmark_item: dict[str, Any] | None = None,
              base_model: ModelRef | None = None, adapters: tuple[ModelRef, ...] = ()) -> None:
        """Set up the world, consumers and navigators, build the trees, then write RunStarted, the command
        and the trees at t = 0. A tree that does not build raises before anything is written."""
        if self.sim is not None:
            raise RuntimeError("the match has already started")
        _check_robots(trees)
        spec = self.spec
        self.run_id = spec.run_id or run_id_for(spec, trees, command)
        cfg = sim_config(spec)
        run = RunStarted(t_ns=0, run_id=self.run_id, seed=spec.seed, team=spec.team,  # type: ignore[arg-type]
                         opponents=spec.opponents,  # type: ignore[arg-type]
                         config={"sim": cfg.to_dict(), "tick_hz": 1e9 / TICK_PERIOD_NS,
                                 "trees": {r: hashlib.sha256(x.encode()).hexdigest()[:16] for r, x in trees.items()}},
                         package_version=__version__, base_model=base_model, adapters=list(adapters))
        runner = self
        perception = PerceptionConsumer()
        ahead = self.camera_ahead
        if ahead is None:
            ahead = worth_it(spec.duration_s, cfg.camera.enabled)
        camera = take_or_start(perception) if ahead and cfg.camera.enabled else None  # it imports meanwhile

        class _ToLive:
            # The simulation is built before the live consumers it writes through (they need its robots):
            # this sink forwards to them once they are there.
            def write(self, event, robot=None):
                assert runner._live is not None
                runner._live.write(event, robot)

        tee = _ToLive()
        if camera is not None:  # the simulation hands its camera shots over instead of drawing them
            tee.write_camera_shot = lambda shot: runner._live.write_camera_shot(shot)  # type: ignore[attr-defined,union-attr]
        try:
            sim, contexts, built, perceived = self._set_up(cfg, tee, trees)
        except BaseException:
            if camera is not None:
                camera.close()
            raise
        self.sim, self._contexts = sim, contexts
        self._last_path = {robot: [] for robot in contexts}
        self.sink.write(run)
        self._write_command(self.sink, 0, trees, command, generation, benchmark_item)
        self._live = LiveConsumers(self.sink, run, [perception, LocalizationConsumer()], on_derived=perceived,
                                   camera=camera)
        self._make_way = MakeWay(contexts, self._live)
        self._install(built)

    def _set_up(self, cfg: SimConfig, tee: Any, trees: dict[str, str]
                ) -> tuple[Simulation, dict[str, SimRobotContext], dict[str, Tree], _Perceived]:
        """The world, what the robots perceive, their contexts and their trees (nothing written yet)."""
        spec = self.spec
        sim = Simulation(cfg, tee)  # writes nothing until its first step
        perceived = _Perceived({r: sim.truth_pose(r) for r in OUR_ROBOTS})  # the known start pose, nothing later
        radius = float(sim.field.robot["radius_m"])
        contexts = {}
        team_cakes: list[str] = []  # plates our robots put a cake on: the team's memory
        ledger = TeamLedger()  # what the team believes it scored: its estimate, not the referee's count
        memory = ElementMemory(sim.field)  # what the team knows is left in the stacks and supports
        self._link = TeamLink()  # what the robots tell each other: whose tree is done
        for i, robot in enumerate(OUR_ROBOTS):
            nav = Navigator(self.nav_config, np.random.default_rng([spec.seed, NAV_STAGE_ID, i]), sim.field)
            contexts[robot] = SimRobotContext(sim, robot, nav, (lambda r=robot: perceived.pose[r]),
                                              (lambda r=robot: perceived.others(r, sim.now_ns, radius)),
                                              lambda: perceived.cakes, team_cakes, ledger, memory, self._link)
        built = _build_trees(trees, contexts, sim)
        return sim, contexts, built, perceived

    def replace_trees(self, trees: dict[str, str], *, command: str | None = None,
                      generation: dict[str, Generation] | None = None) -> None:
        """From now on the named robots run these trees (the others keep theirs); logged at the match's time.

        Every tree is built before anything changes, so a tree that does not build leaves the match as it was.
        """
        sim = self._require_running()
        _check_robots(trees)
        built = _build_trees(trees, self._contexts, sim)
        assert self._live is not None
        self._write_command(self._live, sim.now_ns, trees, command, generation, None)  # through the consumers:
        # they release what they hold up to now first, so log times stay in order
        if "RUNNING" not in self.status.values() and self._next_tick_ns - TICK_PERIOD_NS == sim.now_ns:
            self._next_tick_ns = sim.now_ns  # paused right after an empty tick slot: the new trees take it
        for robot in built:
            old = self._bt.get(robot)
            if old is not None and self.status.get(robot) == "RUNNING":
                old.halt()  # its running action stops and its nodes drop their claims (logged as transitions)
            assert self._make_way is not None
            self._make_way.cancel(robot, sim.now_ns)
            self._contexts[robot].stop()
        self._install(built)

    def run_until_done(self) -> str:
        """Play until every tree is done and the world has settled (then pause), or the match ends.

        Returns "paused", or the end reason ("time_up"). A match paused here goes on at the next call
        (after replace_trees, or as it is)."""
        outcome = self._play(pause_when_done=True, end_when_done=False)
        assert self._live is not None
        self._live.settle()  # the log holds everything so far, for questions asked during the pause
        return outcome

    def finish(self, play_out: bool = True) -> MatchResult:
        """End the match: play the rest (to the end of time; without opponents and with
        ``spec.end_when_done``, once every tree is done: nothing else would move) or, with
        ``play_out=False``, stop it now. Writes MatchEnded (once) and returns the result."""
        sim = self._require_started()
        if not sim.finished:
            if play_out:
                self._play(pause_when_done=False, end_when_done=self.spec.end_when_done
                           and self.spec.opponents == "none")
            else:
                sim.end("stopped")
        return self._result()

    # --- what the chat and callers read -----------------------------------------------------------
    @property
    def started(self) -> bool:
        return self.sim is not None

    @property
    def finished(self) -> bool:
        return self.sim is not None and self.sim.finished

    @property
    def now_s(self) -> float:
        return self.sim.now_ns / 1e9 if self.sim is not None else 0.0

    def scores(self) -> dict[str, int]:
        """Team -> points so far (the final totals once the match has ended)."""
        sim = self._require_started()
        return {team: scoring.total(points) for team, points in sim.scores(final=sim.finished).items()}

    # --- inside -----------------------------------------------------------------------------------
    def _play(self, *, pause_when_done: bool, end_when_done: bool) -> str:
        sim = self._require_started()
        live = self._live
        assert live is not None
        while not sim.finished:
            if sim.now_ns >= self._next_tick_ns:
                self._next_tick_ns += TICK_PERIOD_NS
                for robot, tree in self._bt.items():
                    if self.status[robot] == "RUNNING":
                        self.status[robot] = tree.tick_once()
                for robot in self._contexts:  # a robot without a tree has nothing left to do
                    self._link.done[robot] = self.status.get(robot, "IDLE") != "RUNNING"
                assert self._make_way is not None
                # A robot waiting for its teammate (WaitForTeammate) or for what its action needs stands idle: it
                # makes way like a robot done.
                self._make_way.update(sim.now_ns, {r: self._link.stands_idle(r) for r in self._contexts})
                self._link.making_way = set(self._make_way.moving())
                settled = "RUNNING" not in self.status.values() and not self._make_way.active
                if not settled:
                    self._done_since = None
                elif self._done_since is None:
                    self._done_since = sim.now_ns
            if self._done_since is not None and sim.now_ns - self._done_since >= SETTLE_NS:
                if end_when_done:
                    sim.end("all_trees_done")
                    break
                if pause_when_done:
                    return "paused"
            for robot, ctx in self._contexts.items():
                ctx.drive()
                path = ctx.navigator.path
                if path and path != self._last_path[robot]:  # a new plan: for viewers (Foxglove 3D, Rerun)
                    self._last_path[robot] = list(path)
                    live.write(PathPlanned(timestamp=Timestamp.from_ns(sim.now_ns), frame_id="field",
                                           poses=[Pose.planar(x, y, 0.0) for x, y in ctx.navigator.path]), robot)
            sim.step()
        return sim.end_reason or "time_up"

    def _result(self) -> MatchResult:
        sim = self._require_started()
        assert self._live is not None
        if not self._flushed:  # what the consumers still hold comes after MatchEnded, as it always has
            self._flushed = True
            self._live.flush()
            self.close()
        return MatchResult(run_id=self.run_id, scores=sim.end("time_up"), end_reason=sim.end_reason or "time_up",
                           end_s=sim.now_ns / 1e9, tree_status=dict(self.status))

    def close(self) -> None:
        """End the camera child, if any, once the log holds every frame taken (a match that failed keeps
        what it wrote, as without the child). Idempotent; ``finish`` does it."""
        live = self._live
        if live is None or live.camera is None:
            return
        try:
            live.settle()
        finally:
            live.camera.close()

    def _write_command(self, sink: EventSink, t_ns: int, trees: dict[str, str], command: str | None,
                       generation: dict[str, Generation] | None, benchmark_item: dict[str, Any] | None) -> None:
        command_id = 0
        if command is not None or benchmark_item is not None:
            self.commands += 1
            command_id = self.commands
            sink.write(CommandReceived(t_ns=t_ns, command_id=command_id, text=command or "",
                                       benchmark_item=benchmark_item))
        generation = generation or {}
        for robot, xml in trees.items():
            g = generation.get(robot, Generation())
            sink.write(TreeGenerated(t_ns=t_ns, robot=robot, command_id=command_id, xml=xml, model_id=g.model_id,
                                     base_hash=g.base_hash, adapter_id=g.adapter_id, adapter_hash=g.adapter_hash,
                                     decoding=g.decoding))

    def _install(self, built: dict[str, Tree]) -> None:
        for robot, tree in built.items():
            assert self._live is not None
            tree.add_observer(EventEmitter(self._live.log, robot))  # behind a held frame, in order
            self._bt[robot] = tree
            self.status[robot] = "RUNNING"
            self._link.cakes_planned[robot] = cakes_planned(tree)
            self._link.steals_named[robot] = steals_named(tree)
        self._done_since = None

    def _require_started(self) -> Simulation:
        if self.sim is None:
            raise RuntimeError("the match has not started: call start(trees) first")
        return self.sim

    def _require_running(self) -> Simulation:
        sim = self._require_started()
        if sim.finished:
            raise RuntimeError(f"the match has ended ({sim.end_reason} at {sim.now_ns / 1e9:.1f} s)")
        return sim


def _build_trees(trees: dict[str, str], contexts: dict[str, SimRobotContext], sim: Simulation) -> dict[str, Tree]:
    """Each robot's tree from its document (the tree with the robot's ID, or the main tree); no events yet."""
    built: dict[str, Tree] = {}
    for robot in OUR_ROBOTS:  # the team's order: the trees tick in the same order every time
        if robot not in trees:
            continue
        factory = robot_factory(contexts[robot])
        doc = factory.register_tree_from_text(trees[robot])
        tree_id = robot if robot in factory.registered_behavior_trees() else doc.main_tree_id
        built[robot] = factory.create_tree(tree_id, clock=lambda: sim.now_ns)
    return built


def _check_robots(trees: dict[str, str]) -> None:
    unknown = sorted(set(trees) - set(OUR_ROBOTS))
    if unknown:
        raise ValueError(f"no such robot of ours: {', '.join(unknown)} (ours: {', '.join(OUR_ROBOTS)})")


def run_match(
    spec: MatchSpec,
    trees: dict[str, str],
    sink: EventSink,
    *,
    command: str | None = None,
    generation: dict[str, Generation] | None = None,
    benchmark_item: dict[str, Any] | None = None,
    base_model: ModelRef | None = None,
    adapters: tuple[ModelRef, ...] = (),
    nav_config: NavigatorConfig = NavigatorConfig(),
    camera_ahead: bool | None = None,
) -> MatchResult:
    """Play one match. ``trees`` maps a robot to the BT.CPP document it runs (its tree has the
    robot's ID, or is the document's main tree). A robot without a tree stays where it is.
    One segment of a MatchRunner: started, played out, finished. ``camera_ahead``: as MatchRunner's."""
    runner = MatchRunner(spec, sink, nav_config, camera_ahead)
    runner.start(trees, command=command, generation=generation, benchmark_item=benchmark_item,
                 base_model=base_model, adapters=adapters)
    try:
        return runner.finish()
    except BaseException:
        try:
            runner.close()  # the log keeps the frames taken before the failure
        except Exception:
            pass  # the failure in flight is the one to see
        raise


def load_tree_arguments(pairs: list[str]) -> dict[str, str]:
    """``black_samurai=A.xml`` pairs into robot -> XML text; a team document alone serves both robots."""
    trees: dict[str, str] = {}
    for pair in pairs:
        if "=" in pair:
            robot, path = pair.split("=", 1)
            robots = [robot.strip()]
        else:
            path, robots = pair, list(OUR_ROBOTS)  # a team document: it must hold a tree for each robot
        p = Path(path)
        if not p.is_file():
            raise FileNotFoundError(f"--tree {pair}: no such file {path}")
        try:
            text = p.read_text(encoding="utf-8")
        except UnicodeDecodeError as e:
            raise ValueError(f"--tree {pair}: {path} is not a UTF-8 text file (byte {e.start}): "
                             "give a BehaviorTree.CPP XML document") from None
        if "=" not in pair:
            ids = set(document_tree_ids(text))
            missing = [r for r in OUR_ROBOTS if r not in ids]
            if missing:
                raise ValueError(f"--tree {pair}: the file has no tree with ID {missing[0]!r}: name the robot it is "
                                 f"for (--tree {OUR_ROBOTS[0]}={path}), or give a team document with a tree per robot")
        for robot in robots:
            if robot not in OUR_ROBOTS:
                raise ValueError(f"--tree {pair}: unknown robot {robot!r} (ours: {', '.join(OUR_ROBOTS)})")
            trees[robot] = text
    return trees


def tree_id_warnings(trees: dict[str, str]) -> list[str]:
    """A file given for one robot whose tree is named after the other robot (and not after this one)."""
    out = []
    for robot, xml in trees.items():
        ids = set(document_tree_ids(xml))
        others = [r for r in OUR_ROBOTS if r != robot and r in ids]
        if robot not in ids and others:
            out.append(f"the tree given for {robot} is named {others[0]!r}: {robot} runs it anyway (the main tree)")
    return out


def document_tree_ids(xml: str) -> list[str]:
    return list(parse_document(xml).trees)


DEFAULT_STRATEGY = "legendary_team.xml"


def shipped_strategy(name: str = DEFAULT_STRATEGY) -> str:
    from importlib import resources

    return resources.files("llm_mars.data").joinpath("strategies", name).read_text()


def play_to_log(
    spec: MatchSpec,
    trees: dict[str, str],
    out: str | Path | None = None,
    logs_dir: str | Path = "logs",
    **kwargs: Any,
) -> tuple[MatchResult, Path]:
    """Run a match into an MCAP log (default ``logs/<run id>.mcap``); returns the result and the path."""
    from ..log.writer import LogWriter

    run_id = spec.run_id or run_id_for(spec, trees, kwargs.get("command"))
    path = Path(out) if out is not None else Path(logs_dir) / f"{run_id}.mcap"
    spec = MatchSpec(**{**spec.__dict__, "run_id": run_id})
    check_trees(trees)  # before the file is opened: a refused tree leaves no empty log behind
    with LogWriter(path) as log:
        result = run_match(spec, trees, log, **kwargs)
    return result, path


def check_trees(trees: dict[str, str]) -> None:
    """Raise the error a match would for a tree that does not load over the robots' node library
    (an unknown node, a bad port, a wrong number of children) or a robot that is not ours."""
    from ..bt.library import robot_library
    from ..bt.validate import load_document

    _check_robots(trees)
    library = robot_library()
    for robot in OUR_ROBOTS:
        if robot in trees:
            load_document(trees[robot], library)
