"""One team's stack between its inputs and its radio: datagrams in, commands and radio frames out.

This is the part the three uses of shared/DESIGN.md §2 share: the in-process match (``robostack sim``) feeds it
the simulated camera's and game controller's datagrams on the sim clock, the field daemon (``robostack run``,
robostack/daemon) the multicast datagrams on the wall clock, and log replay (``robostack replay``,
robostack/replay) a recording's datagrams on its recorded clock. Per tick:

    vision datagrams ─ decode ─> Tracker ─ snapshot(now) ─> to_world ─> WorldState ─┐
    referee datagrams ─ decode ─> GameStateMachine (+ the tracked ball) ─> GameState ┼─> team ─> safety
                                                                     wire records <─ WireConverter <─┘ ─> link

Nothing here reads a clock; every call carries ``now`` (seconds, the caller's clock). Bad datagrams are
counted in ``stats`` by kind and dropped. A geometry packet far from the configured field (:data:`GEOMETRY_TOLERANCE`
of its length or width) is refused and counted: one packet must not shrink the field the safety layer and the
tracker judge by.

What the stack notices about its inputs and link goes to :attr:`TeamPipeline.alerts`
(:mod:`robostack.model.health`): stale vision (no frame the tracker *used* for the safety layer's
``stale_vision_s``: the robots stop), a lost link or downlink, a silent robot, a silent referee (no Referee
packet for :data:`REFEREE_SILENT_S` once one was heard) — raised when they begin and cleared when they end — and
the one-off refusals (a geometry packet, a camera clock jump), raised at most once
per :data:`ONE_OFF_INTERVAL` s of each kind.

A :class:`PipelineTap` (a recorder, :mod:`robostack.recording`) set as :attr:`TeamPipeline.tap` sees every
datagram as received, every tick as decided and every change of link; with none set nothing changes.

Pipelines that receive the same vision datagrams at the same times — both stacks of an in-process match — may
share one decode and one tracker (:class:`SharedVision`): the shared part is only what their equal tracker
configs and fields would compute alike; the game state, the geometry each team believes, the refusals, the
counts of ``stats``, the alerts and the tap stay each pipeline's own.
"""

from __future__ import annotations

import copy
import logging
import math
from dataclasses import dataclass, field
from typing import Protocol

from firmware_proto import RobotCommand, RobotFault
from robostack.config import check, setting
from robostack.errors import DecodeError
from robostack.input_stats import InputStats
from robostack.model.command import Command
from robostack.model.game import GameState
from robostack.model.health import Alert, AlertKind, LinkState
from robostack.model.world import FieldGeometry, WorldState
from robostack.radio.errors import LinkError
from robostack.radio.link import RadioLink
from robostack.radio.stats import LinkHealth
from robostack.radio.wire import WireConverter
from robostack.referee.codec import decode_referee
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from robostack.safety import SafetyConfig, enforce, exempt_robot
from robostack.soccer.team import RobotDecision, Team, TeamDecision
from robostack.vision.codec import VisionPacket, decode_vision
from robostack.vision.tracked import TrackedState
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from robostack.vision.world_view import to_world

log = logging.getLogger(__name__)

GEOMETRY_TOLERANCE = 0.15  # relative difference in field length or width beyond which a geometry is refused
ONE_OFF_INTERVAL = 5.0  # s of the caller's clock between two alerts of the same one-off kind
REFEREE_SILENT_S = 1.0
"""s without a Referee packet, once one was heard, after which ``REFEREE_SILENT`` is raised: the game controller
sends one at least every 0.1 s (and on every change), so the game state the team plays by is the last it heard.
An alert for the operator only: the team goes on with that state (vision, not the referee, decides whether the
field is still there), as a team does whose game controller restarts."""


@dataclass(frozen=True)
class PipelineConfig:
    """Which team we are, and how the tracker and the safety layer behave.

    ``robot_ids`` always get a command (a stop, when nothing else applies) even while vision does not see
    them, so that HALT reaches a robot hidden under another.
    """

    game: GameStateConfig
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    geometry: FieldGeometry = field(default_factory=FieldGeometry.division_a)
    robot_ids: tuple[int, ...] = setting((), minimum=0, maximum=15)

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True)
class Tick:
    """What one tick decided: the inputs as the policy saw them, each robot's decision (an order-based team's
    admissible and active EAs; empty for a team without EAs) and what went to the radio."""

    t: float
    world: WorldState | None
    game: GameState
    commands: tuple[Command, ...]
    wire: tuple[RobotCommand, ...]
    decisions: tuple[RobotDecision, ...] = ()


