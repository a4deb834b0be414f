"""``SSL_GeometryData`` ⇄ ``FieldGeometry``: field parameters in millimetres on the wire, metres here.

Only the field parameters cross the seam; the ``field_lines``/``field_arcs`` of a packet are drawings derived
from them (ssl-vision generates them), so the decoder reads the parameters and the encoder regenerates the
standard lines. Optional parameters that an old simulator leaves out take the rules' value for the division the
field size suggests (≥ 10 m long: Division A) — except the defense area, which grSim never sends as parameters:
without ``penalty_area_depth``/``width`` it is read from the penalty-stretch lines, in either convention.

The two official programs disagree on which side of a defense area the four ``*Field*PenaltyStretch`` lines
name (``FieldLines``): grSim (``src/sslworld.cpp``) calls the +y side of the left (−x) defense area
``LeftFieldLeftPenaltyStretch`` (left as its keeper sees it, facing the field), ssl-vision
(``src/shared/util/field.cpp``) calls the −y side so. Both draw ``LeftPenaltyStretch``/``RightPenaltyStretch``
(the front lines) alike. The decoder reads lengths and |y|, which both conventions share.
"""

from __future__ import annotations

import math
from enum import StrEnum

from robostack.model.world import BallModels, FieldGeometry
from robostack.proto import ssl_vision_geometry_pb2 as geometry_pb2
from robostack.proto.units import ABSURD_M, MM
from robostack.vision.errors import VisionDecodeError

_DIVISION_A_MIN_LENGTH_M = 10.0
Shape = geometry_pb2.SSL_FieldShapeType


class FieldLines(StrEnum):
    """Whose names the encoder gives the defense areas' side lines (see the module docstring)."""

    GRSIM = "grsim"
    SSL_VISION = "ssl-vision"


_SIDE_STRETCHES = (
    "LeftFieldLeftPenaltyStretch",
    "LeftFieldRightPenaltyStretch",
    "RightFieldLeftPenaltyStretch",
    "RightFieldRightPenaltyStretch",
)


def geometry_from_proto(message: geometry_pb2.SSL_GeometryData) -> FieldGeometry:
    """Convert and check a parsed ``SSL_GeometryData``; raises ``VisionDecodeError``."""
    size = message.field
    length = _length(size.field_length, "field_length", positive=True)
    width = _length(size.field_width, "field_width", positive=True)
    division_a = (
        FieldGeometry.division_a() if length >= _DIVISION_A_MIN_LENGTH_M else FieldGeometry.division_b()
    )
    boundary = _length(size.boundary_width, "boundary_width")

    def optional(name: str, default: float) -> float:
        return _length(getattr(size, name), name) if size.HasField(name) else default

    depth, width_of_area = _penalty_area_from_lines(size) or (
        division_a.penalty_area_depth,
        division_a.penalty_area_width,
    )

    return FieldGeometry(
        length=length,
        width=width,
        goal_width=_length(size.goal_width, "goal_width", positive=True),
        goal_depth=_length(size.goal_depth, "goal_depth"),
        boundary_width=boundary,
        boundary_width_goal_line=optional("boundary_width_goal_line", boundary),
        penalty_area_depth=optional("penalty_area_depth", depth),
        penalty_area_width=optional("penalty_area_width", width_of_area),
        center_circle_radius=optional("center_circle_radius", division_a.center_circle_radius),
        line_thickness=optional("line_thickness", division_a.line_thickness),
        goal_center_to_penalty_mark=optional(
            "goal_center_to_penalty_mark", division_a.goal_center_to_penalty_mark
        ),
        goal_height=optional("goal_height", division_a.goal_height),
        ball_radius=optional("ball_radius", division_a.ball_radius),
        max_robot_radius=optional("max_robot_radius", division_a.max_robot_radius),
        ball_models=_ball_models(message) if message.HasField("models") else BallModels(),
    )


