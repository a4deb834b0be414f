"""The order-based teams of recordings as :mod:`robostack.core.estimate` reads them: every robot's decisions.

A recording holds, per team, ``/config`` (the team's orderings by name: ``running``, ``keeper``, the game
phases') and one ``/decisions`` message per tick (per robot: the ordering it played, the EA applied, its ψ,
whether the mission held; :func:`robostack.recording.messages.decisions_message`). This turns them into one
:class:`~robostack.core.estimate.Step` sequence per robot of each order-based team, and tallies them.

A team that is not order-based (its ``/config`` names no orderings: the baseline) has no EAs to measure and is
skipped, with its type said. Several files add up: each (file, team, robot) is an agent of its own.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from robostack.core.estimate import Counts, Step, tally
from robostack.errors import ConfigError
from robostack.recording import schemas
from robostack.replay.log import RecordingLog, TeamLog, read_log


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
    for path in paths:
        log = read_log(path)
        for team_log in _teams(log, team):
            where = f"{path}:{team_log.name}"
            found = _orderings(team_log)
            if found is None:
                kind = (team_log.config or {}).get("team", {}).get("type", "no team recorded")
                skipped.append((where, f"not order-based ({kind})"))
                continue
            orderings.update(found)
            measured.append(where)
            for robot_id, robot_steps in _steps(team_log, log.source).items():
                steps[f"{where} robot {robot_id}"] = robot_steps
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
