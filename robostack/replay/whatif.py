"""What-if: a recorded order-based team re-run on its recorded inputs and clock under another ordering.

The replay is :class:`~robostack.replay.replayer.Replayer` with the team replaced by an ``OrderedTeam`` of
the other ordering file; everything else is the recording's: the configuration, the datagrams, the telemetry
heard over the link (``/radio/rx``, handed to the link at its recorded time, so the link's health follows the
recording), the tick times. After each tick the what-if's decisions are set against the recorded
``/decisions`` of the same tick, robot by robot (by id): a *robot-tick* differs when the active EA differs
(``(none)`` when none was: the mission held, or no precondition did).

It is open loop: the inputs are what the recorded ordering's robots did on the field. Had the what-if's
ordering played, the robots, and with them the camera's view, would have moved otherwise from the first
difference on; that cannot be replayed. The counts say where the two orderings decide differently on the
same situations, not what the other ordering would have played.

The radio frames differ by design once a decision does; they are still counted (ticks whose frames are the
recorded bytes), which with the recorded ordering is every tick — the same check as ``--check``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robostack.errors import ConfigError
from robostack.recording import schemas
from robostack.recording.recorder import MessageSink
from robostack.replay import config as recorded
from robostack.replay.log import Event, TeamLog, team_name
from robostack.replay.replayer import Progress, Replayer, check_team, config_where
from robostack.soccer.ordered import OrderedTeam

NONE = "(none)"
"""The name of "no EA active" (the mission held, or no precondition did)."""


@dataclass
class EaCount:
    """One EA's robot-ticks: active in the recording, in the what-if, and where only one of them had it."""

    recorded: int = 0
    whatif: int = 0
    left: int = 0  # recorded active, the what-if's another
    taken: int = 0  # the what-if's active, the recorded another


@dataclass(frozen=True)
class FirstChange:
    """The first robot-tick whose active EA differs."""

    tick: int
    t: float
    robot: int
    recorded: str
    whatif: str


@dataclass
class Decisions:
    """Per EA and in total, how the what-if decided against the recording (see the module docstring)."""

    ticks: int = 0  # ticks compared
    ticks_differing: int = 0
    robot_ticks: int = 0
    robot_ticks_differing: int = 0
    robots_differing: set[int] = field(default_factory=set)
    per_ea: dict[str, EaCount] = field(default_factory=dict)
    first: FirstChange | None = None

    def add(self, tick: int, t: float, recorded: dict[int, str], whatif: dict[int, str]) -> None:
        """One tick's active EA per robot id, recorded and what-if."""
        self.ticks += 1
        differing = 0
        for robot in sorted(recorded.keys() | whatif.keys()):
            ours, theirs = recorded.get(robot, NONE), whatif.get(robot, NONE)
            self.robot_ticks += 1
            self._count(ours).recorded += 1
            self._count(theirs).whatif += 1
            if ours == theirs:
                continue
            differing += 1
            self.robots_differing.add(robot)
            self._count(ours).left += 1
            self._count(theirs).taken += 1
            if self.first is None:
                self.first = FirstChange(tick, t, robot, ours, theirs)
        self.robot_ticks_differing += differing
        self.ticks_differing += differing > 0

    def _count(self, name: str) -> EaCount:
        count = self.per_ea.get(name)
        if count is None:
            count = self.per_ea[name] = EaCount()
        return count


@dataclass(frozen=True)
class TeamWhatIf:
    """One team's what-if: its decisions against the recording's, and its frames (identical in
    ``frames_identical`` of ``decisions.ticks`` ticks); ``start_s``, ``end_s`` as in ``TeamReplay``."""

    prefix: str
    ordering: str
    recorded_ordering: str
    decisions: Decisions
    frames_identical: int
    start_s: float
    end_s: float

    @property
    def team(self) -> str:
        return team_name(self.prefix)


class _WhatIf(Replayer):
    def __init__(self, team: TeamLog, source: str, from_s: float, **options: Any) -> None:
        super().__init__(team, source, from_s, **options)
        self.tally = Decisions()

    def decided(self, event: Event) -> None:
        if self.last is None:
            return
        try:
            robots = json.loads(event.data)["robots"]
            ours = {int(robot["robot_id"]): robot["active"] or NONE for robot in robots}
        except (ValueError, KeyError, TypeError):
            where = f"{self.prefix}/decisions at {event.log_time} ns"
            raise ConfigError(self.source, where, "a decisions message {t, robots}", event.data) from None
        theirs = {decision.robot_id: decision.active or NONE for decision in self.last.decisions}
        self.tally.add(self.ticks, self.last.t, ours, theirs)


def is_ordered(team: TeamLog, source: str) -> bool:
    """Whether ``team``'s recording is of the order-based team (the one a what-if re-orders)."""
    return recorded.team_type(team.config or {}, config_where(team, source)) == recorded.ORDERED


def check_whatif(team: TeamLog, source: str) -> None:
    """The ``ConfigError`` :func:`whatif_team` would raise for ``team`` before it runs (but the ordering file's),
    for a caller that checks every team before any replays (:func:`~robostack.replay.replayer.check_team`)."""
    _refused(team, source)
    check_team(team, source, rebuild=False)


def _refused(team: TeamLog, source: str) -> None:
    where = config_where(team, source)
    kind = recorded.team_type(team.config or {}, where)
    if kind != recorded.ORDERED:
        raise ConfigError(where, "team.type", f"an order-based team for --order ({recorded.ORDERED})", kind)
    if not team.marks.get(schemas.DECISIONS):
        raise ConfigError(source, f"{team.prefix}/decisions", "the recorded decisions to compare with (none)")


def whatif_team(
    team: TeamLog,
    source: str,
    ordering: str | Path,
    *,
    from_s: float = 0.0,
    to_s: float = math.inf,
    finished: bool = True,
    recorder: MessageSink | None = None,
    progress: Progress | None = None,
) -> TeamWhatIf:
    """Replay ``team`` of ``source`` under the ordering file ``ordering`` (see the module docstring).

    ``ConfigError`` when the recorded team is not the order-based one, when the ordering file is missing or
    wrong, or when the recording has no ``/decisions`` to compare with. With ``recorder`` the what-if is
    recorded into it under the team's prefix, its ``/config`` naming the what-if's ordering.
    """
    _refused(team, source)
    policy = OrderedTeam(ordering)
    recorded_ordering = str((team.config or {}).get("team", {}).get("ordering_file", "?"))
    replayer = _WhatIf(
        team,
        source,
        from_s,
        policy=policy,
        recorder=recorder,
    )
    replayer.run(team, to_s=to_s, finished=finished, progress=progress)
    start = replayer.start if replayer.start is not None else 0.0
    return TeamWhatIf(
        team.prefix,
        str(ordering),
        recorded_ordering,
        replayer.tally,
        replayer.identical,
        start,
        replayer.end,
    )
