"""The match loop: a fixed 10 ms step of the world, sensors at their rates, events out.

One ``step()`` moves time from t0 to t1 = t0 + 10 ms. Sensor samples keep their
exact times (odometry and truth every 25 ms fall inside steps: the pose is
interpolated), so events are written in time order: samples before t1, then the
world's events at t1 (collisions, action outcomes, element changes, scores),
then samples at t1. See API.md for the public surface.
"""
from __future__ import annotations

import math
from collections import deque
from typing import Callable

import numpy as np

from ..field import Field, load_field, other_team
from ..msgs.foxglove import Timestamp
from ..msgs.run import MatchEnded, ScoreChanged
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..names import OUR_ROBOTS
from ..record import EventSink
from . import scoring
from .config import STAGE_IDS, SimConfig
from .mechanisms import ACTION_NAMES, ActionHandle, Mechanisms, UnknownActionError
from .opponents import make_opponents
from .sensors import LidarModel, WheelOdometryModel, camera_event, camera_shot, truth_event
from .world import build_world, integrate, layer_color, resolve_collisions


CONTACT_MEMORY_NS = 500_000_000  # a contact seen again within this time is the same collision
_SAMPLE_KINDS = ("truth", "odometry", "lidar", "camera")  # at the same time, samples are written in this order


class MatchOverError(RuntimeError):
    """step() after the match ended."""


class UnknownRobotError(ValueError):
    pass


def _period_ns(rate_hz: float) -> int:
    return int(round(1e9 / rate_hz))


