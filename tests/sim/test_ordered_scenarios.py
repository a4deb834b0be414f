"""Scenarios per EA of the order-based team, over the whole stack (sim/stack_field.py): from a state where the
EA's precondition φ holds, its postcondition ψ is reached within its nominal duration Θ in most seeds.

Each scenario plays the EA alone on top of ``wander`` (an ordering file written for the test: changing the
ordering needs no code), so that what is measured is the EA's own control law, as the paper evaluates an EA. φ
and ψ are the team's own predicates, evaluated on the world the yellow stack tracked (a :class:`Recorder`
keeps each tick's context); the physics' truth only sets the scene up. Yellow attacks +x, so its frame is the
field's.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from robostack.model.game import GameState
from robostack.model.world import TeamColor, WorldState
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.context import Context, Me
from robostack.soccer.ordered import PAPER_ORDERING, OrderedTeam, available_actions
from robostack.soccer.team import TeamDecision
from sim.scenario import Check, MatchView, Scenario, run
from sim.stack_field import StackField

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE
SEEDS = (1, 2, 3)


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
    """paper.toml with running play reduced to ``wander`` and ``action`` on top of it."""
    text = PAPER_ORDERING.read_text(encoding="utf-8")
    start, end = text.index("order = ["), text.index("]", text.index("order = ["))
    names = '"wander"' if action == "wander" else f'"wander", "{action}"'
    path = tmp_path / f"{action}.toml"
    path.write_text(text[:start] + f"order = [{names}" + text[end:], encoding="utf-8")
    return path


def running(view: MatchView) -> bool:
    return all(phase.value == "running" for phase in view.phases.values())


@dataclass(frozen=True)
class Scene:
    """Where robot 1 of yellow and the ball start (blue's field player parked at ``blue``); (x, y, θ)."""

    robot: tuple[float, float, float]
    ball: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # x, y, vx, vy
    blue: tuple[float, float] = (3.5, 2.6)
    ball_at_dribbler: bool = False

    def set(self, field: StackField) -> None:
        """Play until the game runs, then hold the scene for 0.2 s (re-placed every tick), so that the stack's
        tracker has caught up with it when the scenario starts."""
        field.play_until(running, timeout=15.0)
        for _ in range(20):
            self.place(field)
            field.match.step()
        self.place(field)

    def place(self, field: StackField) -> None:
        x, y, theta = self.robot
        field.world.set_robot(YELLOW, 1, x, y, theta)
        field.world.set_robot(BLUE, 1, *self.blue, math.pi)
        if self.ball_at_dribbler:
            field.world.set_ball(x + 0.11 * math.cos(theta), y + 0.11 * math.sin(theta))
        else:
            bx, by, vx, vy = self.ball
            field.world.set_ball(bx, by, vx=vx, vy=vy)


# Not here yet: acquire_for_passing and pass (a 2v2 has one field player, so nobody to pass to). The defense
# scene gives the scripted attacker a ball it must first go round: lined up, it shoots at once, and defense's
# φ (an opponent nearer the ball) stops holding before any defender could reach the ball–goal line.
CASES: dict[str, Scene] = {
    "wander": Scene(robot=(-2.5, -2.0, 0.0), ball=(-3.5, 2.5, 0.0, 0.0)),
    "acquire_to_maneuver": Scene(robot=(-1.0, -0.6, 0.0), ball=(0.0, 0.4, 0.0, 0.0)),
    "defense": Scene(robot=(-3.0, 1.2, 0.0), ball=(-1.0, 1.5, 0.0, 0.0), blue=(-1.0, 2.0)),
    "maneuver": Scene(robot=(-0.5, 0.3, 0.0), ball_at_dribbler=True),
    "avoid_collision": Scene(robot=(0.0, 1.0, 0.0), ball=(-2.5, -1.5, 0.0, 0.0), blue=(0.2, 1.0)),
    "acquire_for_shooting": Scene(robot=(0.2, 0.8, 0.0), ball=(1.5, 0.0, 0.0, 0.0)),
    "shoot": Scene(robot=(2.0, 0.3, 0.0), ball_at_dribbler=True, blue=(-3.0, -2.6)),
}


def attempt(action: str, seed: int, ordering: Path) -> tuple[bool, str]:
    """One seed: does φ hold at the start, is the EA applied, and does ψ follow within Θ?"""
    ea = available_actions()[action]
    team = Recorder(ordering)
    started: list[float] = []

    def setup(field: StackField) -> None:
        CASES[action].set(field)
        team.applied.clear()  # what it did before the scene was set counts for nothing
        started.append(field.time)

    phi = Check(f"φ of {action} holds for yellow 1", lambda _: team.holds(ea.precondition, 1))
    scenario: Scenario[StackField] = Scenario(
        f"{action} from its precondition (seed {seed})",
        setup=setup,
        eventually=[
            phi,
            Check(f"yellow 1 applies {action}", lambda _: team.active(1) == action),
            Check(
                f"ψ of {action} holds for yellow 1 after it applied {action}",
                lambda _: (1, action) in team.applied and team.holds(ea.postcondition, 1),
            ),
        ],
        timeout=ea.nominal_duration,
    )
    with StackField.two_v_two(seed, {YELLOW: team, BLUE: BaselineTeam()}) as field:
        result = run(scenario, field)
    phi_at = result.passed_at.get(phi.name)
    if phi_at is None or phi_at - started[0] > 0.05:
        pytest.fail(f"the scene does not start where φ holds: {result.explain()}")
    return result.passed, result.explain()


@pytest.mark.parametrize("action", sorted(CASES))
def test_from_phi_the_ea_reaches_psi_within_theta_in_most_seeds(action: str, tmp_path: Path) -> None:
    ordering = ordering_with(tmp_path, action)
    outcomes = [attempt(action, seed, ordering) for seed in SEEDS]
    assert sum(passed for passed, _ in outcomes) >= 2, "\n".join(report for _, report in outcomes)
