"""Making way: a teammate whose tree is done moves off the spot the other one must reach, then comes back.

The robots start on plates (Orange Shogun on plate 3, Black Samurai on plate 5, the home plate) and a
robot whose tree has finished stands wherever it ended. Sent to such a spot, the other robot's
navigator waits for the goal to clear and fails ("goal occupied by robot at ..."): nothing would ever
move the idle one. Real teams settle this over their radio link; here the match runner does it, each
tree tick:

1. robot A drives to a goal (its navigator has one, or its drive there failed less than
   ``retry_within_s`` ago: it pauses, then plans again) and teammate B, whose tree is done, stands within
   ``block_radius_m`` of it;
2. B drives to the free spot nearest to it that is clear of A's goal and of A's straight way there;
3. once A has a goal elsewhere (or none) and is clear of where B stood, B drives back there (its end
   zone, often: leaving it for good would cost the team its end-zone points). If A's tree ends with A
   standing there, B parks on the end zone's other spot when it stood in the end zone (A, idle in the
   zone off its spots, first parks on the spot nearest it, so that the other one fits beside it), else
   B stays where it is: nothing is left to wait for.

The end zone's corner spot is walled in by the borders on two sides: a robot parked anywhere on the
zone's open side leaves no way into it, so it makes way too (the spots beside each other are laid out
for two robots, and a robot parked on one blocks no teammate heading for another one, except that).

Each yield is logged as B's ActionOutcome "make_way" (started, then succeeded, failed or halted) with
the robot it made way for. Decisions use the robots' estimated poses only, and no random draws: the same
match makes the same moves.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..msgs.world import ActionOutcome
from ..navigation.home import HOME_SPOT_SPACING_M, home_spots
from ..record import EventSink
from ..sim.scoring import in_home_zone

if TYPE_CHECKING:
    from .robot_context import SimRobotContext

ACTION = "make_way"
ESTIMATE_SLACK_M = 0.03  # how far a parked teammate's estimated pose may be from the spot it parked on
Point = tuple[float, float]


@dataclass(frozen=True)
class MakeWayConfig:
    # A goal is blocked while another robot's centre is within both radii and the navigator's goal
    # margin (0.15 + 0.15 + 0.045 = 0.345 m, grid.goal_blocker); 5 mm more for estimate noise, not
    # more: the end zone's two parking spots are 0.354 m apart and neither blocks the other.
    block_radius_m: float = 0.35
    spot_radii_m: tuple[float, ...] = (0.5, 0.65, 0.8)  # rings around the goal where a yield spot may be
    spot_angles: int = 24  # candidate spots per ring
    clear_of_way_m: float = 0.5  # a spot this close to A's straight way to its goal is in the way (the
    # planner keeps 0.38 m from robots: a spot nearer leaves A no corridor)
    # Where no spot is that clear (a goal in a corner, another robot parked below it): farther rings, and
    # spots just clear of the planner's corridor.
    tight_spot_radii_m: tuple[float, ...] = (0.5, 0.65, 0.8, 0.95, 1.1)
    tight_clear_of_way_m: float = 0.4
    corner_way_m: float = 0.6  # a robot this near the end zone's corner spot closes the way into it
    # A failed drive's goal is still A's for this long: longer than the pauses a drive takes before it
    # plans again (bt.actions: 1, 2, then 4 s), so that B neither misses it nor comes back in a pause.
    retry_within_s: float = 4.5


Pose = tuple[float, float, float]


@dataclass
class _Yield:
    for_robot: str
    origin: Pose  # where it stood, and goes back to
    phase: str  # "leaving" | "waiting" | "returning" | "parking"
    spot: str | None = None  # parking: the end zone's spot it parks on (None: the corner spot)
    clear_m: float = 0.0  # the teammate's goal this far from the origin leaves it free to come back to
    other_spot: bool = False  # returning to the end zone's other spot, its own being taken


def _dist(a: Point, b: Point) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def _dist_to_segment(p: Point, a: Point, b: Point) -> float:
    ax, ay = b[0] - a[0], b[1] - a[1]
    n2 = ax * ax + ay * ay
    t = 0.0 if n2 == 0.0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / n2))
    return math.hypot(p[0] - (a[0] + t * ax), p[1] - (a[1] + t * ay))


def _home_spot_at(ctx: SimRobotContext, p: Point) -> Point | None:
    """The end zone's parking spot at ``p`` (within an estimate's slack), or None."""
    return next(((x, y) for _, x, y in home_spots(ctx.field, ctx.team) if _dist((x, y), p) <= ESTIMATE_SLACK_M), None)


class MakeWay:
    """The match runner's yield protocol between our two robots (see module doc)."""

    def __init__(self, contexts: dict[str, SimRobotContext], sink: EventSink,
                 config: MakeWayConfig = MakeWayConfig()) -> None:
        self.contexts = contexts
        self.sink = sink
        self.config = config
        self._yields: dict[str, _Yield] = {}

    @property
    def active(self) -> bool:
        """Some robot is away from where it stood (the match is not settled while it is)."""
        return bool(self._yields)

    def moving(self) -> frozenset[str]:
        """The robots away from where they stood, making way."""
        return frozenset(self._yields)

    def cancel(self, robot: str, t_ns: int) -> None:
        """The robot got a new tree: its yield ends where it is."""
        y = self._yields.pop(robot, None)
        if y is not None:
            self._event(robot, t_ns, "halted", "a new tree", y)

    def update(self, t_ns: int, tree_done: dict[str, bool]) -> None:
        """One decision round (each tree tick)."""
        for robot, ctx in self.contexts.items():
            y = self._yields.get(robot)
            if y is None:
                if tree_done.get(robot, False):
                    self._maybe_start(robot, ctx, t_ns)
            else:
                self._advance(robot, ctx, y, t_ns, tree_done.get(y.for_robot, False))

    # ---- inside --------------------------------------------------------------------------------------
    def _blocked_teammate(self, robot: str, at: Point) -> tuple[str, Point, float] | None:
        """A teammate driving to a goal that ``at`` blocks, and that goal. A robot parked on one of the end
        zone's spots blocks no teammate heading for another one: the spots are laid out for two robots,
        and their spacing is within the estimates' noise of the blocking radius."""
        for other, octx in self.contexts.items():
            if other == robot:
                continue
            goal = self._goal_of(octx)
            if goal is None:
                continue
            if _dist(at, goal) < self.config.block_radius_m:
                if self._parked_beside(self.contexts[robot], at, goal):
                    continue
                return other, goal, self.config.block_radius_m
            if self._walls_in(self.contexts[robot], at, goal) or self._closes_the_way(octx, at, goal):
                return other, goal, self.config.corner_way_m
        return None

    def _goal_of(self, ctx: SimRobotContext) -> Point | None:
        """Where the robot drives, or is about to try again to."""
        return ctx.active_goal or ctx.failed_goal(int(self.config.retry_within_s * 1e9))

    def _walls_in(self, ctx: SimRobotContext, at: Point, goal: Point) -> bool:
        """The goal is the end zone's corner spot and this robot stands in the zone's open side: the borders
        close the corner's other sides, so the robot's inflated body leaves no way in."""
        corner = home_spots(ctx.field, ctx.team)[0]
        return _dist((corner[1], corner[2]), goal) <= 0.01 and _dist(at, goal) < self.config.corner_way_m

    def _closes_the_way(self, octx: SimRobotContext, at: Point, goal: Point) -> bool:
        """The teammate's planner finds no way to its goal and this robot stands near it: off the goal's
        own spot, but where its inflated body closes the way in (an end zone's open side, by a wall)."""
        return "no path" in (octx.nav_state[1] or "") and _dist(at, goal) < self.config.corner_way_m

    def _parked_beside(self, ctx: SimRobotContext, at: Point, goal: Point) -> bool:
        spots = [(x, y) for _, x, y in home_spots(ctx.field, ctx.team)]
        near = [i for i, p in enumerate(spots) if _dist(p, at) <= 0.05]
        aimed = [i for i, p in enumerate(spots) if _dist(p, goal) <= 0.01]
        # Not the corner spot (the first): a robot parked beside it walls it in (``_walls_in``).
        return bool(near) and bool(aimed) and near[0] != aimed[0] and aimed[0] != 0

    def _maybe_start(self, robot: str, ctx: SimRobotContext, t_ns: int, origin: Pose | None = None) -> None:
        """Leave for a yield spot if this robot blocks a teammate's goal (``origin``: a yield already under
        way, from a spot the teammate now needs too)."""
        x, y, yaw = ctx.pose()
        blocked = self._blocked_teammate(robot, (x, y))
        if blocked is None:
            return
        other, goal, clear_m = blocked
        corner = self._corner_for(ctx, (x, y), goal) if origin is None else None
        if corner is not None:
            # It stands in the end zone the teammate heads for the corner of: it takes the corner itself,
            # the teammate's ReturnHome plans again and parks on the open side (both fit there, in that order).
            self._yields[robot] = _Yield(other, (corner[0], corner[1], yaw), "parking")
            ctx.stop()
            # Its parking spot is left to the teammate: a claim kept on it would leave that one no spot.
            for name, _, _ in home_spots(ctx.field, ctx.team):
                if ctx.claimed_by(name) == robot:
                    ctx.release(name)
            ctx.navigate_to(corner[0], corner[1], None)
            self._event(robot, t_ns, "started", f"parking in the corner spot for {other}", self._yields[robot], corner)
            back = self._yields.get(other)
            if back is not None and back.phase == "returning":
                # The teammate was coming back to the corner from its own yield: like a ReturnHome planned
                # again, it parks on the open side instead.
                spot = self._home_spot(self.contexts[other], back.origin[:2], corner)
                if spot is not None:
                    back.origin, back.other_spot = (spot[0], spot[1], back.origin[2]), True
                    self.contexts[other].navigate_to(spot[0], spot[1], back.origin[2])
            return
        spot = self._spot(robot, ctx, other, goal, clear_m)
        if spot is None:
            return  # nowhere to go: the teammate's navigator reports the blocked goal
        fresh = origin is None
        if origin is None:
            # Parked on one of the end zone's spots (its estimate a few cm off): it comes back to the spot
            # itself, which the end zone's rules above know.
            parked = _home_spot_at(ctx, (x, y))
            origin = (parked[0], parked[1], yaw) if parked else (x, y, yaw)
        state = _Yield(other, origin, "leaving", clear_m=clear_m)
        self._yields[robot] = state
        ctx.stop()
        ctx.navigate_to(spot[0], spot[1], None)
        if fresh:
            self._event(robot, t_ns, "started", f"clearing the way for {other}", state, spot)

    def _corner_for(self, ctx: SimRobotContext, at: Point, goal: Point) -> Point | None:
        """The end zone's corner spot, when the teammate's goal is it and this robot stands in the zone."""
        _, cx, cy = home_spots(ctx.field, ctx.team)[0]
        # In the end zone as the referee counts it: a robot parked on the open-side spot a few cm off (the
        # navigator's tolerance and its estimate) may stand past the plate's own edge.
        in_zone = in_home_zone(ctx.field, ctx.team, at[0], at[1])
        if in_zone and _dist((cx, cy), goal) <= 0.01 and _dist(at, (cx, cy)) > 0.02:
            return cx, cy
        return None

    def _spot(self, robot: str, ctx: SimRobotContext, other: str, goal: Point, clear_m: float) -> Point | None:
        cfg = self.config
        here = ctx.pose()[:2]
        way_from = self.contexts[other].pose()[:2]
        grid = ctx.navigator.grid
        grid.set_robots(ctx.others())
        passes = [(cfg.spot_radii_m, cfg.clear_of_way_m)]
        if _home_spot_at(ctx, goal) is None:
            # (a teammate heading for a parking spot parks beside, by the end zone's rules above)
            passes.append((cfg.tight_spot_radii_m, cfg.tight_clear_of_way_m))
        for radii, clear_of_way in passes:
            for r in radii:
                if r < clear_m:  # a spot that near would close the way again
                    continue
                best: tuple[float, Point] | None = None
                for k in range(cfg.spot_angles):
                    a = 2.0 * math.pi * k / cfg.spot_angles
                    p = (goal[0] + r * math.cos(a), goal[1] + r * math.sin(a))
                    if _dist_to_segment(p, way_from, goal) < clear_of_way or grid.occupant(*p) is not None:
                        continue
                    d = _dist(p, here)
                    if best is None or d < best[0] - 1e-9:
                        best = (d, p)
                if best is not None:
                    return best[1]
        return None

    def _advance(self, robot: str, ctx: SimRobotContext, y: _Yield, t_ns: int, other_done: bool) -> None:
        status, reason = ctx.nav_state
        if y.phase == "parking":
            if status in ("arrived", "failed"):
                self._yields.pop(robot)
                ctx.stop()
                if status == "arrived":  # parked on it (the teammate may hold it yet)
                    ctx.claim(y.spot or home_spots(ctx.field, ctx.team)[0][0])
                self._event(robot, t_ns, "succeeded" if status == "arrived" else "failed",
                            (f"parked on {y.spot}" if y.spot else "parked in the corner spot")
                            if status == "arrived" else reason, y)
            return
        if y.phase == "returning" and status == "failed" and not y.other_spot:
            # Its spot in the end zone is taken (the teammate parked on it): the other one fits beside.
            spot = self._home_spot(ctx, y.origin[:2], self.contexts[y.for_robot].pose()[:2])
            if spot is not None and _dist(spot, y.origin[:2]) > ESTIMATE_SLACK_M:
                y.origin, y.other_spot = (spot[0], spot[1], y.origin[2]), True
                ctx.navigate_to(spot[0], spot[1], y.origin[2])
                return
        if y.phase in ("leaving", "returning") and status == "failed":
            self._yields.pop(robot)
            ctx.stop()
            self._event(robot, t_ns, "failed", reason, y)
            return
        if y.phase == "leaving" and status == "arrived":
            y.phase = "waiting"
            ctx.stop()
        if y.phase == "waiting":
            here = ctx.pose()[:2]
            if self._blocked_teammate(robot, here) is not None:  # the teammate now heads for this spot
                self._maybe_start(robot, ctx, t_ns, origin=y.origin)
                return
            other = self.contexts[y.for_robot]
            origin = y.origin[:2]
            goal = self._goal_of(other)
            goal_clear = goal is None or _dist(goal, origin) >= y.clear_m
            if goal_clear and _dist(other.pose()[:2], origin) >= self.config.block_radius_m - ESTIMATE_SLACK_M:
                y.phase = "returning"
                ctx.navigate_to(y.origin[0], y.origin[1], y.origin[2])
            elif goal_clear and other_done:
                spot = self._home_spot(ctx, origin, other.pose()[:2])
                if spot is not None:  # it stood in its end zone: park on the spot the teammate left free
                    y.origin, y.phase = (spot[0], spot[1], y.origin[2]), "returning"
                    ctx.navigate_to(spot[0], spot[1], y.origin[2])
                    return
                if self._park_teammate(y.for_robot, robot, origin, t_ns):
                    return  # the teammate makes room in the end zone first
                self._yields.pop(robot)
                self._event(robot, t_ns, "succeeded", f"{y.for_robot} ended its tree on that spot", y)
        elif y.phase == "returning" and status == "arrived":
            self._yields.pop(robot)
            ctx.stop()
            self._event(robot, t_ns, "succeeded", "back where it stood", y)

    def _park_teammate(self, idle: str, waiting: str, origin: Point, t_ns: int) -> bool:
        """The teammate ``idle`` ended its tree in the end zone off its spots (at the basket, say), where
        ``waiting`` stood and no spot fits beside it: it parks on the spot nearest it, whose partner is
        left for ``waiting``. False when it is not in that case."""
        ctx = self.contexts[idle]
        if idle in self._yields or ctx.active_goal is not None:
            return False
        x, y, yaw = ctx.pose()
        if not (in_home_zone(ctx.field, ctx.team, *origin) and in_home_zone(ctx.field, ctx.team, x, y)):
            return False
        spots = home_spots(ctx.field, ctx.team)
        paired = [(name, sx, sy) for name, sx, sy in spots
                  if any(_dist((sx, sy), (ox, oy)) >= HOME_SPOT_SPACING_M for _, ox, oy in spots)]
        name, sx, sy = min(paired, key=lambda s: _dist((s[1], s[2]), (x, y)))
        if _dist((sx, sy), (x, y)) <= ESTIMATE_SLACK_M:
            return False  # on a spot already: nothing to gain
        for spot, _, _ in spots:
            if ctx.claimed_by(spot) == idle:
                ctx.release(spot)
        self._yields[idle] = _Yield(waiting, (sx, sy, yaw), "parking", spot=name)
        ctx.navigate_to(sx, sy, None)
        self._event(idle, t_ns, "started", f"parking on {name} for {waiting}", self._yields[idle], (sx, sy))
        return True

    def _home_spot(self, ctx: SimRobotContext, origin: Point, teammate: Point) -> Point | None:
        """When ``origin`` is in the robot's home zone: the zone's parking spot that fits beside the teammate
        standing there (the end zone counts only with both robots in), else None."""
        hx, hy = ctx.field.position("home", ctx.team)
        half = float(ctx.field.raw["plate_size_m"]) / 2
        if abs(origin[0] - hx) > half or abs(origin[1] - hy) > half:
            return None
        # The teammate parked on a spot by its estimate, a few cm off: the spot farthest from it that fits.
        free = [(x, y) for _, x, y in home_spots(ctx.field, ctx.team)
                if _dist((x, y), teammate) >= HOME_SPOT_SPACING_M - ESTIMATE_SLACK_M]
        return max(free, key=lambda p: _dist(p, teammate)) if free else None

    def _event(self, robot: str, t_ns: int, phase: str, reason: str | None, y: _Yield,
               spot: Point | None = None) -> None:
        params: dict[str, object] = {"for": y.for_robot}
        if spot is not None:
            params.update(x_m=round(spot[0], 3), y_m=round(spot[1], 3))
        self.sink.write(ActionOutcome(t_ns=t_ns, robot=robot, action=ACTION, phase=phase,  # type: ignore[arg-type]
                                      reason=reason, params=params), robot)
