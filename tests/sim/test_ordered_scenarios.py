"""Scenarios per EA of the order-based team, over the whole stack (sim/stack_field.py): from a state where the
EA's precondition φ holds, its postcondition ψ is reached within its nominal duration Θ in most seeds.

Each scenario plays the EA alone on top of ``wander`` (an ordering file written for the test: changing the
ordering needs no code), so that what is measured is the EA's own control law, as the paper evaluates an EA. φ
and ψ are the team's own predicates, evaluated on the world the yellow stack tracked (a :class:`Recorder`
keeps each tick's context); the physics' truth only sets the scene up. Yellow attacks +x, so its frame is the
field's. A set piece's scenario first has the operator put the game into the EA's phase (the game controller's
``inject``) and plays that phase's ordering from paper.toml; the pass's plays a 3v3, for a receiver.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest

from robostack.model.game import GamePhase, GameState
from robostack.model.rules import BALL_PLACEMENT_TOLERANCE, PLACEMENT_FORCE_START_ROBOT_DISTANCE
from robostack.model.world import RobotKey, TeamColor, WorldState
from robostack.referee.messages import RefereeCommand
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.context import Context, Me
from robostack.soccer.ordered import PAPER_ORDERING, OrderedTeam, available_actions
from robostack.soccer.team import TeamDecision
from sim.errors import NotReachedError
from sim.events import Kick, Touch
from sim.scenario import Check, MatchView, Observation, Scenario, ScenarioResult, Trigger, run
from sim.stack_field import StackField

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE
HALT, STOP = RefereeCommand.HALT, RefereeCommand.STOP
STOPPED = GamePhase.STOP
SEEDS = (1, 2, 3)
MIN_HOLD = 0.2
"""s a scene is held (re-placed every tick) at least."""
HOLD_LIMIT = 1.0
"""s: a scene not tracked (or its phase not seen) by then is a broken setup."""
PLACEMENT_TARGET = (-0.5, -0.5)


def placed_and_left(seen: Observation) -> bool:
    """The rules' success, on the truth: the ball at rest within tolerance of the target, the placer 0.5 m off
    it (far enough even for a FORCE_START)."""
    ball, placer = seen.truth.ball, seen.truth.robot(YELLOW, 1)
    return (
        ball is not None
        and placer is not None
        and math.hypot(ball.x - PLACEMENT_TARGET[0], ball.y - PLACEMENT_TARGET[1]) <= BALL_PLACEMENT_TOLERANCE
        and ball.speed < 0.1
        and placer.distance_to(ball.x, ball.y) >= PLACEMENT_FORCE_START_ROBOT_DISTANCE
    )


PLACED_AND_LEFT = Check("the ball rests at the target, the placer 0.5 m off it (truth)", placed_and_left)


class Recorder(OrderedTeam):
    """The order-based team, keeping the last tick's context and decisions for the checks."""

    def __init__(self, ordering: Path) -> None:
        super().__init__(ordering)
        self.last: tuple[WorldState, GameState] | None = None
        self.decision: TeamDecision | None = None
        self.applied: set[tuple[int, str | None]] = set()

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        self.last = (world, game)
        self.decision = super().decide(world, game)
        self.applied.update((d.robot_id, d.active) for d in self.decision.decisions)
        return self.decision

    def active(self, robot_id: int) -> str | None:
        if self.decision is None:
            return None
        return next((d.active for d in self.decision.decisions if d.robot_id == robot_id), None)

    def holds(self, predicate: Callable[[Me], bool], robot_id: int) -> bool:
        if self.last is None:
            return False
        context = Context(*self.last)
        robot = next((r for r in context.ours if r.id == robot_id), None)
        return robot is not None and bool(predicate(Me(context, robot)))


