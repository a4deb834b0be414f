"""A recording read back for a replay: per team (topic prefix) its configuration and its messages in file order.

The file is read record by record (:func:`robostack.recording.salvage.records_until_cut`, as ``log info``
and ``log recover`` read it), so the messages come in the order they were written — the order the stack saw
them; messages with equal log times keep it, which sorting by log time would not promise — and a file that
was never finished (killed) is read up to its cut. A team is a prefix under which a robostack channel was
recorded: ``/yellow`` and ``/blue`` for an in-process match, ``""`` for the field daemon's one team
(``robostack.recording.TeamRecorder``).

Only what a replay feeds or compares is kept: the datagrams, the radio frames (their bytes, base64 undone),
the link's changes (``/radio/link``, checked: its ``data`` the state, ``open`` or ``down``, and its ``detail``
the reason) and the tick marks (``/world``, or ``/decisions`` in a file without ``/world``) with their exact
times.
"""

from __future__ import annotations

import base64
import binascii
import json
import re
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.records import Channel, Message

from robostack.errors import ConfigError
from robostack.recording import schemas
from robostack.recording.salvage import StreamEnd, records_until_cut, require_magic

FED = (schemas.VISION, schemas.REFEREE, schemas.RADIO_RX)
"""What the replay hands the pipeline and its link, as the stack received it."""
MARKS = (schemas.WORLD, schemas.DECISIONS)
"""Topics one of which is recorded once per tick, at the tick's time (``/world`` preferred)."""
SUFFIXES = (*FED, schemas.RADIO_TX, schemas.RADIO_LINK, *MARKS, schemas.DIAGNOSTICS, schemas.CONFIG)


@dataclass(frozen=True, slots=True)
class Event:
    """One recorded message: its topic without the team prefix, its log time (ns) and its payload.

    ``t`` is the exact time of a tick mark (its JSON ``t``, full precision), else ``None``; ``data`` is the
    radio frame's bytes for ``/radio/tx`` and ``/radio/rx``, the state (``open``, ``down``) for ``/radio/link``,
    whose ``detail`` says why it is down.
    """

    topic: str
    log_time: int
    data: bytes
    t: float | None = None
    detail: str = ""


def team_name(prefix: str) -> str:
    """What the output calls the team recorded under ``prefix``: ``yellow`` for ``/yellow``, ``team`` for the
    field daemon's unprefixed one."""
    return prefix.lstrip("/") or "team"


@dataclass
class TeamLog:
    """One team's part of a recording: its ``/config`` document and every other message, in file order."""

    prefix: str
    config: Mapping[str, Any] | None = None
    link_url: str = ""
    events: list[Event] = field(default_factory=list)
    marks: dict[str, int] = field(default_factory=dict)  # tick-mark topic -> messages

    @property
    def name(self) -> str:
        return team_name(self.prefix)

    @property
    def mark(self) -> str | None:
        """The topic whose messages are this team's ticks: ``/world``, else ``/decisions``, else none."""
        return next((topic for topic in MARKS if self.marks.get(topic)), None)


@dataclass(frozen=True)
class RecordingLog:
    """The teams of one file (sorted by prefix), and whether the file was finished (has its summary end)."""

    source: str
    teams: tuple[TeamLog, ...]
    finished: bool
    inputs_only: bool = False
    """The file holds datagrams and nothing of a team (no ``/config``, marks or radio frames): a converted SSL
    log (:mod:`.inputs`); its teams are the prefixes with datagrams, their ``config`` ``None``."""


def read_log(path: str | Path, *, keep: Collection[str] = (schemas.DECISIONS,)) -> RecordingLog:
    """Read the recording at ``path``; ``ConfigError`` naming the file when it is missing, no MCAP file, or
    holds no team with its ``/config`` (a file of datagrams alone is a log of inputs: ``inputs_only``).

    Of the tick marks (:data:`MARKS`) only the topics in ``keep`` keep their bytes (``/decisions`` by default:
    what a what-if compares; ``/world`` too for what reads the tracked ball); the others keep only their ``t``."""
    source = str(path)
    try:
        with open(path, "rb") as file:
            require_magic(file, source)
            file.seek(0)
            teams, finished = _read(file, source, frozenset(keep))
    except OSError as error:
        raise ConfigError(source, "file", "a readable MCAP file", error.strerror or str(error)) from None
    if teams and all(team.config is None and not team.marks and not team.link_url for team in teams.values()):
        return RecordingLog(
            source, tuple(teams[prefix] for prefix in sorted(teams)), finished, inputs_only=True
        )
    if not teams:
        raise ConfigError(source, "/config", "a robostack recording (no team's /config in the file)")
    for team in teams.values():
        if team.config is None:
            raise ConfigError(source, f"{team.prefix}/config", "the team's recorded configuration (missing)")
    return RecordingLog(source, tuple(teams[prefix] for prefix in sorted(teams)), finished)


