"""The scenario harness itself: bounded runs, first violations, holds, and failure reports."""

from __future__ import annotations

import pytest

from robostack.model.world import FieldGeometry, TeamColor
from sim import Command, GoalSide, SimWorld
from sim.field import penalty_area_at
from sim.scenario import Check, Scenario, Trigger, robot_inside, robot_near, run

BLUE = TeamColor.BLUE


def world_b() -> SimWorld:
    return SimWorld(FieldGeometry.division_b())


def test_a_scenario_that_cannot_pass_stops_at_its_timeout_and_names_what_never_held():
    scenario: Scenario[SimWorld] = Scenario(
        "stand still, expect to arrive",
        setup=lambda world: world.add_robot(BLUE, 0, 0.0, 0.0),
        eventually=[robot_near(BLUE, 0, 2.0, 0.0, 0.05)],
        timeout=0.5,
    )
    world = world_b()
    result = run(scenario, world)
    assert not result.passed and result.violation is None
    assert result.missed == ("BLUE 0 within 0.05 m of (2.0, 0.0)",)
    assert result.ended_at == world.time == 0.5
    assert "never held by 0.500 s" in result.explain()


def test_the_first_always_violation_ends_the_run_with_its_time_and_name():
    def setup(world: SimWorld) -> None:
        world.add_robot(BLUE, 0, 0.0, 0.0)
        world.command(BLUE, Command(0, vx=2.0))

    scenario = Scenario(
        "drive out of a box",
        setup=setup,
        always=[robot_inside(BLUE, 0, 0.5, 0.5)],
        timeout=3.0,
    )
    result = run(scenario, world_b())
    assert result.violation is not None
    assert result.violation.name == "BLUE 0 inside ±0.5 × ±0.5 m"
    assert 0.4 < result.violation.time < 1.0
    assert result.ended_at == result.violation.time


def test_hold_keeps_checking_always_after_every_eventually_held():
    seen_times: list[float] = []

    def record(seen) -> bool:
        seen_times.append(seen.time)
        return True

    scenario: Scenario[SimWorld] = Scenario(
        "at once, then hold",
        setup=lambda world: None,
        eventually=[Check("true", lambda seen: True)],
        always=[Check("recorded", record)],
        timeout=5.0,
        hold=0.25,
    )
    result = run(scenario, world_b())
    assert result.passed and result.passed_at == {"true": 0.0}
    assert seen_times[-1] == 0.25 and len(seen_times) == 26  # 100 Hz observations from 0 to 0.25 s


def test_the_controller_runs_once_per_observation():
    calls: list[float] = []
    scenario: Scenario[SimWorld] = Scenario(
        "count", setup=lambda world: None, controller=lambda world: calls.append(world.time), timeout=0.1
    )
    run(scenario, world_b())
    assert len(calls) == 10 and calls[0] == 0.0


def test_penalty_areas_are_named_by_their_goal():
    geometry = FieldGeometry.division_b()
    assert penalty_area_at(geometry, 4.2, 0.3) is GoalSide.POSITIVE_X
    assert penalty_area_at(geometry, -4.2, -0.9) is GoalSide.NEGATIVE_X
    assert penalty_area_at(geometry, 0.0, 0.0) is None
    assert penalty_area_at(geometry, 3.4, 0.0) is None
    assert penalty_area_at(geometry, 3.4, 0.0, margin=0.2) is GoalSide.POSITIVE_X


def test_a_trigger_acts_once_right_after_its_check_first_holds() -> None:
    seen_match: list[object] = []

    def no_match(seen) -> bool:
        seen_match.append(seen.match)
        return True

    past = Check("0.1 s passed", lambda seen: seen.time >= 0.1 - 1e-9)
    scenario: Scenario[SimWorld] = Scenario(
        "push once",
        setup=lambda world: world.add_robot(BLUE, 0, 0.0, 0.0),
        triggers=[Trigger(past, then=lambda world: world.command(BLUE, Command(0, vx=1.0)))],
        eventually=[Check("moving", lambda seen: seen.truth.robots[0].speed > 0.5)],
        always=[Check("a bare world has no match", no_match)],
        timeout=1.0,
    )
    result = run(scenario, world_b())
    assert result.passed and result.fired_at == {"0.1 s passed": pytest.approx(0.1)}
    assert result.passed_at["moving"] > 0.1 and set(seen_match) == {None}


def test_events_from_the_setup_are_not_the_scenarios() -> None:
    def setup(world: SimWorld) -> None:
        world.add_robot(BLUE, 0, 0.0, 0.0)
        world.set_ball(0.2, 0.0, vx=-1.0)
        world.step(0.5)  # the ball hits the robot during the setup

    world = world_b()
    result = run(Scenario("quiet", setup=setup, timeout=0.1), world)
    assert world.last_touch == (BLUE, 0) and result.events == ()
