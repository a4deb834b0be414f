"""The simulated game controller: the match flow, real Referee packets at 10 Hz, and the minimal auto-referee."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.errors import ConfigError
from robostack.model.rules import Division
from robostack.model.world import FieldGeometry, TeamColor
from robostack.referee.codec import decode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage
from sim import BallOut, Command, Goal, KickKind, SimWorld
from sim.game_controller import GameController, MatchConfig
from sim.match import DEFENSE_AREA_MARGIN, LINE_MARGIN, restart_point

EPOCH = 1.7e9
TICK = 0.01  # s: the control tick
FAST = MatchConfig(
    half_duration_s=30.0, half_time_s=2.0, halt_time_s=0.5, stop_time_s=3.0, prepare_time_s=1.0
)


def play(
    world: SimWorld, gc: GameController, seconds: float, each: Callable[[SimWorld], None] | None = None
) -> list[RefereeMessage]:
    """Tick the world and the game controller; every Referee packet sent, decoded."""
    packets: list[RefereeMessage] = []
    for _ in range(round(seconds / TICK)):
        if each is not None:
            each(world)
        world.step(TICK)
        gc.tick(world)
        packets.extend(decode_referee(datagram) for datagram in gc.due(world.time))
    return packets


def commands(packets: list[RefereeMessage]) -> list[tuple[RefereeCommand, int]]:
    """The distinct (command, counter) pairs, in order."""
    out: list[tuple[RefereeCommand, int]] = []
    for packet in packets:
        if not out or out[-1] != (packet.command, packet.command_counter):
            out.append((packet.command, packet.command_counter))
    return out


def until(
    world: SimWorld, gc: GameController, done: Callable[[GameController], bool], limit: float = 60.0
) -> list[RefereeMessage]:
    """Play until ``done``, then one packet period more so the packets show it too."""
    packets: list[RefereeMessage] = []
    while not done(gc):
        assert world.time < limit, f"still {gc.command.name} in {gc.stage.name} at {world.time} s"
        packets += play(world, gc, TICK)
    return packets + play(world, gc, 1.0 / gc.config.packet_hz)


def field() -> SimWorld:
    return SimWorld(FieldGeometry.division_b(), seed=1)


def test_the_first_half_starts_halt_stop_kickoff_normal_start() -> None:
    world, gc = field(), GameController(FAST)
    world.set_ball(1.0, 1.0)
    packets = play(world, gc, 6.0)
    assert commands(packets) == [
        (RefereeCommand.HALT, 0),
        (RefereeCommand.STOP, 1),
        (RefereeCommand.PREPARE_KICKOFF_YELLOW, 2),
        (RefereeCommand.NORMAL_START, 3),
    ]
    stages = {packet.command: packet.stage for packet in packets}
    assert stages[RefereeCommand.PREPARE_KICKOFF_YELLOW] is Stage.NORMAL_FIRST_HALF_PRE
    assert stages[RefereeCommand.NORMAL_START] is Stage.NORMAL_FIRST_HALF
    ball = world.truth().ball
    assert ball is not None and (ball.x, ball.y) == (0.0, 0.0), "kickoff ball at the centre"
    first = {packet.command: packet for packet in reversed(packets)}
    assert first[RefereeCommand.STOP].command_timestamp == pytest.approx(EPOCH + FAST.halt_time_s, abs=TICK)
    assert first[RefereeCommand.NORMAL_START].command_timestamp == pytest.approx(
        EPOCH + 0.5 + 3.0 + 1.0, abs=TICK
    )
    last = packets[-1]
    assert (last.yellow.name, last.blue.name, last.source_identifier) == ("Yellow", "Blue", "robostack-sim")
    assert last.blue_team_on_positive_half is False and last.stage_time_left is not None


def test_packets_leave_at_10_hz_stamped_with_sim_time() -> None:
    world, gc = field(), GameController(FAST, packet_epoch=100.0)
    packets = play(world, gc, 5.0)
    stamps = [packet.packet_timestamp - 100.0 for packet in packets]
    assert len(stamps) == 51
    assert stamps == pytest.approx([k * 0.1 for k in range(51)], abs=1e-6)


@pytest.mark.parametrize("blue_positive", [False, True])
@pytest.mark.parametrize("into_positive", [False, True])
def test_a_goal_scores_for_the_attacker_and_the_conceding_team_kicks_off(
    blue_positive: bool, into_positive: bool
) -> None:
    config = replace(FAST, blue_team_on_positive_half=blue_positive)
    world, gc = field(), GameController(config)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    half = world.geometry.half_length
    world.set_ball(half - 0.5 if into_positive else -half + 0.5, 0.0, vx=3.0 if into_positive else -3.0)
    packets = until(
        world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START and gc.command_counter > 3
    )
    conceding = TeamColor.BLUE if blue_positive == into_positive else TeamColor.YELLOW
    scorer = TeamColor.YELLOW if conceding is TeamColor.BLUE else TeamColor.BLUE
    assert gc.score == {scorer: 1, conceding: 0}
    kickoff = (
        RefereeCommand.PREPARE_KICKOFF_BLUE
        if conceding is TeamColor.BLUE
        else RefereeCommand.PREPARE_KICKOFF_YELLOW
    )
    assert [command for command, _ in commands(packets)][-3:] == [
        RefereeCommand.STOP,
        kickoff,
        RefereeCommand.NORMAL_START,
    ]
    score_of = {TeamColor.YELLOW: packets[-1].yellow.score, TeamColor.BLUE: packets[-1].blue.score}
    assert score_of == gc.score
    assert any(isinstance(event, Goal) for event in gc.pop_events()), "world events are handed on"


def test_ball_out_gives_a_free_kick_to_the_other_team_inside_the_field() -> None:
    world, gc = field(), GameController(FAST)
    world.add_robot(TeamColor.BLUE, 3, 1.0, -1.0, math.pi / 2)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.set_robot(TeamColor.BLUE, 3, 1.0, 2.3, math.pi / 2)
    world.set_ball(1.0, 2.3 + 0.0965 + 0.003)
    world.command(TeamColor.BLUE, Command(3, vx=0.5, kick=KickKind.FLAT, kick_speed=3.0))
    play(world, gc, 0.3)
    world.halt(TeamColor.BLUE, 3)
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.DIRECT_FREE_YELLOW)
    assert [command for command, _ in commands(packets)][-2:] == [
        RefereeCommand.STOP,
        RefereeCommand.DIRECT_FREE_YELLOW,
    ]
    out = [event for event in gc.pop_events() if isinstance(event, BallOut)]
    assert out and out[0].last_touch is TeamColor.BLUE
    ball = world.truth().ball
    assert ball is not None
    assert (ball.x, ball.y) == pytest.approx((1.0, world.geometry.half_width - LINE_MARGIN))
    kinds = [event.type for event in packets[-1].game_events]
    assert "BALL_LEFT_FIELD_TOUCH_LINE" not in kinds, "events cleared when play resumes"
    assert kinds in ([], ["DEFENDER_TOO_CLOSE_TO_KICK_POINT"])  # blue 3 still stands at the kick point
    stop = next(packet for packet in packets if packet.command is RefereeCommand.STOP)
    assert stop.next_command is RefereeCommand.DIRECT_FREE_YELLOW
    assert [event.type for event in stop.game_events] == ["BALL_LEFT_FIELD_TOUCH_LINE"]


def test_without_auto_placement_the_robots_are_asked_to_place_the_ball() -> None:
    world, gc = field(), GameController(replace(FAST, auto_placement=False))
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.set_ball(-4.0, -1.0, vx=-2.0, vy=-2.0)  # nobody touched it: -x half is yellow's, blue restarts
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.BALL_PLACEMENT_BLUE)
    placing = packets[-1]
    assert placing.designated_position is not None and placing.next_command is RefereeCommand.DIRECT_FREE_BLUE
    x, y = placing.designated_position
    assert world.geometry.in_field(x, y, -LINE_MARGIN + 1e-9)
    play(world, gc, 1.0)
    assert gc.command is RefereeCommand.BALL_PLACEMENT_BLUE, "waits for the robots"
    world.set_ball(x + 0.05, y)
    placed = play(world, gc, 0.2)[-1]
    assert placed.command is RefereeCommand.DIRECT_FREE_BLUE, "placed: the free kick follows"


def test_a_kickoff_not_taken_in_10_s_is_force_started() -> None:
    world, gc = field(), GameController(FAST)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    started = EPOCH + world.time - 0.1
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.FORCE_START)
    assert packets[-1].command is RefereeCommand.FORCE_START
    assert packets[-1].command_timestamp - started == pytest.approx(10.0, abs=2 * TICK)


def test_a_free_kick_not_taken_in_time_is_force_started_division_a() -> None:
    config = replace(FAST, division=Division.A)
    world, gc = SimWorld(FieldGeometry.division_a(), seed=1), GameController(config)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.set_ball(0.0, 4.0, vy=2.0)
    given = until(world, gc, lambda gc: gc.command is RefereeCommand.DIRECT_FREE_BLUE)[-1]
    assert (
        given.current_action_time_remaining is not None and 4.8 <= given.current_action_time_remaining <= 5.0
    )
    forced = until(world, gc, lambda gc: gc.command is RefereeCommand.FORCE_START)[-1]
    assert forced.current_action_time_remaining is None
    assert forced.command_timestamp - given.command_timestamp == pytest.approx(5.0, abs=2 * TICK)


def test_stop_distance_is_counted_once_per_robot_per_stoppage_after_the_grace() -> None:
    world, gc = field(), GameController(replace(FAST, stop_time_s=4.0))
    world.add_robot(TeamColor.YELLOW, 1, 0.3, 0.0)  # 0.3 m from the kickoff ball, all through STOP
    world.add_robot(TeamColor.BLUE, 2, -2.0, -2.0)  # far away, but racing
    world.add_robot(TeamColor.BLUE, 3, 2.0, 2.0)  # far away and still: never counted

    def race(world: SimWorld) -> None:
        world.set_robot(TeamColor.BLUE, 2, -2.0, -2.0, 0.0, vx=2.0)

    play(world, gc, 0.5 + 1.9, race)
    assert gc.command is RefereeCommand.STOP and gc.rule_violations["stop_distance"] == 0, "grace period"
    play(world, gc, 1.5, race)
    assert gc.rule_violations["stop_distance"] == 2
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    assert gc.rule_violations["stop_distance"] == 2, "counted once per stoppage"
    world.set_ball(4.0, 0.0, vx=3.0)
    until(world, gc, lambda gc: gc.command is RefereeCommand.STOP)
    play(world, gc, 2.5, race)
    assert gc.rule_violations["stop_distance"] == 4, "a new stoppage counts again"


def test_half_time_then_the_second_half_kicked_off_by_the_other_team_then_post_game() -> None:
    config = replace(FAST, half_duration_s=5.0, first_kickoff=TeamColor.BLUE, blue_team_on_positive_half=True)
    world, gc = field(), GameController(config)
    packets = until(world, gc, lambda gc: gc.finished, limit=120.0)
    stages: list[Stage] = []
    for packet in packets:
        if not stages or stages[-1] != packet.stage:
            stages.append(packet.stage)
    assert stages == [
        Stage.NORMAL_FIRST_HALF_PRE,
        Stage.NORMAL_FIRST_HALF,
        Stage.NORMAL_HALF_TIME,
        Stage.NORMAL_SECOND_HALF_PRE,
        Stage.NORMAL_SECOND_HALF,
        Stage.POST_GAME,
    ]
    kickoffs = [command for command, _ in commands(packets) if command.name.startswith("PREPARE_KICKOFF")]
    assert kickoffs == [RefereeCommand.PREPARE_KICKOFF_BLUE, RefereeCommand.PREPARE_KICKOFF_YELLOW]
    assert all(packet.blue_team_on_positive_half for packet in packets), "sides kept"
    assert play(world, gc, 0.5)[-1].command is RefereeCommand.HALT
    counters = [counter for _, counter in commands(packets)]
    assert counters == list(range(len(counters))), "the counter counts every new command"
    half_time = [packet for packet in packets if packet.stage is Stage.NORMAL_HALF_TIME]
    assert half_time[0].command is RefereeCommand.STOP and half_time[0].stage_time_left == pytest.approx(
        2.0, abs=0.1
    )


def test_the_same_play_gives_the_same_bytes() -> None:
    def datagrams() -> list[bytes]:
        world, gc = field(), GameController(FAST)
        out: list[bytes] = []
        for step in range(1200):
            if step == 700:
                world.set_ball(3.0, 0.0, vx=3.0)
            world.step(TICK)
            gc.tick(world)
            out += gc.due(world.time)
        return out

    assert datagrams() == datagrams()


def test_a_bad_match_config_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="half_duration_s"):
        replace(FAST, half_duration_s=0.0)
    with pytest.raises(ConfigError, match="first_kickoff"):
        replace(FAST, first_kickoff=TeamColor.UNKNOWN)
    with pytest.raises(ConfigError, match="blue_goalkeeper"):
        replace(FAST, blue_goalkeeper=16)


@given(
    geometry=st.sampled_from([FieldGeometry.division_a(), FieldGeometry.division_b()]),
    along=st.floats(-1.0, 1.0),
    line=st.sampled_from(["touch", "goal"]),
    sign=st.sampled_from([-1.0, 1.0]),
)
def test_a_restart_point_keeps_off_the_lines_and_the_defense_areas(
    geometry: FieldGeometry, along: float, line: str, sign: float
) -> None:
    if line == "touch":
        x, y = along * (geometry.half_length + 0.1), sign * (geometry.half_width + 0.03)
    else:
        x, y = sign * (geometry.half_length + 0.03), along * (geometry.half_width + 0.1)
    px, py = restart_point(geometry, x, y)
    assert abs(px) <= geometry.half_length - LINE_MARGIN + 1e-9
    assert abs(py) <= geometry.half_width - LINE_MARGIN + 1e-9
    for side in (1.0, -1.0):  # each defense area spans x in [L - depth, L] on its side, |y| <= width / 2
        length, depth = geometry.half_length, geometry.penalty_area_depth
        dx = max(0.0, length - depth - side * px, side * px - length)
        dy = max(0.0, abs(py) - geometry.penalty_area_width / 2.0)
        assert math.hypot(dx, dy) >= DEFENSE_AREA_MARGIN - 1e-9, (
            f"({px}, {py}) near the {side:+} defense area"
        )


def test_a_game_controller_ticked_late_sends_the_latest_packet_not_a_backlog() -> None:
    world, gc = field(), GameController(FAST)
    world.step(5.0)
    gc.tick(world)
    (packet,) = [decode_referee(datagram) for datagram in gc.due(world.time)]
    assert packet.packet_timestamp == pytest.approx(EPOCH + 5.0)
    assert gc.due(world.time) == [], "handed out once"
