"""What the policy sees: the tracked world in SI units, in *our* frame, and the angles and frames it uses.

Inside the stack everything is metres, radians and seconds, and our team attacks +x; the adapters
(``robostack.vision``, ``robostack.referee``) convert from SSL millimetres and turn the field when we attack
−x, both with the one flip defined here (:func:`to_our_point`, :func:`to_our_angle`). Team colours exist in
the model only to name a team (a configuration, the sim); the policy sees :class:`Side`. Nothing here knows a
wire format.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum, IntEnum

from robostack.model.records import fast_init


def wrap_angle(angle: float) -> float:
    """The angle in (−π, π]: headings everywhere in the stack (and the sim) use this one convention."""
    wrapped = math.remainder(angle, math.tau)
    return math.pi if wrapped == -math.pi else wrapped


def field_velocity_to_robot(vx: float, vy: float, theta: float) -> tuple[float, float]:
    """A vector of the field frame (a velocity, or a point relative to the robot) as the robot at heading
    ``theta`` sees it: (forward, left). The robot frame is the firmware's: forward towards the dribbler."""
    cos, sin = math.cos(theta), math.sin(theta)
    return (cos * vx + sin * vy, -sin * vx + cos * vy)


def robot_velocity_to_field(forward: float, left: float, theta: float) -> tuple[float, float]:
    """The inverse of :func:`field_velocity_to_robot`."""
    cos, sin = math.cos(theta), math.sin(theta)
    return (cos * forward - sin * left, sin * forward + cos * left)


class TeamColor(IntEnum):
    """Team colours, numbered as on the SSL wire (``TeamColor`` / game-controller ``Team``) so that the adapters
    convert by value; the policy never sees a colour, only :class:`Side`."""

    UNKNOWN = 0
    YELLOW = 1
    BLUE = 2


class Side(Enum):
    """Whose robot: ours or the opponent's. Colours exist only in the adapters."""

    US = "us"
    THEM = "them"


RobotKey = tuple[TeamColor, int]
"""A robot named by its team colour and its id (0..15), as the tracker and the simulated field key robots."""


def we_attack_positive_x(our_color: TeamColor, blue_team_on_positive_half: bool) -> bool:
    """Whether our team attacks +x in the vision frame.

    ``blue_team_on_positive_half`` (the Referee message's field 10) says blue's *goal* is at +x, so blue then
    attacks −x and yellow +x.
    """
    blue_attacks_positive_x = not blue_team_on_positive_half
    return blue_attacks_positive_x if our_color is TeamColor.BLUE else not blue_attacks_positive_x


def to_our_point(x: float, y: float, we_attack_positive_x: bool) -> tuple[float, float]:
    """A point (or a velocity) of the vision frame in our frame, and back: the map is an involution.

    When we attack −x the field turns by 180° about the centre spot, so x and y (and velocities) negate.
    """
    return (x, y) if we_attack_positive_x else (-x, -y)


def to_our_angle(theta: float, we_attack_positive_x: bool) -> float:
    """A heading of the vision frame in our frame (and back), wrapped to (−π, π]; ω keeps its sign (a turn
    by 180° does not mirror)."""
    return wrap_angle(theta if we_attack_positive_x else theta + math.pi)


@dataclass(frozen=True, slots=True)
class BallModels:
    """SSL-Vision's ball models (``SSL_GeometryModels``); the defaults are typical values, used until a
    geometry packet announces the real ones.

    Attributes:
        acc_slide: deceleration while sliding, m/s² (negative).
        acc_roll: deceleration while rolling, m/s² (negative).
        k_switch: fraction of the initial speed at which sliding turns into rolling.
        chip_damping_xy_first_hop, chip_damping_xy_other_hops, chip_damping_z: chip-kick bounce factors.
    """

    acc_slide: float = -3.0
    acc_roll: float = -0.26
    k_switch: float = 0.64
    chip_damping_xy_first_hop: float = 0.75
    chip_damping_xy_other_hops: float = 0.95
    chip_damping_z: float = 0.5


