"""The simulated field's physical parameters, one frozen dataclass per part, checked when built.

Defaults are round numbers of the order current F180 robots reach, and the SSL rules' limits (0.18 m diameter,
0.15 m height, 6.5 m/s ball speed); every value is in SI units. Types and ranges are declared with
:func:`robostack.config.setting` and checked by :func:`robostack.config.check` when a config is built, in code
or by :func:`robostack.config.load` from a TOML table; a wrong value is a :class:`~robostack.errors.ConfigError`
naming the key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from robostack.config import check, setting
from robostack.errors import ConfigError

MAX_BALL_SPEED = 6.5
"""The rules' ball speed limit, m/s: kicks are capped here (a faster kick would be a foul the robot cannot make)."""

_RIGHT_ANGLE = math.pi / 2


@dataclass(frozen=True, slots=True)
class RobotConfig:
    """The F180 body: a 0.18 m circle cut by the flat dribbler front ``front_distance`` ahead of the centre."""

    radius: float = setting(0.09, above=0.0)
    front_distance: float = setting(0.075, above=0.0)
    height: float = setting(0.15, above=0.0)
    mass: float = setting(2.5, above=0.0)
    friction: float = setting(0.3, minimum=0.0)

    def __post_init__(self) -> None:
        check(self)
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

    max_speed: float = setting(3.5, above=0.0)
    max_acceleration: float = setting(4.0, above=0.0)
    max_angular_speed: float = setting(10.0, above=0.0)
    max_angular_acceleration: float = setting(60.0, above=0.0)
    latency_steps: int = setting(5, minimum=0)
    slip: float = setting(0.0, minimum=0.0, below=1.0)
    slip_noise: float = setting(0.0, minimum=0.0)

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, slots=True)
class KickerConfig:
    """Flat and chip kicker. ``zone_tolerance`` is how far in front of the dribbler bar a ball still gets kicked."""

    max_speed: float = setting(MAX_BALL_SPEED, above=0.0, maximum=MAX_BALL_SPEED)
    chip_angle: float = setting(math.radians(45.0), above=0.0, below=_RIGHT_ANGLE)
    """rad: the chip's elevation, below 90°."""
    zone_tolerance: float = setting(0.01, above=0.0)
    recharge_time: float = setting(0.2, above=0.0)

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, slots=True)
class DribblerConfig:
    """When the dribbler captures a ball and how hard it can be shaken before it lets go.

    A ball is captured when it touches the front within ``zone_tolerance`` and moves slower than
    ``capture_speed`` relative to the bar; it is lost when the bar must accelerate it sideways or backwards harder
    than ``release_acceleration`` × the dribbler setting (0..1).
    """

    capture_speed: float = setting(1.5, above=0.0)
    release_acceleration: float = setting(6.0, above=0.0)
    zone_tolerance: float = setting(0.01, above=0.0)

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, slots=True)
class BallConfig:
    """The ball's mass, its restitution against walls and robots, and when a bouncing chip settles to rolling.

    pymunk multiplies the restitutions of the two shapes in contact: the ball's is 1, walls carry
    ``wall_restitution`` and robots ``robot_restitution``, so robot against robot is ``robot_restitution²``.
    """

    mass: float = setting(0.046, above=0.0)
    wall_restitution: float = setting(0.6, minimum=0.0, maximum=1.0)
    robot_restitution: float = setting(0.5, minimum=0.0, maximum=1.0)
    settle_speed: float = setting(0.1, above=0.0)
    gravity: float = setting(9.81, above=0.0)

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, slots=True)
class WorldConfig:
    """Everything physical about the simulated field. ``control_hz`` is how often the drives re-aim the robots
    (commands are in the robot frame, so a turning robot's world velocity must be updated)."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    motor: MotorConfig = field(default_factory=MotorConfig)
    kicker: KickerConfig = field(default_factory=KickerConfig)
    dribbler: DribblerConfig = field(default_factory=DribblerConfig)
    ball: BallConfig = field(default_factory=BallConfig)
    control_hz: int = setting(100, above=0)
    wall_thickness: float = setting(0.02, above=0.0)

    def __post_init__(self) -> None:
        check(self)
