"""The scripted baseline team: roles, set pieces, and what it never does."""

from __future__ import annotations

import math

from robostack.model import KickKind, robot_velocity_to_field
from robostack.model.game import GamePhase, GameState, safety_limits
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.soccer.scripted import ScriptedTeam

GEOMETRY = FieldGeometry.division_b()


def state(phase: GamePhase, side: Side | None = None) -> GameState:
    speed, distance = safety_limits(phase, side)
    return GameState(phase=phase, side=side, max_speed=speed, ball_distance=distance, our_goalkeeper=0)


def world(ball: tuple[float, float], *robots: tuple[int, float, float, float]) -> WorldState:
    ours = tuple(Robot(Side.US, i, x, y, theta) for i, x, y, theta in robots)
    return WorldState(0.0, GEOMETRY, ours=ours, ball=Ball(*ball))


def field_velocity(world: WorldState, command) -> tuple[float, float]:
    robot = next(r for r in world.ours if r.id == command.robot_id)
    return robot_velocity_to_field(command.vx, command.vy, robot.theta)


def test_a_lined_up_attacker_drives_through_the_ball_with_the_kicker_armed() -> None:
    scene = world((1.0, 0.0), (0, -4.3, 0.0, 0.0), (1, 0.7, 0.0, 0.0), (2, -2.0, 1.0, 0.0))
    decision = ScriptedTeam().decide(scene, state(GamePhase.RUNNING))
    by_id = {c.robot_id: c for c in decision.commands}
    assert by_id[1].kick is KickKind.FLAT and by_id[1].kick_speed == 5.0 and by_id[1].vx > 0.0
    assert by_id[0].kick is KickKind.NONE and by_id[2].kick is KickKind.NONE
    assert set(by_id) == {0, 1, 2}


def test_an_attacker_in_front_of_the_ball_goes_round_it_not_through_it() -> None:
    scene = world((1.0, 0.0), (0, -4.3, 0.0, 0.0), (1, 1.2, 0.0, math.pi))
    command = next(
        c for c in ScriptedTeam().decide(scene, state(GamePhase.RUNNING)).commands if c.robot_id == 1
    )
    _vx, vy = field_velocity(scene, command)
    assert command.kick is KickKind.NONE
    assert abs(vy) > 0.1  # sideways first


def test_our_kicker_coming_from_their_half_to_our_kickoff_goes_round_the_ball() -> None:
    # Touching the ball before NORMAL_START is a foul; straight to its spot it would push the ball ahead.
    scene = world((0.0, 0.0), (0, -4.3, 0.0, 0.0), (1, 0.75, 0.0, math.pi))
    decision = ScriptedTeam().decide(scene, state(GamePhase.PREPARE_KICKOFF, Side.US))
    kicker = next(c for c in decision.commands if c.robot_id == 1)
    vx, vy = field_velocity(scene, kicker)
    to_ball = (0.0 - 0.75, 0.0)
    miss = abs(vx * to_ball[1] - vy * to_ball[0]) / math.hypot(
        vx, vy
    )  # how far its heading passes the ball, m
    assert miss > 0.09 + 0.0215 + 0.05 and kicker.kick is KickKind.NONE  # clear of it, with room to spare
    lined_up = world((0.0, 0.0), (0, -4.3, 0.0, 0.0), (1, -0.6, 0.0, 0.0))
    command = next(c for c in ScriptedTeam().decide(lined_up, state(GamePhase.PREPARE_KICKOFF, Side.US)).commands
                   if c.robot_id == 1)  # fmt: skip
    assert field_velocity(lined_up, command)[0] > 0.0  # from behind: straight to 0.3 m behind the ball


def test_the_keeper_stays_between_ball_and_goal() -> None:
    scene = world((-3.0, 0.8), (0, -4.3, -0.4, 0.0), (1, 0.0, 0.0, 0.0))
    keeper = next(
        c for c in ScriptedTeam().decide(scene, state(GamePhase.RUNNING)).commands if c.robot_id == 0
    )
    _vx, vy = field_velocity(scene, keeper)
    assert vy > 0.0  # towards the ball's side of the goal


def test_at_their_kickoff_nobody_goes_for_the_ball_or_leaves_our_half() -> None:
    scene = world((0.0, 0.0), (0, -4.3, 0.0, 0.0), (1, -0.7, 0.0, 0.0), (2, -0.9, 0.9, 0.0))
    decision = ScriptedTeam().decide(scene, state(GamePhase.PREPARE_KICKOFF, Side.THEM))
    assert decision.exempt == frozenset()
    for command in decision.commands:
        vx, _ = field_velocity(scene, command)
        assert command.kick is KickKind.NONE
        robot = next(r for r in scene.ours if r.id == command.robot_id)
        assert robot.x + vx * 0.1 < 0.0


def test_our_free_kick_exempts_the_kicker_from_the_ball_distance() -> None:
    scene = world((1.0, 0.0), (0, -4.3, 0.0, 0.0), (1, 0.7, 0.0, 0.0))
    decision = ScriptedTeam().decide(scene, state(GamePhase.FREE_KICK, Side.US))
    assert decision.exempt == frozenset({1})


def test_halt_means_stop() -> None:
    scene = world((1.0, 0.0), (0, -4.3, 0.0, 0.0), (1, 0.7, 0.0, 0.0))
    assert all(c.stop for c in ScriptedTeam().decide(scene, state(GamePhase.HALT)).commands)
