"""The model layer: the stack's own terms, which every other part speaks (shared/DESIGN.md §3).

SI units, our team attacking +x, us/them instead of colours. Adapters turn wire types into these types; the
core's EAs, the soccer and the safety layer read only these; the simulator drives its robots with the same
:class:`Command`. It imports nothing of the project but the error root.

- :mod:`~robostack.model.world`: ``WorldState``, ``Robot``, ``Ball``, ``FieldGeometry``, ``Side``, ``TeamColor``,
  angles, the field ↔ robot frame rotation and the vision ↔ our frame flip;
- :mod:`~robostack.model.game`: ``GamePhase``, ``GameState`` and the limits that apply in each phase;
- :mod:`~robostack.model.rules`: the rules' numbers and the divisions;
- :mod:`~robostack.model.command`: ``Command`` and ``KickKind``, what a robot is told for one tick.
"""

from robostack.model.command import Command, KickKind
from robostack.model.game import READY_PHASES, GamePhase, GameState, safety_limits
from robostack.model.rules import Division
from robostack.model.world import (
    Ball,
    BallModels,
    FieldGeometry,
    Robot,
    RobotKey,
    Side,
    TeamColor,
    WorldState,
    field_velocity_to_robot,
    robot_velocity_to_field,
    to_our_angle,
    to_our_point,
    we_attack_positive_x,
    wrap_angle,
)

__all__ = [
    "READY_PHASES",
    "Ball",
    "BallModels",
    "Command",
    "Division",
    "FieldGeometry",
    "GamePhase",
    "GameState",
    "KickKind",
    "Robot",
    "RobotKey",
    "Side",
    "TeamColor",
    "WorldState",
    "field_velocity_to_robot",
    "robot_velocity_to_field",
    "safety_limits",
    "to_our_angle",
    "to_our_point",
    "we_attack_positive_x",
    "wrap_angle",
]
