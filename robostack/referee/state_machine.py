"""From Referee commands to a GameState in our terms: what phase the game is in, for whom, and what is allowed.

The game controller sends its state several times a second; a *new* command is one whose ``command_counter``
differs from the last (the counter wraps mod 2³², so only a change counts, never an order). Repeated packets
only refresh scores, stage, placement target and sides.

A packet whose ``packet_timestamp`` does not follow the stream — older than the last one taken (a reordered or
replayed datagram, or a restarted game controller counting from zero), or further ahead of it than the receive
clock allows (one datagram stamped in the future) — is dropped and counted, with one exception: a packet that
stops the robots (HALT, STOP) is always taken, since stopping on a stale packet is safe and driving on one is
not. A restarted controller begins with HALT, so it is followed from its first packet. A stopping packet that
went back in time also becomes the stream's reference (the restart case); one far ahead never does, so one
future-stamped datagram cannot make the real stream look stale. Dropped packets that persist mean the
controller's clock really moved; they are taken after a few.

The machine adds what the packets do not say: a kickoff, penalty or free kick is *ready* until the ball has
moved :data:`~robostack.model.rules.BALL_IN_PLAY_DISTANCE` from where it lay when the command came (or the
rule's timeout passed), and *running* after (the caller reports the ball with :meth:`observe_ball`). Colours
become us/them here, by our team's name or colour from the configuration.

Deprecated commands, still sent by old logs and refboxes: GOAL_YELLOW/GOAL_BLUE are treated as STOP (the game
stops after a goal; the score comes from ``TeamInfo.score``), INDIRECT_FREE_* as the direct free kick that
replaced them in 2022. NORMAL_START with no kickoff or penalty prepared starts the game like FORCE_START.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from robostack.config import check, setting
from robostack.errors import ConfigError
from robostack.input_stats import InputStats
from robostack.model import rules
from robostack.model.game import READY_PHASES, GamePhase, GameState, safety_limits
from robostack.model.game_events import GameEventReport, in_our_terms
from robostack.model.world import Side, TeamColor, to_our_point, we_attack_positive_x
from robostack.referee.messages import RefereeCommand, RefereeMessage, TeamInfo

logger = logging.getLogger(__name__)

COUNTER_MODULUS = 1 << 32
"""``command_counter`` is a uint32 and wraps."""

_RESTART_AFTER = 10  # consecutive packets off the stream's clock after which its clock really moved
_AHEAD_TOLERANCE = (
    1.0  # s a packet may run ahead of the stream's clock (its last time + the receive time since)
)
_STOPPING = frozenset({RefereeCommand.HALT, RefereeCommand.STOP})

_FOR_YELLOW = {
    RefereeCommand.PREPARE_KICKOFF_YELLOW,
    RefereeCommand.PREPARE_PENALTY_YELLOW,
    RefereeCommand.DIRECT_FREE_YELLOW,
    RefereeCommand.INDIRECT_FREE_YELLOW,
    RefereeCommand.TIMEOUT_YELLOW,
    RefereeCommand.GOAL_YELLOW,
    RefereeCommand.BALL_PLACEMENT_YELLOW,
}
_FOR_BLUE = {RefereeCommand(int(c) + 1) for c in _FOR_YELLOW}

_KNOWN_COMMANDS = frozenset(int(c) for c in RefereeCommand)

_PHASE_OF = {
    RefereeCommand.HALT: GamePhase.HALT,
    RefereeCommand.STOP: GamePhase.STOP,
    RefereeCommand.GOAL_YELLOW: GamePhase.STOP,
    RefereeCommand.GOAL_BLUE: GamePhase.STOP,
    RefereeCommand.FORCE_START: GamePhase.RUNNING,
    RefereeCommand.PREPARE_KICKOFF_YELLOW: GamePhase.PREPARE_KICKOFF,
    RefereeCommand.PREPARE_KICKOFF_BLUE: GamePhase.PREPARE_KICKOFF,
    RefereeCommand.PREPARE_PENALTY_YELLOW: GamePhase.PREPARE_PENALTY,
    RefereeCommand.PREPARE_PENALTY_BLUE: GamePhase.PREPARE_PENALTY,
    RefereeCommand.DIRECT_FREE_YELLOW: GamePhase.FREE_KICK,
    RefereeCommand.DIRECT_FREE_BLUE: GamePhase.FREE_KICK,
    RefereeCommand.INDIRECT_FREE_YELLOW: GamePhase.FREE_KICK,
    RefereeCommand.INDIRECT_FREE_BLUE: GamePhase.FREE_KICK,
    RefereeCommand.TIMEOUT_YELLOW: GamePhase.TIMEOUT,
    RefereeCommand.TIMEOUT_BLUE: GamePhase.TIMEOUT,
    RefereeCommand.BALL_PLACEMENT_YELLOW: GamePhase.BALL_PLACEMENT,
    RefereeCommand.BALL_PLACEMENT_BLUE: GamePhase.BALL_PLACEMENT,
}


_STARTS = {GamePhase.PREPARE_KICKOFF: GamePhase.KICKOFF, GamePhase.PREPARE_PENALTY: GamePhase.PENALTY}


_NOBODYS = frozenset({GamePhase.HALT, GamePhase.STOP, GamePhase.RUNNING})


def _finite_or_none(value: float | None) -> float | None:
    return value if value is not None and math.isfinite(value) else None


def _our_target(position: tuple[float, float] | None, positive: bool) -> tuple[float, float] | None:
    if position is None or not (math.isfinite(position[0]) and math.isfinite(position[1])):
        return None
    return to_our_point(position[0], position[1], positive)


def command_color(command: RefereeCommand) -> TeamColor | None:
    """The team a command is for, or ``None`` (HALT, STOP, NORMAL_START, FORCE_START)."""
    if command in _FOR_YELLOW:
        return TeamColor.YELLOW
    if command in _FOR_BLUE:
        return TeamColor.BLUE
    return None


@dataclass(frozen=True, slots=True)
class GameStateConfig:
    """Which team is ours, and the rules that differ between divisions.

    Give exactly one of ``our_color`` (fixed for the match) or ``our_name`` (the name the game controller
    knows us by; the colour then follows the referee's ``TeamInfo.name``, even if the teams swap colours).
    ``we_attack_positive_x`` is used until the referee sends ``blue_team_on_positive_half``.
    """

    our_color: TeamColor | None = setting(None, choices=(TeamColor.YELLOW, TeamColor.BLUE))
    our_name: str | None = None
    division: rules.Division = rules.Division.A
    we_attack_positive_x: bool = True

    def __post_init__(self) -> None:
        check(self)
        if (self.our_color is None) == (self.our_name is None):
            raise ConfigError("GameStateConfig", "our_color/our_name", "exactly one of them", None)
        if self.our_name is not None and not self.our_name.strip():
            raise ConfigError("GameStateConfig", "our_name", "a non-empty team name", self.our_name)


class GameStateMachine:
    """Follows the game controller; see the module docstring."""

    def __init__(self, config: GameStateConfig) -> None:
        self.config = config
        self.stats = InputStats(logger)
        self._message: RefereeMessage | None = None
        self._counter: int | None = None
        self._off_clock = 0  # consecutive packets off the stream's clock
        self._reference: tuple[float, float] | None = None  # (packet_timestamp, receive time) of the stream
        self._last_now = -math.inf
        self._phase = GamePhase.HALT
        self._for: TeamColor | None = None
        self._since = -math.inf
        self._prepared: tuple[GamePhase, TeamColor | None] | None = None
        self._our_color = config.our_color
        self._ball: tuple[float, float] | None = None
        self._ball_reference: tuple[float, float] | None = None
        self._ball_moved = False
        self._events_for: tuple[RefereeMessage, TeamColor, bool] | None = None  # what _events was made from
        self._events: tuple[GameEventReport, ...] = ()

    def update(self, message: RefereeMessage, now: float) -> None:
        """Take one decoded Referee packet received at caller time ``now``. Stale packets are dropped, counted."""
        clock = self._clock(now)
        if clock is None or not self._valid(message, clock):
            return
        now = clock
        restarted = self._message is not None and message.source_identifier != self._message.source_identifier
        if restarted:
            self._reference = None  # another instance: its clock is its own
        if not self._on_clock(message, now) and not self._taken_off_clock(message, now):
            return
        counter = message.command_counter % COUNTER_MODULUS
        new_command = self._counter is None or counter != self._counter or restarted
        command = RefereeCommand(message.command)
        if command in _STOPPING and _PHASE_OF[command] is not self._phase:
            new_command = True  # a stopping packet stops us even if its counter looks old
        if new_command:
            self._counter = counter
            self._enter(command, now)
        self._message = message
        self._resolve_our_color(message, now)

    def observe_ball(self, x: float, y: float, now: float) -> None:
        """The tracked ball at caller time ``now`` (vision frame, m): decides when a set piece is in play."""
        if not (math.isfinite(x) and math.isfinite(y)):
            self.stats.count("non_finite", now, "ball position")
            return
        self._ball = (x, y)
        if self._phase not in READY_PHASES:
            return
        if self._ball_reference is None:
            self._ball_reference = (x, y)
        elif math.dist(self._ball_reference, (x, y)) >= rules.BALL_IN_PLAY_DISTANCE:
            self._ball_moved = True

    def state(self, now: float) -> GameState:
        """The game state at caller time ``now`` in our terms."""
        phase = self._phase
        if phase in READY_PHASES and self._in_play(now):
            phase = GamePhase.RUNNING
        side = None if phase in _NOBODYS else self._side(self._for)
        message = self._message
        positive = self._we_attack_positive_x()
        max_speed, ball_distance = safety_limits(phase, side)
        stage_time_left: float | None = None
        placement_target: tuple[float, float] | None = None
        next_phase: GamePhase | None = None
        next_side: Side | None = None
        events: tuple[GameEventReport, ...] = ()
        if message is not None:  # what the Referee message adds
            stage_time_left = _finite_or_none(message.stage_time_left)
            placement_target = _our_target(message.designated_position, positive)
            next_command = message.next_command
            if next_command is not None:
                next_phase = _PHASE_OF.get(next_command, GamePhase.RUNNING)
                next_side = self._side(command_color(next_command))
            events = self._game_events(message, positive)
        names: tuple[str, str] = ("", "")
        scores: tuple[int, int] = (0, 0)
        keepers: tuple[int | None, int | None] = (None, None)
        ours, theirs = self._teams()
        if ours is not None and theirs is not None:  # both teams' infos, else none of them
            names, scores = (ours.name, theirs.name), (ours.score, theirs.score)
            keepers = (ours.goalkeeper, theirs.goalkeeper)
        return GameState(  # one construction a tick (``dataclasses.replace`` builds a whole record each time)
            phase=phase,
            side=side,
            since=self._since,
            max_speed=max_speed,
            ball_distance=ball_distance,
            we_attack_positive_x=positive,
            our_color=self._our_color,
            stage_time_left=stage_time_left,
            ball_placement_target=placement_target,
            next_phase=next_phase,
            next_side=next_side,
            game_events=events,
            our_name=names[0],
            their_name=names[1],
            our_score=scores[0],
            their_score=scores[1],
            our_goalkeeper=keepers[0],
            their_goalkeeper=keepers[1],
        )

    def _game_events(self, message: RefereeMessage, positive: bool) -> tuple[GameEventReport, ...]:
        """The packet's game events in our terms, converted once per packet (and sides)."""
        color = self._our_color
        if color is None or not message.game_events:
            return ()
        key = (message, color, positive)
        if self._events_for is None or any(a is not b for a, b in zip(self._events_for, key, strict=True)):
            self._events_for = key
            self._events = tuple(
                GameEventReport(
                    event.type,
                    event.created_timestamp,
                    None if event.payload is None else in_our_terms(event.payload, color, positive),
                )
                for event in message.game_events
            )
        return self._events

    def _clock(self, now: float) -> float | None:
        if not math.isfinite(now):
            self.stats.count("non_finite", now, "caller clock")
            return None
        if now < self._last_now:
            self.stats.count("clock_backwards", now, f"caller clock went back {self._last_now - now:.6f} s")
            return self._last_now
        self._last_now = now
        return now

    def _valid(self, message: RefereeMessage, now: float) -> bool:
        if not math.isfinite(message.packet_timestamp):
            self.stats.count("non_finite", now, "packet_timestamp")
            return False
        if message.command not in _KNOWN_COMMANDS:
            self.stats.count("unknown_command", now, f"command {message.command!r}")
            return False
        return True

    def _on_clock(self, message: RefereeMessage, now: float) -> bool:
        """Does the packet follow the stream's clock? If so it becomes the reference."""
        reference = self._reference
        stamp = message.packet_timestamp
        if reference is not None:
            last_stamp, last_now = reference
            if stamp < last_stamp:
                self._count_off_clock("referee_time_backwards", now, f"packet {last_stamp - stamp:.3f} s old")
                return False
            ahead = stamp - last_stamp - max(0.0, now - last_now)
            if ahead > _AHEAD_TOLERANCE:
                self._count_off_clock("referee_time_ahead", now, f"packet {ahead:.3f} s ahead of the stream")
                return False
        self._off_clock = 0
        self._reference = (stamp, now)
        return True

    def _count_off_clock(self, kind: str, now: float, detail: str) -> None:
        self._off_clock += 1
        self.stats.count(kind, now, detail)

    def _taken_off_clock(self, message: RefereeMessage, now: float) -> bool:
        """Whether a packet off the stream's clock is taken all the same (see the module docstring)."""
        stamp = message.packet_timestamp
        if self._off_clock >= _RESTART_AFTER:
            self.stats.count("referee_restarted", now, "packets keep missing the stream's clock: taking them")
            self._off_clock = 0
            self._counter = None
            self._reference = (stamp, now)
            return True
        if message.command not in _STOPPING:
            return False
        self.stats.count("referee_stop_taken", now, f"{RefereeCommand(message.command).name} off the clock")
        assert self._reference is not None  # off the clock means there is a stream
        if stamp < self._reference[0]:
            self._off_clock = 0
            self._reference = (stamp, now)  # a restarted controller: follow it from here
        return True

    def _enter(self, command: RefereeCommand, now: float) -> None:
        self._since = now
        if command is RefereeCommand.NORMAL_START:
            # NORMAL_START starts what was prepared, for the team it was prepared for; with nothing prepared
            # it starts the game like FORCE_START.
            prepared = self._prepared
            self._phase, self._for = (GamePhase.RUNNING, None) if prepared is None else prepared
        else:
            self._phase = _PHASE_OF[command]
            self._for = command_color(command)
        if self._phase in _STARTS:
            self._prepared = (_STARTS[self._phase], self._for)
        elif command is not RefereeCommand.HALT:  # a HALT in between does not cancel the preparation
            self._prepared = None
        self._ball_reference = self._ball
        self._ball_moved = False

    def _in_play(self, now: float) -> bool:
        if self._ball_moved:
            return True
        if self._phase is GamePhase.KICKOFF:
            return now - self._since >= rules.KICKOFF_TIMEOUT
        if self._phase is GamePhase.FREE_KICK:
            return now - self._since >= rules.free_kick_timeout(self.config.division)
        return False  # a penalty is over when the game controller says so

    def _resolve_our_color(self, message: RefereeMessage, now: float) -> None:
        name = self.config.our_name
        if name is None:
            return
        wanted = name.strip().casefold()
        yellow = message.yellow.name.strip().casefold() == wanted
        blue = message.blue.name.strip().casefold() == wanted
        if yellow and blue:
            self.stats.count("our_name_ambiguous", now, f"both teams are called {name!r}")
        elif yellow or blue:
            self._our_color = TeamColor.YELLOW if yellow else TeamColor.BLUE
        else:
            self.stats.count("our_team_not_found", now, f"no team called {name!r}")

    def _side(self, color: TeamColor | None) -> Side | None:
        if color is None or self._our_color is None:
            return None
        return Side.US if color is self._our_color else Side.THEM

    def _teams(self) -> tuple[TeamInfo | None, TeamInfo | None]:
        message = self._message
        if message is None or self._our_color is None:
            return None, None
        if self._our_color is TeamColor.YELLOW:
            return message.yellow, message.blue
        return message.blue, message.yellow

    def _we_attack_positive_x(self) -> bool:
        message = self._message
        if message is None or message.blue_team_on_positive_half is None or self._our_color is None:
            return self.config.we_attack_positive_x
        return we_attack_positive_x(self._our_color, message.blue_team_on_positive_half)


__all__ = ["COUNTER_MODULUS", "GameStateConfig", "GameStateMachine"]
