"""The team pipeline: real datagrams in, safe commands and wire records out, on the caller's clock."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from robostack.model import Command, KickKind, robot_velocity_to_field
from robostack.model.game import GamePhase, GameState
from robostack.model.health import Alert, AlertKind
from robostack.model.world import FieldGeometry, TeamColor, WorldState
from robostack.pipeline import PipelineConfig, TeamPipeline
from robostack.referee.codec import encode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage, TeamInfo
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.team import TeamDecision
from robostack.vision.codec import encode_detection, encode_geometry
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection


def referee(command: RefereeCommand, counter: int, t: float, *, blue_positive: bool = True) -> bytes:
    """Blue's goal at +x by default: yellow attacks +x, so yellow's frame is the vision frame."""
    return encode_referee(
        RefereeMessage(
            packet_timestamp=1000.0 + t,
            stage=Stage.NORMAL_FIRST_HALF,
            command=command,
            command_counter=counter,
            command_timestamp=1000.0 + t,
            yellow=TeamInfo("Yellows", goalkeeper=0),
            blue=TeamInfo("Blues", goalkeeper=0),
            blue_team_on_positive_half=blue_positive,
        )
    )


def camera(k: int, ball: tuple[float, float] = (1.0, 0.5)) -> bytes:
    t = 2000.0 + k / 60.0
    robots = (
        RobotDetection(TeamColor.YELLOW, 0, -4.2, 0.0, 0.0, 0.9),
        RobotDetection(TeamColor.YELLOW, 1, 0.0, 0.5, 0.0, 0.9),
        RobotDetection(TeamColor.BLUE, 0, 4.2, 0.0, math.pi, 0.9),
    )
    return encode_detection(DetectionFrame(0, k, t, t + 0.01, (BallDetection(*ball, 0.9),), robots))


def pipeline(color: TeamColor = TeamColor.YELLOW) -> TeamPipeline:
    config = PipelineConfig(GameStateConfig(our_color=color), geometry=FieldGeometry.division_b())
    return TeamPipeline(config, BaselineTeam())


def feed(stack: TeamPipeline, command: RefereeCommand, frames: int = 20, **kwargs: bool) -> float:
    now = 0.0
    for k in range(frames):
        now = k / 60.0
        stack.vision(camera(k), now)
        if k % 6 == 0:
            stack.referee(referee(command, 1, now, **kwargs), now)
    return now


def test_halt_sends_stop_to_every_robot() -> None:
    stack = pipeline()
    now = feed(stack, RefereeCommand.HALT)
    tick = stack.tick(now)
    assert tick.game.phase is GamePhase.HALT
    assert [(w.robot_id, w.stop) for w in tick.wire] == [(0, True), (1, True)]


def test_running_play_sends_the_attacker_to_the_ball_and_arms_no_one_else() -> None:
    stack = pipeline()
    now = feed(stack, RefereeCommand.FORCE_START)
    tick = stack.tick(now)
    assert tick.game.phase is GamePhase.RUNNING and tick.world is not None
    by_id = {c.robot_id: c for c in tick.commands}
    attacker, ball = tick.world.ours[1], tick.world.ball
    assert ball is not None and (ball.x, ball.y) == pytest.approx((1.0, 0.5), abs=0.01)
    vx, vy = robot_velocity_to_field(by_id[1].vx, by_id[1].vy, attacker.theta)
    assert vx * (ball.x - attacker.x) + vy * (ball.y - attacker.y) > 0.0  # heading for the ball
    assert by_id[0].kick is KickKind.NONE  # the keeper stays home
    assert all(not w.stop for w in tick.wire)


def test_we_attack_minus_x_when_our_goal_is_at_plus_x() -> None:
    # Blue's goal is on the positive half, and we are blue: our frame is the vision frame turned by 180°.
    stack = pipeline(TeamColor.BLUE)
    now = feed(stack, RefereeCommand.FORCE_START)
    tick = stack.tick(now)
    assert tick.world is not None and tick.game.we_attack_positive_x is False
    keeper = tick.world.ours[0]
    assert keeper.x == pytest.approx(-4.2, abs=0.01)  # vision +4.2 is our own goal line, at -x for us
    assert keeper.theta == pytest.approx(0.0, abs=0.02)  # it faced vision -x: towards their goal
    assert tick.world.ball is not None and tick.world.ball.x == pytest.approx(-1.0, abs=0.01)


def test_stale_vision_stops_the_robots() -> None:
    stack = pipeline()
    now = feed(stack, RefereeCommand.FORCE_START)
    assert all(not w.stop for w in stack.tick(now).wire)
    assert all(w.stop for w in stack.tick(now + 0.3).wire)


def test_frames_the_tracker_cannot_use_do_not_keep_vision_fresh() -> None:
    """Empty frames arrive at 60 Hz, but nothing in them is news: the robots stop 0.1 s + one tick after
    the last frame the tracker used, and the alert says so; a frame it uses clears it."""
    stack = pipeline()
    now = feed(stack, RefereeCommand.FORCE_START)
    assert all(not w.stop for w in stack.tick(now).wire)
    last_used = now
    for k in range(20, 40):
        now = k / 60.0
        t = 2000.0 + now
        stack.vision(encode_detection(DetectionFrame(0, k, t, t + 0.01)), now)
        stopped = all(w.stop for w in stack.tick(now).wire)
        assert stopped == (now - last_used > 0.1)
    assert [(a.kind, a.raised) for a in stack.alerts] == [(AlertKind.VISION_STALE, True)]
    stack.vision(camera(40), 40 / 60.0)
    assert all(not w.stop for w in stack.tick(40 / 60.0).wire)
    assert stack.alerts[-1] == Alert(40 / 60.0, AlertKind.VISION_STALE, False)


@pytest.mark.parametrize("size", [1.0, 6.0])
def test_a_geometry_far_from_the_configured_field_is_refused(size: float) -> None:
    stack = pipeline()
    tiny = replace(FieldGeometry.division_b(), length=size, width=size)
    for k in range(3):
        stack.vision(encode_geometry(tiny), k * 0.1)
    assert stack.geometry == FieldGeometry.division_b()
    assert stack.stats["vision_geometry_refused"] == 3
    assert [(a.kind, a.raised) for a in stack.alerts] == [(AlertKind.GEOMETRY_REFUSED, True)]  # one a while
    close = replace(FieldGeometry.division_b(), length=9.2, width=6.1)  # a real field a little off the rules
    stack.vision(encode_geometry(close), 0.5)
    assert stack.geometry.length == 9.2


def test_garbage_is_counted_by_kind_and_does_not_stop_the_loop() -> None:
    stack = pipeline()
    stack.vision(b"\xff\x00garbage", 0.0)
    stack.referee(b"", 0.0)
    now = feed(stack, RefereeCommand.STOP)
    assert stack.stats["vision_not_protobuf"] == 1 and stack.stats.total == 2
    tick = stack.tick(now)
    assert tick.game.phase is GamePhase.STOP
    assert all(c.speed <= 1.5 for c in tick.commands)


class NominatingBoth:
    """A team that drives both robots at the ball and nominates both to take the set piece."""

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        return TeamDecision(tuple(Command(robot.id, vx=1.0) for robot in world.ours), frozenset({0, 1}))


def test_the_safety_layer_not_the_team_picks_who_may_approach_the_ball_and_counts_the_rest() -> None:
    config = PipelineConfig(GameStateConfig(our_color=TeamColor.YELLOW), geometry=FieldGeometry.division_b())
    for command, granted in (
        (RefereeCommand.PREPARE_KICKOFF_YELLOW, 1),
        (RefereeCommand.PREPARE_KICKOFF_BLUE, None),
    ):
        stack, now = TeamPipeline(config, NominatingBoth()), 0.0
        for k in range(20):  # the ball 0.2 m ahead of robot 1; robot 0 in its goal
            now = k / 60.0
            stack.vision(camera(k, ball=(0.2, 0.5)), now)
            if k % 6 == 0:
                stack.referee(referee(command, 1, now), now)
        tick = stack.tick(now)
        assert tick.game.phase is GamePhase.PREPARE_KICKOFF
        assert stack.stats["nomination_refused"] == 1  # this tick's: robot 0 at our kickoff, both at theirs
        vx = {c.robot_id: c.vx for c in tick.commands}[1]
        assert vx == 1.0 if granted == 1 else vx < 0.0  # let through, or backing off the ball


def test_a_referee_gone_silent_is_an_alert_and_its_next_packet_clears_it() -> None:
    """The game controller sends at least every 0.1 s. After 1 s without a packet the team still plays by the
    last game state it heard, and the operator is told; nothing is said before the first packet (no game
    state yet: the robots stand)."""
    stack = pipeline()
    stack.vision(camera(0), 0.0)
    stack.tick(0.0)
    stack.tick(2.0)
    assert not [a for a in stack.alerts if a.kind is AlertKind.REFEREE_SILENT]
    now = feed(stack, RefereeCommand.FORCE_START)  # the last packet at 18/60 s
    heard = 18 / 60.0
    for k in range(21, 150):
        now = k / 60.0
        stack.vision(camera(k), now)
        stack.tick(now)
    silent = [a for a in stack.alerts if a.kind is AlertKind.REFEREE_SILENT]
    assert [(a.raised, a.t > heard + 1.0, a.t < heard + 1.0 + 0.02) for a in silent] == [(True, True, True)]
    assert silent[0].detail == f"no Referee packet since t = {heard:.3f} s"
    stack.referee(referee(RefereeCommand.FORCE_START, 1, now), now)
    stack.tick(now)
    assert stack.alerts[-1] == Alert(now, AlertKind.REFEREE_SILENT, False)
