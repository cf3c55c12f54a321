"""The navigator a robot's actions drive with: goal in, body-frame velocity out, every 10 ms.

Each ``step``: refresh the other robots in the grid; stop with a reason on timeout or an
occupied goal; plan (straight line first, RRT* when blocked) when there is no path, the path
ahead is blocked by a robot, or the robot was pushed off it (at most one re-plan every
``replan_interval_steps``); advance along the minimum-jerk profile (its clock slowed whenever
the speed limit near robots slows us, so the reference never runs away); track with the PID
loops; report "arrived" within the position (and heading) tolerance.

Deterministic: random draws only from the generator passed in, time only from ``t_ns``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Sequence

import numpy as np

from llm_mars.field import Field, load_field
from llm_mars.navigation.control import (
    ControlConfig,
    PathTracker,
    limit_near_robots,
    slew_limit,
    world_to_body,
    wrap_angle,
)
from llm_mars.navigation.grid import GridConfig, OccupancyGrid, OtherRobot, Point
from llm_mars.navigation.rrt_star import RRTStarConfig, plan
from llm_mars.navigation.trajectory import MinJerkProfile, Polyline, TrajectoryConfig, min_jerk_profile

NavStatus = Literal["running", "arrived", "failed"]


class NavigationError(ValueError):
    """Bad input to the navigator (non-finite pose or goal, time going backwards)."""


@dataclass(frozen=True)
class NavCommand:
    vx_mps: float  # forward, robot frame
    vy_mps: float  # left, robot frame
    wz_radps: float  # counter-clockwise
    status: NavStatus
    reason: str | None = None


@dataclass(frozen=True)
class NavigatorConfig:
    grid: GridConfig = GridConfig()
    planner: RRTStarConfig = RRTStarConfig()
    trajectory: TrajectoryConfig = TrajectoryConfig()
    control: ControlConfig = ControlConfig()
    position_tolerance_m: float = 0.02  # "arrived" radius [m]
    # "arrived" also needs the command slowed to this [m/s]: arriving at 0.38 m/s, the base's
    # braking (1.5 m/s^2) carried the robot 3.5 cm on, into support_north beside its access point.
    arrive_speed_mps: float = 0.05
    heading_tolerance_rad: float = 0.05  # "arrived" heading error when a yaw is given [rad] (~3 deg)
    timeout_s: float = 12.0  # fail a goal not reached within this sim time [s]
    replan_interval_steps: int = 10  # at most one plan per this many steps (0.1 s at 10 ms)
    retry_interval_steps: int = 50  # after a failed plan (a full, costly search) wait longer to retry
    lookahead_m: float = 1.0  # length of path ahead checked against robots each step [m]
    max_deviation_m: float = 0.25  # re-plan when this far from the reference point (pushed) [m]
    blocked_patience_s: float = 1.5  # wait this long for a robot to clear the way [s]
    # Wait this long for a robot to leave the goal [s]: a teammate at work there or an opponent
    # pausing on its patrol usually leaves within a few seconds; failing sooner only makes the
    # tree retry the same goal.
    goal_patience_s: float = 5.0
    # How far a goal a robot stands too close to may be moved [m]; the mechanisms reach 0.1 m, and
    # the pose estimate's error and the arrival tolerance take up to 0.04 m of that.
    goal_shift_m: float = 0.05
    # Slow down for a path's corners: the reference turns at a vertex at once, the base cannot (at
    # 0.6 m/s a right-angle turn carried the robot 7 cm past the corner, into the border; at 0.5 m/s
    # a 50 deg turn cut 4 cm into a support's inflation). Turning through theta at speed v with
    # acceleration a strays ~ (v sin(theta/2))^2 / a off the path, so the speed at a vertex is
    # sqrt(corner_deviation * a) / sin(theta/2) (at least corner_min_speed_mps), braked to at corner_decel.
    corner_deviation_m: float = 0.01
    corner_accel_mps2: float = 1.0
    corner_min_speed_mps: float = 0.1
    corner_decel_mps2: float = 0.8
    # Within this of the planner's inflation of a border or support [m], slowing down for a robot may
    # not add motion toward that obstacle: what the cut leaves of the velocity (a slide past the
    # robot) can point into the border or support the robot is passing.
    wall_band_m: float = 0.1


_STOP = (0.0, 0.0, 0.0)


class Navigator:
    def __init__(self, config: NavigatorConfig = NavigatorConfig(), rng: np.random.Generator | None = None,
                 field: Field | None = None) -> None:
        if rng is None:
            raise NavigationError(
                "Navigator needs a seeded generator: np.random.default_rng([seed, stage_id])")
        self.config = config
        self.rng = rng
        self.grid = OccupancyGrid(field if field is not None else load_field(), config.grid)
        self.tracker = PathTracker(config.control)
        self._goal: np.ndarray | None = None
        self._goal_yaw: float | None = None
        self._idle_reason = "no goal set"
        self.plans_made = 0  # plans since the last set_goal (tests and viewers read it)

    # ---- API ------------------------------------------------------------------------------------------
    def set_goal(self, x_m: float, y_m: float, yaw_rad: float | None, t_ns: int) -> None:
        vals = [x_m, y_m] + ([] if yaw_rad is None else [yaw_rad])
        if not all(math.isfinite(v) for v in vals):
            raise NavigationError(f"goal must be finite, got ({x_m}, {y_m}, {yaw_rad})")
        self._goal = np.array([float(x_m), float(y_m)])
        self._goal_yaw = None if yaw_rad is None else float(yaw_rad)
        self._t0_ns = int(t_ns)
        self._last_t_ns = int(t_ns)
        self._hold_yaw: float | None = None
        self._polyline: Polyline | None = None
        self._profile: MinJerkProfile | None = None
        self._traj_t_s = 0.0
        self._scale = 1.0
        self._steps_since_plan = 0
        self._blocked_since_ns: int | None = None
        self._last_v = np.zeros(2)
        self._done: NavCommand | None = None
        self._target: np.ndarray | None = None  # the goal, moved out of the static margin band if needed
        self._force_plan = False  # the target moved: plan anew at the next allowed step
        self.plans_made = 0
        self.tracker.reset()

    def cancel(self) -> None:
        self._goal = None
        self._polyline = None
        self._idle_reason = "cancelled"

    @property
    def path(self) -> list[Point]:
        if self._goal is None or self._polyline is None:
            return []
        return [(float(p[0]), float(p[1])) for p in self._polyline.points]

    def step(self, est_pose: tuple[float, float, float], others: Sequence[OtherRobot],
             t_ns: int) -> NavCommand:
        if self._goal is None:
            return NavCommand(*_STOP, "failed", self._idle_reason)
        if self._done is not None:
            return self._done
        x, y, yaw = (float(v) for v in est_pose)
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise NavigationError(f"est_pose must be finite, got {est_pose!r}")
        if t_ns < self._last_t_ns:
            raise NavigationError(f"t_ns went backwards: {t_ns} < {self._last_t_ns}")
        dt_s = (t_ns - self._last_t_ns) / 1e9
        self._last_t_ns = int(t_ns)
        cfg = self.config
        self.grid.set_robots(others)
        pos, goal = np.array([x, y]), self._goal
        if self._hold_yaw is None:
            self._hold_yaw = yaw  # without a goal yaw, keep the heading we started with
        target_yaw = self._goal_yaw if self._goal_yaw is not None else self._hold_yaw

        if (t_ns - self._t0_ns) / 1e9 > cfg.timeout_s:
            return self._finish("failed", f"timeout after {cfg.timeout_s:.1f} s")
        heading_ok = (self._goal_yaw is None
                      or abs(wrap_angle(self._goal_yaw - yaw)) <= cfg.heading_tolerance_rad)
        aim = self._target if self._target is not None else goal
        slow = float(np.hypot(*self._last_v)) <= cfg.arrive_speed_mps
        if math.hypot(*(aim - pos)) <= cfg.position_tolerance_m and heading_ok and slow and self._reference_at_goal():
            return self._finish("arrived", None)
        occupant = self.grid.goal_blocker(float(goal[0]), float(goal[1]))
        if occupant is not None and not occupant.startswith("robot"):
            return self._finish("failed", f"goal occupied by {occupant}")
        if self._target is None and occupant is None:
            self._target = self._free_target(goal)
        if occupant is not None or self.grid.goal_blocker(*self._aim()) is not None:
            # A robot stands on (or beside) the goal: a point a few centimetres off may still do
            # (the mechanisms reach 0.1 m); keep a shifted target while it stays usable.
            moved = self.grid.nearest_goal_point(float(goal[0]), float(goal[1]), cfg.goal_shift_m)
            if moved is None:
                reason = f"goal occupied by {occupant or self.grid.goal_blocker(*self._aim())}"
                return self._wait(t_ns, reason, cfg.goal_patience_s)  # a robot may drive away
            self._target = np.array(moved)
            self._force_plan = True

        self._steps_since_plan += 1
        interval = cfg.replan_interval_steps if self._polyline is not None else cfg.retry_interval_steps
        if self._needs_plan(pos) and (self.plans_made == 0 or self._steps_since_plan >= interval):
            if not self._replan(pos):
                reason = f"no path to ({goal[0]:.2f}, {goal[1]:.2f})"
                return self._finish("failed", reason) if len(others) == 0 else self._wait(t_ns, reason)
        if self._polyline is None:  # waiting for the next allowed plan
            return self._wait(t_ns, f"no path to ({goal[0]:.2f}, {goal[1]:.2f})")
        self._blocked_since_ns = None
        return self._track(pos, yaw, target_yaw, others, dt_s)

    # ---- steps ----------------------------------------------------------------------------------------
    def _aim(self) -> tuple[float, float]:
        aim = self._target if self._target is not None else self._goal
        assert aim is not None
        return float(aim[0]), float(aim[1])

    def _reference(self) -> tuple[float, np.ndarray]:
        assert self._polyline is not None and self._profile is not None
        s = self._profile.s(self._traj_t_s)
        return s, self._polyline.point_at(s)

    def _free_target(self, goal: np.ndarray) -> np.ndarray:
        """Where to drive for a goal: itself, or, when it lies in the static margin band (some access
        points put the robot's edge on the border), the nearest point with the full margin, a
        centimetre or so away; that keeps the robot from touching the border while "arriving"."""
        gx, gy = float(goal[0]), float(goal[1])
        what = self.grid.occupant(gx, gy)
        if what is None or what.startswith("robot"):
            return goal
        shift = self.config.grid.static_margin_m + self.config.grid.resolution_m
        moved = self.grid.nearest_free_point(gx, gy, shift)
        return goal if moved is None else np.array(moved)

    def _reference_at_goal(self) -> bool:
        """The profile has (nearly) run out, so "arrived" is not reported while still sweeping through."""
        if self._polyline is None or self._profile is None:
            return True
        s, _ = self._reference()
        return self._polyline.length_m - s <= 0.1 * self.config.position_tolerance_m

    def _needs_plan(self, pos: np.ndarray) -> bool:
        """No path yet, pushed off it, or a robot now blocks the stretch ahead."""
        if self._polyline is None or self._force_plan:
            return True
        s, ref = self._reference()
        if math.hypot(*(ref - pos)) > self.config.max_deviation_m:
            return True
        ahead = [(float(pos[0]), float(pos[1]))] + self._polyline.sub_path(s, s + self.config.lookahead_m)
        to_goal = self._polyline.length_m - s <= self.config.lookahead_m  # the goal may lie in a robot's inflation
        return not self.grid.path_free(ahead, escape_first=True, static=False, escape_last=to_goal)

    def _replan(self, pos: np.ndarray) -> bool:
        self._steps_since_plan = 0
        self._force_plan = False
        self.plans_made += 1
        assert self._goal is not None
        aim = self._target if self._target is not None else self._goal
        result = plan(self.grid, (float(pos[0]), float(pos[1])), (float(aim[0]), float(aim[1])),
                      self.rng, self.config.planner)
        if not result.found:
            self._polyline, self._profile = None, None
            return False
        self._polyline = Polyline(result.path)
        # Keep the current speed along the new path so a re-plan does not brake the robot.
        v0 = float(self._last_v @ self._polyline.tangent_at(0.0))
        self._profile = min_jerk_profile(self._polyline.length_m, self.config.trajectory, v0_mps=v0)
        self._traj_t_s, self._scale = 0.0, 1.0
        self.tracker.cross.reset()
        self.tracker.along.reset()
        return True

    def _track(self, pos: np.ndarray, yaw: float, target_yaw: float, others: Sequence[OtherRobot],
               dt_s: float) -> NavCommand:
        assert self._polyline is not None and self._profile is not None
        self._traj_t_s += dt_s * self._scale
        s, ref = self._reference()
        tangent = self._polyline.tangent_at(s)
        v = self.tracker.velocity(pos, ref, self._profile.v(self._traj_t_s) * tangent, tangent, dt_s)
        corner = self._corner_speed_limit(s)
        speed_now = float(np.hypot(*v))
        if speed_now > corner:
            v = v * (corner / speed_now)
        wall = lambda: self._wall(pos, v)  # noqa: E731
        v_lim = limit_near_robots(v, pos, others, self.config.control, wall)
        v_lim = slew_limit(v_lim, self._last_v, self.config.control.max_command_accel_mps2, dt_s)
        # Braking for a robot is not slewed: the slew smooths the path's own changes, but a robot may
        # come nearer faster than the slew lets the command fall (both driving at each other, a re-plan
        # turning toward it), and the limit must hold on what is sent.
        v_lim = limit_near_robots(v_lim, pos, others, self.config.control, wall)
        speed = float(np.hypot(*v))
        # Slow the reference clock as much as the robot was slowed (near a robot, or while the command
        # ramps up): the reference then waits for the robot instead of running ahead of it. At zero
        # (stopped at a robot) it stays frozen until that robot leaves or the blocked path is re-planned.
        self._scale = 1.0 if speed < 1e-6 else float(np.hypot(*v_lim)) / speed
        self._last_v = v_lim
        wz = self.tracker.yaw_rate(yaw, target_yaw, dt_s)
        vx_b, vy_b = world_to_body(float(v_lim[0]), float(v_lim[1]), yaw)
        return NavCommand(vx_b, vy_b, wz, "running", None)

    def _wall(self, pos: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, float] | None:
        """Near a border or a support (within ``wall_band_m`` of the planner's inflation): the direction
        toward it (down the static clearance field) and the speed toward it that ``v`` already has."""
        grid = self.grid
        band = grid.config.static_inflation_m + self.config.wall_band_m
        h = 2.0 * grid.config.resolution_m
        probe = pos + np.array([[0.0, 0.0], [h, 0.0], [-h, 0.0], [0.0, h], [0.0, -h]])
        c = grid.static_clearance(probe)
        if float(c[0]) >= band:
            return None
        down = -np.array([float(c[1] - c[2]), float(c[3] - c[4])])
        n = float(np.hypot(*down))
        if n <= 1e-9:
            return None
        u = down / n
        return u, max(float(v @ u), 0.0)

    def _corner_speed_limit(self, s_m: float) -> float:
        """The speed [m/s] allowed at path position s_m so the coming vertices can be turned."""
        assert self._polyline is not None
        cfg = self.config
        pts, cum = self._polyline.points, self._polyline.cum_s
        v_max = cfg.control.max_speed_mps
        limit = math.inf
        for k in range(1, len(pts) - 1):
            d = float(cum[k]) - s_m
            if d < -0.05:  # well past it: the turn is done
                continue
            if d > v_max * v_max / (2.0 * cfg.corner_decel_mps2):
                break  # farther than the braking distance from full speed: no limit yet
            a, b = pts[k] - pts[k - 1], pts[k + 1] - pts[k]
            na, nb = float(np.hypot(*a)), float(np.hypot(*b))
            if na < 1e-9 or nb < 1e-9:
                continue
            cos_turn = min(max(float(a @ b) / (na * nb), -1.0), 1.0)
            half_sin = math.sqrt((1.0 - cos_turn) / 2.0)  # sin(theta / 2)
            if half_sin < 1e-6:
                continue
            v_corner = math.sqrt(cfg.corner_deviation_m * cfg.corner_accel_mps2) / half_sin
            v_corner = min(v_max, max(cfg.corner_min_speed_mps, v_corner))
            limit = min(limit, math.sqrt(v_corner * v_corner + 2.0 * cfg.corner_decel_mps2 * max(d, 0.0)))
        return limit

    def _wait(self, t_ns: int, reason: str, patience_s: float | None = None) -> NavCommand:
        """Stand still while a robot blocks the goal or every path; fail once patience runs out."""
        if self._blocked_since_ns is None:
            self._blocked_since_ns = int(t_ns)
        self._last_v = np.zeros(2)
        patience = self.config.blocked_patience_s if patience_s is None else patience_s
        if (t_ns - self._blocked_since_ns) / 1e9 > patience:
            return self._finish("failed", reason)
        return NavCommand(*_STOP, "running", reason)

    def _finish(self, status: NavStatus, reason: str | None) -> NavCommand:
        self._done = NavCommand(*_STOP, status, reason)
        self._polyline = None if status == "failed" else self._polyline
        return self._done
