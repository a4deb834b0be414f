"""Scenario tests in the spirit of Thunderbots' sim tests: a setup, "eventually" and "always" checks, a timeout.

A :class:`Scenario` sets the field up exactly, optionally drives it with a controller called at the check rate,
and is judged on what it observes: every ``eventually`` check must hold at some moment before the timeout, and
every ``always`` check at every observed moment. The run stops at the first ``always`` violation, when every
``eventually`` check has held (and ``hold`` seconds more passed, for "…and stays there"), or at the timeout; a
scenario with only ``always`` checks runs to its timeout.

Checks read an :class:`Observation`: a :class:`~sim.truth.Truth` and the events so far, not the world itself, so
the same checks can later judge a tracked world or a replayed log turned into the same shape.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TypeVar

from robostack.model.world import TeamColor
from sim.events import Event
from sim.truth import Truth
from sim.world import SimWorld

E = TypeVar("E")


@dataclass(frozen=True, slots=True)
class Observation:
    """What a check sees at one moment: the field, and every event since the scenario started."""

    truth: Truth
    events: tuple[Event, ...] = ()

    @property
    def time(self) -> float:
        return self.truth.time

    def of_kind(self, kind: type[E]) -> tuple[E, ...]:
        """The events of one kind so far, oldest first."""
        return tuple(event for event in self.events if isinstance(event, kind))


Predicate = Callable[[Observation], bool]


@dataclass(frozen=True, slots=True)
class Check:
    """A named predicate; the name is the sentence a failure report prints."""

    name: str
    holds: Predicate


@dataclass(frozen=True, slots=True)
class Scenario:
    """One scenario. ``controller`` (if any) runs before each observation, ``check_hz`` times a second."""

    name: str
    setup: Callable[[SimWorld], None]
    eventually: Sequence[Check] = ()
    always: Sequence[Check] = ()
    timeout: float = 5.0
    controller: Callable[[SimWorld], None] | None = None
    check_hz: int = 100
    hold: float = 0.0


@dataclass(frozen=True, slots=True)
class Violation:
    time: float
    name: str


@dataclass(frozen=True, slots=True)
class ScenarioResult:
    """How a scenario went: when each ``eventually`` check first held, the first ``always`` violation."""

    name: str
    passed_at: dict[str, float]
    missed: tuple[str, ...]
    violation: Violation | None
    ended_at: float
    events: tuple[Event, ...] = field(default=())

    @property
    def passed(self) -> bool:
        return not self.missed and self.violation is None

    def explain(self) -> str:
        """One line for a failing test's message."""
        if self.passed:
            return f"{self.name}: passed at {self.ended_at:.3f} s ({self.passed_at})"
        parts = [f"{self.name}: failed"]
        if self.violation is not None:
            parts.append(f"'{self.violation.name}' broken at {self.violation.time:.3f} s")
        if self.missed:
            parts.append(f"never held by {self.ended_at:.3f} s: {', '.join(self.missed)}")
        return "; ".join(parts)


def run(scenario: Scenario, world: SimWorld) -> ScenarioResult:
    """Run ``scenario`` on ``world`` (fresh, or reused) until it is decided or times out; bounded by the timeout."""
    world.pop_events()
    scenario.setup(world)
    start, period = world.time, 1.0 / scenario.check_hz
    ticks = max(1, math.ceil(scenario.timeout * scenario.check_hz - 1e-9))
    events: list[Event] = []
    passed_at: dict[str, float] = {}
    settled_at: float | None = None
    observation = Observation(world.truth(), ())
    for tick in range(ticks + 1):
        if tick:
            if scenario.controller is not None:
                scenario.controller(world)
            world.step_to(start + tick * period)
            events.extend(world.pop_events())
            observation = Observation(world.truth(), tuple(events))
        for check in scenario.always:
            if not check.holds(observation):
                violation = Violation(observation.time, check.name)
                return _result(scenario, passed_at, violation, observation)
        for check in scenario.eventually:
            if check.name not in passed_at and check.holds(observation):
                passed_at[check.name] = observation.time
        if settled_at is None and scenario.eventually and len(passed_at) == len(scenario.eventually):
            settled_at = observation.time
        if settled_at is not None and observation.time - settled_at >= scenario.hold - 1e-9:
            break
    return _result(scenario, passed_at, None, observation)


def _result(
    scenario: Scenario, passed_at: dict[str, float], violation: Violation | None, last: Observation
) -> ScenarioResult:
    missed = tuple(check.name for check in scenario.eventually if check.name not in passed_at)
    return ScenarioResult(scenario.name, passed_at, missed, violation, last.time, last.events)


# -- checks that read like the rules ----------------------------------------------------------------------


def robot_near(color: TeamColor, robot_id: int, x: float, y: float, tolerance: float) -> Check:
    def holds(seen: Observation) -> bool:
        robot = seen.truth.robot(color, robot_id)
        return robot is not None and robot.distance_to(x, y) <= tolerance

    return Check(f"{color.name} {robot_id} within {tolerance} m of ({x}, {y})", holds)


def robot_slower_than(color: TeamColor, robot_id: int, speed: float) -> Check:
    def holds(seen: Observation) -> bool:
        robot = seen.truth.robot(color, robot_id)
        return robot is not None and robot.speed < speed

    return Check(f"{color.name} {robot_id} slower than {speed} m/s", holds)


def robot_inside(color: TeamColor, robot_id: int, half_x: float, half_y: float) -> Check:
    def holds(seen: Observation) -> bool:
        robot = seen.truth.robot(color, robot_id)
        return robot is not None and abs(robot.x) <= half_x and abs(robot.y) <= half_y

    return Check(f"{color.name} {robot_id} inside ±{half_x} × ±{half_y} m", holds)


def count_of(kind: type[Event], at_most: int) -> Check:
    """No more than ``at_most`` events of ``kind`` so far (an ``always`` check for "exactly once")."""
    return Check(
        f"at most {at_most} {kind.__name__} event(s)", lambda seen: len(seen.of_kind(kind)) <= at_most
    )


def ball_slower_than(speed: float) -> Check:
    return Check(
        f"ball slower than {speed} m/s",
        lambda seen: seen.truth.ball is not None and seen.truth.ball.speed_3d < speed,
    )
