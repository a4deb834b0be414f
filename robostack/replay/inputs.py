"""A log of inputs only — an official SSL log converted by ``robostack log convert`` — played by our stack.

Such a file holds the datagrams (``/vision/wrapper``, ``/referee``) and nothing of a team: no ``/config``, no
tick marks, no radio frames. So the configuration comes from the command line (which team we are: a colour,
or a name the referee gives; the ordering, the paper's by default), and the ticks are made here:

- **A tick follows a vision datagram**, at its receive time (the log time), after it is handed over, unless
  the previous tick is less than :data:`TICK_INTERVAL` (10 ms) before it: one tick per camera frame, at most
  100 Hz — the in-process match's control rate — however many cameras the field has. A stretch without
  vision has no ticks (the field daemon's fixed-rate fallback keeps a radio alive; a log has no radio).
- **The field** is the log's first geometry packet (a Division A configuration would refuse a Division B
  field, the pipeline's check of a geometry far from the configured one); the division follows its length
  (A from 10.5 m). Without one: Division A's field.

These ticks are written into the team's events as ``/world`` marks, so the replay itself is the recording's
(:class:`~robostack.replay.replayer.Replayer`), and a file written from it (``-o``) is a recording of our
stack that ``--check`` replays identically. There is nothing to compare with: the result is the ticks run, the
ticks decided (the referee had named us, so the world is in our frame) and each EA's robot-ticks.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robostack.errors import ConfigError, DecodeError
from robostack.model import rules
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import PipelineConfig
from robostack.recording import schemas
from robostack.recording.recorder import MessageSink
from robostack.referee.codec import decode_referee
from robostack.referee.state_machine import GameStateConfig
from robostack.replay.log import Event, TeamLog, team_name
from robostack.replay.replayer import Progress, Replayer
from robostack.replay.whatif import NONE
from robostack.soccer.ordered import OrderedTeam
from robostack.vision.codec import decode_vision

TICK_INTERVAL = 0.01  # s: the shortest time between two ticks (at most 100 Hz)
DIVISION_A_FROM = 10.5  # m of field length


@dataclass(frozen=True)
class InputsReplay:
    """What our stack did on a log of inputs: ``ticks`` run in the window, ``decided`` of them with a world
    (the referee had named us), each EA's robot-ticks (``(none)``: no EA active), the first and last tick."""

    prefix: str
    ordering: str
    ticks: int
    decided: int
    active: Counter[str]
    start_s: float
    end_s: float
    our_color: str | None  # the colour we played at the last tick (None: never named)
    names: tuple[str, ...] = ()  # the teams' names in the log's first Referee packet (yellow, blue)

    @property
    def team(self) -> str:
        return team_name(self.prefix)


def with_ticks(team: TeamLog, interval: float = TICK_INTERVAL) -> TeamLog:
    """``team`` with a ``/world`` mark after each vision datagram that comes ``interval`` s or more after the
    previous mark (see the module docstring)."""
    step = round(interval * 1e9)
    events: list[Event] = []
    last: int | None = None
    for event in team.events:
        events.append(event)
        if event.topic == schemas.VISION and (last is None or event.log_time - last >= step):
            events.append(Event(schemas.WORLD, event.log_time, b"", event.log_time / 1e9))
            last = event.log_time
    marks = sum(event.topic == schemas.WORLD for event in events)
    return TeamLog(team.prefix, None, team.link_url, events, {schemas.WORLD: marks})


def stack_config(team: TeamLog, *, color: TeamColor | None, name: str | None) -> PipelineConfig:
    """Our stack's configuration for a log of inputs: we are ``color`` or the team the referee calls ``name``;
    the field from the log's first geometry packet (see the module docstring)."""
    geometry = next(_geometries(team), None) or FieldGeometry.division_a()
    division = rules.Division.A if geometry.length >= DIVISION_A_FROM else rules.Division.B
    return PipelineConfig(
        GameStateConfig(our_color=color, our_name=name, division=division), geometry=geometry
    )


def _geometries(team: TeamLog) -> Iterator[FieldGeometry]:
    for event in team.events:
        if event.topic == schemas.VISION:
            try:
                geometry = decode_vision(event.data).geometry
            except DecodeError:
                continue
            if geometry is not None:
                yield geometry


class _Played(Replayer):
    def __init__(self, team: TeamLog, source: str, from_s: float, **options: Any) -> None:
        super().__init__(team, source, from_s, **options)
        self.active: Counter[str] = Counter()
        self.decided_ticks = 0

    def ticked(self) -> None:
        tick = self.last
        if tick is None or tick.world is None:
            return
        self.decided_ticks += 1
        self.active.update(decision.active or NONE for decision in tick.decisions)


def play_inputs(
    team: TeamLog,
    source: str,
    *,
    color: TeamColor | None = None,
    name: str | None = None,
    ordering: str | Path | None = None,
    from_s: float = 0.0,
    to_s: float = math.inf,
    recorder: MessageSink | None = None,
    progress: Progress | None = None,
) -> InputsReplay:
    """Our order-based team (``ordering``: the paper's by default) on the inputs of ``team``, as ``color`` or
    as the team the referee names ``name`` (exactly one); with ``recorder``, recorded into it."""
    policy = OrderedTeam() if ordering is None else OrderedTeam(ordering)
    ticked = with_ticks(team)
    replayer = _Played(
        ticked,
        source,
        from_s,
        policy=policy,
        config=stack_config(team, color=color, name=name),
        recorder=recorder,
    )
    replayer.run(ticked, to_s=to_s, progress=progress)
    last = replayer.last
    our = last.game.our_color if last is not None else None
    return InputsReplay(
        team.prefix,
        policy.source,
        replayer.ticks,
        replayer.decided_ticks,
        replayer.active,
        replayer.start if replayer.start is not None else 0.0,
        replayer.end,
        None if our is None else our.name.lower(),
        _names(team),
    )


def _names(team: TeamLog) -> tuple[str, ...]:
    return next(_referee_names(team), ())


def _referee_names(team: TeamLog) -> Iterator[tuple[str, str]]:
    """The two team names (yellow, blue) of each Referee packet of ``team`` that decodes, in order."""
    for event in team.events:
        if event.topic == schemas.REFEREE:
            try:
                message = decode_referee(event.data)
            except DecodeError:
                continue
            yield message.yellow.name, message.blue.name


def check_name(team: TeamLog, source: str, name: str) -> None:
    """``ConfigError`` naming ``--team-name`` when no Referee packet of ``team`` gives a team the name ``name``
    (compared as the game state compares it: case and surrounding spaces aside), with the names it gives."""
    wanted = name.strip().casefold()
    names: dict[str, None] = {}  # every name given, in order
    for given in _referee_names(team):
        if any(one.strip().casefold() == wanted for one in given):
            return  # (the rest of a long log's packets need no decoding here)
        names.update(dict.fromkeys(one for one in given if one))
    known = ", ".join(repr(one) for one in names) or "none: no Referee packet names a team"
    raise ConfigError(source, "--team-name", f"a team the log's referee names ({known})", name)


def shares(counts: Mapping[str, int]) -> list[tuple[str, float]]:
    """Each name's share of the total, largest first (ties by name)."""
    total = sum(counts.values())
    if not total:
        return []
    return sorted(((key, n / total) for key, n in counts.items()), key=lambda item: (-item[1], item[0]))