def ordering_with(tmp_path: Path, action: str) -> Path:
    """paper.toml with running play reduced to ``wander`` and ``action`` on top of it (to ``wander`` alone for a
    set piece, whose phase has its own ordering)."""
    text = PAPER_ORDERING.read_text(encoding="utf-8")
    start, end = text.index("order = ["), text.index("]", text.index("order = ["))
    names = '"wander"' if action == "wander" or action in SET_PIECES else f'"wander", "{action}"'
    path = tmp_path / f"{action}.toml"
    path.write_text(text[:start] + f"order = [{names}" + text[end:], encoding="utf-8")
    return path


def running(view: MatchView) -> bool:
    return all(phase.value == "running" for phase in view.phases.values())


Pose = tuple[float, float, float]
Call = tuple[RefereeCommand, tuple[float, float] | None]
"""An operator's command for the scene, with a placement's target."""


@dataclass(frozen=True)
class Scene:
    """Where yellow's robots and the ball start, and the game phase: (x, y, θ) for robot 1 of yellow, ``mates``
    for any other yellow robot placed (id, x, y, θ), ``blue`` for blue's field players (1, 2, …), parked.

    ``call`` is the operator's command that puts the game into the EA's phase once the scene is set, and the
    run starts when yellow's stack sees ``phase``; ``released`` s of running play come between (robots on their
    way when the command comes), or else the scene is held until then. ``start_after``: the operator's
    NORMAL_START that long into the run (a penalty: the game controller never gives it by itself).
    ``robots`` a side (3: two field players, for a pass); ``subject``: the robot whose EA is measured.
    """

    robot: Pose
    ball: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # x, y, vx, vy
    blue: tuple[tuple[float, float], ...] = ((3.5, 2.6),)
    ball_at_dribbler: bool = False
    mates: tuple[tuple[int, float, float, float], ...] = ()
    robots: int = 2
    call: Call | None = None
    phase: GamePhase = GamePhase.RUNNING
    released: float = 0.0
    start_after: float | None = None
    subject: int = 1

    def set(self, field: StackField, team: Recorder) -> None:
        """Play until the game runs, then hold the scene (re-placed every tick) for at least 0.2 s and until the
        world yellow's stack tracked agrees with it; then the operator's command, and on to its phase.

        The tracker takes a moved ball only once its old track has gone unconfirmed for ``ball_switch_time``
        (0.15 s) and the new blob was seen ``ball_min_detections`` times: 0.17–0.21 s in these scenes, so a fixed
        0.2 s hold sometimes started a scenario with the ball still tracked where the kickoff had left it.
        """
        field.play_until(running, timeout=15.0)
        start = field.time
        while field.time - start < MIN_HOLD - 1e-9 or not self.tracked(field, team):
            if field.time - start >= HOLD_LIMIT:
                raise NotReachedError(f"the tracked world did not agree with the scene in {HOLD_LIMIT} s")
            self.place(field)
            field.match.step()
        field.step_to(field.time + self.released)
        if self.call is not None:
            command, target = self.call
            field.call(command, target=target)
        end = field.time + HOLD_LIMIT
        while team.last is None or team.last[1].phase is not self.phase:
            if field.time >= end:
                raise NotReachedError(f"yellow's stack did not see {self.phase} in {HOLD_LIMIT} s")
            if not self.released:
                self.place(field)
            field.match.step()
        if not self.released:
            self.place(field)

    def place(self, field: StackField) -> None:
        x, y, theta = self.robot
        field.world.set_robot(YELLOW, 1, x, y, theta)
        for robot_id, mx, my, mtheta in self.mates:
            field.world.set_robot(YELLOW, robot_id, mx, my, mtheta)
        for robot_id, (bx, by) in enumerate(self.blue, start=1):
            field.world.set_robot(BLUE, robot_id, bx, by, math.pi)
        if self.ball_at_dribbler:
            field.world.set_ball(x + 0.11 * math.cos(theta), y + 0.11 * math.sin(theta))
        else:
            bx, by, vx, vy = self.ball
            field.world.set_ball(bx, by, vx=vx, vy=vy)

    def tracked(self, field: StackField, team: Recorder) -> bool:
        """The world yellow's stack decided on last has the ball and the placed robots within 5 cm of the truth."""
        if team.last is None:
            return False
        world, truth = team.last[0], field.truth()
        ball = world.ball
        if (
            ball is None
            or truth.ball is None
            or math.hypot(ball.x - truth.ball.x, ball.y - truth.ball.y) > 0.05
        ):
            return False
        for robot_id in (1, *(mate[0] for mate in self.mates)):
            seen = next((r for r in world.ours if r.id == robot_id), None)
            placed = truth.robot(YELLOW, robot_id)
            if seen is None or placed is None or seen.distance_to(placed.x, placed.y) > 0.05:
                return False
        return True


