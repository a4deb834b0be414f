"""Checks that read like the rules, for scenarios over the whole stack: every robot, the referee's calls, the
stacks' view of the game.

They compose, so a test reads as the rule does: ``during(HALT, every_robot_slower_than(0.05), from_s=2.0)`` is
"during HALT, from 2 s on: every robot slower than 0.05 m/s", and a failure prints that sentence. The referee's
side comes from the :class:`~sim.events.RefereeCall` events and the :class:`~sim.scenario.MatchView` of an
observation on the match (:class:`sim.stack_field.StackField`); the robots' side from the physics' truth. A call
counts only if the scenario saw it (calls before its setup ended are not among its events).
"""

from __future__ import annotations

from collections.abc import Sequence

from robostack.model.game import GamePhase
from robostack.model.rules import KICKOFF_DEFENDER_DISTANCE, KICKOFF_TIMEOUT
from robostack.model.world import TeamColor
from robostack.referee.messages import RefereeCommand
from sim.events import Kick, RefereeCall, Touch
from sim.scenario import Check, Happening, Observation
from sim.truth import RobotTruth

PREPARE_KICKOFF = {
    TeamColor.YELLOW: RefereeCommand.PREPARE_KICKOFF_YELLOW,
    TeamColor.BLUE: RefereeCommand.PREPARE_KICKOFF_BLUE,
}

# -- every robot ------------------------------------------------------------------------------------------


def every_robot_slower_than(speed: float) -> Check:
    return Check(
        f"every robot slower than {speed:g} m/s", lambda seen: all(r.speed < speed for r in seen.truth.robots)
    )


def _of(team: TeamColor | None) -> str:
    return "robot" if team is None else f"{team.name.lower()} robot"


def no_robot_faster_than(speed: float, team: TeamColor | None = None) -> Check:
    """No robot (of ``team``, if one is named) faster than ``speed``."""
    return Check(
        f"no {_of(team)} faster than {speed:g} m/s",
        lambda seen: all(r.speed <= speed for r in seen.truth.robots if team is None or r.color is team),
    )


def some_robot_faster_than(speed: float) -> Check:
    return Check(
        f"some robot faster than {speed:g} m/s", lambda seen: any(r.speed > speed for r in seen.truth.robots)
    )


def every_robot_away_from_ball(distance: float, team: TeamColor | None = None) -> Check:
    """Centre to centre, as the simulated game controller measures the STOP distance; every robot of ``team``, if
    one is named."""

    def holds(seen: Observation) -> bool:
        ball = seen.truth.ball
        return ball is not None and all(
            r.distance_to(ball.x, ball.y) >= distance
            for r in seen.truth.robots
            if team is None or r.color is team
        )

    return Check(f"every {_of(team)} at least {distance:g} m from the ball", holds)


def every_robot_away_from_centre(distance: float) -> Check:
    return Check(
        f"every robot at least {distance:g} m from the centre mark",
        lambda seen: all(r.distance_to(0.0, 0.0) >= distance for r in seen.truth.robots),
    )


def kickoff_formation(kicker: TeamColor) -> Check:
    """Every robot in its own half (by its centre) and none inside the centre circle but one of ``kicker``'s
    (refereecommands: Kick-Off). Needs the sides from the match."""

    def holds(seen: Observation) -> bool:
        if seen.match is None:
            return False
        blue_positive = seen.match.blue_on_positive_half
        own_half = all(_in_own_half(r, blue_positive) for r in seen.truth.robots)
        inside = [r for r in seen.truth.robots if r.distance_to(0.0, 0.0) < KICKOFF_DEFENDER_DISTANCE]
        return own_half and len(inside) <= 1 and all(r.color is kicker for r in inside)

    return Check(f"every robot in its own half, none but {kicker.name}'s kicker in the centre circle", holds)


def _in_own_half(robot: RobotTruth, blue_positive: bool) -> bool:
    defends_positive = (robot.color is TeamColor.BLUE) == blue_positive
    return robot.x >= 0.0 if defends_positive else robot.x <= 0.0


def all_of(*checks: Check) -> Check:
    return Check(
        " and ".join(check.name for check in checks), lambda seen: all(c.holds(seen) for c in checks)
    )


# -- the referee ------------------------------------------------------------------------------------------


def calls(seen: Observation) -> tuple[RefereeCall, ...]:
    """The game controller's calls the scenario has seen, oldest first."""
    return seen.of_kind(RefereeCall)


def last_call(seen: Observation, command: RefereeCommand | None = None) -> RefereeCall | None:
    """The latest call (of ``command``, if given), or ``None``."""
    return last_call_in(seen.events, command)


def last_call_in(events: Sequence[Happening], command: RefereeCommand | None = None) -> RefereeCall | None:
    """:func:`last_call` among ``events`` (a finished run's ``ScenarioResult.events``, say)."""
    for event in reversed(events):
        if isinstance(event, RefereeCall) and (command is None or event.command is command):
            return event
    return None


