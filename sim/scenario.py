"""Scenario tests in the spirit of Thunderbots' sim tests: a setup, "eventually" and "always" checks, a timeout.

A :class:`Scenario` sets the field up exactly, optionally drives it with a controller called at the check rate,
and is judged on what it observes: every ``eventually`` check must hold at some moment before the timeout, and
every ``always`` check at every observed moment. The run stops at the first ``always`` violation, when every
``eventually`` check has held (and ``hold`` seconds more passed, for "…and stays there"), or at the timeout; a
scenario with only ``always`` checks runs to its timeout. ``triggers`` script the run: each acts on the field
once, the first time its check holds ("when a robot is faster than 1.5 m/s, the referee calls HALT").

One harness, two fields (:class:`Field`): a bare :class:`~sim.world.SimWorld` driven by a test's controller, and
the whole stack in the in-process match (:class:`sim.stack_field.StackField`), where the stacks drive and the
game controller referees. Checks read an :class:`Observation`: a :class:`~sim.truth.Truth`, the events so far
(the physics' and, on the match, the referee's calls) and, on the match, a :class:`MatchView` of what the referee
and the stacks make of the game — never the world or a team's insides, so the same checks can later judge a
tracked world or a replayed log turned into the same shape.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar, runtime_checkable

from robostack.model.game import GamePhase
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand, Stage
from sim.events import Event, RefereeCall
from sim.truth import Truth

E = TypeVar("E")
Happening = Event | RefereeCall
"""What an observation's events are: the physics' events, and the game controller's calls on a match."""


@dataclass(frozen=True, slots=True)
class MatchView:
    """The referee's and the stacks' side of a match at one moment, beyond the physics.

    Attributes:
        command, since: the game controller's current command and the sim time it was given.
        stage, score: the stage and the goals as the game controller counts them.
        phases: each team's stack: the game phase its game-state machine has made of the Referee packets.
        blue_on_positive_half: the sides, as the packets announce them (blue defends the +x goal).
    """

    command: RefereeCommand
    since: float
    stage: Stage
    score: Mapping[TeamColor, int]
    phases: Mapping[TeamColor, GamePhase]
    blue_on_positive_half: bool


class Field(Protocol):
    """What a scenario runs on: a sim clock to step to, the truth, and the events since the last look."""

    @property
    def time(self) -> float: ...

    def step_to(self, t: float) -> None: ...

    def truth(self) -> Truth: ...

    def pop_events(self) -> Sequence[Happening]: ...


@runtime_checkable
class Refereed(Field, Protocol):
    """A field with a referee and stacks on it (the in-process match): observations carry a :class:`MatchView`."""

    def match_view(self) -> MatchView: ...


F = TypeVar("F", bound=Field)


@dataclass(frozen=True, slots=True)
class Observation:
    """What a check sees at one moment: the field, every event since the scenario started and, on a match,
    what the referee and the stacks make of it."""

    truth: Truth
    events: tuple[Happening, ...] = ()
    match: MatchView | None = None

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
class Trigger(Generic[F]):
    """The scenario's script: ``then`` acts on the field once, right after the first observation where ``when``
    holds; the run records when (``ScenarioResult.fired_at``, by the check's name)."""

    when: Check
    then: Callable[[F], None]


@dataclass(frozen=True, slots=True)
class Scenario(Generic[F]):
    """One scenario on a field of type ``F``. ``controller`` (if any) runs before each observation, ``check_hz``
    times a second."""

    name: str
    setup: Callable[[F], None]
    eventually: Sequence[Check] = ()
    always: Sequence[Check] = ()
    timeout: float = 5.0
    controller: Callable[[F], None] | None = None
    check_hz: int = 100
    hold: float = 0.0
    triggers: Sequence[Trigger[F]] = ()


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
    events: tuple[Happening, ...] = ()
    fired_at: dict[str, float] = dataclasses.field(default_factory=dict)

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


def run(scenario: Scenario[F], field: F) -> ScenarioResult:
    """Run ``scenario`` on ``field`` (fresh, or reused) until it is decided or times out; bounded by the timeout.

    The setup runs first; events from before its end are dropped, so checks see only what the run did."""
    field.pop_events()
    scenario.setup(field)
    field.pop_events()
    start, period = field.time, 1.0 / scenario.check_hz
    ticks = max(1, math.ceil(scenario.timeout * scenario.check_hz - 1e-9))
    events: list[Happening] = []
    passed_at: dict[str, float] = {}
    fired_at: dict[str, float] = {}
    settled_at: float | None = None
    observation = _observe(field, events)
    for tick in range(ticks + 1):
        if tick:
            if scenario.controller is not None:
                scenario.controller(field)
            field.step_to(start + tick * period)
            events.extend(field.pop_events())
            observation = _observe(field, events)
        for check in scenario.always:
            if not check.holds(observation):
                violation = Violation(observation.time, check.name)
                return _result(scenario, passed_at, fired_at, violation, observation)
        for check in scenario.eventually:
            if check.name not in passed_at and check.holds(observation):
                passed_at[check.name] = observation.time
        for trigger in scenario.triggers:
            if trigger.when.name not in fired_at and trigger.when.holds(observation):
                fired_at[trigger.when.name] = observation.time
                trigger.then(field)
        if settled_at is None and scenario.eventually and len(passed_at) == len(scenario.eventually):
            settled_at = observation.time
        if settled_at is not None and observation.time - settled_at >= scenario.hold - 1e-9:
            break
    return _result(scenario, passed_at, fired_at, None, observation)


def _observe(field: Field, events: list[Happening]) -> Observation:
    match = field.match_view() if isinstance(field, Refereed) else None
    return Observation(field.truth(), tuple(events), match)


def _result(
    scenario: Scenario[F],
    passed_at: dict[str, float],
    fired_at: dict[str, float],
    violation: Violation | None,
    last: Observation,
) -> ScenarioResult:
    missed = tuple(check.name for check in scenario.eventually if check.name not in passed_at)
    return ScenarioResult(scenario.name, passed_at, missed, violation, last.time, last.events, fired_at)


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
