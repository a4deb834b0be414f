"""The simulated field: a pymunk world of F180 robots and a 2.5-D ball, and a scenario harness.

``sim`` stands in for the robots, the cameras and the referee in tests and at a desk. It may import
``robostack``; ``robostack`` never imports ``sim``. This package holds the physics (issue 5, part 1); the camera,
game-controller, transceiver and firmware models plug into :class:`SimWorld` through ``truth()``, ``command()``
/ ``halt()`` and ``pop_events()`` / ``set_ball()``.
"""

from robostack.model import Command, KickKind
from robostack.model.command import chip_speed_for_distance
from robostack.model.world import RobotKey
from sim.config import BallConfig, DribblerConfig, KickerConfig, MotorConfig, RobotConfig, WorldConfig
from sim.errors import DuplicateRobotError, SimError, StateError, StepError, UnknownRobotError
from sim.events import BallOut, Collision, Event, Goal, GoalSide, Kick, OutLine, Touch
from sim.truth import BallTruth, RobotTruth, Truth
from sim.world import SimWorld

__all__ = [
    "BallConfig",
    "BallOut",
    "BallTruth",
    "Collision",
    "Command",
    "DribblerConfig",
    "DuplicateRobotError",
    "Event",
    "Goal",
    "GoalSide",
    "Kick",
    "KickKind",
    "KickerConfig",
    "MotorConfig",
    "OutLine",
    "RobotConfig",
    "RobotKey",
    "RobotTruth",
    "SimError",
    "SimWorld",
    "StateError",
    "StepError",
    "Touch",
    "Truth",
    "UnknownRobotError",
    "WorldConfig",
    "chip_speed_for_distance",
]
