"""The order-based team: its ordering file, the shared context, Algorithm 1's pick, and the decisions it reports."""

from __future__ import annotations

import math
import random
from dataclasses import replace
from pathlib import Path

import pytest

from robostack.core.errors import ConfigError
from robostack.core.planfile import load_phase_orderings, load_plans
from robostack.core.plans import check
from robostack.model.command import KickKind
from robostack.model.game import GamePhase, GameState, safety_limits
from robostack.model.world import Ball, FieldGeometry, Robot, Side, TeamColor, WorldState
from robostack.pipeline import PipelineConfig, TeamPipeline
from robostack.referee.messages import RefereeCommand
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.context import Context, open_goal
from robostack.soccer.ordered import PAPER_ORDERING, PHASE_KEYS, OrderedTeam, phase_key
from tests.soccer.test_pipeline import camera, referee

GEOMETRY = FieldGeometry.division_b()
PLANS = PAPER_ORDERING.parent / "plans.toml"
NINE = (
    "wander",
    "acquire_to_maneuver",
    "maneuver",
    "acquire_for_passing",
    "pass",
    "defense",
    "avoid_collision",
    "acquire_for_shooting",
    "shoot",
)


def game(phase: GamePhase = GamePhase.RUNNING, side: Side | None = None) -> GameState:
    speed, distance = safety_limits(phase, side)
    return GameState(phase=phase, side=side, max_speed=speed, ball_distance=distance, our_goalkeeper=0)


def world(
    ball: tuple[float, float],
    ours: list[tuple[int, float, float, float]],
    theirs: tuple[tuple[int, float, float, float], ...] | list[tuple[int, float, float, float]] = (),
) -> WorldState:
    return WorldState(
        0.0,
        GEOMETRY,
        ours=tuple(Robot(Side.US, i, x, y, th) for i, x, y, th in ours),
        theirs=tuple(Robot(Side.THEM, i, x, y, th) for i, x, y, th in theirs),
        ball=Ball(*ball),
    )


def test_the_shipped_ordering_is_the_papers_and_passes_theorem_1s_check() -> None:
    order, phases = load_phase_orderings(PAPER_ORDERING)
    assert order == NINE
    assert set(phases) == set(PHASE_KEYS)
    assert check(order, load_plans(PLANS)).ok


def test_an_unknown_ea_name_is_refused_at_start_naming_the_file_and_the_name(tmp_path: Path) -> None:
    text = PAPER_ORDERING.read_text(encoding="utf-8").replace('"pass",', '"pas",', 1)
    path = tmp_path / "mine.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError) as error:
        OrderedTeam(path)
    assert str(path) in str(error.value) and "'pas'" in str(error.value) and "order[4]" in str(error.value)


def test_a_missing_phase_ordering_is_refused(tmp_path: Path) -> None:
    text = PAPER_ORDERING.read_text(encoding="utf-8").replace('halt = ["halt"]\n', "")
    path = tmp_path / "mine.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match=r"phases\.halt"):
        OrderedTeam(path)


def test_changing_an_ordering_needs_no_code(tmp_path: Path) -> None:
    # Put wander on top of running play: every field player then wanders, whatever the ball does.
    text = PAPER_ORDERING.read_text(encoding="utf-8").replace('    "wander",\n', "", 1)
    text = text.replace('    "shoot",\n]', '    "shoot",\n    "wander",\n]', 1)
    path = tmp_path / "wander_on_top.toml"
    path.write_text(text, encoding="utf-8")
    scene = world((1.0, 0.0), [(0, -4.3, 0.0, 0.0), (1, 0.7, 0.0, 0.0), (2, -2.0, 1.0, 0.0)])
    decisions = OrderedTeam(path).decide(scene, game()).decisions
    assert [d.active for d in decisions if d.robot_id != 0] == ["wander", "wander"]
    assert [d.active for d in OrderedTeam().decide(scene, game()).decisions if d.robot_id == 1] == [
        "acquire_for_shooting"
    ]