class Simulation:
    def __init__(self, config: SimConfig, sink: EventSink, field: Field | None = None) -> None:
        self.config = config
        self.sink = sink
        # A sink that offers write_shot has frames drawn and scans computed elsewhere, later
        # (sensor_pipeline.py): it declares that nothing it is given steers the match. Any other sink gets
        # each frame and scan made here, in its step.
        self._write_shot = getattr(sink, "write_shot", None)
        # A sink that offers write_camera_shot takes camera shots only (the live consumers' camera child,
        # match/camera_ahead.py): it puts each frame, and what is derived from it, in its place.
        self._write_camera_shot = getattr(sink, "write_camera_shot", None) or self._write_shot
        self.field = field or load_field()
        self.team = config.team
        self.world = build_world(config, self.field, spawn_opponents=config.opponents != "none")
        self.now_ns = 0
        self.finished = False
        self.end_reason: str | None = None
        seed = config.seed
        rng = {stage: np.random.default_rng([seed, sid]) for stage, sid in STAGE_IDS.items()}
        self._rng_camera = rng["camera"]
        self._event_t_ns = 0
        self.mechanisms = Mechanisms(self.world, config.mechanisms, rng["mechanisms"], self._emit_element,
                                     self.score_estimate)
        self._actions: dict[str, ActionHandle] = {}
        self._odometry = {name: WheelOdometryModel(name, config.odometry, rng["odometry"],
                                                   self._pose(name), 0) for name in OUR_ROBOTS}
        self._lidar = LidarModel(config.lidar, self.field, self.team, rng["lidar"])
        self._opponents = make_opponents(config.opponents, self.team, rng["opponents"])
        keep = int(config.lidar.scan_time_s * 1e9 / config.dt_ns) + 3
        self._history: dict[str, deque[tuple[int, float, float, float]]] = {
            n: deque([(0, *self._pose(n))], maxlen=keep) for n in self.world.robots}
        self._contacts: dict[str, set[str]] = {n: set() for n in self.world.robots}
        self._no_contacts: dict[str, frozenset[str]] = {n: frozenset() for n in self.world.robots}  # never mutated
        self._contact_seen_ns: dict[tuple[str, str], int] = {}
        self._claims: dict[str, str] = {}
        self._scores: dict[str, dict[str, int] | None] = {"blue": None, "green": None}
        self._started = False
        self._scores_dirty = True  # running points change only when an element moves or an action ends
        self._periods = {
            "truth": _period_ns(config.truth_rate_hz),
            "odometry": _period_ns(config.odometry.rate_hz),
            "lidar": _period_ns(config.lidar.rate_hz),
            "camera": _period_ns(config.camera.rate_hz),
        }
        self._sample_periods = [(order, kind, self._periods[kind]) for order, kind in enumerate(_SAMPLE_KINDS)
                                if kind != "camera" or config.camera.enabled]
        self._next_sample_ns = 0  # no sample is due before this time (steps before it skip the schedule)

    # ------------------------------------------------------------ queries
    @property
    def robots(self) -> tuple[str, ...]:
        return tuple(self.world.robots)

    @property
    def our_robots(self) -> tuple[str, ...]:
        return OUR_ROBOTS

    def _robot(self, robot: str):
        try:
            return self.world.robots[robot]
        except KeyError:
            raise UnknownRobotError(f"unknown robot {robot!r}; on the field: {', '.join(self.world.robots)}") from None

    def _pose(self, robot: str) -> tuple[float, float, float]:
        r = self.world.robots[robot]
        return r.x_m, r.y_m, r.yaw_rad

    def truth_pose(self, robot: str) -> tuple[float, float, float]:
        """Ground truth: for opponents, tests and evaluation; our controllers must use estimates."""
        self._robot(robot)
        return self._pose(robot)

    def time_left_s(self) -> float:
        return max(0.0, (self.config.duration_ns - self.now_ns) / 1e9)

    def held_layers(self, robot: str) -> list[list[str]]:
        """Colours per gripper, bottom -> top."""
        return [[layer_color(layer) for layer in g.layers] for g in self._robot(robot).grippers]

    def held_cherries(self, robot: str) -> int:
        return len(self._robot(robot).cherries)

    def stack_remaining(self, stack: str) -> int:
        return len(self.world.stacks[stack])

    def support_remaining(self, support: str) -> int:
        return len(self.world.supports[support])

    def available_stacks(self, color: str) -> list[str]:
        """Non-empty stacks of a colour (claims not considered: see claimed_by)."""
        return [s for s, spec in self.field.stacks.items() if spec["color"] == color and self.world.stacks[s]]

    def plate_cakes(self, plate: str, team: str | None = None) -> list[tuple[str, tuple[str, ...], bool]]:
        """(cake_id, colours bottom->top, has cherry) of the cakes on a plate (team-relative or absolute name)."""
        absolute = self.field.absolute_name(plate, team or self.team)  # type: ignore[arg-type]
        return [(k.cake_id, tuple(k.colors), k.cherry is not None) for k in self.world.cakes if k.plate == absolute]

    def claim(self, robot: str, element: str) -> bool:
        """Reserve a stack or support for a robot; False if another robot holds the claim."""
        owner = self._claims.setdefault(element, robot)
        return owner == robot

    def release(self, robot: str, element: str | None = None) -> None:
        for e in [e for e, r in self._claims.items() if r == robot and (element is None or e == element)]:
            del self._claims[e]

    def claimed_by(self, element: str) -> str | None:
        return self._claims.get(element)

    def action(self, robot: str) -> ActionHandle | None:
        """The robot's current or last action."""
        return self._actions.get(robot)

    def scores(self, final: bool = False) -> dict[str, dict[str, int]]:
        return {t: scoring.breakdown(self.world, t, final) for t in ("blue", "green")}

    def score_estimate(self, team: str) -> int:
        """What the team's own bookkeeping would announce: points earned so far."""
        return scoring.total(scoring.breakdown(self.world, team, final=False))

    # ------------------------------------------------------------ commands
    def place_robot(self, robot: str, x_m: float, y_m: float, yaw_rad: float | None = None) -> None:
        """Scenario and test setup: move a robot (the truth) and restart its sensors' references there."""
        r = self._robot(robot)
        r.x_m, r.y_m = float(x_m), float(y_m)
        if yaw_rad is not None:
            r.yaw_rad = float(yaw_rad)
        r.vx_mps = r.vy_mps = r.wz_radps = 0.0
        self._history[robot].clear()
        self._history[robot].append((self.now_ns, *self._pose(robot)))
        if robot in self._odometry:
            self._odometry[robot].last_pose = self._pose(robot)
            self._odometry[robot].last_t_ns = self.now_ns - self.now_ns % self._periods["odometry"]

    def set_velocity(self, robot: str, vx_mps: float, vy_mps: float, wz_radps: float) -> None:
        """Body-frame command (vx forward, vy left, wz counter-clockwise), held until changed."""
        r = self._robot(robot)
        if not (math.isfinite(vx_mps) and math.isfinite(vy_mps) and math.isfinite(wz_radps)):
            raise ValueError(f"set_velocity({robot}): non-finite command {(vx_mps, vy_mps, wz_radps)}")
        r.cmd = (0.0, 0.0, 0.0) if self.finished else (float(vx_mps), float(vy_mps), float(wz_radps))

    def start_action(self, robot: str, name: str, **params: object) -> ActionHandle:
        """Start a mechanism action; the handle is updated by later steps (never blocks)."""
        r = self._robot(robot)
        if name not in ACTION_NAMES:
            raise UnknownActionError(f"unknown action {name!r}; known: {', '.join(ACTION_NAMES)}")
        self._ensure_started()
        handle = ActionHandle(robot, name, dict(params), self.now_ns, self.now_ns)
        self._write(ActionOutcome(t_ns=self.now_ns, robot=robot, action=name, phase="started", params=dict(params)))
        current = self._actions.get(robot)
        if self.finished:
            return self._fail_now(handle, "the match is over")
        if current is not None and not current.done:
            return self._fail_now(handle, f"busy with {current.name}")
        self._actions[robot] = handle
        self._event_t_ns = self.now_ns
        plan = self.mechanisms.plan(r, name, dict(params))
        if isinstance(plan, str):
            return self._fail_now(handle, plan)
        duration_s, apply = plan
        handle.ends_ns = self.now_ns + int(round(duration_s * 1e9))
        handle.apply = apply
        r.busy = True
        return handle

    def _fail_now(self, handle: ActionHandle, reason: str) -> ActionHandle:
        handle.status, handle.reason = "failed", reason
        self._write(ActionOutcome(t_ns=self.now_ns, robot=handle.robot, action=handle.name, phase="failed",
                                  reason=reason, params=handle.params))
        return handle

    def halt_action(self, robot: str) -> None:
        handle = self._actions.get(robot)
        if handle is None or handle.done:
            return
        handle.status, handle.reason = "halted", "halted"
        self._robot(robot).busy = False
        self._write(ActionOutcome(t_ns=self.now_ns, robot=robot, action=handle.name, phase="halted",
                                  reason="halted", params=handle.params))

    # ------------------------------------------------------------ events
    def _write(self, event, robot: str | None = None) -> None:
        self.sink.write(event, robot)

    def _emit_element(self, element_id: str, kind: str, change: str, place: str | None, holder: str | None,
                      x_m: float, y_m: float, robot: str) -> None:
        self._scores_dirty = True
        self._write(ElementChanged(t_ns=self._event_t_ns, element_id=element_id, kind=kind,  # type: ignore[arg-type]
                                   change=change, place=place, holder=holder, x_m=x_m, y_m=y_m, robot=robot))

    def _emit_scores(self, final: bool) -> None:
        self._scores_dirty = False
        for team in ("blue", "green"):
            points = scoring.breakdown(self.world, team, final)
            if points != self._scores[team]:
                self._scores[team] = points
                self._write(ScoreChanged(t_ns=self.now_ns, team=team, total=scoring.total(points),
                                         breakdown=points))  # type: ignore[arg-type]

    def _ensure_started(self) -> None:
        if self._started:
            return
        self._started = True
        for name in self.world.robots:
            self._write(truth_event(0, self._pose(name)), name)
        self._emit_scores(final=False)

    # ------------------------------------------------------------ the step
    def _samples(self, t0: int, t1: int) -> list[tuple[int, int, str]]:
        """(time, order, kind) of the sensor samples in (t0, t1], in time order (kinds in _SAMPLE_KINDS order)."""
        if t1 < self._next_sample_ns:  # most 10 ms steps hold no sample
            return []
        out = []
        for order, kind, p in self._sample_periods:
            for k in range(t0 // p + 1, t1 // p + 1):
                out.append((k * p, order, kind))
        self._next_sample_ns = min((t1 // p + 1) * p for _, _, p in self._sample_periods)
        if len(out) > 1:
            out.sort()
        return out

    @staticmethod
    def _poses_at(t: int, t0: int, t1: int, before: dict, after: dict) -> dict[str, tuple[float, float, float]]:
        """Every robot's pose at t in [t0, t1], interpolated between the step's ends (yaw the short way)."""
        frac = (t - t0) / (t1 - t0)
        sin, cos, atan2 = math.sin, math.cos, math.atan2
        poses = {}
        for name, (x0, y0, a0) in before.items():
            x1, y1, a1 = after[name]
            d = a1 - a0
            a = a0 + frac * atan2(sin(d), cos(d))
            poses[name] = (x0 + frac * (x1 - x0), y0 + frac * (y1 - y0), atan2(sin(a), cos(a)))
        return poses

    def _sample(self, t: int, kind: str, poses: Callable[[int], dict[str, tuple[float, float, float]]]) -> None:
        """Write the sample of one kind at t; ``poses(t)`` gives the robots' poses then."""
        if kind == "truth":
            stamp = Timestamp.from_ns(t)
            for name, pose in poses(t).items():
                self._write(truth_event(t, pose, stamp), name)
        elif kind == "odometry":
            robots = self.world.robots
            at_t = poses(t)
            for name, model in self._odometry.items():
                r = robots[name]
                touching = any(o in robots for o in self._contacts[name])
                self._write(model.read(t, at_t[name], r.cmd if not r.busy else (0.0, 0.0, 0.0),
                                       r.hard_accel, touching))
        elif kind == "lidar":
            others_all = [(n, (r.x_m, r.y_m, r.limits.radius_m)) for n, r in self.world.robots.items()]
            scans = []
            for name in OUR_ROBOTS:
                hist = np.array(self._history[name], dtype=np.float64)
                yaw = hist[:, 3]
                if np.abs(np.diff(yaw)).max(initial=0.0) >= math.pi:  # np.unwrap changes nothing otherwise
                    hist[:, 3] = np.unwrap(yaw)
                others = np.array([v for n, v in others_all if n != name], dtype=np.float64).reshape(-1, 3)
                scans.append((name, (hist[:, 0], hist[:, 1], hist[:, 2], hist[:, 3]), others))
            if self._write_shot is not None:
                self._write_shot(self._lidar.shot(t, scans))
            else:
                shot = self._lidar.shot(t, scans)
                for event, robot in shot.events(shot.develop()):  # the scans, then their frames on /tf
                    self._write(event, robot)
        elif kind == "camera":
            if self._write_camera_shot is not None:
                self._write_camera_shot(camera_shot(t, self.world, self._rng_camera))
            else:
                self._write(camera_event(t, self.world, self._rng_camera))

    def step(self) -> None:
        """Advance the world by one 10 ms step and write what happened."""
        if self.finished:
            raise MatchOverError(f"the match ended at {self.now_ns} ns ({self.end_reason})")
        self._ensure_started()
        for opponent in self._opponents:
            opponent.step(self)
        t0, t1 = self.now_ns, self.now_ns + self.config.dt_ns
        dt_s = self.config.dt_ns / 1e9
        robots = self.world.robots
        before = {n: (r.x_m, r.y_m, r.yaw_rad) for n, r in robots.items()}
        for r in robots.values():
            integrate(r, dt_s)
        contacts = resolve_collisions(self.world)
        after = {n: (r.x_m, r.y_m, r.yaw_rad) for n, r in robots.items()}
        for n, (x, y, yaw) in after.items():
            self._history[n].append((t1, x, y, yaw))
        samples = self._samples(t0, t1)
        memo: dict[int, dict[str, tuple[float, float, float]]] = {}  # truth and odometry share their times

        def poses(t: int) -> dict[str, tuple[float, float, float]]:
            at_t = memo.get(t)
            if at_t is None:
                at_t = memo[t] = self._poses_at(t, t0, t1, before, after)
            return at_t

        for t, _, kind in samples:
            if t < t1:
                self._sample(t, kind, poses)
        self.now_ns = self._event_t_ns = t1
        now_contacts: dict[str, set[str]] = {n: set() for n in robots} if contacts else self._no_contacts
        for robot, other in contacts:
            now_contacts[robot].add(other)
            # A push against the same obstacle clamps every few steps: report it once, not per clamp.
            if t1 - self._contact_seen_ns.get((robot, other), -CONTACT_MEMORY_NS) >= CONTACT_MEMORY_NS:
                r = self.world.robots[robot]
                self._write(CollisionDetected(t_ns=t1, robot=robot, other=other, x_m=r.x_m, y_m=r.y_m))
            self._contact_seen_ns[(robot, other)] = t1
        self._contacts = now_contacts
        for robot, handle in list(self._actions.items()):
            if not handle.done and t1 >= handle.ends_ns and handle.apply is not None:
                ok, reason = handle.apply()
                handle.status, handle.reason = ("succeeded" if ok else "failed"), reason
                self.world.robots[robot].busy = False
                self._scores_dirty = True
                self._write(ActionOutcome(t_ns=t1, robot=robot, action=handle.name,
                                          phase="succeeded" if ok else "failed", reason=reason, params=handle.params))
        if self._scores_dirty:
            self._emit_scores(final=False)
        for t, _, kind in samples:
            if t == t1:
                self._sample(t, kind, poses)
        if self.now_ns >= self.config.duration_ns:
            self.end("time_up")

    def run_until(self, t_ns: int) -> None:
        while not self.finished and self.now_ns < t_ns:
            self.step()

    def end(self, reason: str = "stopped") -> dict[str, int]:
        """End the match now: halt actions, stop robots, final scores, MatchEnded. Returns team -> total."""
        if self.finished:
            return {t: scoring.total(p or {}) for t, p in self._scores.items()}
        self._ensure_started()
        for robot in list(self._actions):
            self.halt_action(robot)
        for r in self.world.robots.values():
            r.cmd = (0.0, 0.0, 0.0)
        self.finished, self.end_reason = True, reason
        self._emit_scores(final=True)
        final = {t: dict(p or {}) for t, p in self._scores.items()}
        totals = {t: scoring.total(p) for t, p in final.items()}
        self._write(MatchEnded(t_ns=self.now_ns, reason=reason, scores=totals, breakdown=final))
        return totals

    @property
    def opponent_team(self) -> str:
        return other_team(self.team)