def _penalty_area_from_lines(size: geometry_pb2.SSL_GeometryFieldSize) -> tuple[float, float] | None:
    """The defense area's (depth, width) in metres from a side stretch (its length, twice its |y|) or a front
    stretch; ``None`` when the packet draws neither. Raises ``VisionDecodeError`` for absurd lines."""
    lines = {line.name: line for line in size.field_lines}
    for name in _SIDE_STRETCHES:
        if name in lines:
            line = lines[name]
            depth = _length(abs(line.p2.x - line.p1.x), f"field_lines.{name}", positive=True)
            return depth, _length(2.0 * abs(line.p1.y), f"field_lines.{name}", positive=True)
    for name in ("LeftPenaltyStretch", "RightPenaltyStretch"):
        if name in lines:
            line = lines[name]
            depth = _length(size.field_length / 2.0 - abs(line.p1.x), f"field_lines.{name}", positive=True)
            return depth, _length(abs(line.p2.y - line.p1.y), f"field_lines.{name}", positive=True)
    return None


def geometry_to_proto(
    geometry: FieldGeometry,
    message: geometry_pb2.SSL_GeometryData,
    goal_substitution_area_width: float | None = None,
    field_lines: FieldLines = FieldLines.GRSIM,
) -> None:
    """Fill ``message`` with ``geometry``, its standard lines and arcs, and its ball models."""
    size = message.field
    size.field_length = _mm(geometry.length)
    size.field_width = _mm(geometry.width)
    size.goal_width = _mm(geometry.goal_width)
    size.goal_depth = _mm(geometry.goal_depth)
    size.boundary_width = _mm(geometry.boundary_width)
    size.boundary_width_goal_line = _mm(geometry.boundary_width_goal_line)
    size.penalty_area_depth = _mm(geometry.penalty_area_depth)
    size.penalty_area_width = _mm(geometry.penalty_area_width)
    size.center_circle_radius = _mm(geometry.center_circle_radius)
    size.line_thickness = _mm(geometry.line_thickness)
    size.goal_center_to_penalty_mark = _mm(geometry.goal_center_to_penalty_mark)
    size.goal_height = _mm(geometry.goal_height)
    size.ball_radius = geometry.ball_radius * MM
    size.max_robot_radius = geometry.max_robot_radius * MM
    if goal_substitution_area_width is not None:
        size.goal_substitution_area_width = _mm(goal_substitution_area_width)
    _add_field_markings(geometry, size, field_lines)
    models = geometry.ball_models
    message.models.straight_two_phase.acc_slide = models.acc_slide
    message.models.straight_two_phase.acc_roll = models.acc_roll
    message.models.straight_two_phase.k_switch = models.k_switch
    message.models.chip_fixed_loss.damping_xy_first_hop = models.chip_damping_xy_first_hop
    message.models.chip_fixed_loss.damping_xy_other_hops = models.chip_damping_xy_other_hops
    message.models.chip_fixed_loss.damping_z = models.chip_damping_z


