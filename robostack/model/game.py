"""The game state the policy and the safety layer read: phase, for whom, and the limits that apply now.

Everything is in our terms (us/them, our frame: we attack +x) and nothing here knows the Referee wire format:
the referee adapter (:mod:`robostack.referee.state_machine`) turns packets into a :class:`GameState`. The limits
follow the rules (:mod:`robostack.model.rules`) and are *conservative where the side is unknown*: a set piece
whose team we cannot tell apart from ours (our name not found in the referee packet) is treated as theirs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from robostack.model import rules
from robostack.model.game_events import GameEventReport
from robostack.model.world import Side, TeamColor


class GamePhase(Enum):
    """What the game is doing; ``side`` of the :class:`GameState` says for whom where it matters."""

    HALT = "halt"
    """Nobody moves (2 s to brake)."""
    STOP = "stop"
    """Below 1.5 m/s and 0.5 m from the ball; also after a goal."""
    TIMEOUT = "timeout"
    """A team's timeout: a break; robots stay as in STOP."""
    PREPARE_KICKOFF = "prepare_kickoff"
    """Go to the own half; only the kicker of ``side`` may enter the centre circle. Nobody kicks yet."""
    KICKOFF = "kickoff"
    """NORMAL_START given: ``side``'s kicker may kick (the game is *ready*, not yet running)."""
    PREPARE_PENALTY = "prepare_penalty"
    """The keeper on its line, everyone else 1 m behind the ball; nobody kicks yet."""
    PENALTY = "penalty"
    """NORMAL_START given: ``side``'s kicker may shoot, the ball may only move towards the goal."""
    FREE_KICK = "free_kick"
    """``side`` may kick the ball (ready); the others keep 0.5 m away."""
    BALL_PLACEMENT = "ball_placement"
    """``side`` places the ball at ``ball_placement_target``; the others keep away from ball and path."""
    RUNNING = "running"
    """The ball is in play for both teams."""


READY_PHASES = frozenset({GamePhase.KICKOFF, GamePhase.PENALTY, GamePhase.FREE_KICK})
"""Set pieces that become RUNNING once the ball moved 0.05 m (or their timeout passed)."""


_STOP_LIMITS = (rules.STOP_MAX_SPEED, rules.STOP_BALL_DISTANCE)
_FREE = (math.inf, 0.0)

# phase -> (limits when the phase is ours, limits when it is theirs or its side is unknown)
_LIMITS: dict[GamePhase, tuple[tuple[float, float], tuple[float, float]]] = {
    GamePhase.HALT: ((0.0, 0.0), (0.0, 0.0)),
    GamePhase.STOP: (_STOP_LIMITS, _STOP_LIMITS),
    GamePhase.TIMEOUT: (_STOP_LIMITS, _STOP_LIMITS),
    # The rules lift the speed limit during a placement; for the other team's we keep STOP's limits anyway,
    # so that no robot of ours can interfere with it.
    GamePhase.BALL_PLACEMENT: (_FREE, _STOP_LIMITS),
    # At a kickoff everyone but the kicker stays outside the centre circle, whoever kicks off.
    GamePhase.PREPARE_KICKOFF: ((math.inf, rules.KICKOFF_DEFENDER_DISTANCE),) * 2,
    GamePhase.KICKOFF: ((math.inf, rules.KICKOFF_DEFENDER_DISTANCE),) * 2,
    GamePhase.PREPARE_PENALTY: ((math.inf, rules.PENALTY_BEHIND_BALL_DISTANCE),) * 2,
    GamePhase.PENALTY: ((math.inf, rules.PENALTY_BEHIND_BALL_DISTANCE),) * 2,
    GamePhase.FREE_KICK: (_FREE, (math.inf, rules.FREE_KICK_DEFENDER_DISTANCE)),
    GamePhase.RUNNING: (_FREE, _FREE),
}


def safety_limits(phase: GamePhase, side: Side | None) -> tuple[float, float]:
    """(max speed m/s, ball distance m) that our robots must respect in ``phase`` for ``side``.

    ``math.inf`` means the rules set no speed limit. The distance applies to our robots other than the one
    taking a set piece of ours (and, at their penalty, other than our keeper).
    """
    ours, theirs = _LIMITS[phase]
    return ours if side is Side.US else theirs


@dataclass(frozen=True, slots=True)
class GameState:
    """The game as the policy sees it at one instant.

    Attributes:
        phase: what the game is doing; ``side`` for whom (``None`` for HALT, STOP, RUNNING or when our team is
            unknown).
        since: caller time the current command arrived, s.
        max_speed, ball_distance: the limits that apply now (:func:`safety_limits`).
        we_attack_positive_x: whether we attack +x in the vision frame.
        our_color: our colour, once known.
        ball_placement_target: where the ball is to be placed, in our frame (m).
        stage_time_left: s left in the stage, when the stage has a clock.
        next_phase, next_side: what the game controller announced to follow the stoppage or placement
            (``next_command``): e.g. a free kick for us after our placement, so the placer knows how far to
            back off (:data:`~robostack.model.rules.PLACEMENT_MIN_ROBOT_DISTANCE` or
            :data:`~robostack.model.rules.PLACEMENT_FORCE_START_ROBOT_DISTANCE`).
        game_events: what the game controller reports since the last running state (a goal, the ball out, a
            foul), in our terms (:mod:`robostack.model.game_events`); empty until our colour is known.
    """

    phase: GamePhase
    side: Side | None = None
    since: float = -math.inf
    max_speed: float = 0.0
    ball_distance: float = 0.0
    we_attack_positive_x: bool = True
    our_color: TeamColor | None = None
    ball_placement_target: tuple[float, float] | None = None
    stage_time_left: float | None = None
    our_name: str = ""
    their_name: str = ""
    our_score: int = 0
    their_score: int = 0
    our_goalkeeper: int | None = None
    their_goalkeeper: int | None = None
    next_phase: GamePhase | None = None
    next_side: Side | None = None
    game_events: tuple[GameEventReport, ...] = ()

    @property
    def ready(self) -> bool:
        """A kickoff, penalty or free kick may be taken now, and the ball is not yet in play."""
        return self.phase in READY_PHASES

    @property
    def running(self) -> bool:
        return self.phase is GamePhase.RUNNING

    @property
    def ours(self) -> bool:
        """The current set piece, placement or timeout is ours."""
        return self.side is Side.US
