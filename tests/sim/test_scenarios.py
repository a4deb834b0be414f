"""Physics scenarios that read like the rules: setup, eventually, always, timeout (sim/scenario.py)."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from robostack.model.world import FieldGeometry, TeamColor, field_velocity_to_robot
from sim import (
    BallOut,
    Command,
    Goal,
    GoalSide,
    Kick,
    KickKind,
    MotorConfig,
    OutLine,
    RobotTruth,
    SimWorld,
    Touch,
    WorldConfig,
)
from sim.scenario import (
    Check,
    Observation,
    Scenario,
    ball_slower_than,
    count_of,
    robot_near,
    robot_slower_than,
    run,
)

BLUE, YELLOW = TeamColor.BLUE, TeamColor.YELLOW
LIMITS = MotorConfig()
FRONT = 0.075 + 0.0215  # centre of a ball touching the dribbler bar, ahead of the robot's centre


def division_b() -> SimWorld:
    return SimWorld(FieldGeometry.division_b())


def toward(robot: RobotTruth, x: float, y: float, cruise: float = 2.0, dribbler: float = 0.0) -> Command:
    """A plain point controller: cruise towards (x, y), braking on a √(2·a·d) profile with margin; robot frame."""
    dx, dy = x - robot.x, y - robot.y
    distance = math.hypot(dx, dy)
    speed = min(cruise, math.sqrt(2.0 * 0.6 * LIMITS.max_acceleration * distance), 4.0 * distance)
    wx, wy = (dx / distance * speed, dy / distance * speed) if distance > 1e-6 else (0.0, 0.0)
    forward, left = field_velocity_to_robot(wx, wy, robot.theta)
    return Command(robot.id, forward, left, dribbler=dribbler)


def go_to(color: TeamColor, robot_id: int, x: float, y: float) -> Callable[[SimWorld], None]:
    def controller(world: SimWorld) -> None:
        robot = world.truth().robot(color, robot_id)
        assert robot is not None
        world.command(color, toward(robot, x, y))

    return controller


def ball_at_front(world: SimWorld, color: TeamColor, robot_id: int, x: float, y: float, theta: float) -> None:
    world.add_robot(color, robot_id, x, y, theta)
    world.set_ball(x + FRONT * math.cos(theta), y + FRONT * math.sin(theta))


def kick_setup(
    color: TeamColor, robot_id: int, pose: tuple[float, float, float], kick: KickKind, speed: float
) -> Callable[[SimWorld], None]:
    """A robot at ``pose`` with the ball at its bar, told to kick it."""

    def setup(world: SimWorld) -> None:
        ball_at_front(world, color, robot_id, *pose)
        world.command(color, Command(robot_id, kick=kick, kick_speed=speed))

    return setup


def test_a_robot_told_to_drive_to_a_point_reaches_it_and_never_exceeds_its_speed_limit():
    speed_limit = Check(
        "no robot faster than its speed limit",
        lambda seen: all(r.speed <= LIMITS.max_speed + 1e-9 for r in seen.truth.robots),
    )
    scenario = Scenario(
        "drive to (1, 0.5)",
        setup=lambda world: world.add_robot(BLUE, 3, -1.0, -0.5, 0.7),
        controller=go_to(BLUE, 3, 1.0, 0.5),
        eventually=[robot_near(BLUE, 3, 1.0, 0.5, 0.05), robot_slower_than(BLUE, 3, 0.1)],
        always=[speed_limit],
        timeout=3.0,
        hold=0.5,
    )
    result = run(scenario, division_b())
    assert result.passed, result.explain()
    assert max(result.passed_at.values()) < 3.0


def test_a_flat_kick_at_4_m_s_leaves_the_dribbler_at_4_plus_minus_0_2_m_s():
    def leaves_at_asked_speed(seen: Observation) -> bool:
        ball, robot = seen.truth.ball, seen.truth.robot(BLUE, 0)
        assert ball is not None and robot is not None
        gone = 0.05 <= ball.x - (robot.x + FRONT) <= 0.3
        return gone and abs(ball.speed - 4.0) <= 0.2 and ball.z == 0.0

    scenario = Scenario(
        "flat kick 4 m/s",
        setup=kick_setup(BLUE, 0, (0.0, 0.0, 0.0), KickKind.FLAT, 4.0),
        eventually=[Check("the ball leaves the bar at 4 ± 0.2 m/s", leaves_at_asked_speed)],
        always=[count_of(Kick, 1)],
        timeout=1.0,
    )
    result = run(scenario, division_b())
    assert result.passed, result.explain()
    (kick,) = (event for event in result.events if isinstance(event, Kick))
    assert (kick.color, kick.robot_id, kick.speed, kick.chip) == (BLUE, 0, 4.0, False)


def test_a_kick_faster_than_the_rules_allow_is_capped_at_6_5_m_s():
    world = division_b()
    ball_at_front(world, BLUE, 0, -2.0, 0.0, 0.0)
    world.command(BLUE, Command(0, kick=KickKind.FLAT, kick_speed=12.0))
    world.step(0.05)
    (kick,) = (event for event in world.pop_events() if isinstance(event, Kick))
    ball = world.truth().ball
    assert ball is not None
    assert kick.speed == 6.5
    assert 6.3 <= ball.speed <= 6.5


def _chip_over_a_robot(kick: KickKind) -> Scenario[SimWorld]:
    def setup(world: SimWorld) -> None:
        ball_at_front(world, BLUE, 0, 0.0, 0.0, 0.0)
        world.add_robot(YELLOW, 1, 0.5, 0.0, math.pi)
        world.command(BLUE, Command(0, kick=kick, kick_speed=3.0))

    def never_touched(seen: Observation) -> bool:
        return not any(isinstance(e, Touch) and e.color is YELLOW for e in seen.events)

    def rolls_beyond(seen: Observation) -> bool:
        ball = seen.truth.ball
        return (
            ball is not None and ball.z == 0.0 and ball.x > 0.5 + 0.09 + 0.0215 and bool(seen.of_kind(Kick))
        )

    return Scenario(
        f"{kick.value} kick at 3 m/s over a robot 0.5 m ahead",
        setup=setup,
        eventually=[Check("the ball is down beyond the robot", rolls_beyond)],
        always=[Check("the robot in the way never touches the ball", never_touched)],
        timeout=1.5,
    )


def test_a_ball_chipped_at_3_m_s_over_a_robot_0_5_m_ahead_is_never_touched_by_it_and_lands_beyond_it():
    result = run(_chip_over_a_robot(KickKind.CHIP), division_b())
    assert result.passed, result.explain()
    kicks = [event for event in result.events if isinstance(event, Kick)]
    assert len(kicks) == 1 and kicks[0].chip and kicks[0].speed == 3.0


def test_the_same_ball_kicked_flat_hits_the_robot_in_the_way():
    result = run(_chip_over_a_robot(KickKind.FLAT), division_b())
    assert result.violation is not None
    assert result.violation.name == "the robot in the way never touches the ball"


def test_a_ball_rolled_into_the_positive_x_goal_counts_one_goal_for_the_kicking_colour_and_only_one():
    def goal_for_yellow(seen: Observation) -> bool:
        goals = seen.of_kind(Goal)
        return len(goals) == 1 and goals[0] == Goal(
            goals[0].time, GoalSide.POSITIVE_X, YELLOW, 4, goals[0].x, goals[0].y
        )

    scenario = Scenario(
        "roll into +x goal",
        setup=kick_setup(YELLOW, 4, (3.0, 0.1, 0.0), KickKind.FLAT, 3.0),
        eventually=[Check("one goal on +x for YELLOW 4", goal_for_yellow)],
        always=[count_of(Goal, 1), count_of(BallOut, 0)],
        timeout=3.0,
        hold=2.0,  # the ball rattles around in the goal; still one goal
    )
    result = run(scenario, division_b())
    assert result.passed, result.explain()


def test_a_ball_chipped_over_the_crossbar_is_out_over_the_goal_line_not_a_goal():
    world = division_b()
    world.set_ball(4.3, 0.0, z=0.3, vx=2.0)
    world.step(0.5)
    events = world.pop_events()
    assert [type(e) for e in events if isinstance(e, Goal | BallOut)] == [BallOut]
    (out,) = (e for e in events if isinstance(e, BallOut))
    assert out.where is OutLine.GOAL_LINE


def test_a_ball_rolled_over_the_touch_line_is_reported_out_once_with_the_last_toucher():
    scenario = Scenario(
        "roll over the touch line",
        setup=kick_setup(BLUE, 2, (1.0, 2.5, math.pi / 2), KickKind.FLAT, 2.0),
        eventually=[
            Check(
                "out over the touch line, last touched by BLUE 2",
                lambda seen: any(
                    e.where is OutLine.TOUCH_LINE
                    and (e.last_touch, e.last_touch_id) == (BLUE, 2)
                    and e.y > 3.0
                    for e in seen.of_kind(BallOut)
                ),
            )
        ],
        always=[count_of(BallOut, 1), count_of(Goal, 0)],
        timeout=2.0,
        hold=1.0,
    )
    result = run(scenario, division_b())
    assert result.passed, result.explain()


def test_a_rolling_ball_decelerates_like_the_two_phase_model_and_stops():
    geometry = FieldGeometry.division_a()
    models = geometry.ball_models
    v0 = 3.0
    v_switch = models.k_switch * v0
    t_switch = (v_switch - v0) / models.acc_slide
    x_switch = (v_switch**2 - v0**2) / (2 * models.acc_slide)
    t_stop = t_switch - v_switch / models.acc_roll
    x_stop = x_switch - v_switch**2 / (2 * models.acc_roll)

    def model_x(t: float) -> float:
        if t <= t_switch:
            return v0 * t + models.acc_slide * t * t / 2
        if t <= t_stop:
            tr = t - t_switch
            return x_switch + v_switch * tr + models.acc_roll * tr * tr / 2
        return x_stop

    start = -5.0

    def follows_model(seen: Observation) -> bool:
        ball = seen.truth.ball
        return ball is not None and abs(ball.x - start - model_x(seen.time)) < 0.01 and abs(ball.y) < 1e-9

    scenario: Scenario[SimWorld] = Scenario(
        "roll at 3 m/s",
        setup=lambda world: world.set_ball(start, 0.0, vx=v0),
        eventually=[ball_slower_than(1e-9)],
        always=[Check("the ball is within 1 cm of the two-phase model", follows_model)],
        timeout=t_stop + 0.5,
    )
    result = run(scenario, SimWorld(geometry))
    assert result.passed, result.explain()
    assert result.passed_at[ball_slower_than(1e-9).name] == pytest.approx(t_stop, abs=0.02)


def test_a_halted_robot_brakes_below_0_05_m_s_within_its_braking_time():
    speed = 2.0
    braking_time = speed / LIMITS.max_acceleration
    world = division_b()
    world.add_robot(BLUE, 1, -2.0, 0.0, 0.0)
    world.command(BLUE, Command(1, vx=speed))
    world.step(1.0)
    robot = world.truth().robot(BLUE, 1)
    assert robot is not None and robot.speed == pytest.approx(speed)
    world.command(BLUE, Command(1, vx=speed))  # still queued in the latency FIFO: halt drops it
    halted_at = world.time
    world.halt(BLUE, 1)
    scenario: Scenario[SimWorld] = Scenario(
        "halt at 2 m/s",
        setup=lambda world: None,
        eventually=[robot_slower_than(BLUE, 1, 0.05)],
        timeout=1.0,
        hold=0.5,
    )
    result = run(scenario, world)
    assert result.passed, result.explain()
    assert result.passed_at[robot_slower_than(BLUE, 1, 0.05).name] - halted_at <= braking_time + 0.02


def test_command_latency_delays_the_response_by_the_configured_steps():
    steps = 7
    world = SimWorld(FieldGeometry.division_b(), config=WorldConfig(motor=MotorConfig(latency_steps=steps)))
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.command(BLUE, Command(0, vx=1.0))
    speeds = []
    for _ in range(steps + 3):
        world.step(world.dt)
        robot = world.truth().robot(BLUE, 0)
        assert robot is not None
        speeds.append(robot.vx)
    assert speeds[:steps] == [0.0] * steps
    assert all(v > 0.0 for v in speeds[steps:])
    assert speeds[steps] == pytest.approx(
        LIMITS.max_acceleration * world.dt, rel=0.05
    )  # one step at the limit


def test_a_robot_with_its_dribbler_on_takes_a_resting_ball_and_carries_it_to_a_point():
    target = (1.0, 1.0)

    def setup(world: SimWorld) -> None:
        world.add_robot(BLUE, 5, -1.0, 0.0, 0.0)
        world.set_ball(0.0, 0.0)

    def controller(world: SimWorld) -> None:
        robot = world.truth().robot(BLUE, 5)
        assert robot is not None
        if robot.has_ball:  # carry: put the ball, not the robot, on the target
            x, y = target[0] - FRONT * math.cos(robot.theta), target[1] - FRONT * math.sin(robot.theta)
            world.command(BLUE, toward(robot, x, y, cruise=1.0, dribbler=1.0))
        else:  # approach until the bar meets the ball
            world.command(BLUE, toward(robot, -FRONT + 0.005, 0.0, cruise=1.0, dribbler=1.0))

    def carried_to_target(seen: Observation) -> bool:
        robot, ball = seen.truth.robot(BLUE, 5), seen.truth.ball
        return (
            robot is not None
            and ball is not None
            and robot.has_ball
            and math.dist((ball.x, ball.y), target) < 0.05
        )

    scenario = Scenario(
        "dribble to (1, 1)",
        setup=setup,
        controller=controller,
        eventually=[Check("BLUE 5 holds the ball within 5 cm of (1, 1)", carried_to_target)],
        timeout=6.0,
    )
    result = run(scenario, division_b())
    assert result.passed, result.explain()


@pytest.mark.parametrize("division", [FieldGeometry.division_a, FieldGeometry.division_b], ids=["A", "B"])
@pytest.mark.parametrize("side", [GoalSide.POSITIVE_X, GoalSide.NEGATIVE_X])
def test_both_goals_of_both_divisions_count_a_ball_rolled_in_and_stop_it(division, side):
    geometry = division()
    sign = 1.0 if side is GoalSide.POSITIVE_X else -1.0
    inside_goal = Check(
        "the ball stays in the goal box",
        lambda seen: (
            seen.truth.ball is not None
            and (
                abs(seen.truth.ball.x) <= geometry.half_length
                or (
                    abs(seen.truth.ball.x) < geometry.half_length + geometry.goal_depth
                    and abs(seen.truth.ball.y) < geometry.goal_width / 2
                )
            )
        ),
    )
    scenario: Scenario[SimWorld] = Scenario(
        f"roll into {side.value}",
        setup=lambda world: world.set_ball(sign * (geometry.half_length - 1.0), 0.2, vx=sign * 3.0),
        eventually=[
            Check(
                f"a goal in {side.value}", lambda seen: [g.scored_on for g in seen.of_kind(Goal)] == [side]
            ),
            ball_slower_than(0.01),
        ],
        always=[inside_goal, count_of(Goal, 1), count_of(BallOut, 0)],
        timeout=10.0,
    )
    result = run(scenario, SimWorld(geometry))
    assert result.passed, result.explain()
    (goal,) = result.events
    assert isinstance(goal, Goal) and goal.by is None  # placed, not touched
