"""The simulated field's physical parameters, one frozen dataclass per part, checked when built.

Defaults are round numbers of the order current F180 robots reach, and the SSL rules' limits (0.18 m diameter,
0.15 m height, 6.5 m/s ball speed); every value is in SI units. A wrong value raises
:class:`~robostack.errors.ConfigError` naming the key, so a TOML loader added later can report it as one line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from robostack.errors import ConfigError

MAX_BALL_SPEED = 6.5
"""The rules' ball speed limit, m/s: kicks are capped here (a faster kick would be a foul the robot cannot make)."""


def _check_positive(owner: object, *names: str, allow_zero: tuple[str, ...] = ()) -> None:
    for name in names:
        value = getattr(owner, name)
        ok = isinstance(value, int | float) and math.isfinite(value)
        ok = ok and (value >= 0 if name in allow_zero else value > 0)
        if not ok:
            expected = "a finite number >= 0" if name in allow_zero else "a finite number > 0"
            raise ConfigError(type(owner).__name__, name, expected, value)


@dataclass(frozen=True, slots=True)
class RobotConfig:
    """The F180 body: a 0.18 m circle cut by the flat dribbler front ``front_distance`` ahead of the centre."""

    radius: float = 0.09
    front_distance: float = 0.075
    height: float = 0.15
    mass: float = 2.5
    friction: float = 0.3

    def __post_init__(self) -> None:
        _check_positive(self, "radius", "front_distance", "height", "mass")
        _check_positive(self, "friction", allow_zero=("friction",))
        if self.front_distance >= self.radius:
            raise ConfigError(
                "RobotConfig", "front_distance", f"less than radius {self.radius}", self.front_distance
            )

    @property
    def dribbler_half_width(self) -> float:
        """Half the chord of the flat front: the dribbler bar spans it."""
        return math.sqrt(self.radius**2 - self.front_distance**2)


@dataclass(frozen=True, slots=True)
class MotorConfig:
    """The drive: limits the motors and the carpet impose, and how late a command takes effect.

    ``max_acceleration`` is the traction limit (wheel slip is modelled as this saturation, see docs/decisions.md);
    it brakes as hard as it accelerates. ``slip`` is the fraction of the commanded speed lost on the carpet and
    ``slip_noise`` the standard deviation of a per-update multiplicative noise on it (seeded by the world).
    """

    max_speed: float = 3.5
    max_acceleration: float = 4.0
    max_angular_speed: float = 10.0
    max_angular_acceleration: float = 60.0
    latency_steps: int = 5
    slip: float = 0.0
    slip_noise: float = 0.0

    def __post_init__(self) -> None:
        _check_positive(
            self, "max_speed", "max_acceleration", "max_angular_speed", "max_angular_acceleration"
        )
        _check_positive(self, "slip", "slip_noise", allow_zero=("slip", "slip_noise"))
        if not isinstance(self.latency_steps, int) or self.latency_steps < 0:
            raise ConfigError("MotorConfig", "latency_steps", "an integer >= 0", self.latency_steps)
        if self.slip >= 1.0:
            raise ConfigError("MotorConfig", "slip", "a fraction in [0, 1)", self.slip)


@dataclass(frozen=True, slots=True)
class KickerConfig:
    """Flat and chip kicker. ``zone_tolerance`` is how far in front of the dribbler bar a ball still gets kicked."""

    max_speed: float = MAX_BALL_SPEED
    chip_angle: float = math.radians(45.0)
    zone_tolerance: float = 0.01
    recharge_time: float = 0.2

    def __post_init__(self) -> None:
        _check_positive(self, "max_speed", "chip_angle", "zone_tolerance", "recharge_time")
        if self.max_speed > MAX_BALL_SPEED:
            raise ConfigError(
                "KickerConfig", "max_speed", f"at most the rule limit {MAX_BALL_SPEED}", self.max_speed
            )
        if self.chip_angle >= math.pi / 2:
            raise ConfigError(
                "KickerConfig", "chip_angle", "an elevation below 90° (radians)", self.chip_angle
            )


@dataclass(frozen=True, slots=True)
class DribblerConfig:
    """When the dribbler captures a ball and how hard it can be shaken before it lets go.

    A ball is captured when it touches the front within ``zone_tolerance`` and moves slower than
    ``capture_speed`` relative to the bar; it is lost when the bar must accelerate it sideways or backwards harder
    than ``release_acceleration`` × the dribbler setting (0..1).
    """

    capture_speed: float = 1.5
    release_acceleration: float = 6.0
    zone_tolerance: float = 0.01

    def __post_init__(self) -> None:
        _check_positive(self, "capture_speed", "release_acceleration", "zone_tolerance")


@dataclass(frozen=True, slots=True)
class BallConfig:
    """The ball's mass, its restitution against walls and robots, and when a bouncing chip settles to rolling.

    pymunk multiplies the restitutions of the two shapes in contact: the ball's is 1, walls carry
    ``wall_restitution`` and robots ``robot_restitution``, so robot against robot is ``robot_restitution²``.
    """

    mass: float = 0.046
    wall_restitution: float = 0.6
    robot_restitution: float = 0.5
    settle_speed: float = 0.1
    gravity: float = 9.81

    def __post_init__(self) -> None:
        _check_positive(self, "mass", "settle_speed", "gravity")
        for name in ("wall_restitution", "robot_restitution"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and 0.0 <= value <= 1.0):
                raise ConfigError("BallConfig", name, "a restitution in [0, 1]", value)


@dataclass(frozen=True, slots=True)
class WorldConfig:
    """Everything physical about the simulated field. ``control_hz`` is how often the drives re-aim the robots
    (commands are in the robot frame, so a turning robot's world velocity must be updated)."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    motor: MotorConfig = field(default_factory=MotorConfig)
    kicker: KickerConfig = field(default_factory=KickerConfig)
    dribbler: DribblerConfig = field(default_factory=DribblerConfig)
    ball: BallConfig = field(default_factory=BallConfig)
    control_hz: int = 100
    wall_thickness: float = 0.02

    def __post_init__(self) -> None:
        if not isinstance(self.control_hz, int) or self.control_hz <= 0:
            raise ConfigError("WorldConfig", "control_hz", "an integer > 0", self.control_hz)
        _check_positive(self, "wall_thickness")
