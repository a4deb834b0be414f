"""Faults injected into the simulated field at set sim times: what ``robostack sim --fault KIND@T[:D]`` names.

One :class:`InjectedFault` per fault, parsed from ``KIND@T[:D][/TEAM]`` by :func:`parse_fault`, and one
:class:`FaultSchedule` that the :class:`~sim.runner.SimulatedField` arms when it is built: the radio faults
become windows of its base stations' :class:`~sim.faults.LinkFaults`, every other fault is handed, with its
time, to the part it strikes (game controller, cameras, a robot's firmware), which acts at its first tick at or
after that time. Everything runs on sim time and draws no random numbers, so the same seed and faults play the
same match, and a fault after the match's end changes nothing.

The kinds (docs/decisions.md, "Fault injection (issue 10)"):

- ``halt@T``, ``stop@T``: the operator gives HALT (STOP) at T and resumes :data:`RESUME_AFTER_S` later
  (``GameController.resume``).
- ``gc-restart@T``: the game controller's process restarts (``GameController.restart``): timestamps from 0,
  counter from 0, a new source identifier, HALT first; resumed as after ``halt@T``.
- ``vision-outage@T:D``: every camera is silent for D s (``CameraSystem.silence``).
- ``clock-spoof@T``: camera 0's first datagram sent at or after T says ``t_sent`` = ``t_capture`` + 0.99 s.
- ``tiny-geometry@T``: one geometry packet announcing :data:`TINY_FIELD` (1 m × 1 m) at T.
- ``radio-downlink@T:D``: one team's commands are lost for D s; telemetry still flows.
- ``radio-outage@T:D``: one team's link is dead both ways for D s.
- ``robot-dead@T:ID``: robot ID of one team stops answering for the rest of the match (``RobotFirmware.kill``).

Radio and robot faults hit one team, yellow unless ``/blue`` follows; the rest hit the field both teams share.
So every vision fault (``FaultKind.vision``) strikes the cameras both teams watch: both stacks still receive the
same datagrams at the same times, which is what lets an in-process match share one decode and one tracker
between them (``InjectedFault.splits_vision``, ``sim.runner.vision_sharing_off``).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from enum import StrEnum

from robostack.errors import ConfigError
from robostack.model.world import FieldGeometry, TeamColor
from robostack.referee.messages import RefereeCommand
from sim.camera import CameraSystem
from sim.faults import LinkFaults
from sim.game_controller import GameController
from sim.transceiver import Transceiver

RESUME_AFTER_S = 3.0
"""s from a halt, stop or game-controller restart to the operator resuming play."""

SPOOF_OFFSET_S = 0.99
"""s: a spoofed datagram's ``t_sent`` is its ``t_capture`` plus this."""

SPOOFED_CAMERA = 0

TINY_FIELD = FieldGeometry(1.0, 1.0, 0.2, 0.18, 0.3, 0.3, 0.2, 0.4, 0.1, goal_center_to_penalty_mark=0.3)
"""The 1 m × 1 m field a ``tiny-geometry`` packet announces (a consistent one, so only its size is wrong)."""


class FaultKind(StrEnum):
    HALT = "halt"
    STOP = "stop"
    GC_RESTART = "gc-restart"
    VISION_OUTAGE = "vision-outage"
    CLOCK_SPOOF = "clock-spoof"
    TINY_GEOMETRY = "tiny-geometry"
    RADIO_DOWNLINK = "radio-downlink"
    RADIO_OUTAGE = "radio-outage"
    ROBOT_DEAD = "robot-dead"

    @property
    def lasts(self) -> bool:
        """Does this kind take a duration (``KIND@T:D``)?"""
        return self in (FaultKind.VISION_OUTAGE, FaultKind.RADIO_DOWNLINK, FaultKind.RADIO_OUTAGE)

    @property
    def one_team(self) -> bool:
        """Does this kind hit one team's radio or robot (``/yellow``, ``/blue``) rather than the shared field?"""
        return self in (FaultKind.RADIO_DOWNLINK, FaultKind.RADIO_OUTAGE, FaultKind.ROBOT_DEAD)

    @property
    def vision(self) -> bool:
        """Does this kind change the vision datagrams (rather than the referee's, a radio or a robot)?"""
        return self in (FaultKind.VISION_OUTAGE, FaultKind.CLOCK_SPOOF, FaultKind.TINY_GEOMETRY)


