"""One team's stack between its inputs and its radio: datagrams in, commands and radio frames out.

This is the part the three uses of shared/DESIGN.md §2 are to share. Today the in-process match
(``robostack sim``) feeds it the simulated camera's and game controller's datagrams on the sim clock; the field
daemon (multicast datagrams on the wall clock) and log replay (a recording) do not exist yet. Per tick:

    vision datagrams ─ decode ─> Tracker ─ snapshot(now) ─> to_world ─> WorldState ─┐
    referee datagrams ─ decode ─> GameStateMachine (+ the tracked ball) ─> GameState ┼─> team ─> safety
                                                                     wire records <─ WireConverter <─┘ ─> link

Nothing here reads a clock; every call carries ``now`` (seconds, the caller's clock). Bad datagrams are
counted in ``stats`` by kind and dropped.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

from firmware_proto import RobotCommand
from robostack.config import check, setting
from robostack.errors import DecodeError
from robostack.input_stats import InputStats
from robostack.model.command import Command
from robostack.model.game import GameState
from robostack.model.health import Alert
from robostack.model.world import FieldGeometry, WorldState
from robostack.radio.link import RadioLink
from robostack.radio.wire import WireConverter
from robostack.referee.codec import decode_referee
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from robostack.safety import SafetyConfig, enforce
from robostack.soccer.team import RobotDecision, Team, TeamDecision
from robostack.vision.codec import decode_vision
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from robostack.vision.world_view import to_world

log = logging.getLogger(__name__)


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


class TeamPipeline:
    """Decode, track, decide, make safe, serialise — for one team. ``close()`` stops every robot."""

    def __init__(self, config: PipelineConfig, team: Team, link: RadioLink | None = None) -> None:
        self.config = config
        self.team = team
        self.link = link
        self.tracker = Tracker(config.tracker, config.geometry)
        self.game = GameStateMachine(config.game)
        self.stats = InputStats(log)
        self.wire = WireConverter()
        self.geometry = config.geometry
        self._last_vision = -math.inf
        self._known_ids: set[int] = set(config.robot_ids)
        self.alerts: list[Alert] = []  # what the stack noticed about its inputs and link, in time order

    def vision(self, datagram: bytes, now: float) -> None:
        """One SSL-Vision datagram received at ``now``."""
        try:
            packet = decode_vision(datagram)
        except DecodeError as error:
            self.stats.count(f"vision_{error.kind}", now, str(error))
            return
        if packet.geometry is not None:
            self.geometry = packet.geometry
            self.tracker.set_geometry(packet.geometry)
        if packet.detection is not None:
            self.tracker.update(packet.detection, now)
            self._last_vision = now

    def referee(self, datagram: bytes, now: float) -> None:
        """One Referee datagram received at ``now``."""
        try:
            message = decode_referee(datagram)
        except DecodeError as error:
            self.stats.count(f"referee_{error.kind}", now, str(error))
            return
        self.game.update(message, now)

    def tick(self, now: float) -> Tick:
        """Decide for every robot at ``now`` and, with a link, send the frame."""
        tracked = self.tracker.snapshot(now)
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
        commands = enforce(
            decision.commands,
            self._known_ids,
            world,
            game,
            vision_age=now - self._last_vision,
            exempt=decision.exempt,
            config=self.config.safety,
        )
        wire = tuple(self.wire(command) for command in commands)
        if self.link is not None and wire:
            self.link.send(wire)
        return Tick(now, world, game, tuple(commands), wire, decision.decisions)

    def close(self) -> None:
        """Stop every robot (the link sends its stop frames) and release the link. Safe twice."""
        if self.link is not None:
            self.link.close()
