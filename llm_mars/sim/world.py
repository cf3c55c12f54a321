"""The world's truth: robots, game elements, and the rigid-body step.

Plain Python floats for four robots are faster than numpy here. Cakes, stacks
and cherries are not obstacles (robots drive over a stack to grip it); borders,
the four cherry supports and the other robots are. A robot that would overlap an
obstacle is clamped out of it and stopped; the caller turns new contacts into
CollisionDetected events.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..field import COLORS, Field, Team, other_team
from ..names import OPPONENTS, OUR_ROBOTS
from .config import RobotLimits, SimConfig

LAYER_RADIUS_M = 0.06


def layer_color(layer_id: str) -> str:
    """``layer_brown_1_0`` -> ``brown``."""
    return layer_id.split("_")[1]


@dataclass
class GripperLoad:
    """What one gripper holds: a stack of layers (bottom->top), maybe with a cherry on top."""

    layers: list[str] = field(default_factory=list)
    cherry: str | None = None


@dataclass
class Cake:
    """A cake standing on the field (usually on a plate)."""

    cake_id: str
    layers: list[str]  # bottom -> top
    cherry: str | None
    x_m: float
    y_m: float
    plate: str | None  # absolute plate name, when put down on one

    @property
    def colors(self) -> list[str]:
        return [layer_color(layer) for layer in self.layers]


@dataclass
class RobotState:
    name: str
    team: Team
    limits: RobotLimits
    x_m: float
    y_m: float
    yaw_rad: float
    vx_mps: float = 0.0  # world frame
    vy_mps: float = 0.0
    wz_radps: float = 0.0
    cmd: tuple[float, float, float] = (0.0, 0.0, 0.0)  # body frame (vx forward, vy left, wz)
    grippers: list[GripperLoad] = field(default_factory=list)
    cherries: list[str] = field(default_factory=list)
    contacts: set[str] = field(default_factory=set)
    hard_accel: bool = False  # the last step hit the acceleration limit (odometry slip risk)
    busy: bool = False  # a mechanism is acting: the robot holds still

    def held_layer_count(self) -> int:
        return sum(len(g.layers) for g in self.grippers)


@dataclass
class World:
    field: Field
    team: Team  # our team
    robots: dict[str, RobotState]
    stacks: dict[str, list[str]]  # stack name -> layer ids bottom -> top
    supports: dict[str, list[str]]  # support name -> cherry ids
    cakes: list[Cake]
    baskets: dict[str, list[str]]  # team -> cherry ids in its basket
    counters: dict[str, int]  # team -> what its basket counter shows
    dropped: list[tuple[str, float, float]]  # elements lost on the field
    funny: dict[str, bool]
    announced: dict[str, int | None]
    baskets_present: bool = True
    next_cake: int = 0
    # (name, centre x, centre y, half width, half length) of each support: collisions check them every step
    support_boxes: tuple[tuple[str, float, float, float, float], ...] = field(init=False, repr=False)
    size_m: tuple[float, float] = field(init=False, repr=False)  # (width, length) of the table

    def __post_init__(self) -> None:
        self.size_m = (self.field.width_m, self.field.length_m)
        self.support_boxes = tuple(
            (name, spec["xy"][0], spec["xy"][1], spec["size_m"][0] / 2.0, spec["size_m"][1] / 2.0)
            for name, spec in self.field.supports.items())

    def new_cake_id(self) -> str:
        self.next_cake += 1
        return f"cake_{self.next_cake}"

    def team_robots(self, team: str) -> list[RobotState]:
        return [r for r in self.robots.values() if r.team == team]


def _start_plates(config: SimConfig, field_: Field, names: tuple[str, ...]) -> dict[str, str]:
    """Each robot's start plate (field.json's). An opponent whose start plate holds a cake of the setup (one
    it built there, the setup says) stands on the nearest plate of its team that holds none, as it would
    have driven off the cake it put down; a robot and a cake never share a place."""
    them = other_team(config.team)
    caked = {field_.absolute_name(rel, config.team) for rel in config.opponent_cakes}
    starts: dict[str, str] = {}
    for name in names:
        robot_team: Team = config.team if name in OUR_ROBOTS else them
        starts[name] = field_.plate_name(robot_team, field_.start_plate(name))
    taken = set(starts.values()) | caked
    for name in names:
        if name in OUR_ROBOTS or starts[name] not in caked:
            continue
        sx, sy = field_.plates[starts[name]]
        theirs = (field_.plate_name(them, k) for k in range(1, len(field_.plates) // 2 + 1))
        free = [p for p in theirs if p not in taken]
        if free:
            starts[name] = min(free, key=lambda p: (math.hypot(field_.plates[p][0] - sx, field_.plates[p][1] - sy), p))
            taken.add(starts[name])
    return starts


def build_world(config: SimConfig, field_: Field, spawn_opponents: bool) -> World:
    """The table at the start: elements in place, robots on their start plates."""
    team = config.team
    them = other_team(team)
    robots: dict[str, RobotState] = {}
    names = OUR_ROBOTS + (OPPONENTS if spawn_opponents else ())
    starts = _start_plates(config, field_, names)
    for name in names:
        spec = field_.raw["robots"][name]
        robot_team: Team = team if name in OUR_ROBOTS else them
        x, y = field_.plates[starts[name]]
        yaw = float(spec["start_yaw_rad"])
        # field.json writes start yaws for the default sides (ours blue, theirs green); mirror about x = 1
        if robot_team != ("blue" if name in OUR_ROBOTS else "green"):
            yaw = math.atan2(math.sin(yaw), -math.cos(yaw))
        limits = config.limits if name in OUR_ROBOTS else config.opponent_limits
        n = int(field_.robot["grippers"])
        robots[name] = RobotState(name, robot_team, limits, x, y, yaw, grippers=[GripperLoad() for _ in range(n)])
    stacks = {
        s: [f"layer_{spec['color']}_{s.rsplit('_', 1)[1]}_{k}" for k in range(int(field_.raw["layer"]["per_stack"]))]
        for s, spec in field_.stacks.items()
    }
    supports = {
        s: [f"cherry_{s.split('_', 1)[1]}_{k}" for k in range(int(field_.raw["cherry"]["per_support"]))]
        for s in field_.supports
    }
    world = World(field_, team, robots, stacks, supports, [], {"blue": [], "green": []},
                  {"blue": 0, "green": 0}, [], {"blue": False, "green": False},
                  {"blue": None, "green": None}, config.baskets_present)
    # Cakes standing at the start. The grader (eval.conventions.setup_layer_ids) knows these ids: they
    # say the layers stood there. Opponent plates keep the ids without the team (logs stay as they were).
    standing = [(rel, colors, "") for rel, colors in sorted(config.opponent_cakes.items())]
    standing += [(rel, colors, f"{team}_") for rel, colors in sorted(config.own_cakes.items())]
    for rel_plate, colors, tag in standing:
        plate = field_.absolute_name(rel_plate, team)
        px, py = field_.plates[plate]
        layers = [f"layer_{c}_pre_{tag}{plate.rsplit('_', 1)[1]}_{k}" for k, c in enumerate(colors)]
        assert all(c in COLORS for c in colors)
        world.cakes.append(Cake(world.new_cake_id(), layers, None, px, py, plate))
    return world


# ---------------------------------------------------------------- dynamics

def _approach(current: float, target: float, max_delta: float) -> float:
    d = target - current
    return target if abs(d) <= max_delta else current + math.copysign(max_delta, d)


def integrate(robot: RobotState, dt_s: float) -> None:
    """Apply the body-frame command under speed and acceleration limits (world-frame velocity)."""
    bvx, bvy, bwz = (0.0, 0.0, 0.0) if robot.busy else robot.cmd
    yaw = robot.yaw_rad
    if bvx == bvy == bwz == 0.0 and robot.vx_mps == robot.vy_mps == robot.wz_radps == 0.0:
        # At rest and told to stay: only the yaw's normalisation below would run (most steps of a match).
        robot.hard_accel = False
        robot.yaw_rad = math.atan2(math.sin(yaw), math.cos(yaw))
        return
    lim = robot.limits
    c, s = math.cos(yaw), math.sin(yaw)
    tvx, tvy = c * bvx - s * bvy, s * bvx + c * bvy
    speed = math.hypot(tvx, tvy)
    if speed > lim.max_speed_mps:
        tvx, tvy = tvx * lim.max_speed_mps / speed, tvy * lim.max_speed_mps / speed
    dvx, dvy = tvx - robot.vx_mps, tvy - robot.vy_mps
    dv = math.hypot(dvx, dvy)
    max_dv = lim.max_accel_mps2 * dt_s
    robot.hard_accel = dv > 0.9 * max_dv
    if dv > max_dv:
        dvx, dvy = dvx * max_dv / dv, dvy * max_dv / dv
    robot.vx_mps += dvx
    robot.vy_mps += dvy
    twz = max(-lim.max_yaw_rate_radps, min(lim.max_yaw_rate_radps, bwz))
    robot.wz_radps = _approach(robot.wz_radps, twz, lim.max_yaw_accel_radps2 * dt_s)
    robot.x_m += robot.vx_mps * dt_s
    robot.y_m += robot.vy_mps * dt_s
    yaw += robot.wz_radps * dt_s
    robot.yaw_rad = math.atan2(math.sin(yaw), math.cos(yaw))


def _stop(robot: RobotState) -> None:
    robot.vx_mps = robot.vy_mps = 0.0


def resolve_collisions(world: World) -> list[tuple[str, str]]:
    """Clamp robots out of borders, supports and each other; return the (robot, other) contacts now."""
    contacts: list[tuple[str, str]] = []
    w, length = world.size_m
    robots = list(world.robots.values())
    supports = world.support_boxes
    for _ in range(2):  # a second pass settles robot pushes that moved a robot into a wall
        pushed = False
        for a_i, a in enumerate(robots):
            for b in robots[a_i + 1:]:
                dx, dy = b.x_m - a.x_m, b.y_m - a.y_m
                min_d = a.limits.radius_m + b.limits.radius_m
                if abs(dx) >= min_d or abs(dy) >= min_d:
                    continue
                dist = math.hypot(dx, dy)
                if dist < min_d:
                    nx, ny = (dx / dist, dy / dist) if dist > 1e-9 else (1.0, 0.0)
                    push = (min_d - dist) / 2.0 + 1e-6
                    a.x_m -= nx * push
                    a.y_m -= ny * push
                    b.x_m += nx * push
                    b.y_m += ny * push
                    _stop(a)
                    _stop(b)
                    pushed = True
                    contacts += [(a.name, b.name), (b.name, a.name)]
        for r in robots:
            rad = r.limits.radius_m
            for name, cx, cy, hx, hy in supports:
                if abs(r.x_m - cx) >= hx + rad or abs(r.y_m - cy) >= hy + rad:  # far from it (nearly always)
                    continue
                qx = min(max(r.x_m, cx - hx), cx + hx)
                qy = min(max(r.y_m, cy - hy), cy + hy)
                dx, dy = r.x_m - qx, r.y_m - qy
                dist = math.hypot(dx, dy)
                if dist < rad:
                    if dist < 1e-9:  # centre inside the support: push out along x (the thin side)
                        dx, dy, dist = (1.0 if r.x_m >= cx else -1.0), 0.0, 1.0
                        qx = cx + hx * dx
                        qy = r.y_m
                    r.x_m = qx + dx / dist * (rad + 1e-6)
                    r.y_m = qy + dy / dist * (rad + 1e-6)
                    _stop(r)
                    contacts.append((r.name, name))
            x, y = r.x_m, r.y_m
            if x < rad or y < rad or x > w - rad or y > length - rad:
                r.x_m, r.y_m = min(max(x, rad), w - rad), min(max(y, rad), length - rad)
                _stop(r)
                contacts.append((r.name, "border"))
        if not pushed:
            break
    return list(dict.fromkeys(contacts)) if contacts else contacts