FAULT_FORMAT = "KIND@T[:D][/TEAM]"
_FORMS = {
    kind: f"{kind.value}@T" + (":D" if kind.lasts else ":ID" if kind is FaultKind.ROBOT_DEAD else "")
    for kind in FaultKind
}
_TEAMS = {"yellow": TeamColor.YELLOW, "blue": TeamColor.BLUE}
_SYNTAX = re.compile(r"(?P<kind>[a-z-]+)@(?P<t>[^:/]*)(?::(?P<value>[^/]*))?(?:/(?P<team>.*))?")


@dataclass(frozen=True, slots=True)
class InjectedFault:
    """One fault: its ``kind``, its sim time ``t`` (s), how long it lasts (``duration_s``, 0 for a one-off),
    the robot (``robot-dead``) and the team it hits (``None``: both, through the field they share)."""

    kind: FaultKind
    t: float
    duration_s: float = 0.0
    robot_id: int | None = None
    team: TeamColor | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.t) and self.t >= 0.0):
            raise ConfigError("InjectedFault", "t", "a sim time >= 0 (s)", self.t)
        if self.kind.lasts != (self.duration_s > 0.0) or not math.isfinite(self.duration_s):
            expected = "a duration > 0 (s)" if self.kind.lasts else "no duration"
            raise ConfigError(
                "InjectedFault", "duration_s", f"{expected} for {self.kind.value}", self.duration_s
            )
        if (self.kind is FaultKind.ROBOT_DEAD) != (self.robot_id is not None):
            raise ConfigError("InjectedFault", "robot_id", "a robot id with robot-dead, and only there")
        if self.kind.one_team != (self.team is not None):
            raise ConfigError(
                "InjectedFault", "team", "a team for the radio and robot faults, and only there"
            )

    @property
    def end(self) -> float:
        return self.t + self.duration_s

    @property
    def teams(self) -> tuple[TeamColor, ...]:
        """The teams whose stacks meet the fault."""
        return (self.team,) if self.team is not None else (TeamColor.YELLOW, TeamColor.BLUE)

    @property
    def splits_vision(self) -> bool:
        """Does the fault change one team's vision datagrams and not the other's? No kind does today: the vision
        kinds strike the field's cameras, the one-team kinds a radio or a robot."""
        return self.team is not None and self.kind.vision

    def __str__(self) -> str:
        """The fault as ``--fault`` takes it (``parse_fault(str(fault)) == fault``)."""
        text = f"{self.kind.value}@{_text(self.t)}"
        if self.kind.lasts:
            text += f":{_text(self.duration_s)}"
        if self.robot_id is not None:
            text += f":{self.robot_id}"
        if self.team is not None:
            text += f"/{self.team.name.lower()}"
        return text


def parse_fault(text: str, option: str = "--fault") -> InjectedFault:
    """``KIND@T[:D][/TEAM]`` as an :class:`InjectedFault`; a :class:`ConfigError` naming ``option``, the text
    and what was expected otherwise."""

    def wrong(expected: str) -> ConfigError:
        return ConfigError(option, "", expected, text)

    match = _SYNTAX.fullmatch(text.strip())
    if match is None:
        raise wrong(f"{FAULT_FORMAT}, e.g. halt@10, vision-outage@10:0.5, robot-dead@9:1/blue")
    try:
        kind = FaultKind(match["kind"])
    except ValueError:
        raise wrong("a fault kind of " + ", ".join(kind.value for kind in FaultKind)) from None
    form = _FORMS[kind]
    t = _number(match["t"])
    if t is None or t < 0.0:
        raise wrong(f"{form} with T a sim time >= 0 in seconds")
    value, duration, robot_id = match["value"], 0.0, None
    if kind.lasts:
        length = _number(value)
        if length is None or not length > 0.0:
            raise wrong(f"{form} with D a duration > 0 in seconds")
        duration = length
    elif kind is FaultKind.ROBOT_DEAD:
        if value is None or not re.fullmatch(r"[0-9]{1,2}", value.strip()) or not 0 <= int(value) <= 15:
            raise wrong(f"{form} with ID a robot id 0..15")
        robot_id = int(value)
    elif value is not None:
        raise wrong(f"{form} (no value after a colon)")
    team: TeamColor | None = None
    if kind.one_team:
        team = _TEAMS.get((match["team"] or "yellow").strip().lower())
        if team is None:
            raise wrong(f"{form}[/TEAM] with TEAM yellow (the default) or blue")
    elif match["team"] is not None:
        raise wrong(f"{form} without a team: {kind.value} hits the field both teams share")
    return InjectedFault(kind, t, duration, robot_id, team)


