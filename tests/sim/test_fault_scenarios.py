"""Scenarios with faults injected mid-play by a trigger (``StackField.inject``), judged on the physics' truth.

Like tests/sim/test_stack_scenarios.py, each first makes sure it can fail (robots are fast when the fault comes)
and reads as the rule it checks.
"""

from __future__ import annotations

import math

import pytest

from robostack.model.game import GamePhase
from robostack.referee.messages import RefereeCommand
from sim.injection import FaultKind, InjectedFault
from sim.rule_checks import (
    after,
    before,
    during,
    every_robot_slower_than,
    some_robot_faster_than,
    stacks_see,
    within,
)
from sim.scenario import Check, Observation, Scenario, Trigger, run
from sim.stack_field import StackField
from tests.sim.test_stack_scenarios import a_game_in_progress

HALT, FORCE_START = RefereeCommand.HALT, RefereeCommand.FORCE_START
robots_fast = some_robot_faster_than(1.5)
standing_still = every_robot_slower_than(0.05)


def restart_the_game_controller(field: StackField) -> None:
    """At the next Referee packet (10 Hz), so that its HALT goes out at the restart."""
    field.inject(InjectedFault(FaultKind.GC_RESTART, math.ceil(field.time * 10.0 - 1e-6) / 10.0))


def test_within_2_s_of_a_restarted_game_controllers_halt_every_robot_stands_until_play_resumes() -> None:
    scenario: Scenario[StackField] = Scenario(
        "the game controller restarts mid-play; it resumes 3 s later (STOP), then FORCE_START",
        setup=a_game_in_progress,
        triggers=[Trigger(robots_fast, then=restart_the_game_controller)],
        eventually=[
            before(HALT, robots_fast),
            within(2.0, of=HALT, check=standing_still),
            after(FORCE_START, stacks_see(GamePhase.RUNNING)),
        ],
        always=[during(HALT, standing_still, from_s=2.0)],
        timeout=10.0,
    )
    with StackField.two_v_two(1) as field:
        result = run(scenario, field)
        (report,) = field.fault_reports()
    assert result.passed, result.explain()
    assert report.worst.commands_stopped_after_s is not None and report.worst.commands_stopped_after_s <= 0.01


@pytest.mark.slow
def test_during_a_vision_outage_every_robot_stands_within_the_braking_time_and_drives_again_after() -> None:
    outage_s = 2.0
    struck: list[float] = []

    def strike(field: StackField) -> None:
        struck.append(field.time)
        field.inject(InjectedFault(FaultKind.VISION_OUTAGE, field.time, outage_s))

    def blind(seen: Observation) -> bool:
        return bool(struck) and struck[0] + 1.5 <= seen.time < struck[0] + outage_s

    def moving_again(seen: Observation) -> bool:
        back = bool(struck) and seen.time > struck[0] + outage_s + 0.5
        return back and some_robot_faster_than(0.5).holds(seen)

    scenario: Scenario[StackField] = Scenario(
        "every camera silent for 2 s mid-play",
        setup=a_game_in_progress,
        triggers=[Trigger(robots_fast, then=strike)],
        eventually=[
            Check("fast when vision goes", lambda seen: not struck and robots_fast.holds(seen)),
            Check("moving again after vision is back", moving_again),
        ],
        always=[
            Check(
                "standing still from 1.5 s into the outage",
                lambda seen: not blind(seen) or standing_still.holds(seen),
            )
        ],
        timeout=8.0,
    )
    with StackField.two_v_two(2) as field:
        result = run(scenario, field)
    assert result.passed, result.explain()
