"""The order-based teams of recordings as :mod:`robostack.core.estimate` reads them: every robot's decisions.

A recording holds, per team, ``/config`` (the team's orderings by name: ``running``, ``keeper``, the game
phases') and one ``/decisions`` message per tick (per robot: the ordering it played, the EA applied, its ψ,
whether the mission held; :func:`robostack.recording.messages.decisions_message`). This turns them into one
:class:`~robostack.core.estimate.Step` sequence per robot of each order-based team, and tallies them.

A team that is not order-based (its ``/config`` names no orderings: the baseline) has no EAs to measure and is
skipped, with its type said. Several files add up: each (file, team, robot) is an agent of its own.

**Time to the mission** (:class:`ToGoal`), what Theorem 1 bounds: from every *possession start* of a measured
team — the first tick of running play at which the ball is at one of its robots' dribblers (the tracker's hold
test, :func:`robostack.vision.ball_holder.find_holder`, on ``/world``) after nobody or the other team held it
since play resumed — the running-play seconds to its next goal (the mission flag in ``/decisions``), or to the
end of the record (censored). The clock runs only while the recorded phase is running play: the bound speaks of
the running ordering, and set pieces, which the game controller times, are not its symbols. Starts overlap (a
possession lost and won back starts again); each is a sample, as a survival curve from "any possession start"
needs.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from robostack.core.estimate import MAX_GAP_S, Counts, Step, tally
from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.recording import schemas
from robostack.replay.log import RecordingLog, TeamLog, json_document, read_log
from robostack.vision.ball_holder import RobotPose, find_holder
from robostack.vision.tracker_config import TrackerConfig

RUNNING = "RUNNING"
"""``/world``'s ``phase`` in running play (the name of :attr:`robostack.model.game.GamePhase.RUNNING`)."""


@dataclass(frozen=True)
class ToGoal:
    """From each possession start (see the module docstring): running-play seconds to the team's next goal
    (``observed``) or to the end of its record (censored); and the goals seen."""

    times: tuple[float, ...] = ()
    observed: tuple[bool, ...] = ()
    goals: int = 0

    def __add__(self, other: ToGoal) -> ToGoal:
        return ToGoal(self.times + other.times, self.observed + other.observed, self.goals + other.goals)


@dataclass(frozen=True)
class Measured:
    """What the files' order-based teams did: each EA's counts, the orderings they played (the last team's
    when several name one differently), the teams measured (``file:team``) and those skipped (with why)."""

    counts: Mapping[str, Counts]
    orderings: Mapping[str, Sequence[str]]
    teams: tuple[str, ...]
    skipped: tuple[tuple[str, str], ...]
    steps: Mapping[str, Sequence[Step]]
    """Each robot's steps (``"FILE:TEAM robot N"``), in the order measured: what a timeline draws."""
    to_goal: ToGoal = ToGoal()
    """Every measured team's possession starts and their time to its next goal."""

    @property
    def robot_ticks(self) -> int:
        return sum(len(robot) for robot in self.steps.values())


def measure(paths: Sequence[str], team: str | None = None) -> Measured:
    """Read ``paths`` and tally their order-based teams (``team``: only the one of that name, ``yellow``,
    ``blue`` or ``team`` for the field daemon's); ``ConfigError`` naming the file for a file that is not a
    recording, and when no order-based team is left to measure."""
    repeated = sorted(path for path, times in Counter(paths).items() if times > 1)
    if repeated:
        raise ConfigError(repeated[0], "files", "each recording once (named twice: it would count twice)")
    steps: dict[str, list[Step]] = {}  # "FILE:TEAM robot N" -> its steps
    orderings: dict[str, Sequence[str]] = {}
    measured, skipped = [], []
    to_goal = ToGoal()
    for path in paths:
        log = read_log(path, keep=(schemas.DECISIONS, schemas.WORLD))
        for team_log in _teams(log, team):
            where = f"{path}:{team_log.name}"
            found = _orderings(team_log)
            if found is None:
                kind = (team_log.config or {}).get("team", {}).get("type", "no team recorded")
                skipped.append((where, f"not order-based ({kind})"))
                continue
            orderings.update(found)
            measured.append(where)
            team_steps = _steps(team_log, log.source)
            for robot_id, robot_steps in team_steps.items():
                steps[f"{where} robot {robot_id}"] = robot_steps
            goals_at = {step.t for robot_steps in team_steps.values() for step in robot_steps if step.mission}
            to_goal += _to_goal(team_log, log.source, goals_at)
    if not measured:
        what = "an order-based team (its /config with orderings)" + (f" named {team!r}" if team else "")
        found_teams = ", ".join(f"{where}: {why}" for where, why in skipped) or "none"
        raise ConfigError(", ".join(paths), "team", what, found_teams)
    return Measured(
        tally(steps, orderings),
        orderings,
        tuple(measured),
        tuple(skipped),
        steps,
        to_goal,
    )