# Running play: 2v2 (one field player) but for the pass, which needs a receiver: a 3v3, keeper at its goal, the
# receiver (yellow 2) on its wander spot, where wander keeps it. The defense scene gives the scripted attacker a
# ball it must first go round: lined up, it shoots at once, and defense's φ (an opponent nearer the ball) stops
# holding before any defender could reach the ball–goal line.
RECEIVER = (2, -1.35, -1.2, math.pi / 2)  # yellow 2 on its wander spot (the second field player's)
PARKED = ((3.5, 2.6), (3.5, -2.6))
CASES: dict[str, Scene] = {
    "wander": Scene(robot=(-2.5, -2.0, 0.0), ball=(-3.5, 2.5, 0.0, 0.0)),
    "acquire_to_maneuver": Scene(robot=(-1.0, -0.6, 0.0), ball=(0.0, 0.4, 0.0, 0.0)),
    "defense": Scene(robot=(-3.0, 1.2, 0.0), ball=(-1.0, 1.5, 0.0, 0.0), blue=((-1.0, 2.0),)),
    "maneuver": Scene(robot=(-0.5, 0.3, 0.0), ball_at_dribbler=True),
    "avoid_collision": Scene(robot=(0.0, 1.0, 0.0), ball=(-2.5, -1.5, 0.0, 0.0), blue=((0.2, 1.0),)),
    "acquire_for_passing": Scene(
        robot=(-3.0, 1.5, 0.0), ball=(-2.3, 0.6, 0.0, 0.0), blue=PARKED, mates=(RECEIVER,), robots=3
    ),
    "pass": Scene(robot=(-2.5, 0.8, -0.5), ball_at_dribbler=True, blue=PARKED, mates=(RECEIVER,), robots=3),
    "acquire_for_shooting": Scene(robot=(0.2, 0.8, 0.0), ball=(1.5, 0.0, 0.0, 0.0)),
    "shoot": Scene(robot=(2.0, 0.3, 0.0), ball_at_dribbler=True, blue=((-3.0, -2.6),)),
}
"""Running play's EAs: the game runs, the scene is held until the stack tracks it."""