class PipelineTap(Protocol):
    """Told of every input and every tick of a pipeline, on the caller's thread; must not block or raise."""

    def vision(self, datagram: bytes, now: float) -> None: ...

    def referee(self, datagram: bytes, now: float) -> None: ...

    def ticked(self, pipeline: TeamPipeline, tick: Tick) -> None: ...

    def linked(self, pipeline: TeamPipeline, now: float, why: str) -> None:
        """The pipeline goes on with another link (:meth:`TeamPipeline.replace_link`), ``None`` while down."""


class SharedVision:
    """One decode and one tracker for pipelines that receive the same vision datagrams at the same times.

    Both stacks of an in-process match (``robostack sim``) get every camera datagram at the same sim time and
    tick at the same sim time; with equal tracker configs and fields, their two trackers would take the same
    frames to the same tracks. Here it is done once: :meth:`decode` decodes a datagram and feeds the one
    tracker with it (the geometry it accepts first, as :meth:`TeamPipeline.vision` does), then the caller hands
    the result to each pipeline built with ``shared=`` this (``pipeline.vision(datagram, now, decoded)``);
    :meth:`snapshot` predicts to a tick's ``now`` once for all of them. The tracker's ``stats`` and
    ``last_used`` are then the ones each pipeline's own tracker would have had; the snapshot's side effects
    (the ``output_bounded`` count) happen once per ``now``, as they did once per pipeline.
    """

    def __init__(self, tracker: TrackerConfig, geometry: FieldGeometry) -> None:
        self.tracker = Tracker(tracker, geometry)
        self.geometry = geometry  # the configured field: a geometry packet far from it is refused
        self._snapshot: TrackedState | None = None  # the latest snapshot, until the tracker takes a frame

    def serves(self, config: PipelineConfig) -> bool:
        """Would a pipeline of ``config`` have built this tracker (the same tracker config and field)?"""
        return self.tracker.config == config.tracker and self.geometry == config.geometry

    def decode(self, datagram: bytes, now: float) -> VisionPacket | DecodeError:
        """``datagram`` decoded (or why it could not be), with the tracker fed once for every sharer."""
        try:
            packet = decode_vision(datagram)
        except DecodeError as error:
            return error
        if packet.geometry is not None and _far_from(packet.geometry, self.geometry) is None:
            self.tracker.set_geometry(packet.geometry)
            self._snapshot = None
        if packet.detection is not None:
            self.tracker.update(packet.detection, now)
            self._snapshot = None
        return packet

    def snapshot(self, now: float) -> TrackedState:
        """The tracker's snapshot at ``now``, made once for every sharer that ticks at that ``now``."""
        snapshot = self._snapshot
        if snapshot is None or snapshot.t != now:
            snapshot = self._snapshot = self.tracker.snapshot(now)
        return snapshot