@dataclass(frozen=True, slots=True)
class FieldGeometry:
    """The field, in metres; symmetric about both axes, so it reads the same in our frame and the vision frame.

    Distances are between line centres, as in the rules. ``boundary_width`` is the run-off beyond the touch
    lines, ``boundary_width_goal_line`` beyond the goal lines.
    """

    length: float
    width: float
    goal_width: float
    goal_depth: float
    boundary_width: float
    boundary_width_goal_line: float
    penalty_area_depth: float
    penalty_area_width: float
    center_circle_radius: float = 0.5
    line_thickness: float = 0.01
    goal_center_to_penalty_mark: float = 8.0
    goal_height: float = 0.155
    ball_radius: float = 0.0215
    max_robot_radius: float = 0.09
    ball_models: BallModels = field(default_factory=BallModels)

    @classmethod
    def division_a(cls) -> FieldGeometry:
        """The game controller's default Division A field: 12 × 9 m."""
        return cls(12.0, 9.0, 1.8, 0.18, 0.3, 0.6, 1.8, 3.6, goal_center_to_penalty_mark=8.0)

    @classmethod
    def division_b(cls) -> FieldGeometry:
        """The game controller's default Division B field: 9 × 6 m."""
        return cls(9.0, 6.0, 1.0, 0.18, 0.3, 0.3, 1.0, 2.0, goal_center_to_penalty_mark=6.0)

    @property
    def half_length(self) -> float:
        return self.length / 2.0

    @property
    def half_width(self) -> float:
        return self.width / 2.0

    @property
    def their_goal(self) -> tuple[float, float]:
        """Centre of the goal we attack (on the +x goal line, in our frame)."""
        return (self.half_length, 0.0)

    @property
    def our_goal(self) -> tuple[float, float]:
        """Centre of the goal we defend (on the -x goal line, in our frame)."""
        return (-self.half_length, 0.0)

    def in_field(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Inside the field lines, grown by ``margin`` metres (negative shrinks)."""
        return abs(x) <= self.half_length + margin and abs(y) <= self.half_width + margin

    def in_penalty_area(self, x: float, y: float, ours: bool, margin: float = 0.0) -> bool:
        """Inside our (``ours``) or their penalty (defense) area, grown by ``margin`` metres."""
        inner_x = self.half_length - self.penalty_area_depth - margin
        along = -x if ours else x
        return (
            along >= inner_x
            and along <= self.half_length + margin
            and abs(y) <= (self.penalty_area_width / 2.0 + margin)
        )


@fast_init
@dataclass(frozen=True, slots=True)
class Robot:
    """A tracked robot in our frame: position (m), heading θ (rad, CCW from +x), velocities (m/s, rad/s);
    ``position_sigma`` is the tracker's standard deviation of x or y (m; 0 when nobody said), which the safety
    layer adds to its margins."""

    side: Side
    id: int
    x: float
    y: float
    theta: float
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    confidence: float = 1.0
    position_sigma: float = 0.0

    def distance_to(self, x: float, y: float) -> float:
        return math.hypot(self.x - x, self.y - y)


@fast_init
@dataclass(frozen=True, slots=True)
class Ball:
    """The tracked ball in our frame; z is the height above the carpet (0 while it rolls); ``position_sigma``
    as for :class:`Robot`."""

    x: float
    y: float
    z: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    confidence: float = 1.0
    position_sigma: float = 0.0

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)


@dataclass(frozen=True, slots=True)
class WorldState:
    """One tracked snapshot of the field at time ``t`` (the caller's clock, seconds), in our frame."""

    t: float
    geometry: FieldGeometry
    ours: tuple[Robot, ...] = ()
    theirs: tuple[Robot, ...] = ()
    ball: Ball | None = None

    def robot(self, side: Side, robot_id: int) -> Robot | None:
        for robot in self.ours if side is Side.US else self.theirs:
            if robot.id == robot_id:
                return robot
        return None