def _split(topic: str) -> tuple[str, str] | None:
    for suffix in SUFFIXES:
        if topic.endswith(suffix):
            return topic[: -len(suffix)], suffix
    return None


def _read(file: Any, source: str, keep: frozenset[str]) -> tuple[dict[str, TeamLog], bool]:
    channels: dict[int, tuple[str, str] | None] = {}
    teams: dict[str, TeamLog] = {}  # a team is a prefix with a message (a channel alone is none)
    end = StreamEnd()
    for record in records_until_cut(file, end):  # a killed recording: what came before its cut
        if isinstance(record, Channel):
            channels[record.id] = _split(record.topic)
        elif isinstance(record, Message):
            known = channels.get(record.channel_id)
            if known is not None:
                prefix, suffix = known
                _add(teams.setdefault(prefix, TeamLog(prefix)), suffix, record, source, keep)
    return teams, end.finished


def _add(team: TeamLog, suffix: str, message: Message, source: str, keep: frozenset[str]) -> None:
    where = f"{team.prefix}{suffix} at {message.log_time} ns"
    if suffix == schemas.CONFIG:
        if team.config is None:
            team.config = json_document(message.data, source, where)
        return
    if suffix in (schemas.RADIO_TX, schemas.RADIO_RX):
        link, data = _radio(message.data, source, where, need_link=not team.link_url)
        team.link_url = team.link_url or link
        team.events.append(Event(suffix, message.log_time, data))
    elif suffix == schemas.RADIO_LINK:
        link, state, detail = _link_change(message.data, source, where)
        team.link_url = team.link_url or link
        team.events.append(Event(suffix, message.log_time, state.encode(), detail=detail))
    elif suffix in MARKS:
        team.marks[suffix] = team.marks.get(suffix, 0) + 1
        kept = bytes(message.data) if suffix in keep else b""
        team.events.append(Event(suffix, message.log_time, kept, _mark_time(message.data, source, where)))
    elif suffix in FED:
        team.events.append(Event(suffix, message.log_time, bytes(message.data)))


# The recorder's own shapes, read without a JSON parser (most of a file's messages are these two; the
# replay needs only a mark's ``t`` and a frame's bytes). Anything else is parsed whole, with its errors.
_MARK_HEAD = re.compile(rb'\{"t":(-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?|null)[,}]')
_RADIO = re.compile(rb'\{"link":("(?:[^"\\]|\\.)*"),"data":"([A-Za-z0-9+/=]*)"\}\Z')


def _mark_time(data: bytes, source: str, where: str) -> float | None:
    """A tick mark's exact ``t`` (``None`` when it has none): the head ``{"t":<number>,`` the recorder writes."""
    head = _MARK_HEAD.match(data)
    if head is not None:
        number = head.group(1)
        return None if number == b"null" else float(number)
    t = json_document(data, source, where).get("t")
    return float(t) if isinstance(t, int | float) and not isinstance(t, bool) else None


def _radio(data: bytes, source: str, where: str, *, need_link: bool) -> tuple[str, bytes]:
    """A radio message's link URL (read only when ``need_link``) and its frame's bytes."""
    fast = _RADIO.match(data)
    if fast is not None:
        link, encoded = (json.loads(fast.group(1)) if need_link else ""), fast.group(2)
    else:
        document = json_document(data, source, where)
        link, encoded = document.get("link", ""), document.get("data")
    try:
        if not isinstance(encoded, bytes | str):
            raise ValueError("no data")
        return str(link), base64.b64decode(encoded, validate=True)
    except (binascii.Error, ValueError):
        raise ConfigError(source, where, "a radio frame {link, data: base64}", data) from None


def _link_change(data: bytes, source: str, where: str) -> tuple[str, str, str]:
    """A ``/radio/link`` message's URL, state and detail; ``ConfigError`` for another shape."""
    document = json_document(data, source, where)
    link, state, detail = (document.get(key) for key in ("link", "state", "detail"))
    if state not in schemas.LINK_STATES or not isinstance(link, str) or not isinstance(detail, str):
        expected = "a link change {link, state: " + " or ".join(schemas.LINK_STATES) + ", detail}"
        raise ConfigError(source, where, expected, bytes(data[:80]))
    return link, state, detail


def json_document(data: bytes, source: str, where: str) -> Any:
    """``data`` as a JSON object; ``ConfigError`` naming ``source`` and ``where`` for anything else."""
    try:
        document = json.loads(data)
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise ConfigError(source, where, "a JSON message", bytes(data[:40])) from None
    if not isinstance(document, dict):
        raise ConfigError(source, where, "a JSON object", document)
    return document
