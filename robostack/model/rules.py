"""The F180 rules' numbers that the game state and the safety layer act on, in SI units.

Each constant cites where it comes from: the ssl-rules chapters (``refereecommands.adoc``, ``offenses.adoc``,
``robots.adoc``, ``gamestructure.adoc``) and the game controller's defaults (``DefaultControllerConfig``), as
tabulated in shared/reference/ssl_protocols.md §3.6, §3.7 and §6. Values that differ between the divisions are
functions of :class:`Division`.
"""

from __future__ import annotations

from enum import Enum
from typing import Final


class Division(Enum):
    """The two SSL divisions; A plays on 12 × 9 m with 11 robots, B on 9 × 6 m with 6."""

    A = "A"
    B = "B"


STOP_MAX_SPEED: Final = 1.5
"""m/s: during STOP every robot stays *below* this speed (refereecommands: Stop; foul BOT_TOO_FAST_IN_STOP)."""

STOP_BALL_DISTANCE: Final = 0.5
"""m: during STOP every robot keeps at least this far from the ball (refereecommands: Stop)."""

FREE_KICK_DEFENDER_DISTANCE: Final = 0.5
"""m: the defending team keeps this far from the ball during a free kick (DEFENDER_TOO_CLOSE_TO_KICK_POINT)."""

KICKOFF_DEFENDER_DISTANCE: Final = 0.5
"""m: at a kickoff every robot but the kicker stays outside the centre circle (radius 0.5 m), each team in its
own half (refereecommands: Kick-Off)."""

PENALTY_BEHIND_BALL_DISTANCE: Final = 1.0
"""m: at a penalty kick, every robot but the kicker and the keeper stays this far behind the ball."""

MAX_ROBOT_ID: Final = 15
"""Robot ids run 0..15 per team: SSL-Vision's 16 standard patterns (robots.adoc), the radio's 4-bit id."""

HALT_BRAKE_GRACE: Final = 2.0
"""s: after HALT robots have this long to brake to a standstill (refereecommands: Halt)."""

STOP_GRACE: Final = 2.0
"""s: after STOP robots have this long to slow below :data:`STOP_MAX_SPEED` (refereecommands: Stop)."""

BALL_IN_PLAY_DISTANCE: Final = 0.05
"""m: after NORMAL_START or a free kick the ball is in play once it moved this far (also the double-touch
threshold; refereecommands)."""

KICKOFF_TIMEOUT: Final = 10.0
"""s: the ball is in play this long after a kickoff's NORMAL_START even if nobody kicked it."""

PENALTY_TIMEOUT: Final = 10.0
"""s: the kicker has this long after NORMAL_START to score a penalty kick."""

BALL_PLACEMENT_TOLERANCE: Final = 0.15
"""m: a placement succeeds with the ball this close to the target, and stationary (GC ball-placement tolerance)."""

PLACEMENT_MIN_ROBOT_DISTANCE: Final = 0.05
"""m: after a placement no robot may be closer to the ball than this if a free kick for the placing team
follows (GC min-robot-distance)."""

PLACEMENT_FORCE_START_ROBOT_DISTANCE: Final = 0.5
"""m: ... and no robot closer than this if FORCE_START follows (refereecommands: Ball Placement)."""

PLACEMENT_OPPONENT_DISTANCE: Final = 0.5
"""m: during a placement the other team keeps this far from the line between ball and target (a stadium)."""

PLACEMENT_TIME: Final = 30.0
"""s: time a team has to place the ball (GC ball-placement-time)."""

PLACEMENT_REQUIRED_DISTANCE: Final = 1.0
"""m: the GC skips the placement if the ball is closer than this to the target (and stationary, in the field,
0.7 m from both defense areas)."""

PLACEMENT_MIN_DISTANCE_TO_DEFENSE_AREA: Final = 0.7
"""m: see :data:`PLACEMENT_REQUIRED_DISTANCE` (GC min-dist-to-defense-area)."""

MAX_BALL_SPEED: Final = 6.5
"""m/s: the ball may not be kicked faster, in 3-D (foul BOT_KICKED_BALL_TOO_FAST)."""

MAX_GOAL_BALL_HEIGHT: Final = 0.15
"""m: a goal counts only if the ball stayed below this height after the last touch."""

ROBOT_RADIUS: Final = 0.09
"""m: robots fit a cylinder of 0.18 m diameter; the rules measure distances with this radius (robots.adoc)."""

ROBOT_MAX_HEIGHT: Final = 0.15
"""m: the height of that cylinder."""

CRASH_RELATIVE_SPEED: Final = 1.5
"""m/s: a collision with a projected relative speed above this is a crash foul (BOT_CRASH_*)."""

TIMEOUTS_PER_GAME: Final = 4
"""Timeouts a team may take in the regular game, :data:`TIMEOUT_TOTAL_TIME` s in all."""

TIMEOUT_TOTAL_TIME: Final = 300.0
"""s: the total length of a team's timeouts in the regular game."""

YELLOW_CARD_DURATION: Final = 120.0
"""s of playing time a yellow card sends one robot off."""


def free_kick_timeout(division: Division) -> float:
    """s: the ball is in play this long after a free kick command even if it was not kicked (5 s A, 10 s B)."""
    return 5.0 if division is Division.A else 10.0


def max_robots(division: Division) -> int:
    """Robots a team may have on the field: 11 in Division A, 6 in Division B."""
    return 11 if division is Division.A else 6
