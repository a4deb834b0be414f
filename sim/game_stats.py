"""What a tournament counts in one game, read from the simulated field's events and the stacks' ticks.

The definitions (docs/decisions.md, "Tournaments (issue 9)"):

- **shot**: a :class:`~sim.events.Kick` by a team whose ball, at the end of that control tick, moves towards the
  goal that team attacks and whose straight path crosses that goal line between the posts widened by
  ``SHOT_MARGIN`` on each side. An own-half clearance up the field is no shot; a near miss is.
- **pass completed**: a kick whose next touch by a robot other than the kicker is a teammate's. A touch by the
  kicker itself within ``KICK_CONTACT_S`` of the kick is the kick's own contact and is ignored; a later one, an
  opponent's touch, a goal or the ball leaving the field ends the pass as not completed.
- **possession**: of the control ticks in which some robot had touched the ball since it was last placed
  (``SimWorld.last_touch``), the share in which it was one of the team's.
- **EA share**: per team, the control ticks × robots in which each elementary action was the active one, read
  from the stack's decisions (``Tick.decisions``: one per robot, empty for a team without EAs; a robot whose
  mission held counts as ``(none)``).

Everything is per colour here; the tournament maps colours to home and away. :class:`GameStats` takes one
call per control tick, so a test can feed it a hand-made event list.
"""

from __future__ import annotations

from collections import Counter, defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from robostack.model.world import FieldGeometry, RobotKey, TeamColor
from robostack.soccer.team import RobotDecision
from sim.events import BallOut, Event, Goal, Kick, Touch
from sim.truth import BallTruth

if TYPE_CHECKING:
    from sim.runner import InProcessMatch

SHOT_MARGIN = 0.25  # m beyond each post that still counts as a shot (a near miss)
KICK_CONTACT_S = 0.1  # s after a kick in which the kicker's own touch is the kick's contact


def shares(time_s: Mapping[str, float]) -> dict[str, float]:
    """Each name's share of the total time, by name, rounded to 6 digits ({} when nothing was counted)."""
    total = sum(time_s.values())
    return {name: round(time_s[name] / total, 6) for name in sorted(time_s)} if total > 0 else {}


def is_shot(color: TeamColor, ball: BallTruth, geometry: FieldGeometry, blue_on_positive_half: bool) -> bool:
    """Does ``color``'s kick send ``ball`` towards the goal it attacks (see the module docstring)?"""
    attacks_positive = (color is TeamColor.YELLOW) == blue_on_positive_half
    goal_x = geometry.half_length if attacks_positive else -geometry.half_length
    towards = ball.vx > 0.0 if attacks_positive else ball.vx < 0.0
    if not towards:
        return False
    y_at_line = ball.y + (goal_x - ball.x) / ball.vx * ball.vy
    return abs(y_at_line) <= geometry.goal_width / 2.0 + SHOT_MARGIN


@dataclass
class _Pass:
    kicker: RobotKey
    time: float


@dataclass
class GameStats:
    """Counts of one game per colour; :meth:`feed` once per control tick."""

    geometry: FieldGeometry
    blue_on_positive_half: bool = True
    dt: float = 0.01  # s a control tick lasts, the unit of possession and EA time
    shots: Counter[TeamColor] = field(default_factory=Counter)
    kicks: Counter[TeamColor] = field(default_factory=Counter)
    passes: Counter[TeamColor] = field(default_factory=Counter)
    possession_s: defaultdict[TeamColor, float] = field(default_factory=lambda: defaultdict(float))
    ea_time_s: dict[TeamColor, defaultdict[str, float]] = field(default_factory=dict)
    _pass: _Pass | None = None

    @classmethod
    def of(cls, match: InProcessMatch) -> GameStats:
        """Counts for ``match``: its field, which half blue defends, its control period."""
        options = match.options
        blue_positive = match.game_controller.config.blue_team_on_positive_half
        return cls(options.kind.geometry, blue_positive, dt=1.0 / options.control_hz)

    def observe(self, match: InProcessMatch) -> None:
        """One control tick of ``match`` (``InProcessMatch.run(observe=...)``): its game controller's events, the
        ball as the cameras captured it this tick (no second ``truth()``), the last touch and both stacks' decisions."""
        self.feed(
            match.game_controller.pop_events(),
            match.field.truth.ball,
            match.world.last_touch,
            {color: tick.decisions for color, tick in match.last_ticks.items()},
        )

    def feed(
        self,
        events: Sequence[Event],
        ball: BallTruth | None,
        last_touch: RobotKey | None,
        decisions: Mapping[TeamColor, Sequence[RobotDecision]] | None = None,
    ) -> None:
        """One control tick: the field's events of it, the ball at its end, who touched it last, and each
        team's decisions in it (``RobotDecision``; none for a team without EAs)."""
        for event in events:
            if isinstance(event, Kick):
                self._kick(event, ball)
            elif isinstance(event, Touch):
                self._touch((event.color, event.robot_id), event.time)
            elif isinstance(event, Goal | BallOut):
                self._pass = None
        if last_touch is not None:
            self.possession_s[last_touch[0]] += self.dt
        for color, robots in (decisions or {}).items():
            counts = self.ea_time_s.setdefault(color, defaultdict(float))
            for decision in robots:
                counts["(none)" if decision.active is None else decision.active] += self.dt

    def _kick(self, kick: Kick, ball: BallTruth | None) -> None:
        self._touch((kick.color, kick.robot_id), kick.time)  # a kick is a touch: it may complete a pass
        self.kicks[kick.color] += 1
        if ball is not None and is_shot(kick.color, ball, self.geometry, self.blue_on_positive_half):
            self.shots[kick.color] += 1
        self._pass = _Pass((kick.color, kick.robot_id), kick.time)

    def _touch(self, robot: RobotKey, time: float) -> None:
        pending = self._pass
        if pending is None:
            return
        if robot == pending.kicker and time - pending.time <= KICK_CONTACT_S:
            return
        if robot != pending.kicker and robot[0] == pending.kicker[0]:
            self.passes[robot[0]] += 1
        self._pass = None

    def possession(self, color: TeamColor) -> float:
        """Share of the ticks with a known last touch in which it was ``color``'s (0 when there were none)."""
        total = sum(self.possession_s.values())
        return self.possession_s[color] / total if total > 0 else 0.0