def _add_field_markings(
    geometry: FieldGeometry, size: geometry_pb2.SSL_GeometryFieldSize, field_lines: FieldLines
) -> None:
    """The lines and the centre circle of a standard field, in millimetres, line centres; the side stretches in
    ``field_lines``' convention (grSim's left is +y on the left field, ssl-vision's −y)."""
    hl, hw = geometry.half_length * MM, geometry.half_width * MM
    depth = geometry.penalty_area_depth * MM
    half_pen = geometry.penalty_area_width * MM / 2 * (1.0 if field_lines is FieldLines.GRSIM else -1.0)
    thickness = geometry.line_thickness * MM
    lines = [
        ("TopTouchLine", (-hl, hw), (hl, hw), Shape.TopTouchLine),
        ("BottomTouchLine", (-hl, -hw), (hl, -hw), Shape.BottomTouchLine),
        ("LeftGoalLine", (-hl, -hw), (-hl, hw), Shape.LeftGoalLine),
        ("RightGoalLine", (hl, -hw), (hl, hw), Shape.RightGoalLine),
        ("HalfwayLine", (0.0, -hw), (0.0, hw), Shape.HalfwayLine),
        ("CenterLine", (-hl, 0.0), (hl, 0.0), Shape.CenterLine),
        (
            "LeftPenaltyStretch",
            (-hl + depth, -abs(half_pen)),
            (-hl + depth, abs(half_pen)),
            Shape.LeftPenaltyStretch,
        ),
        (
            "RightPenaltyStretch",
            (hl - depth, -abs(half_pen)),
            (hl - depth, abs(half_pen)),
            Shape.RightPenaltyStretch,
        ),
        # grSim: "Left"/"Right" of a defense area as its keeper sees it, facing the field; ssl-vision: mirrored
        (
            "LeftFieldLeftPenaltyStretch",
            (-hl, half_pen),
            (-hl + depth, half_pen),
            Shape.LeftFieldLeftPenaltyStretch,
        ),
        (
            "LeftFieldRightPenaltyStretch",
            (-hl, -half_pen),
            (-hl + depth, -half_pen),
            Shape.LeftFieldRightPenaltyStretch,
        ),
        (
            "RightFieldLeftPenaltyStretch",
            (hl, -half_pen),
            (hl - depth, -half_pen),
            Shape.RightFieldLeftPenaltyStretch,
        ),
        (
            "RightFieldRightPenaltyStretch",
            (hl, half_pen),
            (hl - depth, half_pen),
            Shape.RightFieldRightPenaltyStretch,
        ),
    ]
    for name, (x1, y1), (x2, y2), shape in lines:
        line = size.field_lines.add(name=name, thickness=thickness, type=shape)
        line.p1.x, line.p1.y = x1, y1
        line.p2.x, line.p2.y = x2, y2
    arc = size.field_arcs.add(
        name="CenterCircle",
        radius=geometry.center_circle_radius * MM,
        a1=0.0,
        a2=2 * math.pi,
        thickness=thickness,
        type=Shape.CenterCircle,
    )
    arc.center.x, arc.center.y = 0.0, 0.0


def _ball_models(message: geometry_pb2.SSL_GeometryData) -> BallModels:
    defaults = BallModels()
    straight, chip = message.models.straight_two_phase, message.models.chip_fixed_loss
    has_straight = message.models.HasField("straight_two_phase")
    has_chip = message.models.HasField("chip_fixed_loss")
    values = {
        "acc_slide": straight.acc_slide if has_straight else defaults.acc_slide,
        "acc_roll": straight.acc_roll if has_straight else defaults.acc_roll,
        "k_switch": straight.k_switch if has_straight else defaults.k_switch,
        "chip_damping_xy_first_hop": chip.damping_xy_first_hop
        if has_chip
        else defaults.chip_damping_xy_first_hop,
        "chip_damping_xy_other_hops": chip.damping_xy_other_hops
        if has_chip
        else defaults.chip_damping_xy_other_hops,
        "chip_damping_z": chip.damping_z if has_chip else defaults.chip_damping_z,
    }
    for name, value in values.items():
        if not math.isfinite(value):
            raise VisionDecodeError("non_finite", f"geometry.models.{name} = {value}")
        if abs(value) > ABSURD_M:
            raise VisionDecodeError("absurd_value", f"geometry.models.{name} = {value}")
    return BallModels(**values)


def _length(millimetres: float, name: str, positive: bool = False) -> float:
    if not math.isfinite(millimetres):
        raise VisionDecodeError("non_finite", f"geometry.{name} = {millimetres}")
    metres = millimetres / MM
    if abs(metres) > ABSURD_M or metres < 0 or (positive and metres == 0):
        raise VisionDecodeError("absurd_value", f"geometry.{name} = {millimetres} mm")
    return metres


def _mm(metres: float) -> int:
    return round(metres * MM)
