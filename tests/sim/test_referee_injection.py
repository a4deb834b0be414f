"""The operator's commands injected into the simulated game controller mid-play: real packets, new counters, the
match flow around them kept, and nothing changed when nothing is injected."""

from __future__ import annotations

import math

import pytest

from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from sim import SimWorld, StepError
from sim.events import RefereeCall
from sim.game_controller import GameController
from tests.sim.test_game_controller import EPOCH, FAST, commands, field, play, until

HALT, STOP = RefereeCommand.HALT, RefereeCommand.STOP
NORMAL_START, FORCE_START = RefereeCommand.NORMAL_START, RefereeCommand.FORCE_START


def in_play() -> tuple[SimWorld, GameController]:
    """The first kickoff given (NORMAL_START, counter 3) at 4.5 s with FAST's times."""
    world, gc = field(), GameController(FAST)
    until(world, gc, lambda gc: gc.command is NORMAL_START)
    return world, gc


def test_halt_mid_play_goes_out_with_a_new_counter_holds_and_force_start_resumes() -> None:
    world, gc = in_play()
    gc.pop_calls()
    halt_at = world.time + 0.5
    gc.inject(HALT, at=halt_at)
    gc.inject(FORCE_START, at=halt_at + 5.0)  # far longer than any stoppage the flow would end by itself
    packets = play(world, gc, 4.0)
    assert commands(packets)[-2:] == [(NORMAL_START, 3), (HALT, 4)]
    halt_packet = next(packet for packet in packets if packet.command is HALT)
    assert halt_packet.command_timestamp == pytest.approx(EPOCH + halt_at, abs=1e-6)
    packets = play(world, gc, 2.0)
    assert commands(packets) == [(HALT, 4), (FORCE_START, 5)]
    assert [(call.command, call.counter) for call in gc.pop_calls()] == [(HALT, 4), (FORCE_START, 5)]


def test_stop_mid_play_lasts_until_the_next_command_and_counts_robots_too_close() -> None:
    world, gc = in_play()
    world.add_robot(TeamColor.BLUE, 1, 0.2, 0.0, math.pi)  # 0.2 m from the ball, and stays there
    gc.inject(STOP, at=world.time)
    packets = play(world, gc, 6.0)  # twice the flow's stop time
    assert commands(packets)[-1] == (STOP, 4) and gc.command is STOP
    assert gc.rule_violations == {"stop_distance": 1}
    gc.inject(RefereeCommand.DIRECT_FREE_BLUE, at=world.time)
    assert commands(play(world, gc, 0.2))[-1] == (RefereeCommand.DIRECT_FREE_BLUE, 5)


def test_a_halt_during_a_stoppage_keeps_the_restart_that_was_pending() -> None:
    world, gc = in_play()
    half = world.geometry.half_length
    world.set_ball(half - 0.5, 0.0, vx=3.0)  # into yellow's goal: STOP, then yellow's kickoff
    until(world, gc, lambda gc: gc.command is STOP)
    gc.inject(HALT, at=world.time + 1.0)
    gc.inject(STOP, at=world.time + 4.0)
    packets = until(world, gc, lambda gc: gc.command is RefereeCommand.PREPARE_KICKOFF_YELLOW)
    assert [command for command, _ in commands(packets)] == [
        STOP,
        HALT,
        STOP,
        RefereeCommand.PREPARE_KICKOFF_YELLOW,
    ]


def test_with_nothing_injected_yet_the_match_is_the_same() -> None:
    (world, gc), (other_world, injected) = (field(), GameController(FAST)), (field(), GameController(FAST))
    injected.inject(HALT, at=100.0)
    assert play(world, gc, 8.0) == play(other_world, injected, 8.0)
    assert world.truth() == other_world.truth()


def test_every_command_given_is_a_call_with_its_counter() -> None:
    world, gc = field(), GameController(FAST)
    play(world, gc, 5.0)
    calls = gc.pop_calls()
    assert [(call.command, call.counter) for call in calls] == [
        (STOP, 1),
        (RefereeCommand.PREPARE_KICKOFF_YELLOW, 2),
        (NORMAL_START, 3),
    ]
    assert all(isinstance(call, RefereeCall) for call in calls) and gc.pop_calls() == []
    assert calls[-1].time == pytest.approx(gc.command_time)


def test_an_injection_at_no_time_is_refused() -> None:
    with pytest.raises(StepError, match="finite"):
        GameController(FAST).inject(HALT, at=math.nan)


def test_an_injected_ball_placement_sends_its_target_and_lasts_until_the_next_command() -> None:
    world, gc = in_play()
    gc.inject(RefereeCommand.BALL_PLACEMENT_YELLOW, at=world.time, target=(-0.5, 1.0))
    packets = play(world, gc, 6.0)
    placing = [packet for packet in packets if packet.command is RefereeCommand.BALL_PLACEMENT_YELLOW]
    assert placing and all(packet.designated_position == (-0.5, 1.0) for packet in placing)
    assert gc.command is RefereeCommand.BALL_PLACEMENT_YELLOW  # nobody placed it; no restart was pending


@pytest.mark.parametrize(
    ("command", "target"),
    [
        (RefereeCommand.BALL_PLACEMENT_BLUE, None),
        (STOP, (0.0, 0.0)),
        (RefereeCommand.BALL_PLACEMENT_BLUE, (0.0, math.inf)),
    ],
)
def test_a_placement_without_its_target_or_a_target_without_a_placement_is_refused(
    command: RefereeCommand, target: tuple[float, float] | None
) -> None:
    with pytest.raises(StepError, match="target"):
        GameController(FAST).inject(command, at=0.0, target=target)
