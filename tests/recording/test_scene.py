"""``/foxglove/scene``: decoded with the foxglove schema recorded in the file, each tick's update draws the
field, an entity per robot (its team's colour, its id and active EA) and the ball, with velocity arrows."""

from __future__ import annotations

import io
import math
from typing import Any

from mcap.reader import make_reader

from robostack.model.game import GamePhase, GameState
from robostack.model.world import Ball, FieldGeometry, Robot, Side, TeamColor, WorldState
from robostack.recording import channels
from robostack.recording.scene import COLORS, scene_message
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from tests.recording.test_recorder import _message_class

SPEC = channels()["/foxglove/scene"]
SceneUpdate = _message_class(SPEC.schema_name, SPEC.schema_data)  # from the recorded schema alone


def _decision(robot_id: int, active: str) -> Any:
    return type("Decision", (), {"robot_id": robot_id, "active": active})()


def _world() -> WorldState:
    ours = (Robot(Side.US, 0, 1.0, 0.5, 0.3, 0.3, 0.5, 0.0), Robot(Side.US, 3, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    theirs = (
        Robot(Side.THEM, 5, 2.0, -1.0, math.pi, -1.0, 0.0, 0.0),
        Robot(Side.THEM, 6, math.nan, 0.0, 0, 0, 0, 0),
    )
    return WorldState(2.0, FieldGeometry.division_b(), ours, theirs, Ball(0.1, 0.2, 0.0, 2.0, 0.0, 0.0))


def _color(primitive: Any) -> tuple[float, ...]:
    return (primitive.color.r, primitive.color.g, primitive.color.b, primitive.color.a)


def test_a_tick_draws_the_field_every_robot_and_the_ball() -> None:
    game = GameState(GamePhase.RUNNING, our_color=TeamColor.BLUE)
    data = scene_message(2.0, _world(), game, (_decision(0, "shoot"), _decision(3, "wander")))
    update = SceneUpdate.FromString(data)
    assert SPEC.schema_name == "foxglove.SceneUpdate" and SPEC.message_encoding == "protobuf"
    entities = {entity.id: entity for entity in update.entities}
    assert set(entities) == {"field", "ours/0", "ours/3", "theirs/5", "ball"}  # theirs/6 has no position
    assert all(entity.frame_id == "field" for entity in update.entities)
    field = entities["field"]
    assert len(field.lines) >= 6 and len(field.cubes) == 1  # outline, circle, halfway, areas, goals; carpet
    xs = [point.x for line in field.lines for point in line.points]
    assert max(xs) >= 4.5 and min(xs) <= -4.5  # the goal lines of a 9 m field, and the goals beyond
    shooter = entities["ours/0"]
    assert shooter.texts[0].text == "0 shoot" and entities["ours/3"].texts[0].text == "3 wander"
    assert entities["theirs/5"].texts[0].text == "5"
    cylinder = shooter.cylinders[0]
    assert (cylinder.pose.position.x, cylinder.pose.position.y) == (1.0, 0.5)
    assert (
        _color(cylinder) == COLORS[TeamColor.BLUE]
        and _color(entities["theirs/5"].cylinders[0]) == COLORS[TeamColor.YELLOW]
    )
    assert math.isclose(shooter.arrows[0].shaft_length, math.hypot(0.3, 0.5))
    assert not entities["ours/3"].arrows  # standing still: no arrow
    ball = entities["ball"]
    assert ball.spheres[0].pose.position.x == 0.1 and math.isclose(ball.arrows[0].shaft_length, 2.0)
    assert shooter.timestamp.ToNanoseconds() == 2_000_000_000 and shooter.lifetime.ToNanoseconds() > 0


def test_before_a_world_the_update_is_empty() -> None:
    assert SceneUpdate.FromString(scene_message(0.5, None, GameState(GamePhase.HALT), ())).entities == []


def test_a_recorded_match_has_a_scene_per_tick() -> None:
    output = io.BytesIO()
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: OrderedTeam()}
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=0.5, seed=3), teams, record=output) as match:
        match.run()
    output.seek(0)
    updates = [
        SceneUpdate.FromString(message.data)
        for _, _, message in make_reader(output).iter_messages(topics=["/yellow/foxglove/scene"])
    ]
    assert len(updates) == 50
    last = {entity.id: entity for entity in updates[-1].entities}
    assert {"field", "ball", "ours/0", "ours/1", "theirs/0", "theirs/1"} <= set(last)
    assert all(len(last[f"ours/{i}"].texts[0].text.split()) == 2 for i in (0, 1))  # the id and the active EA
