"""An in-process match: the whole stack against the simulated field on one sim clock, as fast as the CPU goes.

Per control tick (100 Hz by default), in this order:

1. each team's ``TeamPipeline`` decides on what it has received and sends one radio frame over its link; the
   runner flushes the link and lets the base station read until that frame has arrived whole, so that the
   station sees it in this tick on every transport;
2. each team's simulated base station (``Transceiver``) decodes the bytes and drives its robots' firmware;
3. the world advances one control period of fixed physics steps;
4. the cameras capture the new truth, the game controller judges it;
5. every datagram due by now — SSL-Vision from the cameras, Referee from the game controller — is handed to
   both pipelines with the sim time as their receive time, and telemetry is drained from the links until
   each has what its base station sent in this tick.

The radio transport is configuration (``RADIOS``): ``pair`` (an in-process ``pair://`` serial cable, the
default: no file descriptors, no threads), ``pty`` (a real pty per team, the stack opening the slave path
through pyserial as the field daemon opens a USB base station) or ``can`` (python-can's virtual bus, one fresh
channel per team). The same bytes go over each, and the hand-offs above make them equally exact, so one seed
gives the same match on all three; a hand-off that does not complete within ``HANDOFF_TIMEOUT`` seconds is
counted as a radio error (``late``) rather than waited for forever.

When both stacks' tracker configs and fields are equal (and no fault gives one team other vision datagrams than
the other: none does, ``sim.injection``), they share one decode and one tracker
(``robostack.pipeline.SharedVision``): step 5 decodes each SSL-Vision datagram once, feeds the one tracker with it
and hands the decoded packet to both pipelines, and the tracker predicts to each tick's time once for both. The
per-team parts stay per team (game state, geometry refusals, counts, alerts, the recorder's tap), and a match
plays the same with ``share_vision=False`` as with it, byte for byte: the sharing only saves the second copy of
the same work. :func:`vision_sharing_off` says when it is off.

With ``record`` (a path or a binary stream) both stacks are recorded into one MCAP file, each team's topics
under ``/yellow`` and ``/blue`` (:class:`robostack.recording.TeamRecorder`); the file is finished at
``close()``, after the stop frames. ``live`` is another sink the same channels go to (a
:class:`robostack.recording.live.LiveView`, with the file through a ``Tee``); the caller owns it and closes it after
the match. Recording changes no decision: it only taps the pipelines and links.

The stack cannot tell this from the field: it only ever sees datagrams and a link. Nothing here reads the
wall clock (the hand-offs wait on the transport, bounded); ``robostack sim`` measures the real-time factor
around ``run``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from functools import partial
from typing import IO

from firmware_proto import TelemetryFrame
from robostack.errors import ConfigError
from robostack.model.rules import Division
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import PipelineConfig, SharedVision, TeamPipeline, Tick
from robostack.radio import RadioLink, open_link
from robostack.recording import MessageSink, Recorder, TeamRecorder, Tee
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.team import Team
from robostack.vision.codec import FieldLines
from sim.camera import PROFILES, CameraSystem
from sim.endpoints import open_endpoint
from sim.fault_report import FaultMeter, FaultReport
from sim.faults import LinkFaults
from sim.game_controller import GameController
from sim.injection import FaultSchedule, InjectedFault
from sim.match import MatchConfig
from sim.transceiver import Transceiver
from sim.world import SimWorld

COLORS = (TeamColor.YELLOW, TeamColor.BLUE)
TEAM_NAMES = {TeamColor.YELLOW: "robostack yellow", TeamColor.BLUE: "robostack blue"}
# radio transport -> the base stations' endpoint (sim.endpoints); every one is fresh, so matches never meet
RADIOS: dict[str, str] = {"pair": "memory", "pty": "pty", "can": "can"}
HANDOFF_TIMEOUT = 1.0  # s a transport may stay silent while a frame or telemetry is due before it is late
MAX_DRAIN = 10_000  # frames taken from a link per tick: bounded even if a station floods it


@dataclass(frozen=True, slots=True)
class MatchKind:
    """A match format: the division's field and rules, and robots per team."""

    division: Division
    robots: int

    @property
    def geometry(self) -> FieldGeometry:
        return FieldGeometry.division_a() if self.division is Division.A else FieldGeometry.division_b()