def _text(value: float) -> str:
    """``value`` short (``10``, ``0.5``) where that is exact, else in full."""
    short = f"{value:g}"
    return short if float(short) == value else repr(value)


def _number(text: str | None) -> float | None:
    try:
        value = float(text) if text is not None else math.nan
    except ValueError:
        return None
    return value if math.isfinite(value) else None


class FaultSchedule:
    """The faults of one match, in time order, applied by the field (see the module docstring)."""

    def __init__(self, faults: Iterable[InjectedFault] = ()) -> None:
        self.faults = tuple(
            sorted(faults, key=lambda fault: fault.t)
        )  # stable: one time keeps the given order

    def link_faults(self, base: LinkFaults, color: TeamColor) -> LinkFaults:
        """``base`` with this schedule's radio windows for team ``color`` added."""
        return _with_windows(base, [fault for fault in self.faults if fault.team is color])

    def arm(
        self,
        game_controller: GameController,
        cameras: CameraSystem,
        stations: Mapping[TeamColor, Transceiver],
    ) -> None:
        """Give every fault that is not a link window to the part of the field it strikes, with its time; each
        part acts at its first tick at or after that time (so a camera frame captured before T and sent after
        it is the one a spoof stamps, as it would be). Called once, when the field is built."""
        for fault in self.faults:
            _arm(fault, game_controller, cameras, stations)

    def add(
        self,
        fault: InjectedFault,
        game_controller: GameController,
        cameras: CameraSystem,
        stations: Mapping[TeamColor, Transceiver],
    ) -> None:
        """One more fault on a field already built and running (a scenario's trigger): armed at once, a radio
        window added to its team's base station. A fault whose time has passed strikes at the next tick."""
        self.faults = tuple(sorted((*self.faults, fault), key=lambda known: known.t))
        _arm(fault, game_controller, cameras, stations)
        if fault.team is not None and fault.kind in (FaultKind.RADIO_OUTAGE, FaultKind.RADIO_DOWNLINK):
            station = stations[fault.team]
            station.set_faults(_with_windows(station.faults, [fault]))


def _with_windows(base: LinkFaults, faults: Iterable[InjectedFault]) -> LinkFaults:
    """``base`` with the radio windows of ``faults`` added."""
    faults = list(faults)
    outages = tuple((f.t, f.end) for f in faults if f.kind is FaultKind.RADIO_OUTAGE)
    downlink = tuple((f.t, f.end) for f in faults if f.kind is FaultKind.RADIO_DOWNLINK)
    if not (outages or downlink):
        return base
    return dataclasses.replace(
        base, outages=base.outages + outages, downlink_outages=base.downlink_outages + downlink
    )


def _arm(
    fault: InjectedFault,
    game_controller: GameController,
    cameras: CameraSystem,
    stations: Mapping[TeamColor, Transceiver],
) -> None:
    kind, t = fault.kind, fault.t
    if kind in (FaultKind.HALT, FaultKind.STOP):
        game_controller.inject(RefereeCommand.HALT if kind is FaultKind.HALT else RefereeCommand.STOP, t)
        game_controller.resume(t + RESUME_AFTER_S)
    elif kind is FaultKind.GC_RESTART:
        game_controller.restart(t)
        game_controller.resume(t + RESUME_AFTER_S)
    elif kind is FaultKind.VISION_OUTAGE:
        cameras.silence(t, fault.end)
    elif kind is FaultKind.CLOCK_SPOOF:
        cameras.spoof_clock(SPOOFED_CAMERA, t, SPOOF_OFFSET_S)
    elif kind is FaultKind.TINY_GEOMETRY:
        cameras.announce(TINY_FIELD, t)
    elif kind is FaultKind.ROBOT_DEAD and fault.team is not None and fault.robot_id is not None:
        firmware = stations[fault.team].firmware.get(fault.robot_id)
        if firmware is not None:  # a robot not on the field cannot die
            firmware.kill(t)
    # radio-downlink and radio-outage are LinkFaults windows, set when the base stations were built