def test_every_robot_computes_the_same_best_placed_robot_and_only_that_one_acquires() -> None:
    rng = random.Random(7)
    for _ in range(200):
        ours = [(i, rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), rng.uniform(-3.0, 3.0)) for i in range(5)]
        theirs = [(i, rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), 0.0) for i in range(5)]
        scene = world((rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8)), ours, theirs)
        # Each robot builds its own context from the same world, with its team-mates listed in another order.
        views = [Context(WorldState(0.0, GEOMETRY, tuple(rng.sample(scene.ours, 5)), scene.theirs, scene.ball), game())
                 for _ in range(5)]  # fmt: skip
        chosen = {view.best_placed for view in views}
        assert len(chosen) == 1 and None not in chosen
        decisions = OrderedTeam().decide(scene, game()).decisions
        acquiring = [d.robot_id for d in decisions if d.active and d.active.startswith("acquire")]
        assert len(acquiring) <= 1 and set(acquiring) <= chosen


def test_algorithm_1_picks_the_highest_admissible_ea_of_the_ordering() -> None:
    team = OrderedTeam()
    rng = random.Random(3)
    for _ in range(100):
        ours = [(i, rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), rng.uniform(-3.0, 3.0)) for i in range(3)]
        theirs = [(i, rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), 0.0) for i in range(3)]
        scene = world((rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8)), ours, theirs)
        for decision in team.decide(scene, game()).decisions:
            policy = team.policies[decision.ordering]
            assert decision.admissible and decision.active == max(decision.admissible, key=policy.index)


def test_a_robot_holding_the_ball_with_an_open_goal_shoots_and_arms_its_kicker_when_aimed() -> None:
    # Robot 1 at 2.5 m from their goal, facing it, the ball at its dribbler; nobody in the way.
    scene = world((2.6, 0.0), [(0, -4.3, 0.0, 0.0), (1, 2.5, 0.0, 0.0)])
    decision = OrderedTeam().decide(scene, game())
    mine = {d.robot_id: d for d in decision.decisions}[1]
    command = {c.robot_id: c for c in decision.commands}[1]
    assert mine.active == "shoot" and "maneuver" in mine.admissible and not mine.postcondition
    assert command.kick is KickKind.FLAT and command.kick_speed > 5.0
    assert {d.robot_id: d for d in decision.decisions}[0].active == "goalkeeper"


def test_a_blocked_goal_leaves_the_ball_carrier_to_maneuver_or_pass() -> None:
    wall = [(i, 2.8, y, math.pi) for i, y in enumerate((-0.3, -0.1, 0.1, 0.3))]
    assert (
        open_goal((2.6, 0.0), Context(world((2.6, 0.0), [], wall), game()).their_points, GEOMETRY)[1] < 0.12
    )
    scene = world((2.6, 0.0), [(0, -4.3, 0.0, 0.0), (1, 2.5, 0.0, 0.0)], wall)
    mine = {d.robot_id: d for d in OrderedTeam().decide(scene, game()).decisions}[1]
    assert mine.active == "maneuver" and "shoot" not in mine.admissible


def test_each_game_phase_has_its_ordering_and_a_set_piece_taker_is_nominated() -> None:
    assert phase_key(game(GamePhase.FREE_KICK, Side.US)) == "free_kick_ours"
    assert phase_key(game(GamePhase.FREE_KICK, None)) == "free_kick_theirs"
    assert phase_key(game(GamePhase.STOP)) == "stop"
    scene = world((1.0, 0.0), [(0, -4.3, 0.0, 0.0), (1, 0.5, 0.0, 0.0), (2, -2.0, 1.0, 0.0)])
    ours = OrderedTeam().decide(scene, game(GamePhase.FREE_KICK, Side.US))
    assert ours.nominated == frozenset({1})
    assert {d.robot_id: d.active for d in ours.decisions} == {0: "goalkeeper", 1: "free_kick", 2: "wander"}
    stop = OrderedTeam().decide(scene, game(GamePhase.STOP))
    assert stop.nominated == frozenset() and {d.active for d in stop.decisions} == {
        "goalkeeper",
        "keep_distance",
    }
    assert all(c.speed <= 1.5 for c in stop.commands)
    halt = OrderedTeam().decide(scene, game(GamePhase.HALT))
    assert all(c.stop for c in halt.commands) and {d.active for d in halt.decisions} == {"halt"}


