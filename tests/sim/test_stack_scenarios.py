"""Scenarios over the whole stack: both teams' pipelines, the cameras, the game controller and the radio in one
process (sim/stack_field.py), judged on the physics' truth and the referee's calls (sim/rule_checks.py).

Each scenario first makes sure it can fail — robots really are fast when HALT or STOP comes — and names the rule
it checks. They read only the field, the referee and the stacks' game state, never a team's insides, so they run
unchanged against any team that the pipeline takes.
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

from robostack.model.game import GamePhase
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.match import other
from sim.rule_checks import (
    PREPARE_KICKOFF,
    after,
    all_of,
    at,
    ball_untouched_during,
    before,
    called,
    during,
    every_robot_away_from_ball,
    every_robot_away_from_centre,
    every_robot_slower_than,
    goal_counted,
    kickoff_formation,
    kickoff_taken,
    last_call_in,
    never_called,
    no_robot_faster_than,
    seconds_into,
    some_robot_faster_than,
    stacks_see,
    within,
)
from sim.scenario import Check, MatchView, Scenario, Trigger, run
from sim.stack_field import StackField

HALT, STOP = RefereeCommand.HALT, RefereeCommand.STOP
NORMAL_START, FORCE_START = RefereeCommand.NORMAL_START, RefereeCommand.FORCE_START
YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE
SEEDS = [1, 2]

robots_fast = some_robot_faster_than(1.5)
standing_still = every_robot_slower_than(0.05)


def keeping_stop_of(team: TeamColor | None) -> Check:
    """STOP's two rules for every robot, or for every robot of ``team``."""
    return all_of(no_robot_faster_than(1.5, team), every_robot_away_from_ball(0.5, team))


keeping_stop = keeping_stop_of(None)
game_runs = stacks_see(GamePhase.RUNNING)


def game_running(view: MatchView) -> bool:
    return all(phase is GamePhase.RUNNING for phase in view.phases.values())


def a_game_in_progress(field: StackField) -> None:
    """Setup: the first kickoff is taken and both stacks see the game running."""
    field.play_until(game_running, timeout=15.0)


def referee_calls(command: RefereeCommand) -> Callable[[StackField], None]:
    return lambda field: field.call(command)


def ball_rolls_into_the_goal_of(team: TeamColor) -> Callable[[StackField], None]:
    """A shot nobody can stop: the ball 5 cm before ``team``'s goal line, off the keeper, rolling in at 2 m/s."""

    def shoot(field: StackField) -> None:
        config, half_length = field.match.game_controller.config, field.world.geometry.half_length
        sign = 1.0 if config.goal_team(positive_x=True) is team else -1.0
        field.world.set_ball(sign * (half_length - 0.05), 0.3, vx=sign * 2.0)

    return shoot


@pytest.mark.parametrize("seed", SEEDS)
def test_within_2_s_of_halt_every_robot_is_below_0_05_m_s_and_stays_there_until_play_resumes(
    seed: int,
) -> None:
    scenario: Scenario[StackField] = Scenario(
        "HALT mid-play, FORCE_START 4 s later",
        setup=a_game_in_progress,
        triggers=[
            Trigger(robots_fast, then=referee_calls(HALT)),
            Trigger(seconds_into(HALT, 4.0), then=referee_calls(FORCE_START)),
        ],
        eventually=[
            before(HALT, robots_fast),
            within(2.0, of=HALT, check=standing_still),
            after(FORCE_START, game_runs),
            after(FORCE_START, some_robot_faster_than(0.5)),
        ],
        always=[during(HALT, standing_still, from_s=2.0)],
        timeout=10.0,
    )
    with StackField.two_v_two(seed) as field:
        result = run(scenario, field)
    assert result.passed, result.explain()
    halt = last_call_in(result.events, HALT)
    assert halt is not None
    assert (
        result.passed_at[within(2.0, of=HALT, check=standing_still).name] - halt.time < 1.0
    )  # brakes in < 1 s


def lineup(name: str) -> dict[TeamColor, Team] | None:
    """The teams of a scenario: the default (baseline against baseline), or the order-based team as yellow."""
    return {YELLOW: OrderedTeam(), BLUE: BaselineTeam()} if name == "order" else None


