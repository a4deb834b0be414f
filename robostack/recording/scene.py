"""``/foxglove/scene``: one ``foxglove.SceneUpdate`` per tick, so that a recording opened in Foxglove's 3D panel
shows the game.

Drawn in the team's own frame (metres, we attack +x; frame ``field``), as the stack sees it: the field (a
green carpet, its lines, goals and penalty areas), each robot a cylinder in its team's colour with a label —
its id and, for ours, the active EA of ``/decisions`` — and an arrow for its velocity, the ball an orange
sphere with its own arrow. Robots and the ball live for ``LIFETIME`` s, so one that is no longer tracked
disappears; the field lives forever.

A pure function, value in, bytes out, called on the writer thread like the JSON messages. The field is
the same every tick, so its entity is serialized once per geometry and prepended: protobuf parses two
concatenated messages as one with the repeated fields joined.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from functools import cache
from typing import Any

from foxglove_schemas_protobuf.Color_pb2 import Color
from foxglove_schemas_protobuf.LinePrimitive_pb2 import LinePrimitive
from foxglove_schemas_protobuf.Point3_pb2 import Point3
from foxglove_schemas_protobuf.SceneEntity_pb2 import SceneEntity
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

from robostack.model.game import GameState
from robostack.model.world import Ball, FieldGeometry, Robot, TeamColor, WorldState

FRAME = "field"
LIFETIME = 0.2  # s a robot or the ball stays drawn without a newer update
ROBOT_HEIGHT = 0.15  # m
BALL_COLOR = (1.0, 0.5, 0.0, 1.0)
COLORS = {TeamColor.YELLOW: (1.0, 0.85, 0.0, 1.0), TeamColor.BLUE: (0.15, 0.35, 1.0, 1.0)}
UNKNOWN_COLORS = ((0.8, 0.8, 0.8, 1.0), (0.3, 0.3, 0.3, 1.0))  # ours, theirs before the referee names us


def scene_message(t: float, world: WorldState | None, game: GameState, decisions: Sequence[Any]) -> bytes:
    """``/foxglove/scene`` at tick time ``t``: the field (once a world is known), robots, ball, velocities.

    ``decisions`` are read by attribute (``robot_id``, ``active``), as in ``/decisions``.
    """
    if world is None:
        return SceneUpdate().SerializeToString()
    update = SceneUpdate()
    ours, theirs = _colors(game.our_color)
    active = {decision.robot_id: decision.active for decision in decisions}
    for side, robots, color in (("ours", world.ours, ours), ("theirs", world.theirs, theirs)):
        for robot in robots:
            if _finite(robot.x, robot.y):  # a robot without a position is not drawn
                mine = active.get(robot.id) if side == "ours" else None
                _robot(update.entities.add(), t, side, robot, color=color, active=mine)
    ball = world.ball
    if ball is not None and _finite(ball.x, ball.y):
        entity = _entity(update.entities.add(), t, "ball", LIFETIME)
        radius = world.geometry.ball_radius
        sphere = entity.spheres.add()
        _position(sphere.pose, ball.x, ball.y, max(ball.z, 0.0) + radius if math.isfinite(ball.z) else radius)
        sphere.size.x = sphere.size.y = sphere.size.z = 2 * radius
        _color(sphere.color, BALL_COLOR)
        _velocity(entity, ball, BALL_COLOR)
    return _field(world.geometry) + update.SerializeToString()


def _colors(our_color: TeamColor | None) -> tuple[tuple[float, ...], tuple[float, ...]]:
    if our_color in COLORS:
        other = TeamColor.BLUE if our_color is TeamColor.YELLOW else TeamColor.YELLOW
        return COLORS[our_color], COLORS[other]
    return UNKNOWN_COLORS


def _robot(
    entity: SceneEntity, t: float, side: str, robot: Robot, *, color: Sequence[float], active: str | None
) -> None:
    _entity(entity, t, f"{side}/{robot.id}", LIFETIME)
    cylinder = entity.cylinders.add()
    _position(cylinder.pose, robot.x, robot.y, ROBOT_HEIGHT / 2)
    theta = robot.theta if math.isfinite(robot.theta) else 0.0
    cylinder.pose.orientation.z, cylinder.pose.orientation.w = math.sin(theta / 2), math.cos(theta / 2)
    diameter = 0.18
    cylinder.size.x, cylinder.size.y, cylinder.size.z = diameter, diameter, ROBOT_HEIGHT
    cylinder.bottom_scale = cylinder.top_scale = 1.0
    _color(cylinder.color, color)
    text = entity.texts.add()
    _position(text.pose, robot.x, robot.y, ROBOT_HEIGHT + 0.1)
    text.billboard, text.scale_invariant, text.font_size = True, True, 14.0
    text.text = f"{robot.id} {active}" if active else str(robot.id)
    _color(text.color, (1.0, 1.0, 1.0, 1.0))
    _velocity(entity, robot, color)


def _velocity(entity: SceneEntity, body: Robot | Ball, color: Sequence[float]) -> None:
    """An arrow from the body along its velocity, 1 m long per m/s (none below 1 cm/s)."""
    x, y, vx, vy = body.x, body.y, body.vx, body.vy
    if not _finite(vx, vy):
        return
    speed = math.hypot(vx, vy)
    if speed < 0.01:
        return
    arrow = entity.arrows.add()
    _position(arrow.pose, x, y, 0.02)
    heading = math.atan2(vy, vx)
    arrow.pose.orientation.z, arrow.pose.orientation.w = math.sin(heading / 2), math.cos(heading / 2)
    arrow.shaft_length, arrow.shaft_diameter = speed, 0.02
    arrow.head_length, arrow.head_diameter = 0.06, 0.05
    _color(arrow.color, color)


def _entity(entity: SceneEntity, t: float, name: str, lifetime: float) -> SceneEntity:
    entity.frame_id, entity.id = FRAME, name
    if math.isfinite(t) and t > 0:
        entity.timestamp.FromNanoseconds(round(t * 1e9))
    if lifetime:
        entity.lifetime.FromNanoseconds(round(lifetime * 1e9))
    return entity


@cache
def _field(geometry: FieldGeometry) -> bytes:
    """The field entity, serialized as a ``SceneUpdate`` of its own (no timestamp: it never changes)."""
    update = SceneUpdate()
    entity = _entity(update.entities.add(), 0.0, "field", 0.0)
    half_x, half_y = geometry.length / 2, geometry.width / 2
    carpet = entity.cubes.add()
    margin_x, margin_y = geometry.boundary_width_goal_line, geometry.boundary_width
    carpet.size.x, carpet.size.y, carpet.size.z = 2 * (half_x + margin_x), 2 * (half_y + margin_y), 0.001
    carpet.pose.position.z, carpet.pose.orientation.w = -0.001, 1.0
    _color(carpet.color, (0.0, 0.4, 0.1, 1.0))
    white = (1.0, 1.0, 1.0, 1.0)
    loops = [
        [(-half_x, -half_y), (half_x, -half_y), (half_x, half_y), (-half_x, half_y)],
        [
            (geometry.center_circle_radius * math.cos(a), geometry.center_circle_radius * math.sin(a))
            for a in (2 * math.pi * i / 48 for i in range(48))
        ],
    ]
    strips = [[(0.0, -half_y), (0.0, half_y)]]
    depth, half_width = geometry.penalty_area_depth, geometry.penalty_area_width / 2
    half_goal = geometry.goal_width / 2
    for sign in (-1.0, 1.0):
        line = sign * half_x
        strips.append(
            [(line, -half_width), (line - sign * depth, -half_width), (line - sign * depth, half_width)]
        )
        strips[-1].append((line, half_width))
        goal = line + sign * geometry.goal_depth
        strips.append([(line, -half_goal), (goal, -half_goal), (goal, half_goal), (line, half_goal)])
    for kind, shapes in ((LinePrimitive.LINE_LOOP, loops), (LinePrimitive.LINE_STRIP, strips)):
        for points in shapes:
            _line(entity, kind, points, geometry.line_thickness, white)
    return update.SerializeToString()


def _line(
    entity: SceneEntity,
    kind: Any,
    points: Iterable[tuple[float, float]],
    thickness: float,
    color: Sequence[float],
) -> None:
    line = entity.lines.add()
    line.type, line.thickness, line.scale_invariant = kind, max(thickness, 0.005), False
    line.pose.orientation.w = 1.0
    line.points.extend(Point3(x=x, y=y, z=0.0) for x, y in points)
    _color(line.color, color)


def _position(pose: Any, x: float, y: float, z: float) -> None:
    pose.position.x, pose.position.y, pose.position.z = x, y, z
    pose.orientation.w = 1.0  # upright; a caller that turns it sets z and w after


def _color(message: Color, rgba: Sequence[float]) -> None:
    message.r, message.g, message.b, message.a = rgba


def _finite(*values: float) -> bool:
    return all(math.isfinite(value) for value in values)
