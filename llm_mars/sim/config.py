"""Configuration of a simulated match: frozen dataclasses with unit-suffixed names.

Defaults follow the reference note (``reference/eurobot2023.md``): sensor noise is
no kinder than its "Sensor realism" section. Every random draw of the simulator
comes from ``np.random.default_rng([seed, STAGE_IDS[stage], ...])``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

from ..field import COLORS, Team, load_field

OpponentMode = Literal["none", "static", "patrol", "contest"]
OPPONENT_MODES: tuple[str, ...] = ("none", "static", "patrol", "contest")

# One id per random stage, so adding draws to one stage never shifts another's.
STAGE_IDS: dict[str, int] = {
    "mechanisms": 301,
    "odometry": 302,
    "lidar": 303,
    "camera": 304,
    "opponents": 305,
    "demo": 306,
}


class SimConfigError(ValueError):
    """A simulation config value that cannot be used."""


@dataclass(frozen=True)
class RobotLimits:
    radius_m: float = 0.15
    max_speed_mps: float = 0.8
    max_accel_mps2: float = 1.5
    max_yaw_rate_radps: float = 3.0
    max_yaw_accel_radps2: float = 12.0


@dataclass(frozen=True)
class MechanismConfig:
    """How long each mechanism takes and how often it fails (independent seeded draws)."""

    reach_m: float = 0.1  # a mechanism acts only this close to its place's position
    take_stack_s: float = 1.5
    restack_base_s: float = 2.0
    restack_per_layer_s: float = 0.3
    place_cake_s: float = 1.0
    collect_base_s: float = 0.5
    collect_per_cherry_s: float = 0.3
    drop_cherry_s: float = 0.5
    fill_basket_base_s: float = 0.5
    fill_basket_per_cherry_s: float = 0.2
    steal_cake_s: float = 1.5
    funny_action_s: float = 1.0
    announce_s: float = 0.5
    p_layer_slip: float = 0.03  # take_stack / steal_cake / place_cake: the load slips, nothing moves
    p_restack_jam: float = 0.03  # restack: the sorter jams, layers stay as they were
    p_cherry_miss: float = 0.05  # per cherry: collector, dispenser and basket throws miss
    p_funny_fail: float = 0.0


@dataclass(frozen=True)
class OdometryConfig:
    rate_hz: float = 40.0
    wheel_noise_frac: float = 0.02  # white noise per reading, of each wheel's travel
    wheel_bias_frac: float = 0.012  # per-robot wheel scale error (std), fixed for the match
    heading_drift_radpm: float = math.radians(1.0)  # std of the per-robot heading drift per metre
    slip_prob_hard_accel: float = 0.02  # per reading while accelerating near the limit
    slip_prob_contact: float = 0.05  # per reading while touching another robot
    slip_gain_max: float = 0.3  # a slipping reading over-reports motion by up to this fraction


@dataclass(frozen=True)
class LidarConfig:
    rate_hz: float = 10.0
    beams: int = 360
    range_min_m: float = 0.15
    range_max_m: float = 8.0
    noise_base_m: float = 0.01
    noise_frac: float = 0.01
    dropout_prob: float = 0.03
    scan_time_s: float = 0.1  # one turn: the beams are taken while the robot moves


@dataclass(frozen=True)
class CameraConfig:
    enabled: bool = True
    rate_hz: float = 5.0


@dataclass(frozen=True)
class SimConfig:
    seed: int = 0
    team: Team = "blue"
    opponents: OpponentMode = "patrol"
    match_duration_s: float = 100.0
    dt_ns: int = 10_000_000
    truth_rate_hz: float = 40.0
    limits: RobotLimits = field(default_factory=RobotLimits)
    opponent_limits: RobotLimits = field(default_factory=lambda: RobotLimits(max_speed_mps=0.5))
    mechanisms: MechanismConfig = field(default_factory=MechanismConfig)
    odometry: OdometryConfig = field(default_factory=OdometryConfig)
    lidar: LidarConfig = field(default_factory=LidarConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    # Cakes already on opponent plates at the start, named from our team's viewpoint:
    # {"opponent_plate_1": ("brown", "yellow", "pink")}. Used by stealing tasks.
    opponent_cakes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    # Cakes already standing on our plates at the start ({"plate_2": ("brown",)}): "the cake on plate 2".
    own_cakes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    baskets_present: bool = True

    def __post_init__(self) -> None:
        if self.team not in ("blue", "green"):
            raise SimConfigError(f"SimConfig.team must be 'blue' or 'green', got {self.team!r}")
        if self.opponents not in OPPONENT_MODES:
            raise SimConfigError(f"SimConfig.opponents must be one of {OPPONENT_MODES}, got {self.opponents!r}")
        if self.dt_ns <= 0 or self.match_duration_s <= 0:
            raise SimConfigError("SimConfig.dt_ns and match_duration_s must be positive")
        n_plates = len(load_field().raw["plates"]) // 2
        _check_cakes("opponent_cakes", self.opponent_cakes, "opponent_plate_", n_plates)
        _check_cakes("own_cakes", self.own_cakes, "plate_", n_plates)

    @property
    def duration_ns(self) -> int:
        return int(round(self.match_duration_s * 1e9))

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (for RunStarted.config)."""
        d = asdict(self)
        d["opponent_cakes"] = {k: list(v) for k, v in self.opponent_cakes.items()}
        if self.own_cakes:
            d["own_cakes"] = {k: list(v) for k, v in self.own_cakes.items()}
        else:  # logs of matches without them stay as they were
            del d["own_cakes"]
        return d


def _check_cakes(what: str, cakes: dict[str, tuple[str, ...]], prefix: str, n_plates: int) -> None:
    """Cakes standing at the start: team-relative plates ``<prefix>1..n`` with 1..3 known layers each."""
    for plate, colors in cakes.items():
        if not plate.startswith(prefix) or plate[len(prefix):] not in {str(i) for i in range(1, n_plates + 1)}:
            raise SimConfigError(f"{what}: {plate!r} is not {prefix}1..{n_plates}")
        if not 1 <= len(colors) <= 3 or any(c not in COLORS for c in colors):
            raise SimConfigError(f"{what}[{plate!r}]: 1..3 layers of {COLORS}, got {colors!r}")
