"""The simulated game controller's game events carry what the real one sends: a deterministic unique id, the
origin, the created timestamp and the payload (goal, ball out, too fast in STOP, too close to the kick point,
placement succeeded and failed, no progress), all read back through our Referee decoder."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from robostack.model.game_events import (
    BallLeftField,
    BotTooFastInStop,
    DefenderTooCloseToKickPoint,
    Goal,
    NoProgressInGame,
    PlacementFailed,
    PlacementSucceeded,
)
from robostack.model.world import Side, TeamColor
from robostack.referee.messages import GameEvent, RefereeCommand, RefereeMessage
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from sim import Command, KickKind
from sim.game_controller import AUTOREF, GameController
from tests.sim.test_game_controller import EPOCH, FAST, field, play, until

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE


def events_of(packets: list[RefereeMessage], kind: str) -> list[GameEvent]:
    """Every distinct event of type ``kind`` the packets carried, by id, in order."""
    seen: dict[str | None, GameEvent] = {}
    for packet in packets:
        for event in packet.game_events:
            if event.type == kind:
                seen.setdefault(event.id, event)
    return list(seen.values())


def test_a_goal_carries_scorer_kicker_where_and_how_high():
    world, gc = field(), GameController(FAST)  # blue defends -x (FAST's default sides)
    world.add_robot(YELLOW, 4, -3.5, 0.2, math.pi)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.set_robot(YELLOW, 4, -3.5, 0.0, math.pi)
    world.set_ball(-3.5 - 0.0965 - 0.003, 0.0)
    world.command(YELLOW, Command(4, vx=0.3, kick=KickKind.FLAT, kick_speed=4.0))
    packets = until(world, gc, lambda gc: gc.score[YELLOW] == 1)
    (event,) = events_of(packets, "GOAL")
    payload = event.payload
    assert isinstance(payload, Goal)
    assert (payload.by_team, payload.kicking_team, payload.kicking_bot) == (YELLOW, YELLOW, 4)
    assert payload.location is not None and payload.location[0] == pytest.approx(-4.5, abs=0.05)
    assert payload.kick_location is not None and payload.kick_location[0] == pytest.approx(-3.6, abs=0.1)
    assert payload.max_ball_height is not None and payload.max_ball_height < 0.05  # a flat kick
    assert event.origin == (AUTOREF,) and event.created_timestamp is not None
    assert EPOCH < event.created_timestamp <= EPOCH + world.time
    # through each stack's game state: blue's goal is at -x (FAST), so blue attacks +x and its frame is the
    # vision frame; yellow attacks -x and its frame is turned by 180°
    for color, sign in ((YELLOW, -1.0), (BLUE, 1.0)):
        machine = GameStateMachine(GameStateConfig(our_color=color))
        with_goal = next(p for p in packets if any(e.type == "GOAL" for e in p.game_events))
        machine.update(with_goal, 0.0)
        (report,) = [r for r in machine.state(0.0).game_events if r.type == "GOAL"]
        assert isinstance(report.payload, Goal)
        assert report.payload.by_team is (Side.US if color is YELLOW else Side.THEM)
        assert report.payload.location is not None
        assert report.payload.location[0] == pytest.approx(sign * payload.location[0])


def test_ball_out_names_the_team_and_robot_that_touched_it_last_and_where_it_crossed():
    world, gc = field(), GameController(FAST)
    world.add_robot(BLUE, 3, 1.0, -1.0, math.pi / 2)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.set_robot(BLUE, 3, 1.0, 2.3, math.pi / 2)
    world.set_ball(1.0, 2.3 + 0.0965 + 0.003)
    world.command(BLUE, Command(3, vx=0.5, kick=KickKind.FLAT, kick_speed=3.0))
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.STOP)
    (event,) = events_of(packets, "BALL_LEFT_FIELD_TOUCH_LINE")
    assert isinstance(event.payload, BallLeftField)
    assert (event.payload.by_team, event.payload.by_bot) == (BLUE, 3)
    assert event.payload.location is not None
    assert event.payload.location[1] == pytest.approx(world.geometry.half_width, abs=0.05)


def test_ids_are_unique_and_the_same_in_every_run():
    def run() -> list[str | None]:
        world, gc = field(), GameController(FAST)
        world.add_robot(BLUE, 2, -2.0, -2.0)
        until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
        packets = []
        for y in (5.0, -5.0, 5.0):  # three balls out, each nobody's
            world.set_ball(0.0, 0.0, vy=y)
            packets += until(world, gc, lambda gc: gc.command is RefereeCommand.STOP)
            packets += until(world, gc, lambda gc: gc.command in (RefereeCommand.DIRECT_FREE_BLUE,
                                                                   RefereeCommand.DIRECT_FREE_YELLOW))  # fmt: skip
        return [event.id for packet in packets for event in packet.game_events]

    ids = run()
    assert ids == run()
    assert len(set(ids)) == 3 and None not in ids


def test_a_robot_too_fast_in_stop_is_reported_once_per_stoppage():
    world, gc = field(), GameController(replace(FAST, stop_time_s=4.0))
    world.add_robot(BLUE, 2, -2.0, -2.0)

    def race(world):
        world.set_robot(BLUE, 2, -2.0, -2.0, 0.0, vx=2.0)

    packets = play(world, gc, 0.5 + 3.5, race)
    (event,) = events_of(packets, "BOT_TOO_FAST_IN_STOP")
    assert isinstance(event.payload, BotTooFastInStop)
    assert (event.payload.by_team, event.payload.by_bot) == (BLUE, 2)
    assert event.payload.speed == pytest.approx(2.0, abs=0.1) and event.payload.location is not None


def test_a_defender_at_the_kick_point_is_reported_and_a_kick_not_taken_is_no_progress():
    world, gc = field(), GameController(FAST)
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.set_ball(0.0, 0.0, vy=5.0)  # out over the +y touch line, nobody's: the half's defender restarts
    until(
        world,
        gc,
        lambda gc: gc.command in (RefereeCommand.DIRECT_FREE_BLUE, RefereeCommand.DIRECT_FREE_YELLOW),
    )
    kicker = YELLOW if gc.command is RefereeCommand.DIRECT_FREE_YELLOW else BLUE
    defender = BLUE if kicker is YELLOW else YELLOW
    ball = world.truth().ball
    assert ball is not None
    world.add_robot(defender, 5, ball.x + 0.3, ball.y - 0.1)
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.FORCE_START)
    (close,) = events_of(packets, "DEFENDER_TOO_CLOSE_TO_KICK_POINT")
    assert isinstance(close.payload, DefenderTooCloseToKickPoint)
    assert (close.payload.by_team, close.payload.by_bot) == (defender, 5)
    assert close.payload.distance == pytest.approx(math.hypot(0.3, 0.1), abs=0.01)
    (stuck,) = events_of(packets, "NO_PROGRESS_IN_GAME")
    assert isinstance(stuck.payload, NoProgressInGame)
    assert stuck.payload.time == pytest.approx(10.0, abs=0.02)  # Division B's free-kick time
    assert stuck.payload.location == pytest.approx((ball.x, ball.y), abs=0.01)


def test_placements_report_success_and_failure():
    world, gc = field(), GameController(replace(FAST, auto_placement=False, placement_time_s=2.0))
    until(world, gc, lambda gc: gc.command is RefereeCommand.NORMAL_START)
    world.add_robot(BLUE, 1, 2.0, 2.0)
    world.set_ball(-4.0, -1.0, vx=-2.0, vy=-2.0)
    placing = until(world, gc, lambda gc: gc.command is RefereeCommand.BALL_PLACEMENT_BLUE)[-1]
    assert placing.designated_position is not None
    x, y = placing.designated_position
    world.set_ball(x + 0.05, y)
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.DIRECT_FREE_BLUE)
    (done,) = events_of(packets, "PLACEMENT_SUCCEEDED")
    assert isinstance(done.payload, PlacementSucceeded) and done.payload.by_team is BLUE
    assert done.payload.precision == pytest.approx(0.05, abs=1e-6)
    assert done.payload.time_taken is not None and 0.0 < done.payload.time_taken < 1.0
    world.set_ball(0.0, 0.0, vy=5.0)  # out again, over +y: yellow defends? whoever it is, nobody places it
    packets = until(world, gc, lambda gc: gc.command in (RefereeCommand.DIRECT_FREE_BLUE,
                                                          RefereeCommand.DIRECT_FREE_YELLOW) and
                    gc.command_counter > packets[-1].command_counter)  # fmt: skip
    (failed,) = events_of(packets, "PLACEMENT_FAILED")
    assert isinstance(failed.payload, PlacementFailed) and failed.payload.remaining_distance is not None
    assert failed.payload.remaining_distance > 0.15