PENALTY_MARK_X = 4.5 - 6.0  # Division B: the mark 6 m from the goal centre, so 1.5 m behind the halfway line
SET_PIECES: dict[str, Scene] = {
    # Robot 1 on its way to its wander spot, 2.5 m off, when HALT comes.
    "halt": Scene(
        robot=(-2.5, -1.5, 0.0),
        ball=(-3.5, 2.5, 0.0, 0.0),
        call=(HALT, None),
        phase=GamePhase.HALT,
        released=0.6,
    ),
    "keep_distance": Scene(
        robot=(0.3, 0.1, math.pi), ball=(0.5, 0.1, 0.0, 0.0), call=(STOP, None), phase=STOPPED
    ),
    "goalkeeper": Scene(
        robot=(0.0, 1.5, 0.0),
        ball=(0.5, 0.5, 0.0, 0.0),
        mates=((0, -4.0, -0.6, 0.0),),
        call=(STOP, None),
        phase=STOPPED,
        subject=0,
    ),
    "kickoff_formation": Scene(
        robot=(-1.5, 1.5, 0.0),
        call=(RefereeCommand.PREPARE_KICKOFF_BLUE, None),
        phase=GamePhase.PREPARE_KICKOFF,
    ),
    "kickoff_kick": Scene(
        robot=(-0.8, 0.6, 0.0),
        call=(RefereeCommand.PREPARE_KICKOFF_YELLOW, None),
        phase=GamePhase.PREPARE_KICKOFF,
    ),
    "free_kick": Scene(
        robot=(0.4, -1.3, 0.0),
        ball=(1.0, -1.0, 0.0, 0.0),
        call=(RefereeCommand.DIRECT_FREE_YELLOW, None),
        phase=GamePhase.FREE_KICK,
    ),
    # Blue's penalty at yellow's goal: the ball on the mark 6 m from the -x goal.
    "penalty_formation": Scene(
        robot=(0.5, 1.0, 0.0),
        ball=(-PENALTY_MARK_X, 0.0, 0.0, 0.0),
        blue=((-PENALTY_MARK_X - 0.4, 0.0),),
        call=(RefereeCommand.PREPARE_PENALTY_BLUE, None),
        phase=GamePhase.PREPARE_PENALTY,
    ),
    "penalty_kick": Scene(
        robot=(PENALTY_MARK_X - 0.8, 0.5, 0.0),
        ball=(PENALTY_MARK_X, 0.0, 0.0, 0.0),
        call=(RefereeCommand.PREPARE_PENALTY_YELLOW, None),
        phase=GamePhase.PREPARE_PENALTY,
        start_after=2.0,  # the game controller's prepare time for a kickoff
    ),
    "place_ball": Scene(
        robot=(0.5, 0.9, 0.0),
        ball=(1.0, 0.5, 0.0, 0.0),
        call=(RefereeCommand.BALL_PLACEMENT_YELLOW, PLACEMENT_TARGET),
        phase=GamePhase.BALL_PLACEMENT,
    ),
}
"""The set pieces' EAs: the operator's command puts the game in the EA's phase (paper.toml's ordering for it)."""


@dataclass(frozen=True)
class Outcome:
    """One seed's run: ψ within Θ and every ``extra`` check met (``passed``), when ψ held, and the run."""

    passed: bool
    time_to_psi: float | None
    result: ScenarioResult

    def explain(self) -> str:
        return self.result.explain()


def attempt(
    action: str,
    seed: int,
    ordering: Path,
    extra: Sequence[Check] = (),
    always: Sequence[Check] = (),
    more: float = 0.0,
) -> Outcome:
    """One seed: φ holds and ψ does not at the start; is the EA applied, and does ψ follow within Θ?

    ``extra`` and ``always`` checks watch the same run, which goes on ``more`` seconds past Θ for them."""
    ea = available_actions()[action]
    scene = CASES[action] if action in CASES else SET_PIECES[action]
    team = Recorder(ordering)
    started: list[float] = []
    subject = scene.subject

    def setup(field: StackField) -> None:
        scene.set(field, team)
        team.applied.clear()  # what it did before the scene was set counts for nothing
        started.append(field.time)
        if team.holds(ea.postcondition, subject):
            pytest.fail(f"ψ of {action} already holds where the scene starts (seed {seed})")

    triggers: list[Trigger[StackField]] = []
    if scene.start_after is not None:
        delay = scene.start_after
        when = Check(f"{delay:g} s into the run", lambda seen: seen.time >= started[0] + delay - 1e-9)
        triggers.append(Trigger(when, then=lambda field: field.call(RefereeCommand.NORMAL_START)))
    phi = Check(f"φ of {action} holds for yellow {subject}", lambda _: team.holds(ea.precondition, subject))
    psi = Check(
        f"ψ of {action} holds for yellow {subject} after it applied {action}",
        lambda _: (subject, action) in team.applied and team.holds(ea.postcondition, subject),
    )
    applies = Check(f"yellow {subject} applies {action}", lambda _: team.active(subject) == action)
    scenario: Scenario[StackField] = Scenario(
        f"{action} from its precondition (seed {seed})",
        setup=setup,
        eventually=[phi, applies, psi, *extra],
        always=always,
        triggers=triggers,
        timeout=ea.nominal_duration + more,
    )
    with StackField.division_b(scene.robots, seed, {YELLOW: team, BLUE: BaselineTeam()}) as field:
        result = run(scenario, field)
    phi_at, psi_at = result.passed_at.get(phi.name), result.passed_at.get(psi.name)
    if phi_at is None or phi_at - started[0] > 0.05:
        pytest.fail(f"the scene does not start where φ holds: {result.explain()}")
    took = None if psi_at is None else psi_at - started[0]
    extras_met = all(check.name in result.passed_at for check in extra) and result.violation is None
    return Outcome(took is not None and took <= ea.nominal_duration + 1e-6 and extras_met, took, result)


