"""The match the simulated game controller runs: its configuration, and where the rules restart play.

Kept apart from the state machine (:mod:`sim.game_controller`) because both are read on their own: a scenario
builds a :class:`MatchConfig`, and the restart point of a ball that went out is a pure function of the field
(refereecommands: a free kick's position keeps ≥ 0.2 m from the field lines and ≥ 1 m from the defense areas).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robostack.config import check, setting
from robostack.model.rules import Division
from robostack.model.world import FieldGeometry, TeamColor

LINE_MARGIN = 0.2
"""m: a free kick's ball keeps this far inside the field lines (DIRECT_FREE placement position)."""

DEFENSE_AREA_MARGIN = 1.0
"""m: ... and this far from both defense areas."""


@dataclass(frozen=True, slots=True)
class MatchConfig:
    """One match: the teams, the clock and how the game controller restarts play. Times in seconds.

    Attributes:
        division: A or B; sets the free-kick timeout (5 s / 10 s) and the robots a team may field.
        yellow_name, blue_name, yellow_goalkeeper, blue_goalkeeper: the teams as the packets announce them.
        half_duration_s: playing time of each half (300 s in the rules; short for demos and tests).
        half_time_s: the break between the halves.
        blue_team_on_positive_half: blue defends the +x goal; kept for both halves (see docs/decisions.md).
        first_kickoff: who kicks off the first half; the other team kicks off the second.
        auto_placement: ``True``: the game controller puts the ball at the restart point itself, at the start
            of the stoppage, as simulators' auto-referees do; ``False``: it commands BALL_PLACEMENT for the team
            that restarts, with ``designated_position``, and waits for the robots.
        halt_time_s: the HALT at the start of each half before the first STOP.
        stop_time_s: how long a STOP lasts before the restart (or placement) command.
        prepare_time_s: how long PREPARE_KICKOFF lasts before NORMAL_START.
        placement_time_s: how long a team has to place the ball (the GC's 30 s); then the GC places it.
        packet_hz: Referee packets per second (the real game controller's 10 Hz).
    """

    division: Division = Division.B
    yellow_name: str = "Yellow"
    blue_name: str = "Blue"
    yellow_goalkeeper: int = setting(0, minimum=0, maximum=15)
    blue_goalkeeper: int = setting(0, minimum=0, maximum=15)
    half_duration_s: float = setting(300.0, above=0.0)
    half_time_s: float = setting(300.0, minimum=0.0)
    blue_team_on_positive_half: bool = False
    first_kickoff: TeamColor = setting(TeamColor.YELLOW, choices=(TeamColor.YELLOW, TeamColor.BLUE))
    auto_placement: bool = True
    halt_time_s: float = setting(1.0, minimum=0.0)
    stop_time_s: float = setting(3.0, minimum=0.0)
    prepare_time_s: float = setting(2.0, minimum=0.0)
    placement_time_s: float = setting(30.0, minimum=0.0)
    packet_hz: float = setting(10.0, above=0.0)

    def __post_init__(self) -> None:
        check(self)

    def goal_team(self, positive_x: bool) -> TeamColor:
        """The team that defends the +x goal (``positive_x``) or the -x goal."""
        blue_there = self.blue_team_on_positive_half == positive_x
        return TeamColor.BLUE if blue_there else TeamColor.YELLOW


def other(team: TeamColor) -> TeamColor:
    return TeamColor.BLUE if team is TeamColor.YELLOW else TeamColor.YELLOW


def _distance_to_defense_area(geometry: FieldGeometry, x: float, y: float) -> float:
    """Distance from (x, y) to the nearer defense area rectangle (0 inside)."""
    dx = max(0.0, geometry.half_length - geometry.penalty_area_depth - abs(x), abs(x) - geometry.half_length)
    dy = max(0.0, abs(y) - geometry.penalty_area_width / 2.0)
    return math.hypot(dx, dy)


def restart_point(geometry: FieldGeometry, x: float, y: float) -> tuple[float, float]:
    """Where a free kick for a ball that left the field at (x, y) is taken.

    The crossing point pulled :data:`LINE_MARGIN` inside the field; if that is nearer than
    :data:`DEFENSE_AREA_MARGIN` to a defense area, it moves sideways towards the touch line (a corner or a goal
    kick) or, where the field is too narrow for that, towards the centre line.
    """
    limit_x, limit_y = geometry.half_length - LINE_MARGIN, geometry.half_width - LINE_MARGIN
    px, py = max(-limit_x, min(limit_x, x)), max(-limit_y, min(limit_y, y))
    if _distance_to_defense_area(geometry, px, py) >= DEFENSE_AREA_MARGIN:
        return px, py
    side_y = geometry.penalty_area_width / 2.0 + DEFENSE_AREA_MARGIN
    if (
        side_y <= limit_y
        and abs(px) > geometry.half_length - geometry.penalty_area_depth - DEFENSE_AREA_MARGIN
    ):
        return px, math.copysign(side_y, py if py else 1.0)
    inner_x = geometry.half_length - geometry.penalty_area_depth - DEFENSE_AREA_MARGIN
    return math.copysign(inner_x, px), py