MATCHES: dict[str, MatchKind] = {
    "2v2": MatchKind(Division.B, 2),
    "5v5": MatchKind(Division.B, 5),
    "6v6": MatchKind(Division.B, 6),
    "11v11": MatchKind(Division.A, 11),
}


@dataclass(frozen=True)
class MatchOptions:
    """What to play. ``duration_s`` of sim time is split into two halves with a short break between.

    ``faults`` is what goes wrong on both teams' radio links all match long; ``inject`` the faults injected at
    set times (``sim.injection``), each measured in ``MatchResult.faults``. ``field_lines`` is whose names the
    geometry packet gives the defense areas' side lines (``robostack.vision.codec.FieldLines``).
    """

    kind: MatchKind
    duration_s: float = 60.0
    seed: int = 0
    camera: str = "realistic"
    physics_hz: int = 500
    control_hz: int = 100
    half_time_s: float = 2.0
    faults: LinkFaults = field(default_factory=LinkFaults)
    inject: tuple[InjectedFault, ...] = ()
    field_lines: FieldLines = FieldLines.GRSIM


@dataclass(frozen=True)
class MatchResult:
    """``watchdog_stops``: times a robot's firmware watchdog halted it, by team; ``faults``: one report per
    injected fault (``MatchOptions.inject``)."""

    score: dict[str, int]
    sim_time_s: float
    radio: dict[str, int]
    rule_violations: dict[str, int]
    input_rejected: dict[str, int]
    watchdog_stops: dict[str, int] = field(default_factory=dict)
    faults: tuple[FaultReport, ...] = ()


def kickoff_positions(kind: MatchKind, positive_half: bool) -> list[tuple[int, float, float, float]]:
    """(id, x, y, heading) for a team in its own half, keeper (id 0) on its goal line, facing the centre."""
    geometry = kind.geometry
    sign = 1.0 if positive_half else -1.0
    spots = [(0, sign * (geometry.half_length - 0.2), 0.0)]
    field_players = kind.robots - 1
    for index in range(field_players):
        row, col = divmod(index, 3)
        x = sign * (geometry.half_length * (0.25 + 0.2 * row))
        y = (col - 1) * geometry.half_width * 0.5 if field_players > 1 else 0.0
        spots.append((index + 1, x, y))
    heading = math.pi if positive_half else 0.0
    return [(robot_id, x, y, heading) for robot_id, x, y in spots]