def called(command: RefereeCommand) -> Check:
    return Check(f"the referee calls {command.name}", lambda seen: last_call(seen, command) is not None)


def never_called(command: RefereeCommand) -> Check:
    return Check(f"the referee never calls {command.name}", lambda seen: last_call(seen, command) is None)


def before(command: RefereeCommand, check: Check) -> Check:
    """``check`` holds at a moment before the first ``command`` (an ``eventually``: a precondition met)."""
    return Check(
        f"before {command.name}: {check.name}",
        lambda seen: last_call(seen, command) is None and check.holds(seen),
    )


def after(command: RefereeCommand, check: Check) -> Check:
    """``check`` holds at a moment after ``command`` was called."""
    return Check(
        f"after {command.name}: {check.name}",
        lambda seen: last_call(seen, command) is not None and check.holds(seen),
    )


def within(seconds: float, of: RefereeCommand, check: Check) -> Check:
    """``check`` holds no later than ``seconds`` after the latest ``of`` (an ``eventually``)."""

    def holds(seen: Observation) -> bool:
        call = last_call(seen, of)
        return call is not None and seen.time - call.time <= seconds + 1e-9 and check.holds(seen)

    return Check(f"within {seconds:g} s of {of.name}: {check.name}", holds)


def during(command: RefereeCommand, check: Check, from_s: float = 0.0) -> Check:
    """While ``command`` is the referee's latest call, from ``from_s`` s after it on, ``check`` holds (an
    ``always``; true whenever another command is in force)."""

    def holds(seen: Observation) -> bool:
        call = last_call(seen)
        in_force = call is not None and call.command is command and seen.time - call.time >= from_s - 1e-9
        return not in_force or check.holds(seen)

    return Check(f"during {command.name}, from {from_s:g} s on: {check.name}", holds)


def at(command: RefereeCommand, check: Check, tolerance_s: float = 0.01) -> Check:
    """``check`` holds when ``command`` is called (at the first observation, ``tolerance_s`` after at most)."""

    def holds(seen: Observation) -> bool:
        call = last_call(seen, command)
        return call is not None and seen.time - call.time <= tolerance_s + 1e-9 and check.holds(seen)

    return Check(f"at {command.name}: {check.name}", holds)


def ball_untouched_during(command: RefereeCommand) -> Check:
    """While ``command`` is in force no robot touches the ball (an ``always``: PREPARE_KICKOFF, say)."""

    def holds(seen: Observation) -> bool:
        call = last_call(seen)
        if call is None or call.command is not command:
            return True
        return not any(isinstance(e, Touch | Kick) and e.time >= call.time for e in seen.events)

    return Check(f"during {command.name}: no robot touches the ball", holds)


def seconds_into(command: RefereeCommand, seconds: float) -> Check:
    """``command`` is in force and has been for ``seconds`` (for a trigger: "4 s into HALT, resume")."""

    def holds(seen: Observation) -> bool:
        call = last_call(seen)
        return call is not None and call.command is command and seen.time - call.time >= seconds - 1e-9

    return Check(f"{seconds:g} s into {command.name}", holds)


def goal_counted(color: TeamColor) -> Check:
    """The game controller counts a goal for ``color`` (its score is above zero)."""
    return Check(
        f"the game controller counts a goal for {color.name}",
        lambda seen: seen.match is not None and seen.match.score[color] > 0,
    )


def kickoff_taken(color: TeamColor, within_s: float = KICKOFF_TIMEOUT) -> Check:
    """After ``color``'s PREPARE_KICKOFF, a robot of ``color`` kicks the ball within ``within_s`` of NORMAL_START,
    and no robot of the other team touches it first."""

    def holds(seen: Observation) -> bool:
        prepare = last_call(seen, PREPARE_KICKOFF[color])
        if prepare is None:
            return False
        start = next(
            (c for c in calls(seen) if c.time >= prepare.time and c.command is RefereeCommand.NORMAL_START),
            None,
        )
        if start is None:
            return False
        for event in seen.events:
            if isinstance(event, Touch | Kick) and start.time <= event.time <= start.time + within_s:
                if event.color is not color:
                    return False
                if isinstance(event, Kick):
                    return True
        return False

    return Check(f"{color.name} kicks off within {within_s:g} s of NORMAL_START", holds)


# -- the stacks -------------------------------------------------------------------------------------------


def stacks_see(phase: GamePhase) -> Check:
    """Every stack's game-state machine has the game in ``phase``."""

    def holds(seen: Observation) -> bool:
        match = seen.match
        return match is not None and bool(match.phases) and all(p is phase for p in match.phases.values())

    return Check(f"both stacks see the game {phase.name}", holds)
