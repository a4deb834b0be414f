"""The context's batched collision threats are the per-robot definition, computed for all robots at once."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.model import FieldGeometry, GamePhase, GameState, Side
from robostack.model.world import Robot, WorldState
from robostack.soccer.context import CLOSING_SPEED, COLLISION_DISTANCE, TOUCHING, Context

coordinate = st.floats(-0.6, 0.6)
speed = st.floats(-2.0, 2.0)


def robots(side: Side, count: int) -> st.SearchStrategy[tuple[Robot, ...]]:
    return st.lists(st.tuples(coordinate, coordinate, speed, speed), min_size=count, max_size=count).map(
        lambda rows: tuple(Robot(side, i, x, y, 0.0, vx, vy) for i, (x, y, vx, vy) in enumerate(rows))
    )


def by_loop(context: Context, robot: Robot) -> tuple[float, float] | None:
    """The definition, one robot at a time: the nearest threat, theirs first, then ours by id."""
    best: tuple[float, float, float] | None = None
    for other in (*context.world.theirs, *(r for r in context.ours if r.id != robot.id)):
        dx, dy = other.x - robot.x, other.y - robot.y
        gap = math.hypot(dx, dy)
        closing = ((robot.vx - other.vx) * dx + (robot.vy - other.vy) * dy) / max(gap, 1e-6)
        threat = gap < TOUCHING or (gap < COLLISION_DISTANCE and closing > CLOSING_SPEED)
        if threat and (best is None or gap < best[0]):
            best = (gap, other.x, other.y)
    return None if best is None else (best[1], best[2])


@settings(max_examples=60)
@given(robots(Side.US, 4), robots(Side.THEM, 3))
def test_threats_match_the_definition(ours: tuple[Robot, ...], theirs: tuple[Robot, ...]) -> None:
    world = WorldState(0.0, FieldGeometry.division_b(), ours, theirs)
    context = Context(world, GameState(GamePhase.RUNNING))
    for robot in context.ours:
        assert context.threats[robot.id] == by_loop(context, robot)


def test_a_robot_alone_is_threatened_by_nobody() -> None:
    world = WorldState(0.0, FieldGeometry.division_b(), (Robot(Side.US, 3, 0.0, 0.0, 0.0),))
    assert Context(world, GameState(GamePhase.RUNNING)).threats == {3: None}