class SimulatedField:
    """Everything that stands in for the field: world, cameras, game controller, one base station per team.

    ``advance`` runs one control period and returns the datagrams that came due, so the same field serves an
    in-process match (``InProcessMatch``) and another process over UDP and a pty (``sim.serve``).
    """

    def __init__(
        self,
        options: MatchOptions,
        radio: str = "memory",
        radio_spec: Callable[[str], str] | None = None,
    ) -> None:
        """``radio`` names the base stations' endpoint (``sim.endpoints``); ``radio_spec`` may make one per
        team from the team's name (``"yellow"``, ``"blue"``), for endpoints that cannot be shared."""
        if options.camera not in PROFILES:
            raise ValueError(f"camera: expected one of {sorted(PROFILES)}, got {options.camera!r}")
        self.options = options
        kind = options.kind
        geometry = kind.geometry
        self.world = SimWorld(geometry, physics_hz=options.physics_hz, seed=options.seed)
        for color in COLORS:
            for robot_id, x, y, heading in kickoff_positions(kind, positive_half=color is TeamColor.BLUE):
                self.world.add_robot(color, robot_id, x, y, heading)
        self.world.set_ball(0.0, 0.0)
        self.cameras = CameraSystem(
            geometry, PROFILES[options.camera], seed=options.seed + 1, field_lines=options.field_lines
        )
        half = max(1.0, (options.duration_s - options.half_time_s) / 2.0)
        self.game_controller = GameController(
            MatchConfig(
                division=kind.division,
                yellow_name=TEAM_NAMES[TeamColor.YELLOW],
                blue_name=TEAM_NAMES[TeamColor.BLUE],
                yellow_goalkeeper=0,
                blue_goalkeeper=0,
                half_duration_s=half,
                half_time_s=options.half_time_s,
                blue_team_on_positive_half=True,  # blue defends +x; the stack learns it from the referee
                first_kickoff=TeamColor.YELLOW,
            )
        )
        self.dt = 1.0 / options.control_hz
        self.schedule = FaultSchedule(options.inject)
        self.truth = self.world.truth()  # the field as the cameras last captured it (refreshed by advance)
        self.stations: dict[TeamColor, Transceiver] = {}
        for number, color in enumerate(COLORS):
            self.stations[color] = Transceiver(
                self.world,
                color,
                endpoint=open_endpoint(radio_spec(color.name.lower()) if radio_spec else radio),
                faults=self.schedule.link_faults(options.faults, color),
                seed=options.seed + 10 + number,
            )
        self.schedule.arm(self.game_controller, self.cameras, self.stations)

    @property
    def time(self) -> float:
        return self.world.time

    def advance(self) -> tuple[list[bytes], list[bytes]]:
        """Base stations take what arrived, the world moves one control period, cameras and referee judge it.

        Returns the SSL-Vision and the Referee datagrams due by the new sim time.
        """
        now = self.world.time
        for station in self.stations.values():
            station.tick(now)
        self.world.step(self.dt)
        now = self.world.time
        self.truth = self.world.truth()
        self.cameras.tick(self.truth)
        self.game_controller.tick(self.world)
        return self.cameras.due(now), self.game_controller.due(now)

    def inject(self, fault: InjectedFault) -> None:
        """One more fault, mid-match (``FaultSchedule.add``)."""
        self.schedule.add(fault, self.game_controller, self.cameras, self.stations)

    def watchdog_stops(self) -> dict[str, int]:
        """Times a robot's firmware watchdog halted it, by team."""
        return {
            color.name.lower(): sum(firmware.watchdog_stops for firmware in station.firmware.values())
            for color, station in self.stations.items()
        }

    def radio_errors(self) -> int:
        return sum(sum(station.stats.errors.values()) for station in self.stations.values())

    def close(self) -> None:
        """Let the base stations take the links' last (stop) frames, then release them. Safe twice."""
        for station in self.stations.values():
            if not station.closed:
                station.tick(self.world.time)
                station.close()


def vision_sharing_off(
    configs: Mapping[TeamColor, PipelineConfig], faults: Iterable[InjectedFault]
) -> str | None:
    """Why the two stacks of a match cannot share one decode and one tracker, or ``None`` when they can: their
    trackers would differ if their configs or fields did, or if a fault gave one team other datagrams."""
    yellow, blue = configs[TeamColor.YELLOW], configs[TeamColor.BLUE]
    if yellow.tracker != blue.tracker:
        return "the teams' tracker configs differ"
    if yellow.geometry != blue.geometry:
        return "the teams' fields differ"
    for fault in faults:
        if fault.splits_vision:
            return f"{fault} changes one team's vision only"
    return None