def in_most_seeds(outcomes: Sequence[Outcome]) -> None:
    assert sum(outcome.passed for outcome in outcomes) > len(outcomes) // 2, "\n".join(
        outcome.explain() for outcome in outcomes
    )


EXTRA: dict[str, list[Check]] = {"place_ball": [PLACED_AND_LEFT]}
"""Checks beyond ψ: the placement as the rules judge it."""
ADDED = ("acquire_for_passing", "pass", *SET_PIECES)
"""The scenarios added after the first seven: one seed each in ``make test``, all of them in ``make test-slow``
(each set-piece run plays some 6 s of sim time to get the game running first)."""


def outcomes(action: str, seeds: Sequence[int], tmp_path: Path) -> list[Outcome]:
    ordering = ordering_with(tmp_path, action)
    return [attempt(action, seed, ordering, EXTRA.get(action, ())) for seed in seeds]


@pytest.mark.parametrize(
    "action",
    [
        *sorted(set(CASES) - set(ADDED)),
        *(pytest.param(action, marks=pytest.mark.slow) for action in sorted(ADDED)),
    ],
)
def test_from_phi_the_ea_reaches_psi_within_theta_in_most_seeds(action: str, tmp_path: Path) -> None:
    in_most_seeds(outcomes(action, SEEDS, tmp_path))


@pytest.mark.parametrize("action", sorted(ADDED))
def test_from_phi_the_ea_reaches_psi_within_theta_in_the_first_seed(action: str, tmp_path: Path) -> None:
    (outcome,) = outcomes(action, SEEDS[:1], tmp_path)
    assert outcome.passed, outcome.explain()


def touched_by(seen: Observation) -> list[RobotKey]:
    """Every robot that touched or kicked the ball in the run, in order."""
    return [(event.color, event.robot_id) for event in seen.events if isinstance(event, Touch | Kick)]


RECEIVED = Check(
    "the next robot to touch the ball after yellow 1 is yellow 2",
    lambda seen: next((key for key in touched_by(seen) if key != (YELLOW, 1)), None) == (YELLOW, 2),
)
NOBODY_ELSE = Check(
    "nobody but yellow 1 and yellow 2 touches the ball",
    lambda seen: set(touched_by(seen)) <= {(YELLOW, 1), (YELLOW, 2)},
)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="the pass misses its receiver in most seeds: it kicks on the first tick the tracked heading is within "
    "0.08 rad of the receiver, 0.18 m at 2.2 m, and the tracked heading is ±0.04 rad noisy (docs/decisions.md)",
)
def test_the_pass_reaches_the_receiver_in_most_seeds(tmp_path: Path) -> None:
    """ψ of pass only says the ball left fast; here the receiver, standing still on its spot (no EA of the
    nine receives), must be the next to touch it, within 3 s more."""
    ordering = ordering_with(tmp_path, "pass")
    in_most_seeds([attempt("pass", seed, ordering, [RECEIVED], [NOBODY_ELSE], more=3.0) for seed in SEEDS])