def test_the_placer_lets_go_of_the_ball_once_it_rests_on_the_target_and_backs_off() -> None:
    # Robot 1 facing -x, the ball at its dribbler on the target: held, it used to keep dribbling there for good
    # (placed's ψ wants nobody holding the ball).
    target = (-0.5, -0.5)
    placing = replace(game(GamePhase.BALL_PLACEMENT, Side.US), ball_placement_target=target)
    ours = [(0, -4.3, 0.0, 0.0), (1, -0.4, -0.5, math.pi)]
    assert Context(world((-0.49, -0.5), ours), placing).our_holder == 1
    resting = {c.robot_id: c for c in OrderedTeam().decide(world((-0.49, -0.5), ours), placing).commands}[1]
    assert resting.dribbler == 0.0 and resting.vx < 0.0  # backs away from the ball, off the dribbler
    moving = replace(world((-0.49, -0.5), ours), ball=Ball(-0.49, -0.5, vx=-0.4))
    rolling = {c.robot_id: c for c in OrderedTeam().decide(moving, placing).commands}[1]
    assert rolling.dribbler == 1.0  # still rolling: it keeps the ball


def test_seconds_active_count_from_when_the_ea_took_over() -> None:
    team = OrderedTeam()
    ours = [(0, -4.3, 0.0, 0.0), (1, 0.5, 0.0, 0.0)]
    for t in (0.0, 0.5, 1.0):
        scene = WorldState(t, GEOMETRY, world((1.0, 0.0), ours).ours, (), Ball(1.0, 0.0))
        decision = {d.robot_id: d for d in team.decide(scene, game()).decisions}[1]
    assert decision.active == "acquire_for_shooting" and decision.active_for == pytest.approx(1.0)
    scene = WorldState(1.5, GEOMETRY, world((1.0, 0.0), ours).ours, (), Ball(1.0, 0.0))
    decision = {d.robot_id: d for d in team.decide(scene, game(GamePhase.STOP)).decisions}[1]
    assert decision.active == "keep_distance" and decision.active_for == 0.0


def test_the_pipelines_tick_carries_each_robots_decision() -> None:
    config = PipelineConfig(GameStateConfig(our_color=TeamColor.YELLOW), geometry=GEOMETRY)
    stack = TeamPipeline(config, OrderedTeam())
    now = 0.0
    for k in range(20):
        now = k / 60.0
        stack.vision(camera(k), now)
        if k % 6 == 0:
            stack.referee(referee(RefereeCommand.FORCE_START, 1, now), now)
    tick = stack.tick(now)
    assert [d.robot_id for d in tick.decisions] == [0, 1]
    assert tick.decisions[0].active == "goalkeeper" and tick.decisions[1].ordering == "running"
    assert all(d.active in d.admissible and not d.mission for d in tick.decisions)


def test_the_same_inputs_give_the_same_decisions_and_commands() -> None:
    # No wall clock, no unseeded randomness: two teams fed the same ticks decide alike, bit for bit.
    first, second = OrderedTeam(), OrderedTeam()
    rng = random.Random(11)
    phases = [
        game(),
        game(GamePhase.STOP),
        game(GamePhase.FREE_KICK, Side.US),
        game(GamePhase.KICKOFF, Side.US),
    ]
    for tick in range(60):
        ours = [(i, rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), rng.uniform(-3.0, 3.0)) for i in range(4)]
        theirs = [(i, rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), 0.0) for i in range(4)]
        scene = world((rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8)), ours, theirs)
        scene = WorldState(tick * 0.01, GEOMETRY, scene.ours, scene.theirs, scene.ball)
        state = phases[tick // 15]
        assert first.decide(scene, state) == second.decide(scene, state)