def _teams(log: RecordingLog, team: str | None) -> list[TeamLog]:
    if log.inputs_only:
        raise ConfigError(log.source, "/decisions", "a recording of our stack (a converted SSL log has none)")
    return [team_log for team_log in log.teams if team is None or team_log.name == team]


def _orderings(team: TeamLog) -> dict[str, list[str]] | None:
    described = (team.config or {}).get("team", {})
    orderings = described.get("orderings") if isinstance(described, Mapping) else None
    if not isinstance(orderings, Mapping) or not orderings:
        return None
    return {str(name): [str(action) for action in order] for name, order in orderings.items()}


def _steps(team: TeamLog, source: str) -> dict[int, list[Step]]:
    """Each robot's steps, in the file's order (the order they were decided)."""
    out: dict[int, list[Step]] = {}
    for event in team.events:
        if event.topic != schemas.DECISIONS:
            continue
        where = f"{team.prefix}{schemas.DECISIONS} at {event.log_time} ns"
        try:
            document = json.loads(event.data)
            t = float(document["t"])
            for robot in document["robots"]:
                out.setdefault(int(robot["robot_id"]), []).append(
                    Step(
                        t,
                        str(robot["ordering"]),
                        robot["active"],
                        robot["postcondition"],
                        bool(robot["mission"]),
                        robot.get("handed_over"),  # not in recordings made before it was recorded
                    )
                )
        except (ValueError, KeyError, TypeError) as error:
            raise ConfigError(source, where, "a /decisions message {t, robots: [...]}", str(error)) from None
    return out


def _to_goal(team: TeamLog, source: str, goals_at: Collection[float]) -> ToGoal:
    """The team's possession starts and goals on its running-play clock (see the module docstring); ``goals_at``
    the ticks' ``t`` at which its mission held (from its ``/decisions``, read once by :func:`_steps`)."""
    tracker = TrackerConfig()
    clock, last_t, last_running = 0.0, None, False
    holder: bool | None = None  # since play resumed: None nobody held the ball, True we did, False they did
    starts: list[tuple[float, int]] = []  # (clock, how many goals came before it)
    goals: list[float] = []
    for event in team.events:
        if event.topic != schemas.WORLD or not event.data:
            continue
        where = f"{team.prefix}{schemas.WORLD} at {event.log_time} ns"
        document = json_document(event.data, source, where)
        t = document.get("t")
        if not isinstance(t, int | float):
            continue
        if last_t is not None and last_running and 0.0 <= t - last_t <= MAX_GAP_S:
            clock += t - last_t
        last_t, last_running = t, document.get("phase") == RUNNING
        if not last_running:
            holder = None
        else:
            try:
                held = _held_by_us(document, tracker)
            except (AttributeError, KeyError, TypeError, ValueError) as error:
                raise ConfigError(
                    source, where, "a /world message {t, phase, ours, theirs, ball}", str(error)
                ) from None
            if held is not None and held != holder:
                holder = held
                if held:
                    starts.append((clock, len(goals)))
        if (
            t in goals_at
        ):  # the goal seen at this tick (its /decisions came after this /world: the same clock)
            goals.append(clock)
    end = clock
    times, observed = [], []
    for start, before in starts:
        reached = before < len(goals)  # the first goal after the start in the record's order
        times.append((goals[before] if reached else end) - start)
        observed.append(reached)
    return ToGoal(tuple(times), tuple(observed), len(goals))


def _held_by_us(document: Mapping[str, Any], tracker: TrackerConfig) -> bool | None:
    """Whose robot holds the ``/world`` document's ball: ours (``True``), theirs (``False``), nobody's."""
    ball = document.get("ball")
    if not isinstance(ball, Mapping) or ball.get("x") is None or ball.get("y") is None:
        return None
    poses = [
        RobotPose((color, int(robot["id"])), robot["x"], robot["y"], robot["theta"], 0.0, 0.0, True)
        for color, side in ((TeamColor.YELLOW, "ours"), (TeamColor.BLUE, "theirs"))  # colours only tell apart
        for robot in document.get(side, ())
        if None not in (robot.get("x"), robot.get("y"), robot.get("theta"))
    ]
    held = find_holder(ball["x"], ball["y"], poses, tracker.dribbler_distance, tracker.hold_radius)
    return None if held is None else held.key[0] is TeamColor.YELLOW
