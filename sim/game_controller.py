"""The simulated game controller: runs a match on a :class:`~sim.world.SimWorld` and sends real Referee packets.

It is the one consumer of the world's events (goal, ball out, ...) and hands them on through its own
:meth:`GameController.pop_events`. Its match flow follows the real ssl-game-controller with a minimal
auto-referee:

- each half: HALT → STOP → PREPARE_KICKOFF_<team> → NORMAL_START (the stage turns from ``*_PRE`` to the half);
- a goal → STOP → kickoff for the team that conceded; the ball out → STOP → DIRECT_FREE for the team that did
  not touch it last, at :func:`~sim.match.restart_point` (placed by the GC, or by the robots through
  BALL_PLACEMENT when ``auto_placement`` is off);
- a kickoff or free kick not taken in the rules' time (10 s; 5 s / 10 s for A / B) → FORCE_START, as the real
  GC's no-progress handling would;
- during STOP, after the 2 s grace, a robot nearer than 0.5 m to the ball or faster than 1.5 m/s is counted once
  per robot per stoppage in ``rule_violations["stop_distance"]`` (counted, not punished);
- the stage clock runs in the halves; at zero the first half goes to NORMAL_HALF_TIME (STOP) and then to the
  second half, kicked off by the other team with the sides kept; the second half ends in POST_GAME + HALT.

Packets leave every 1/``packet_hz`` s of sim time; timestamps are ``packet_epoch`` + sim time, in seconds (the
codec writes microseconds).

Game events carry what the real controller sends (``robostack.model.game_events``): an ``id`` (uuid5 of the
source identifier and the event's number: unique and the same in every run), ``origin`` (:data:`AUTOREF`),
``created_timestamp`` and the payload: GOAL (scorer, the last toucher and where the ball was at the end of
that tick, the ball's highest since), BALL_LEFT_FIELD_* (last toucher, where it crossed), BOT_TOO_FAST_IN_STOP
(once per robot per STOP, after the grace), DEFENDER_TOO_CLOSE_TO_KICK_POINT (a robot of the other team within
0.5 m of a free kick's ball before it is taken, once per robot per kick), PLACEMENT_SUCCEEDED / _FAILED, and
NO_PROGRESS_IN_GAME (a kickoff or free kick force-started). They are reported, never punished: the match plays
as it did without them. Events are cleared at each restart; a placement's outcome is added after that clearing
so that it is sent.

A scenario plays the human operator through :meth:`GameController.inject`: a command given at a set sim time,
mid-play, with a new command counter like any other (HALT, then FORCE_START to resume; STOP, then a restart). Each
command given is also kept as a :class:`~sim.events.RefereeCall` for :meth:`GameController.pop_calls`. Nothing
injected, nothing changes: the same seed plays the same match. Fault injection (``sim.injection``) adds two more
operator actions: :meth:`GameController.resume` (play on after a HALT or STOP) and :meth:`GameController.restart`
(the game controller's process restarts).
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Callable
from functools import partial

from robostack.model.game_events import (
    BallLeftField,
    BotTooFastInStop,
    DefenderTooCloseToKickPoint,
    GameEventPayload,
    NoProgressInGame,
    PlacementFailed,
    PlacementSucceeded,
)
from robostack.model.game_events import Goal as GoalPayload
from robostack.model.rules import (
    BALL_IN_PLAY_DISTANCE,
    BALL_PLACEMENT_TOLERANCE,
    FREE_KICK_DEFENDER_DISTANCE,
    KICKOFF_TIMEOUT,
    STOP_BALL_DISTANCE,
    STOP_GRACE,
    STOP_MAX_SPEED,
    TIMEOUT_TOTAL_TIME,
    TIMEOUTS_PER_GAME,
    free_kick_timeout,
    max_robots,
)
from robostack.model.world import RobotKey, TeamColor
from robostack.referee.codec import encode_referee
from robostack.referee.messages import GameEvent, MatchType, RefereeCommand, RefereeMessage, Stage, TeamInfo
from sim.errors import StepError
from sim.events import BallOut, Event, Goal, GoalSide, Kick, OutLine, RefereeCall, Touch
from sim.match import MatchConfig, other, restart_point
from sim.world import SimWorld

__all__ = ["GameController", "MatchConfig"]

_KICKOFF = {
    TeamColor.YELLOW: RefereeCommand.PREPARE_KICKOFF_YELLOW,
    TeamColor.BLUE: RefereeCommand.PREPARE_KICKOFF_BLUE,
}
_FREE = {TeamColor.YELLOW: RefereeCommand.DIRECT_FREE_YELLOW, TeamColor.BLUE: RefereeCommand.DIRECT_FREE_BLUE}
_PLACE = {
    TeamColor.YELLOW: RefereeCommand.BALL_PLACEMENT_YELLOW,
    TeamColor.BLUE: RefereeCommand.BALL_PLACEMENT_BLUE,
}
_RUNNING = {
    RefereeCommand.NORMAL_START,
    RefereeCommand.FORCE_START,
    RefereeCommand.DIRECT_FREE_YELLOW,
    RefereeCommand.DIRECT_FREE_BLUE,
}
_SETTLED_SPEED = 0.1  # m/s: a placed ball slower than this counts as stationary
# the namespace of a restarted instance's source identifier (uuid5 of the old one and the restart count)
_INSTANCES = uuid.UUID("6f1c2a3e-9b7d-4e21-8c55-0a1b2c3d4e5f")
# the namespace of the game events' ids (uuid5 of the source identifier and the event's number)
_EVENT_IDS = uuid.UUID("0b7e4f1d-2c6a-4d8e-9f13-5a7c9e2b4d60")
AUTOREF = "robostack-sim"
"""The ``origin`` of every game event: the auto-referee inside this game controller."""


class GameController:
    """The match state machine, the auto-referee and the Referee packet stream.

    Call :meth:`tick` at every control tick (it reads ``world.time``), then :meth:`due` for the packets.
    """

    def __init__(
        self, config: MatchConfig, *, packet_epoch: float = 1.7e9, source_identifier: str = "robostack-sim"
    ) -> None:
        self.config = config
        self.packet_epoch = packet_epoch
        self.source_identifier = source_identifier
        self._score = {TeamColor.YELLOW: 0, TeamColor.BLUE: 0}
        self._violations: dict[str, int] = {"stop_distance": 0}
        # the same counts by the offending robot's team (tournaments report them per team)
        self._team_violations: dict[TeamColor, dict[str, int]] = {
            color: {"stop_distance": 0} for color in (TeamColor.YELLOW, TeamColor.BLUE)
        }
        self._stage = Stage.NORMAL_FIRST_HALF_PRE
        self._command = RefereeCommand.HALT
        self._counter = 0
        self._command_time = 0.0
        self._now = 0.0
        self._stage_time_left: float | None = None
        self._next: RefereeCommand | None = None  # the restart that follows the stoppage or placement
        self._restart_at: tuple[float, float] = (0.0, 0.0)
        self._restart_ball: tuple[float, float] | None = None  # where the ball was when the restart was given
        self._flagged: set[RobotKey] = set()  # robots already counted in this stoppage
        self._game_events: list[GameEvent] = []
        self._event_count = 0  # game events created, for their ids
        self._touch: tuple[TeamColor, int, float, float] | None = None  # last touch and where the ball was
        self._max_height = 0.0  # m, the ball's highest since the last touch
        self._judged: set[tuple[str, RobotKey]] = set()  # (rule, robot) already reported in this command
        self._judged_at = -1  # ... the command counter they are of
        self._placement_from: tuple[int, float, float] | None = (
            None  # (counter, ball x, y) when placing began
        )
        self._events: list[Event] = []
        self._calls: list[RefereeCall] = []
        # the operator's actions to come, by time: commands (with a placement's target), resumes, restarts
        self._injected: list[tuple[float, Callable[[SimWorld], None]]] = []
        self.restarts = 0  # times the process restarted (restart)
        self._outbox: list[tuple[float, bytes]] = []
        self._next_packet = 0
        self._second_half_kickoff = other(config.first_kickoff)
        self._next = _KICKOFF[config.first_kickoff]

    # -- what the runner and the scenarios read ------------------------------------------------------------
    @property
    def score(self) -> dict[TeamColor, int]:
        return dict(self._score)

    @property
    def command(self) -> RefereeCommand:
        return self._command

    @property
    def stage(self) -> Stage:
        return self._stage

    @property
    def command_counter(self) -> int:
        return self._counter

    @property
    def command_time(self) -> float:
        """Sim time the current command was given, s."""
        return self._command_time

    @property
    def rule_violations(self) -> dict[str, int]:
        return dict(self._violations)

    @property
    def team_rule_violations(self) -> dict[TeamColor, dict[str, int]]:
        """:attr:`rule_violations` split by the team of the robot that broke the rule."""
        return {color: dict(counts) for color, counts in self._team_violations.items()}

    @property
    def finished(self) -> bool:
        return self._stage is Stage.POST_GAME

    def pop_events(self) -> list[Event]:
        """The world's events the game controller drained since the last call, oldest first."""
        events, self._events = self._events, []
        return events

    def pop_calls(self) -> list[RefereeCall]:
        """The commands given since the last call, oldest first."""
        calls, self._calls = self._calls, []
        return calls

    def inject(
        self, command: RefereeCommand, at: float, *, target: tuple[float, float] | None = None
    ) -> None:
        """Give ``command`` at the first tick at or after sim time ``at``, as the operator would mid-play.

        It overrides whatever the match flow would do at that tick. A HALT or STOP keeps the restart that was
        pending (a STOP then ends with it as usual; with none pending, a STOP lasts until the next command is
        injected, and so does a HALT during the halves); any other command cancels it. The ball stays where it is.
        A BALL_PLACEMENT needs its ``target`` (field frame, m), sent as the designated position; with no restart
        pending, it too lasts until the next command is injected.
        """
        placing = command in _PLACE.values()
        if placing != (target is not None):
            raise StepError(f"inject: a target goes with a BALL_PLACEMENT and only with it, got {command!r}")
        if target is not None and not all(math.isfinite(value) for value in target):
            raise StepError(f"inject: expected a finite placement target, got {target!r}")
        self._schedule("inject", at, partial(self._operator, command=RefereeCommand(command), target=target))

    def resume(self, at: float) -> None:
        """At the first tick at or after ``at``, play on as an operator would after a fault's HALT or STOP.

        A HALT becomes a STOP; a STOP ends, after the usual ``stop_time_s``, with the restart that was pending
        or, with none, with FORCE_START from where the ball is. Nothing happens if play already went on.
        """
        self._schedule("resume", at, self._resume)

    def restart(self, at: float, *, new_identifier: bool = True) -> None:
        """At the first tick at or after ``at``, the game controller's process restarts.

        As a fresh process: packet and command timestamps count from 0 at the restart, the command counter
        starts at 0 with HALT, the game events are gone and the source identifier is a new one (the
        reference's "random UUID of the GC instance"; here derived from the old one and the restart count, so
        that runs repeat) unless ``new_identifier`` is false (a controller whose identifier does not change,
        as one that sends none). What the real GC keeps in its state store stays: the stage and its clock, the
        score, the restart that was pending. Play resumes when :meth:`resume` is called.
        """
        self._schedule("restart", at, partial(self._restart_process, new_identifier=new_identifier))

    def _schedule(self, what: str, at: float, action: Callable[[SimWorld], None]) -> None:
        if not math.isfinite(at):
            raise StepError(f"{what}: expected a finite sim time, got {at!r}")
        self._injected.append((at, action))
        self._injected.sort(key=lambda item: item[0])  # stable: two at one time keep their order

    def due(self, t: float) -> list[bytes]:
        """The Referee datagrams sent by sim time ``t`` (ticks put them out; this hands them over, once)."""
        cut = t + 1e-9
        out = [datagram for sent, datagram in self._outbox if sent <= cut]
        self._outbox = [(sent, datagram) for sent, datagram in self._outbox if sent > cut]
        return out

    # -- the match -----------------------------------------------------------------------------------------
    def tick(self, world: SimWorld) -> None:
        """Advance the match to ``world.time``: referee what happened, issue commands, queue packets."""
        now = world.time
        elapsed, self._now = max(0.0, now - self._now), now
        events = world.pop_events()
        self._events.extend(events)
        self._follow_ball(world, events)
        if self._stage_time_left is not None:  # only the halves and the half-time break have a clock
            self._stage_time_left -= elapsed
        while self._injected and self._injected[0][0] <= now + 1e-9:
            self._injected.pop(0)[1](world)
        if not self.finished:
            if self._command in _RUNNING:
                self._referee(world, events)
            self._advance(world)
        latest = math.floor(now * self.config.packet_hz + 1e-6)
        if (
            latest - self._next_packet > self.config.packet_hz
        ):  # not ticked for over a second: send the latest
            self._next_packet = latest
        while self._next_packet / self.config.packet_hz <= now + 1e-9:
            sent = self._next_packet / self.config.packet_hz
            self._outbox.append((sent, encode_referee(self._message(sent))))
            self._next_packet += 1

    def _follow_ball(self, world: SimWorld, events: list[Event]) -> None:
        """The last touch (robot and where the ball was at the end of the tick) and the ball's highest since, for
        the goal's payload."""
        ball = world.truth().ball
        if ball is None:
            return
        for event in events:
            if isinstance(event, Touch | Kick):
                self._touch, self._max_height = (event.color, event.robot_id, ball.x, ball.y), ball.z
        self._max_height = max(self._max_height, ball.z)

    def _report(self, kind: str, time: float, payload: GameEventPayload[TeamColor]) -> None:
        """Add one game event (``kind`` its type name) with a deterministic, unique id."""
        self._event_count += 1
        event_id = str(uuid.uuid5(_EVENT_IDS, f"{self.source_identifier}/{self._event_count}"))
        created = self.packet_epoch + time
        self._game_events.append(GameEvent(kind, event_id, (AUTOREF,), created, payload))

    def _first(self, rule: str, key: RobotKey) -> bool:
        """Is this robot's breach of ``rule`` new in this command? (each is reported once per command)"""
        if self._judged_at != self._counter:  # a new command: nobody reported yet
            self._judged, self._judged_at = set(), self._counter
        item = (rule, key)
        if item in self._judged:
            return False
        self._judged.add(item)
        return True

    def _issue(self, command: RefereeCommand) -> None:
        self._command, self._counter, self._command_time = command, self._counter + 1, self._now
        self._calls.append(RefereeCall(self._now, command, self._counter))

    def _operator(self, world: SimWorld, command: RefereeCommand, target: tuple[float, float] | None) -> None:
        """An injected command (see :meth:`inject`): a new stoppage, a placement, or the restart taken from where
        the ball is."""
        if target is not None:
            self._restart_at = target
        self._issue(command)
        self._flagged = set()
        if command not in (RefereeCommand.HALT, RefereeCommand.STOP):
            self._next = None
        taken = command is RefereeCommand.NORMAL_START or command in _FREE.values()
        self._restart_ball = self._ball(world) if taken else None

    def _resume(self, world: SimWorld) -> None:
        if self._command is RefereeCommand.HALT and self._stage not in (
            Stage.NORMAL_FIRST_HALF_PRE,
            Stage.NORMAL_SECOND_HALF_PRE,
            Stage.POST_GAME,
        ):
            self._issue(RefereeCommand.STOP)
            self._flagged = set()
        if (
            self._command is RefereeCommand.STOP
            and self._next is None
            and self._stage is not Stage.NORMAL_HALF_TIME
        ):
            self._next, self._restart_at = RefereeCommand.FORCE_START, self._ball(world)

    def _restart_process(self, world: SimWorld, new_identifier: bool) -> None:
        self.restarts += 1
        self.packet_epoch = -self._now  # the new process's clock: 0 at the restart
        if new_identifier:
            self.source_identifier = str(uuid.uuid5(_INSTANCES, f"{self.source_identifier}/{self.restarts}"))
        self._game_events.clear()
        self._counter = -1  # HALT goes out with 0
        self._issue(RefereeCommand.HALT)
        self._flagged = set()

    def _since(self) -> float:
        return self._now - self._command_time

    def _referee(self, world: SimWorld, events: list[Event]) -> None:
        """The auto-referee while the ball is in play: goals and the ball leaving the field."""
        for event in events:
            if isinstance(event, Goal):
                conceding = self.config.goal_team(event.scored_on is GoalSide.POSITIVE_X)
                self._score[other(conceding)] += 1
                touch = self._touch
                kicked_at = touch[2:] if touch is not None and (event.by, event.by_id) == touch[:2] else None
                payload = GoalPayload(
                    by_team=other(conceding),
                    kicking_team=event.by,
                    kicking_bot=event.by_id,
                    location=(event.x, event.y),
                    kick_location=kicked_at,
                    max_ball_height=self._max_height,
                )
                self._report("GOAL", event.time, payload)
                self._stoppage(world, _KICKOFF[conceding], (0.0, 0.0))
                return
            if isinstance(event, BallOut):
                if event.last_touch in (TeamColor.YELLOW, TeamColor.BLUE):
                    kicker = other(event.last_touch)
                else:  # nobody touched it since it was placed: the team defending that half restarts
                    kicker = self.config.goal_team(event.x > 0.0)
                name = "TOUCH_LINE" if event.where is OutLine.TOUCH_LINE else "GOAL_LINE"
                out = BallLeftField(event.last_touch, event.last_touch_id, (event.x, event.y))
                self._report(f"BALL_LEFT_FIELD_{name}", event.time, out)
                self._stoppage(world, _FREE[kicker], restart_point(world.geometry, event.x, event.y))
                return

    def _stoppage(self, world: SimWorld, restart: RefereeCommand, at: tuple[float, float]) -> None:
        self._issue(RefereeCommand.STOP)
        self._next, self._restart_at, self._flagged = restart, at, set()
        if self.config.auto_placement:
            world.set_ball(*at)

    def _advance(self, world: SimWorld) -> None:
        """Time-driven transitions: the half's clock, the end of each stoppage, and kicks not taken."""
        config, command, since = self.config, self._command, self._since()
        if self._stage_time_left is not None and self._stage_time_left <= 0.0:
            self._end_stage(world)
            return
        if command is RefereeCommand.HALT and self._stage in (
            Stage.NORMAL_FIRST_HALF_PRE,
            Stage.NORMAL_SECOND_HALF_PRE,
        ):
            if since >= config.halt_time_s:
                self._stoppage(world, self._next or _KICKOFF[config.first_kickoff], (0.0, 0.0))
        elif command is RefereeCommand.STOP:
            self._check_stop_distance(world)
            if (
                since >= config.stop_time_s
                and self._stage is not Stage.NORMAL_HALF_TIME
                and self._next is not None
            ):
                self._restart(world)
        elif command in _PLACE.values():
            self._check_placement(world)
        elif command in _KICKOFF.values() and since >= config.prepare_time_s:
            self._issue(RefereeCommand.NORMAL_START)
            self._restart_ball = self._ball(world)
            if self._stage is Stage.NORMAL_FIRST_HALF_PRE:
                self._begin_half(Stage.NORMAL_FIRST_HALF)
            elif self._stage is Stage.NORMAL_SECOND_HALF_PRE:
                self._begin_half(Stage.NORMAL_SECOND_HALF)
        elif command is RefereeCommand.NORMAL_START or command in _FREE.values():
            self._force_start_if_not_taken(world)

    def _restart(self, world: SimWorld) -> None:
        """End the STOP: place the ball (or have it placed), then the restart command."""
        restart, at = self._next, self._restart_at
        if restart is None:
            return
        if restart is RefereeCommand.FORCE_START:  # play on from where the ball is (resume)
            self._give(world, restart)
            return
        bx, by = self._ball(world)
        if math.hypot(bx - at[0], by - at[1]) > BALL_PLACEMENT_TOLERANCE:
            if not self.config.auto_placement:
                yellow = restart in (_FREE[TeamColor.YELLOW], _KICKOFF[TeamColor.YELLOW])
                self._issue(_PLACE[TeamColor.YELLOW if yellow else TeamColor.BLUE])
                return
            world.set_ball(*at)
        self._give(world, restart)

    def _give(self, world: SimWorld, restart: RefereeCommand) -> None:
        self._issue(restart)
        self._next, self._restart_ball = None, self._ball(world)
        self._game_events.clear()

    def _check_placement(self, world: SimWorld) -> None:
        """Robots placing the ball: done when it rests within tolerance; after the placement time the GC does it.
        Either way the outcome is reported (after the restart's clearing of the game events, so it is sent)."""
        at, ball, restart = self._restart_at, world.truth().ball, self._next
        if restart is None:
            return
        bx, by = self._ball(world)
        if self._placement_from is None or self._placement_from[0] != self._counter:
            self._placement_from = (self._counter, bx, by)
        placer = TeamColor.YELLOW if self._command is _PLACE[TeamColor.YELLOW] else TeamColor.BLUE
        precision, taken = math.hypot(bx - at[0], by - at[1]), self._since()
        placed = ball is not None and precision <= BALL_PLACEMENT_TOLERANCE
        if placed and ball is not None and ball.speed < _SETTLED_SPEED:
            moved = math.hypot(at[0] - self._placement_from[1], at[1] - self._placement_from[2])
            self._give(world, restart)
            self._report(
                "PLACEMENT_SUCCEEDED", self._now, PlacementSucceeded(placer, taken, precision, moved)
            )
        elif taken >= self.config.placement_time_s:
            robots = [r.distance_to(bx, by) for r in world.truth().robots if r.color is placer]
            failed = PlacementFailed(placer, precision, min(robots) if robots else None)
            world.set_ball(*at)
            self._give(world, restart)
            self._report("PLACEMENT_FAILED", self._now, failed)

    def _force_start_if_not_taken(self, world: SimWorld) -> None:
        if self._restart_ball is None:
            return
        bx, by = self._ball(world)
        if math.hypot(bx - self._restart_ball[0], by - self._restart_ball[1]) >= BALL_IN_PLAY_DISTANCE:
            self._restart_ball = None  # taken: the ball is in play
            return
        if self._command in _FREE.values():
            self._check_kick_point(world, bx, by)
        limit = (
            KICKOFF_TIMEOUT
            if self._command is RefereeCommand.NORMAL_START
            else free_kick_timeout(self.config.division)
        )
        if self._since() >= limit:
            waited = self._since()
            self._issue(RefereeCommand.FORCE_START)
            self._restart_ball = None
            self._report("NO_PROGRESS_IN_GAME", self._now, NoProgressInGame((bx, by), waited))

    def _check_kick_point(self, world: SimWorld, bx: float, by: float) -> None:
        """A free kick not yet taken: every robot of the other team nearer the ball than the rules allow is
        reported once (counted nowhere else: the simulated referee does not punish it)."""
        kicker = TeamColor.YELLOW if self._command is _FREE[TeamColor.YELLOW] else TeamColor.BLUE
        for robot in world.truth().robots:
            if robot.color is kicker:
                continue
            distance = robot.distance_to(bx, by)
            if distance < FREE_KICK_DEFENDER_DISTANCE and self._first("kick_point", (robot.color, robot.id)):
                payload = DefenderTooCloseToKickPoint(robot.color, robot.id, (robot.x, robot.y), distance)
                self._report("DEFENDER_TOO_CLOSE_TO_KICK_POINT", self._now, payload)

    def _check_stop_distance(self, world: SimWorld) -> None:
        if self._since() < STOP_GRACE:
            return
        truth = world.truth()
        if truth.ball is None:
            return
        for robot in truth.robots:
            key = (robot.color, robot.id)
            too_close = robot.distance_to(truth.ball.x, truth.ball.y) < STOP_BALL_DISTANCE
            too_fast = robot.speed > STOP_MAX_SPEED
            if key not in self._flagged and (too_close or too_fast):
                self._flagged.add(key)
                self._violations["stop_distance"] += 1
                self._team_violations[robot.color]["stop_distance"] += 1
            if too_fast and self._first("too_fast_in_stop", key):
                payload = BotTooFastInStop(robot.color, robot.id, (robot.x, robot.y), robot.speed)
                self._report("BOT_TOO_FAST_IN_STOP", self._now, payload)

    def _begin_half(self, stage: Stage) -> None:
        self._stage, self._stage_time_left = stage, self.config.half_duration_s

    def _end_stage(self, world: SimWorld) -> None:
        if self._stage is Stage.NORMAL_FIRST_HALF:
            self._stage, self._stage_time_left = Stage.NORMAL_HALF_TIME, self.config.half_time_s
            self._issue(RefereeCommand.STOP)
            self._next, self._flagged = None, set()
        elif self._stage is Stage.NORMAL_HALF_TIME:
            self._stage, self._stage_time_left = Stage.NORMAL_SECOND_HALF_PRE, None
            self._next = _KICKOFF[self._second_half_kickoff]
            self._issue(RefereeCommand.HALT)
        else:
            self._stage, self._stage_time_left, self._next = Stage.POST_GAME, None, None
            self._issue(RefereeCommand.HALT)

    @staticmethod
    def _ball(world: SimWorld) -> tuple[float, float]:
        ball = world.truth().ball
        return (ball.x, ball.y) if ball is not None else (0.0, 0.0)

    # -- the packet ----------------------------------------------------------------------------------------
    def _action_time_left(self) -> float | None:
        """Seconds left to place the ball, or to take the kickoff or free kick before FORCE_START."""
        if self._command in _PLACE.values():
            return self.config.placement_time_s - self._since()
        if self._restart_ball is not None and self._command is RefereeCommand.NORMAL_START:
            return KICKOFF_TIMEOUT - self._since()
        if self._restart_ball is not None and self._command in _FREE.values():
            return free_kick_timeout(self.config.division) - self._since()
        return None

    def _team(self, color: TeamColor) -> TeamInfo:
        yellow = color is TeamColor.YELLOW
        config = self.config
        return TeamInfo(
            name=config.yellow_name if yellow else config.blue_name,
            score=self._score[color],
            timeouts=TIMEOUTS_PER_GAME,
            timeout_time=TIMEOUT_TOTAL_TIME,
            goalkeeper=config.yellow_goalkeeper if yellow else config.blue_goalkeeper,
            foul_counter=0,
            ball_placement_failures=0,
            can_place_ball=True,
            max_allowed_bots=max_robots(config.division),
        )

    def _message(self, sent: float) -> RefereeMessage:
        placing = self._command in _PLACE.values()
        message = RefereeMessage(
            packet_timestamp=max(0.0, self.packet_epoch + sent),  # a restart's epoch: never before 0
            stage=self._stage,
            command=self._command,
            command_counter=self._counter,
            command_timestamp=max(0.0, self.packet_epoch + self._command_time),
            yellow=self._team(TeamColor.YELLOW),
            blue=self._team(TeamColor.BLUE),
            stage_time_left=self._stage_time_left,
            designated_position=self._restart_at if placing else None,
            blue_team_on_positive_half=self.config.blue_team_on_positive_half,
            next_command=self._next if self._command is RefereeCommand.STOP or placing else None,
            current_action_time_remaining=self._action_time_left(),
            source_identifier=self.source_identifier,
            match_type=MatchType.FRIENDLY,
            game_events=tuple(self._game_events),
        )
        return message