class InProcessMatch:
    """One match, stack and sim in one process; see the module docstring. A context manager.

    ``radio`` is the transport between each stack and its base station, one of ``RADIOS``. ``share_vision``
    False keeps a decode and a tracker per stack even where they could be shared (the tests compare the two);
    :attr:`vision_shared` says whether they are, :attr:`vision_sharing` why not.
    """

    def __init__(
        self,
        options: MatchOptions,
        teams: dict[TeamColor, Team] | None = None,
        *,
        radio: str = "pair",
        record: str | IO[bytes] | None = None,
        live: MessageSink | None = None,
        share_vision: bool = True,
    ) -> None:
        if radio not in RADIOS:
            raise ConfigError("InProcessMatch", "radio", " or ".join(RADIOS), radio)
        self.options = options
        self.radio = radio
        self.field = SimulatedField(options, radio=RADIOS[radio])
        self.world = self.field.world
        self.game_controller = self.field.game_controller
        kind = options.kind
        self.links: dict[TeamColor, RadioLink] = {}
        self.pipelines: dict[TeamColor, TeamPipeline] = {}
        self._telemetry_heard = dict.fromkeys(COLORS, 0)
        self._late = 0
        self.last_ticks: dict[
            TeamColor, Tick
        ] = {}  # what each stack decided in the latest step (tournaments)
        teams = teams or {color: BaselineTeam() for color in COLORS}
        ids = range(kind.robots)
        self.fault_meter = FaultMeter(options.inject, dict.fromkeys(COLORS, ids)) if options.inject else None
        configs = {
            color: PipelineConfig(
                GameStateConfig(our_color=color, division=kind.division),
                geometry=kind.geometry,
                robot_ids=tuple(range(kind.robots)),
            )
            for color in COLORS
        }
        off = vision_sharing_off(configs, options.inject)
        self.vision_sharing = "off by share_vision=False" if not share_vision else off or "on"
        self.shared_vision: SharedVision | None = None
        if share_vision and off is None:
            first = configs[COLORS[0]]
            self.shared_vision = SharedVision(first.tracker, first.geometry)
        try:
            for color in COLORS:
                link = open_link(
                    self.field.stations[color].stack_url,
                    clock=self._link_clock,
                    stop_robots=range(kind.robots),
                )
                self.links[color] = link
                self.pipelines[color] = TeamPipeline(
                    configs[color], teams[color], link, shared=self.shared_vision
                )
        except BaseException:
            for link in self.links.values():
                link.close()
            self.field.close()
            raise
        self.recorder: Recorder | None = None
        if record is not None:
            self.recorder = Recorder(record, clock=self._clock)
        sinks = [sink for sink in (self.recorder, live) if sink is not None]
        if sinks:
            sink = sinks[0] if len(sinks) == 1 else Tee(*sinks)
            for color, pipeline in self.pipelines.items():
                prefix = f"/{color.name.lower()}"
                TeamRecorder(sink, pipeline, clock=self._clock, prefix=prefix).attach()

    def _clock(self) -> float:
        return self.world.time

    @property
    def _link_clock(self) -> Callable[[], float]:
        """:meth:`_clock` as the links read it, several times a tick: ``world.time`` without a method of ours
        around it (``getattr`` bound by ``partial`` is C code; the property is the one Python call left)."""
        return partial(getattr, self.world, "time")

    @property
    def vision_shared(self) -> bool:
        """Do the two stacks share one decode and one tracker now?"""
        return self.shared_vision is not None

    def stop_sharing_vision(self, why: str) -> None:
        """Give each stack a tracker of its own from here, a copy of the shared one (a fault is about to give
        one team other vision datagrams than the other); the match plays on as if they had never shared."""
        if self.shared_vision is None:
            return
        for pipeline in self.pipelines.values():
            pipeline.leave_shared()
        self.shared_vision = None
        self.vision_sharing = why

    def inject(self, fault: InjectedFault) -> None:
        """One more fault, mid-match: armed on the field and measured with the others (``MatchResult.faults``)."""
        if fault.splits_vision:
            self.stop_sharing_vision(f"{fault} changes one team's vision only")
        self.field.inject(fault)
        if self.fault_meter is None:
            ids = range(self.options.kind.robots)
            self.fault_meter = FaultMeter((), dict.fromkeys(COLORS, ids))
        self.fault_meter.add(fault)

    @property
    def time(self) -> float:
        return self.world.time

    def step(self) -> None:
        """One control tick (see the module docstring)."""
        now = self.world.time
        for color, pipeline in self.pipelines.items():
            self.last_ticks[color] = pipeline.tick(now)
            self._hand_over(color)
        vision, referee = self.field.advance()
        now = self.world.time
        shared = self.shared_vision
        decoded = [shared.decode(datagram, now) for datagram in vision] if shared is not None else None
        for pipeline in self.pipelines.values():
            for index, datagram in enumerate(vision):
                pipeline.vision(datagram, now, decoded[index] if decoded is not None else None)
            for datagram in referee:
                pipeline.referee(datagram, now)
        for color in COLORS:
            self._drain(color)
        if self.fault_meter is not None:
            self.fault_meter.observe(self.last_ticks, self.field.truth)

    def _hand_over(self, color: TeamColor) -> None:
        """The frames the stack sent are at its base station: written by the link, read by the station."""
        link, station = self.links[color], self.field.stations[color]
        if not (link.flush(HANDOFF_TIMEOUT) and station.await_frames(link.frames_sent, HANDOFF_TIMEOUT)):
            self._late += 1

    def _drain(self, color: TeamColor) -> None:
        """Take every frame the link holds, waiting (bounded) for the telemetry its station sent so far."""
        link = self.links[color]
        due = self.field.stations[color].telemetry_sent
        heard = self._telemetry_heard[color]
        taken = 0
        while taken < MAX_DRAIN:
            frames = link.drain(MAX_DRAIN - taken)  # what recv(0.0) gives until it gives None
            taken += len(frames)
            for frame in frames:
                if isinstance(frame, TelemetryFrame):
                    heard += 1
            if heard >= due or taken >= MAX_DRAIN:
                break
            # a pty hands over at once almost always; wait only when it did not
            late = link.recv(HANDOFF_TIMEOUT)
            if late is None:  # lost or very late: count it once, stop waiting
                self._late += 1
                heard = due
                break
            taken += 1
            heard += isinstance(late, TelemetryFrame)
        self._telemetry_heard[color] = heard

    def run(self, observe: Callable[[InProcessMatch], None] | None = None) -> MatchResult:
        """Play until ``duration_s`` of sim time passed or the game controller ended the match; ``observe`` (a
        tournament's counts, ``sim.game_stats.GameStats.observe``) sees the match after every control tick."""
        ticks = round(self.options.duration_s / self.field.dt)
        for _ in range(ticks):
            if self.game_controller.finished:
                break
            self.step()
            if observe is not None:
                observe(self)
        return self.result()

    def result(self) -> MatchResult:
        score = self.game_controller.score
        links = [link.stats() for link in self.links.values()]
        errors = self.field.radio_errors() + sum(sum(stats.errors.values()) for stats in links) + self._late
        rejected: dict[str, int] = {}
        for color, pipeline in self.pipelines.items():
            layers = pipeline.rejected()
            for kind, count in {**layers["pipeline"], **layers["tracker"]}.items():
                rejected[f"{color.name.lower()}.{kind}"] = count
        reports: tuple[FaultReport, ...] = ()
        if self.fault_meter is not None:
            alerts = {color: pipeline.alerts for color, pipeline in self.pipelines.items()}
            reports = tuple(self.fault_meter.figures(alerts, self.world.time))
        return MatchResult(
            score={"yellow": score[TeamColor.YELLOW], "blue": score[TeamColor.BLUE]},
            sim_time_s=self.world.time,
            radio={"frames": sum(stats.frames_sent for stats in links), "errors": errors},
            rule_violations=dict(self.game_controller.rule_violations),
            input_rejected=rejected,
            watchdog_stops=self.field.watchdog_stops(),
            faults=reports,
        )

    def close(self) -> None:
        """Stop every robot over its link (the links send stop frames), then release the base stations.

        The stations read the stop frames first (bounded, as every tick), so they reach the robots on a pty too.
        """
        for color, pipeline in self.pipelines.items():
            pipeline.close()
            station = self.field.stations[color]
            if not station.closed:
                station.await_frames(self.links[color].frames_sent, HANDOFF_TIMEOUT)
        if self.recorder is not None:
            self.recorder.close()
        self.field.close()

    def __enter__(self) -> InProcessMatch:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