class TeamPipeline:
    """Decode, track, decide, make safe, serialise — for one team. ``close()`` stops every robot.

    With ``shared`` (a :class:`SharedVision` whose tracker config and field are this config's) the pipeline
    reads that tracker and leaves feeding it to the caller: every datagram must then come with what
    :meth:`SharedVision.decode` made of it.
    """

    def __init__(
        self,
        config: PipelineConfig,
        team: Team,
        link: RadioLink | None = None,
        *,
        shared: SharedVision | None = None,
    ) -> None:
        self.config = config
        self.team = team
        self.link = link
        if shared is not None and not shared.serves(config):
            raise ValueError("TeamPipeline: a SharedVision of another tracker config or field")
        self.shared = shared
        self.tracker = Tracker(config.tracker, config.geometry) if shared is None else shared.tracker
        self.game = GameStateMachine(config.game)
        self.stats = InputStats(log)
        self.wire = WireConverter()
        self.geometry = config.geometry
        self._known_ids: set[int] = set(config.robot_ids)
        self.alerts: list[Alert] = []  # what the stack noticed about its inputs and link, in time order
        self._active: set[tuple[AlertKind, int | None]] = set()
        self._one_off_at: dict[AlertKind, float] = {}
        self._clock_jumps = 0
        self._referee_at: float | None = None  # when the last Referee packet was taken
        self.link_state = LinkState.UNKNOWN
        self._watched_health: LinkHealth | None = None  # the link's health the alerts were last raised from
        self.tap: PipelineTap | None = None

    def vision(self, datagram: bytes, now: float, decoded: VisionPacket | DecodeError | None = None) -> bool:
        """One SSL-Vision datagram received at ``now``; True when it carried a detection frame for the tracker
        (the field daemon ticks on those, not on a geometry packet or a datagram it could not decode).

        ``decoded`` is the caller's decode of ``datagram`` (the packet, or the error that refused it), which
        this pipeline then takes instead of decoding again; a pipeline with a :class:`SharedVision` needs the
        one its :meth:`~SharedVision.decode` returned, which has fed the shared tracker already.
        """
        if self.tap is not None:
            self.tap.vision(datagram, now)
        if decoded is None:
            if self.shared is not None:
                raise ValueError(
                    "TeamPipeline.vision: a shared tracker's datagrams come with SharedVision.decode's"
                )
            try:
                decoded = decode_vision(datagram)
            except DecodeError as error:
                decoded = error
        if isinstance(decoded, DecodeError):
            self.stats.count(f"vision_{decoded.kind}", now, str(decoded))
            return False
        packet = decoded
        for kind, detail in packet.dropped:  # one detection left out, the rest of the frame kept
            self.stats.count(f"vision_{kind}", now, detail)
        if packet.geometry is not None:
            refusal = _far_from(packet.geometry, self.config.geometry)
            if refusal is not None:
                self.stats.count("vision_geometry_refused", now, refusal)
                self._one_off(AlertKind.GEOMETRY_REFUSED, now, refusal)
            else:
                self.geometry = packet.geometry
                if self.shared is None:
                    self.tracker.set_geometry(packet.geometry)
        if packet.detection is None:
            return False
        if self.shared is None:
            self.tracker.update(packet.detection, now)
        return True

    def leave_shared(self) -> None:
        """Go on with a tracker of its own, a copy of the shared one as it is now: from here this pipeline's
        vision datagrams may differ from the other sharers' (in a match, a fault on one team's vision)."""
        if self.shared is not None:
            self.tracker = copy.deepcopy(self.tracker)
            self.shared = None

    def referee(self, datagram: bytes, now: float) -> None:
        """One Referee datagram received at ``now``."""
        if self.tap is not None:
            self.tap.referee(datagram, now)
        try:
            message = decode_referee(datagram)
        except DecodeError as error:
            self.stats.count(f"referee_{error.kind}", now, str(error))
            return
        if message.invalid_text:  # repaired, not dropped: the command still counts
            self.stats.count("referee_invalid_utf8", now, f"not UTF-8: {', '.join(message.invalid_text)}")
        self.game.update(message, now)
        self._referee_at = now

    def tick(self, now: float) -> Tick:
        """Decide for every robot at ``now`` and, with a link, send the frame.

        A link that refuses the frame (``LinkError``: closed under this tick) is dropped as :meth:`replace_link`
        drops one, the tick is told to the tap all the same, and then the error is raised for the link's owner
        (the daemon fails the port and reopens it). A recording thus has the link down and then this tick, and
        its replay sends nothing at this tick either."""
        tracked = self.tracker.snapshot(now) if self.shared is None else self.shared.snapshot(now)
        if tracked.ball is not None:
            self.game.observe_ball(tracked.ball.x, tracked.ball.y, now)
        game = self.game.state(now)
        world = None
        if game.our_color is not None:
            world = to_world(
                tracked,
                our_color=game.our_color,
                we_attack_positive_x=game.we_attack_positive_x,
                geometry=self.geometry,
                t=now,
            )
            self._known_ids.update(robot.id for robot in world.ours)
        decision = self.team.decide(world, game) if world is not None else TeamDecision(())
        if decision.nominated and world is not None:  # the safety layer lets one through, at our set piece
            refused = len(decision.nominated) - (exempt_robot(decision.nominated, world, game) is not None)
            if refused:
                self.stats.count(
                    "nomination_refused", now, f"{refused} of robots {sorted(decision.nominated)}"
                )
        vision_age = now - self.tracker.last_used
        self._watch(now, vision_age)
        commands = enforce(
            decision.commands,
            self._known_ids,
            world,
            game,
            vision_age=vision_age,
            nominated=decision.nominated,
            config=self.config.safety,
        )
        wire, words = self.wire.frame(commands)
        refusal: LinkError | None = None
        if self.link is not None and wire:
            try:
                self.link.send(wire, words)
            except LinkError as error:  # closed under this tick: no link from here, and the caller is told
                refusal = error
                self.replace_link(None, now, str(error))
        result = Tick(now, world, game, tuple(commands), wire, decision.decisions)
        if self.tap is not None:
            self.tap.ticked(self, result)
        if refusal is not None:  # after the tap: a recording has the link down, then this tick, as it was
            raise refusal
        return result

    def _watch(self, now: float, vision_age: float) -> None:
        """Raise and clear the alerts of this tick (see the module docstring)."""
        stale = vision_age > self.config.safety.stale_vision_s
        if stale != ((AlertKind.VISION_STALE, None) in self._active):  # a change: only then the detail
            since = "yet" if math.isinf(vision_age) else f"for {vision_age:.3f} s"
            self._alert(AlertKind.VISION_STALE, stale, now, detail=f"no camera frame used {since}")
        heard = self._referee_at
        silent = heard is not None and now - heard > REFEREE_SILENT_S
        if silent != ((AlertKind.REFEREE_SILENT, None) in self._active):
            self._alert(
                AlertKind.REFEREE_SILENT, silent, now, detail=f"no Referee packet since t = {heard:.3f} s"
            )
        jumps = self.tracker.stats["camera_clock_jump"]
        if jumps > self._clock_jumps:
            self._clock_jumps = jumps
            self._one_off(AlertKind.CAMERA_CLOCK, now, "a camera's t_sent jumped; not believed")
        if self.link is None:
            return
        health = self.link.health()
        if (
            health is self._watched_health
        ):  # the link reuses its record while nothing changed: no alert changes
            return
        self._watched_health = health
        self.link_state = state = health.state
        self._alert(AlertKind.LINK_LOST, state is LinkState.LOST, now, detail=self.link.url)
        self._alert(AlertKind.DOWNLINK_LOST, state is LinkState.DOWNLINK_LOST, now, detail=self.link.url)
        self._per_robot(AlertKind.ROBOT_SILENT, {robot: "silent" for robot in health.silent}, now)
        reports = {
            robot: ", ".join(flag.name or "" for flag in RobotFault if flag & bits)
            for robot, bits in health.faults.items()
            if bits & ~RobotFault.RADIO_TIMEOUT  # the watchdog's bit is the downlink's alert
        }
        self._per_robot(AlertKind.ROBOT_FAULT, reports, now)

    def _per_robot(self, kind: AlertKind, active: dict[int, str], now: float) -> None:
        """Raise ``kind`` for the robots in ``active`` (with their detail), clear it for the others."""
        for robot_id, detail in sorted(active.items()):
            self._alert(kind, True, now, robot_id, detail)
        # sorted: a set's order differs between processes, the alert log must not
        back = sorted(
            robot for k, robot in self._active if k is kind and robot is not None and robot not in active
        )
        for robot_id in back:
            self._alert(kind, False, now, robot_id)

    def _alert(
        self, kind: AlertKind, active: bool, now: float, robot_id: int | None = None, detail: str = ""
    ) -> None:
        key = (kind, robot_id)
        if active == (key in self._active):
            return
        if active:
            self._active.add(key)
            log.warning("%s%s: %s", kind.value, "" if robot_id is None else f" robot {robot_id}", detail)
        else:
            self._active.discard(key)
            log.info("%s%s: cleared", kind.value, "" if robot_id is None else f" robot {robot_id}")
        self.alerts.append(Alert(now, kind, active, robot_id, detail if active else ""))

    def _one_off(self, kind: AlertKind, now: float, detail: str) -> None:
        last = self._one_off_at.get(kind)
        if last is not None and 0.0 <= now - last < ONE_OFF_INTERVAL:
            return
        self._one_off_at[kind] = now
        self.alerts.append(Alert(now, kind, True, None, detail))

    def rejected(self) -> dict[str, dict[str, int]]:
        """The rejected-input counts so far by layer (``pipeline``, ``tracker``, ``game``) and kind: what the
        field daemon's health line and a recording's ``/diagnostics`` report."""
        return {
            "pipeline": self.stats.as_dict(),
            "tracker": self.tracker.stats.as_dict(),
            "game": self.game.stats.as_dict(),
        }

    @property
    def active_alerts(self) -> list[tuple[AlertKind, int | None]]:
        """The alerts raised and not cleared (kind, robot or ``None``), sorted: what a health line shows."""
        return sorted(self._active, key=lambda key: (key[0].value, -1 if key[1] is None else key[1]))

    def replace_link(self, link: RadioLink | None, now: float, why: str = "") -> None:
        """Go on with ``link`` (the field daemon reopened a failed port), or with none while it is down.

        The old link is not closed here, and the new one's ``tap`` is its owner's to set (the daemon keeps the
        recorder's on every link it opens). With no link the pipeline still decides every tick, the frames go
        nowhere, and the link is reported lost (``LINK_LOST``, with ``why``) until a new one answers. The
        pipeline's tap is told (a recording's ``/radio/link``: the replay changes links where this did).
        """
        old, self.link = self.link, link
        if link is None:
            self.link_state = LinkState.LOST
            why = why or f"{old.url if old is not None else 'the link'}: closed"
            self._alert(AlertKind.LINK_LOST, True, now, detail=why)
        if self.tap is not None:
            self.tap.linked(self, now, why if link is None else "")

    def close(self) -> None:
        """Stop every robot (the link sends its stop frames) and release the link. Safe twice."""
        if self.link is not None:
            self.link.close()


def _far_from(geometry: FieldGeometry, configured: FieldGeometry) -> str | None:
    """Why ``geometry`` is too far from the configured field to be believed, or ``None``."""
    for name in ("length", "width"):
        got, expected = getattr(geometry, name), getattr(configured, name)
        if not abs(got - expected) <= GEOMETRY_TOLERANCE * expected:
            return f"field {name} {got:g} m, configured {expected:g} m (± {GEOMETRY_TOLERANCE:.0%})"
    return None
