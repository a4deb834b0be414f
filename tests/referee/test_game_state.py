"""The GameState machine, read like the rules: a command, what the robots may do, and when play begins."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.errors import ConfigError
from robostack.model.game import GamePhase
from robostack.model.rules import Division
from robostack.model.world import Side, TeamColor
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage, TeamInfo
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from tests.budgets import budgets


class Referee:
    """A scripted game controller: each ``send`` issues a new command; ``repeat`` resends the last packet."""

    def __init__(self, machine: GameStateMachine, **fields: object) -> None:
        self.machine, self.fields = machine, fields
        self.counter, self.t = 0, 100.0
        self.last: RefereeMessage | None = None

    def send(self, command: RefereeCommand, now: float, **fields: object) -> None:
        self.counter += 1
        self.t += 0.1
        merged = {**self.fields, **fields}
        self.last = RefereeMessage(self.t, Stage.NORMAL_FIRST_HALF, command, self.counter, self.t, **merged)  # type: ignore[arg-type]
        self.machine.update(self.last, now)

    def repeat(self, now: float) -> None:
        assert self.last is not None
        self.t += 0.1
        self.last = replace(self.last, packet_timestamp=self.t)
        self.machine.update(self.last, now)


@pytest.fixture
def machine() -> GameStateMachine:
    return GameStateMachine(GameStateConfig(our_color=TeamColor.BLUE))


@pytest.fixture
def referee(machine: GameStateMachine) -> Referee:
    return Referee(machine)


def test_before_any_referee_packet_robots_halt(machine: GameStateMachine) -> None:
    state = machine.state(0.0)
    assert state.phase is GamePhase.HALT
    assert state.max_speed == 0.0


def test_our_kickoff_runs_once_the_ball_moved_five_centimetres(
    machine: GameStateMachine, referee: Referee
) -> None:
    machine.observe_ball(0.0, 0.0, 0.0)
    referee.send(RefereeCommand.STOP, 1.0)
    assert machine.state(1.0).phase is GamePhase.STOP
    referee.send(RefereeCommand.PREPARE_KICKOFF_BLUE, 2.0)
    state = machine.state(2.0)
    assert (state.phase, state.side, state.ready) == (GamePhase.PREPARE_KICKOFF, Side.US, False)
    referee.send(RefereeCommand.NORMAL_START, 3.0)
    state = machine.state(3.0)
    assert (state.phase, state.side, state.ready, state.running) == (GamePhase.KICKOFF, Side.US, True, False)
    machine.observe_ball(0.04, 0.0, 3.2)
    assert machine.state(3.2).phase is GamePhase.KICKOFF
    machine.observe_ball(0.06, 0.0, 3.3)
    assert machine.state(3.3).phase is GamePhase.RUNNING
    assert machine.state(3.3).max_speed == math.inf


def test_at_any_kickoff_only_the_kicker_enters_the_centre_circle(
    machine: GameStateMachine, referee: Referee
) -> None:
    referee.send(RefereeCommand.PREPARE_KICKOFF_YELLOW, 1.0)
    state = machine.state(1.0)
    assert (state.side, state.ball_distance) == (Side.THEM, 0.5)
    referee.send(RefereeCommand.PREPARE_KICKOFF_BLUE, 2.0)
    state = machine.state(2.0)
    assert (state.side, state.ball_distance) == (Side.US, 0.5)


def test_a_kickoff_nobody_takes_is_running_after_ten_seconds(
    machine: GameStateMachine, referee: Referee
) -> None:
    machine.observe_ball(0.0, 0.0, 0.0)
    referee.send(RefereeCommand.PREPARE_KICKOFF_YELLOW, 1.0)
    referee.send(RefereeCommand.NORMAL_START, 2.0)
    assert machine.state(11.9).phase is GamePhase.KICKOFF
    assert machine.state(12.0).phase is GamePhase.RUNNING


@pytest.mark.parametrize(("division", "timeout"), [(Division.A, 5.0), (Division.B, 10.0)])
def test_a_free_kick_is_running_after_the_division_timeout(division: Division, timeout: float) -> None:
    machine = GameStateMachine(GameStateConfig(our_color=TeamColor.BLUE, division=division))
    referee = Referee(machine)
    machine.observe_ball(1.0, 1.0, 0.0)
    referee.send(RefereeCommand.DIRECT_FREE_YELLOW, 1.0)
    state = machine.state(1.0 + timeout - 0.01)
    assert (state.phase, state.side, state.ball_distance) == (GamePhase.FREE_KICK, Side.THEM, 0.5)
    assert machine.state(1.0 + timeout).phase is GamePhase.RUNNING


def test_the_ball_reference_is_where_it_lay_when_the_command_came(
    machine: GameStateMachine, referee: Referee
) -> None:
    machine.observe_ball(1.0, 1.0, 0.0)
    machine.observe_ball(2.0, 1.0, 0.5)  # it rolled before the free kick was given
    referee.send(RefereeCommand.DIRECT_FREE_BLUE, 1.0)
    machine.observe_ball(2.03, 1.0, 1.1)
    assert machine.state(1.1).phase is GamePhase.FREE_KICK
    assert machine.state(1.1).ball_distance == 0.0  # ours: our other robots need not keep away
    machine.observe_ball(2.0, 1.06, 1.2)
    assert machine.state(1.2).phase is GamePhase.RUNNING


def test_a_penalty_runs_when_the_ball_moves_and_not_by_time(
    machine: GameStateMachine, referee: Referee
) -> None:
    machine.observe_ball(4.0, 0.0, 0.0)
    referee.send(RefereeCommand.PREPARE_PENALTY_BLUE, 1.0)
    assert machine.state(1.0).ball_distance == 1.0
    referee.send(RefereeCommand.NORMAL_START, 2.0)
    assert machine.state(30.0).phase is GamePhase.PENALTY
    machine.observe_ball(4.1, 0.0, 30.0)
    assert machine.state(30.0).phase is GamePhase.RUNNING


def test_halt_stops_and_stop_limits(machine: GameStateMachine, referee: Referee) -> None:
    referee.send(RefereeCommand.FORCE_START, 1.0)
    assert machine.state(1.0).phase is GamePhase.RUNNING
    referee.send(RefereeCommand.HALT, 2.0)
    assert (machine.state(2.0).phase, machine.state(2.0).max_speed) == (GamePhase.HALT, 0.0)
    referee.send(RefereeCommand.STOP, 3.0)
    assert (machine.state(3.0).max_speed, machine.state(3.0).ball_distance) == (1.5, 0.5)


def test_ball_placement_target_is_in_our_frame(machine: GameStateMachine, referee: Referee) -> None:
    # We are blue and blue's goal is at +x: we attack −x, so the target turns half a turn.
    referee.send(
        RefereeCommand.BALL_PLACEMENT_YELLOW,
        1.0,
        designated_position=(1.0, -2.0),
        blue_team_on_positive_half=True,
    )
    state = machine.state(1.0)
    assert (state.phase, state.side) == (GamePhase.BALL_PLACEMENT, Side.THEM)
    assert state.we_attack_positive_x is False
    assert state.ball_placement_target == (-1.0, 2.0)
    assert (state.max_speed, state.ball_distance) == (1.5, 0.5)
    referee.send(
        RefereeCommand.BALL_PLACEMENT_BLUE,
        2.0,
        designated_position=(1.0, -2.0),
        blue_team_on_positive_half=False,
    )
    state = machine.state(2.0)
    assert (state.side, state.ball_placement_target, state.max_speed) == (Side.US, (1.0, -2.0), math.inf)


def test_repeated_packets_do_not_restart_a_command(machine: GameStateMachine, referee: Referee) -> None:
    machine.observe_ball(0.0, 0.0, 0.0)
    referee.send(RefereeCommand.DIRECT_FREE_BLUE, 1.0)
    machine.observe_ball(0.1, 0.0, 1.5)
    assert machine.state(1.5).phase is GamePhase.RUNNING
    for step in range(5):
        referee.repeat(1.6 + step * 0.1)
    assert machine.state(2.1).phase is GamePhase.RUNNING
    assert machine.state(2.1).since == 1.0


def test_the_command_counter_wraps(machine: GameStateMachine, referee: Referee) -> None:
    referee.counter = 2**32 - 2
    referee.send(RefereeCommand.STOP, 1.0)  # counter 2**32 - 1
    referee.send(RefereeCommand.FORCE_START, 2.0)  # counter 2**32: on the wire, 0
    assert machine.state(2.0).phase is GamePhase.RUNNING
    assert referee.last is not None
    machine.update(replace(referee.last, command_counter=0, packet_timestamp=referee.t + 0.1), 2.1)
    assert machine.state(2.1).since == 2.0


def test_a_stale_packet_is_dropped_and_a_controller_whose_clock_moved_taken(
    machine: GameStateMachine, referee: Referee
) -> None:
    referee.send(RefereeCommand.STOP, 1.0)
    old = RefereeMessage(50.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.FORCE_START, 99, 50.0)
    machine.update(old, 1.1)
    assert machine.state(1.1).phase is GamePhase.STOP
    assert machine.stats["referee_time_backwards"] == 1
    for step in range(9):
        machine.update(replace(old, packet_timestamp=50.0 + step * 0.1), 1.2 + step * 0.1)
    assert machine.stats["referee_restarted"] == 1
    assert machine.state(2.2).phase is GamePhase.RUNNING


def test_a_restarted_game_controller_halts_us_with_its_first_packet(
    machine: GameStateMachine, referee: Referee
) -> None:
    """A restart starts the timestamps and the counter again and begins with HALT: taken at once, and the
    restarted stream is followed from there (no packet of it dropped)."""
    referee.send(RefereeCommand.FORCE_START, 1.0)
    restarted = RefereeMessage(0.5, Stage.NORMAL_FIRST_HALF, RefereeCommand.HALT, 0, 0.5)
    machine.update(restarted, 1.1)
    assert machine.state(1.1).phase is GamePhase.HALT
    machine.update(
        replace(restarted, packet_timestamp=0.6, command=RefereeCommand.STOP, command_counter=1), 1.2
    )
    assert machine.state(1.2).phase is GamePhase.STOP
    machine.update(
        replace(restarted, packet_timestamp=0.7, command=RefereeCommand.FORCE_START, command_counter=2), 1.3
    )
    assert machine.state(1.3).phase is GamePhase.RUNNING
    assert machine.stats["referee_time_backwards"] == 1  # the HALT itself; the rest follows it


@pytest.mark.parametrize("counter_clash", [False, True])
def test_one_datagram_stamped_in_the_future_neither_blinds_us_nor_delays_a_halt(
    machine: GameStateMachine, referee: Referee, counter_clash: bool
) -> None:
    referee.send(RefereeCommand.FORCE_START, 1.0)
    assert referee.last is not None
    future = replace(
        referee.last, packet_timestamp=referee.t + 3600.0, command=RefereeCommand.DIRECT_FREE_YELLOW
    )
    machine.update(future, 1.05)
    assert machine.stats["referee_time_ahead"] == 1
    assert machine.state(1.05).phase is GamePhase.RUNNING  # dropped: the stream did not follow it
    if counter_clash:  # the HALT reuses the running command's counter: still a HALT
        assert referee.last is not None
        referee.t += 0.1
        machine.update(replace(referee.last, packet_timestamp=referee.t, command=RefereeCommand.HALT), 1.1)
    else:
        referee.send(RefereeCommand.HALT, 1.1)
    assert machine.state(1.1).phase is GamePhase.HALT


def test_a_replayed_halt_halts_and_the_stream_goes_on(machine: GameStateMachine, referee: Referee) -> None:
    referee.send(RefereeCommand.HALT, 1.0)
    halt = referee.last
    referee.send(RefereeCommand.FORCE_START, 2.0)
    assert halt is not None
    machine.update(halt, 2.05)  # late or replayed: stopping on it is safe
    assert machine.state(2.05).phase is GamePhase.HALT
    assert machine.stats["referee_stop_taken"] == 1
    referee.repeat(2.1)  # the next real packet resumes what runs
    assert machine.state(2.1).phase is GamePhase.RUNNING


def test_a_new_game_controller_instance_is_taken_at_once(machine: GameStateMachine, referee: Referee) -> None:
    referee.send(RefereeCommand.FORCE_START, 1.0, source_identifier="gc-1")
    machine.update(
        RefereeMessage(5.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 1, 5.0, source_identifier="gc-2"),
        1.1,
    )
    assert machine.state(1.1).phase is GamePhase.STOP


def test_our_team_found_by_name_follows_a_colour_swap() -> None:
    machine = GameStateMachine(GameStateConfig(our_name="RoboStack"))
    referee = Referee(machine)
    us, them = (
        TeamInfo(name="robostack", score=2, goalkeeper=1),
        TeamInfo(name="TIGERs", score=1, goalkeeper=0),
    )
    referee.send(RefereeCommand.DIRECT_FREE_YELLOW, 1.0, yellow=us, blue=them)
    state = machine.state(1.0)
    assert (state.our_color, state.side, state.our_score, state.their_score) == (
        TeamColor.YELLOW,
        Side.US,
        2,
        1,
    )
    assert (state.our_goalkeeper, state.their_name) == (1, "TIGERs")
    referee.send(RefereeCommand.DIRECT_FREE_YELLOW, 2.0, yellow=them, blue=us)
    assert (machine.state(2.0).our_color, machine.state(2.0).side) == (TeamColor.BLUE, Side.THEM)


def test_an_unknown_team_name_is_counted_and_set_pieces_treated_as_theirs() -> None:
    machine = GameStateMachine(GameStateConfig(our_name="robostack"))
    Referee(machine).send(
        RefereeCommand.DIRECT_FREE_BLUE, 1.0, yellow=TeamInfo(name="a"), blue=TeamInfo(name="b")
    )
    state = machine.state(1.0)
    assert (state.side, state.ball_distance) == (None, 0.5)
    assert machine.stats["our_team_not_found"] == 1


def test_which_way_we_attack_comes_from_config_until_the_referee_says(machine: GameStateMachine) -> None:
    machine = GameStateMachine(GameStateConfig(our_color=TeamColor.YELLOW, we_attack_positive_x=False))
    referee = Referee(machine)
    referee.send(RefereeCommand.STOP, 1.0)
    assert machine.state(1.0).we_attack_positive_x is False
    referee.send(RefereeCommand.STOP, 2.0, blue_team_on_positive_half=True)
    assert machine.state(2.0).we_attack_positive_x is True


@pytest.mark.parametrize(
    ("command", "phase", "side"),
    [
        (RefereeCommand.GOAL_BLUE, GamePhase.STOP, None),
        (RefereeCommand.INDIRECT_FREE_YELLOW, GamePhase.FREE_KICK, Side.THEM),
        (RefereeCommand.TIMEOUT_BLUE, GamePhase.TIMEOUT, Side.US),
        (RefereeCommand.NORMAL_START, GamePhase.RUNNING, None),
    ],
)
def test_deprecated_and_odd_commands(
    machine: GameStateMachine, referee: Referee, command: RefereeCommand, phase: GamePhase, side: Side | None
) -> None:
    referee.send(RefereeCommand.STOP, 0.5)
    referee.send(command, 1.0)
    state = machine.state(1.0)
    assert (state.phase, state.side) == (phase, side)


def test_halt_keeps_a_prepared_kickoff(machine: GameStateMachine, referee: Referee) -> None:
    referee.send(RefereeCommand.PREPARE_KICKOFF_YELLOW, 1.0)
    referee.send(RefereeCommand.HALT, 2.0)
    referee.send(RefereeCommand.NORMAL_START, 3.0)
    assert (machine.state(3.0).phase, machine.state(3.0).side) == (GamePhase.KICKOFF, Side.THEM)


@pytest.mark.parametrize("kwargs", [{}, {"our_color": TeamColor.BLUE, "our_name": "x"}, {"our_name": " "}])
def test_the_config_names_our_team_exactly_once(kwargs: dict[str, object]) -> None:
    with pytest.raises(ConfigError):
        GameStateConfig(**kwargs)  # type: ignore[arg-type]


def test_absurd_times_and_balls_are_counted(machine: GameStateMachine) -> None:
    machine.update(RefereeMessage(math.nan, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 1, 0.0), 1.0)
    machine.update(RefereeMessage(1.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 1, 0.0), math.inf)
    machine.observe_ball(math.nan, 0.0, 1.0)
    assert machine.stats["non_finite"] == 3
    assert machine.state(1.0).phase is GamePhase.HALT


messages = st.builds(
    RefereeMessage,
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(Stage),
    st.sampled_from(RefereeCommand),
    st.integers(0, 2**33),
    st.floats(allow_nan=True),
    st.builds(TeamInfo, st.sampled_from(["", "robostack", "other"])),
    st.builds(TeamInfo, st.sampled_from(["", "robostack", "other"])),
    designated_position=st.one_of(st.none(), st.tuples(st.floats(), st.floats())),
    blue_team_on_positive_half=st.one_of(st.none(), st.booleans()),
    source_identifier=st.one_of(st.none(), st.sampled_from(["a", "b"])),
)


@budgets(quick=40, long=2000)
def test_the_machine_never_raises_and_halt_always_means_standstill(budget: int) -> None:
    @settings(max_examples=budget)
    @given(st.lists(st.tuples(messages, st.floats(0.0, 100.0), st.floats(-7.0, 7.0)), max_size=25))
    def hostile(stream: list[tuple[RefereeMessage, float, float]]) -> None:
        machine = GameStateMachine(GameStateConfig(our_name="robostack"))
        for message, now, ball_x in stream:
            machine.update(message, now)
            machine.observe_ball(ball_x, 0.0, now)
            state = machine.state(now)
            if state.phase is GamePhase.HALT:
                assert state.max_speed == 0.0
            assert state.max_speed >= 0.0 and state.ball_distance >= 0.0
        final = RefereeMessage(
            1e12, Stage.NORMAL_FIRST_HALF, RefereeCommand.HALT, 7, 1e12, source_identifier="c"
        )
        machine.update(final, 200.0)
        assert (machine.state(200.0).phase, machine.state(200.0).max_speed) == (GamePhase.HALT, 0.0)

    hostile()