@pytest.mark.parametrize(
    ("seed", "teams", "checked", "camera"),
    [
        *((seed, "baseline", None, "realistic") for seed in SEEDS),
        # The order-based lineup, each team on its own: the order-based team shoots at blue's keeper when STOP
        # comes, and the safety layer steps the keeper out of the ball's path rather than backing it along the
        # path into its goal, where it could not get 0.5 m off the ball in time (issue 10).
        *((seed, "order", YELLOW, "realistic") for seed in SEEDS),
        *((seed, "order", BLUE, "realistic") for seed in SEEDS),
        # Under the harsh camera (10 mm noise, 60 ms, a fifth of the detections lost) the safety layer's ball
        # distance grows with the tracker's uncertainty (issue 10).
        (3, "baseline", None, "harsh"),
        (1, "order", None, "harsh"),
    ],
)
def test_from_2_s_after_stop_every_robot_keeps_below_1_5_m_s_and_0_5_m_from_the_ball(
    seed: int, teams: str, checked: TeamColor | None, camera: str
) -> None:
    keeping = keeping_stop_of(checked)
    scenario: Scenario[StackField] = Scenario(
        "STOP mid-play, FORCE_START 4 s later",
        setup=a_game_in_progress,
        triggers=[
            Trigger(robots_fast, then=referee_calls(STOP)),
            Trigger(seconds_into(STOP, 4.0), then=referee_calls(FORCE_START)),
        ],
        eventually=[
            before(STOP, robots_fast),
            within(2.0, of=STOP, check=keeping),
            after(FORCE_START, game_runs),
        ],
        always=[during(STOP, keeping, from_s=2.0)],
        timeout=10.0,
    )
    with StackField.two_v_two(seed, lineup(teams), camera=camera) as field:
        result = run(scenario, field)
        counted = (
            field.match.result().rule_violations
            if checked is None
            else field.match.game_controller.team_rule_violations[checked]
        )
        assert counted == {"stop_distance": 0}  # the referee agrees
    assert result.passed, result.explain()


@pytest.mark.parametrize("seed", SEEDS)
def test_the_kickoff_team_kicks_off_within_10_s_and_the_game_runs(seed: int) -> None:
    with StackField.two_v_two(seed) as field:
        kicker = field.match.game_controller.config.first_kickoff
        scenario: Scenario[StackField] = Scenario(
            f"the first kickoff, {kicker.name}'s",
            setup=lambda field: None,
            eventually=[
                at(NORMAL_START, kickoff_formation(kicker)),
                kickoff_taken(kicker),
                after(NORMAL_START, game_runs),
            ],
            always=[ball_untouched_during(PREPARE_KICKOFF[kicker]), never_called(FORCE_START)],
            timeout=12.0,
        )
        result = run(scenario, field)
    assert result.passed, result.explain()


@pytest.mark.parametrize(("scorer", "seed"), [(YELLOW, 1), (BLUE, 2)])
def test_after_a_goal_the_other_team_kicks_off(scorer: TeamColor, seed: int) -> None:
    kicker = other(scorer)
    scenario: Scenario[StackField] = Scenario(
        f"{scorer.name} scores, {kicker.name} kicks off",
        setup=a_game_in_progress,
        # The game controller puts the ball on the centre mark at the goal: not onto a robot.
        triggers=[Trigger(every_robot_away_from_centre(0.5), then=ball_rolls_into_the_goal_of(kicker))],
        eventually=[
            goal_counted(scorer),
            called(PREPARE_KICKOFF[kicker]),
            at(NORMAL_START, kickoff_formation(kicker)),
            kickoff_taken(kicker),
            after(NORMAL_START, game_runs),
        ],
        always=[
            never_called(PREPARE_KICKOFF[scorer]),
            during(STOP, keeping_stop, from_s=2.0),
            ball_untouched_during(PREPARE_KICKOFF[kicker]),
            never_called(FORCE_START),
        ],
        timeout=15.0,
    )
    with StackField.two_v_two(seed) as field:
        result = run(scenario, field)
    assert result.passed, result.explain()
