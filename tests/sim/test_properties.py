"""Properties of the simulated field under arbitrary input (hypothesis)."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.model.world import FieldGeometry, TeamColor
from sim import BallOut, Command, Goal, Kick, KickKind, MotorConfig, OutLine, SimWorld, WorldConfig
from sim.field import LineJudge

GEOMETRY = FieldGeometry.division_b()
LIMITS = MotorConfig()
absurd = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False)
command = st.builds(Command, st.just(0), vx=absurd, vy=absurd, omega=absurd)


@settings(max_examples=25)
@given(
    commands=st.lists(command, min_size=1, max_size=12),
    x=st.floats(-4.6, 4.6),
    y=st.floats(-3.1, 3.1),
    theta=st.floats(-math.pi, math.pi),
)
def test_random_commands_never_push_a_robot_through_a_wall(commands, x, y, theta):
    world = SimWorld(GEOMETRY)
    world.add_robot(TeamColor.BLUE, 0, x, y, theta)
    world.set_ball(x + 0.3, y)
    wall_x = GEOMETRY.half_length + GEOMETRY.boundary_width_goal_line
    wall_y = GEOMETRY.half_width + GEOMETRY.boundary_width
    for sent in commands:
        world.command(TeamColor.BLUE, sent)
        for _ in range(10):
            world.step(0.02)
            robot = world.truth().robot(TeamColor.BLUE, 0)
            assert robot is not None
            assert abs(robot.x) < wall_x and abs(robot.y) < wall_y


@settings(max_examples=25)
@given(commands=st.lists(command, min_size=1, max_size=6), theta=st.floats(-math.pi, math.pi))
def test_random_commands_never_drive_a_robot_past_its_speed_or_turn_limit(commands, theta):
    # In free space: 1.2 s at most at 3.5 m/s cannot reach a wall from the centre of a Division A field. A
    # collision (a goal post, another robot) may spin or throw a robot faster than its motors can; that is physics.
    world = SimWorld(FieldGeometry.division_a())
    world.add_robot(TeamColor.BLUE, 0, 0.0, 0.0, theta)
    world.set_ball(5.8, 4.3)
    for sent in commands:
        world.command(TeamColor.BLUE, sent)
        for _ in range(10):
            world.step(0.02)
            robot = world.truth().robot(TeamColor.BLUE, 0)
            assert robot is not None
            assert robot.speed <= LIMITS.max_speed + 1e-6
            assert abs(robot.omega) <= LIMITS.max_angular_speed + 1e-6


@settings(max_examples=20)
@given(v0=st.floats(0.05, 2.5), heading=st.floats(-0.3, 0.3))
def test_a_rolling_ball_stops_where_the_two_phase_model_says(v0, heading):
    geometry = FieldGeometry.division_a()
    models = geometry.ball_models
    v_switch = models.k_switch * v0
    distance = (v_switch**2 - v0**2) / (2 * models.acc_slide) - v_switch**2 / (2 * models.acc_roll)
    world = SimWorld(geometry)
    world.set_ball(-5.5, 0.0, vx=v0 * math.cos(heading), vy=v0 * math.sin(heading))
    world.step_to(2.0 + v0 / -models.acc_slide - v_switch / models.acc_roll)
    ball = world.truth().ball
    assert ball is not None and ball.speed == 0.0
    assert math.hypot(ball.x + 5.5, ball.y) == pytest.approx(distance, abs=0.005)


@given(
    y=st.floats(-4.0, 4.0),
    z=st.floats(0.0, 0.4),
    sign=st.sampled_from([1.0, -1.0]),
    overshoot=st.floats(0.05, 0.5),
)
def test_the_line_judge_reports_one_goal_or_one_out_per_exit_over_a_goal_line(y, z, sign, overshoot):
    judge = LineJudge(GEOMETRY)
    last = (TeamColor.YELLOW, 3)
    path = [
        (sign * (GEOMETRY.half_length - 0.5 + i * 0.01), y * i / 100)
        for i in range(int((0.5 + overshoot) * 100))
    ]
    events = [e for x, py in path if (e := judge.judge(0.0, x, py, z, last)) is not None]
    margin = GEOMETRY.line_thickness / 2 + GEOMETRY.ball_radius
    over = [
        (x, py)
        for x, py in path
        if abs(x) > GEOMETRY.half_length + margin or abs(py) > GEOMETRY.half_width + margin
    ]
    assert len(events) == (1 if over else 0)
    if over:
        x, py = over[0]
        event = events[0]
        into_goal = abs(x) > GEOMETRY.half_length + margin and abs(py) < GEOMETRY.goal_width / 2
        if into_goal and z < GEOMETRY.goal_height:
            assert isinstance(event, Goal) and (event.by, event.by_id) == last
            assert event.scored_on.value == ("+x" if sign > 0 else "-x")
        else:
            assert isinstance(event, BallOut) and (event.last_touch, event.last_touch_id) == last
            over_goal_line = abs(x) > GEOMETRY.half_length + margin
            assert event.where is (OutLine.GOAL_LINE if over_goal_line else OutLine.TOUCH_LINE)


@settings(max_examples=30)
@given(
    speed=st.floats(0.5, 8.0),
    heading=st.floats(-math.pi, math.pi),
    vz=st.floats(0.0, 4.0),
    physics_hz=st.sampled_from([100, 200, 500, 1000]),
)
def test_a_ball_at_any_kick_speed_stays_inside_the_boundary_walls(speed, heading, vz, physics_hz):
    # Collisions are discrete: a fast ball can sink into a wall for up to one physics step of travel before
    # it is pushed back (≈ 2 mm at the default 500 Hz, up to 8 cm at 100 Hz and 8 m/s). What must never
    # happen is more than that: tunnelling, or a ball that stays in the wall.
    world = SimWorld(GEOMETRY, physics_hz=physics_hz)
    world.set_ball(0.0, 0.0, vx=speed * math.cos(heading), vy=speed * math.sin(heading), vz=vz)
    wall_x = GEOMETRY.half_length + GEOMETRY.boundary_width_goal_line
    wall_y = GEOMETRY.half_width + GEOMETRY.boundary_width
    one_step = speed / physics_hz
    for _ in range(60):
        world.step(0.05)
        ball = world.truth().ball
        assert ball is not None
        sunk = max(abs(ball.x) - wall_x, abs(ball.y) - wall_y) + GEOMETRY.ball_radius
        assert sunk <= one_step
        if physics_hz >= 500:
            assert abs(ball.x) < wall_x and abs(ball.y) < wall_y
    final = world.truth().ball
    assert final is not None and abs(final.x) < wall_x and abs(final.y) < wall_y


full_command = st.builds(
    Command,
    vx=absurd,
    vy=absurd,
    omega=absurd,
    kick=st.sampled_from(list(KickKind)),
    kick_speed=st.floats(-5.0, 20.0),
    dribbler=st.floats(0.0, 2.0),
)


@settings(max_examples=15)
@given(
    script=st.lists(st.lists(full_command, min_size=4, max_size=4), min_size=1, max_size=10),
    seed=st.integers(0, 9),
)
def test_a_melee_of_robots_kicking_chipping_and_dribbling_keeps_everything_finite_and_inside(script, seed):
    world = SimWorld(GEOMETRY, seed=seed, config=WorldConfig(motor=MotorConfig(slip_noise=0.1)))
    keys = [(TeamColor.BLUE, 0), (TeamColor.BLUE, 1), (TeamColor.YELLOW, 0), (TeamColor.YELLOW, 1)]
    for n, (color, i) in enumerate(keys):
        world.add_robot(
            color,
            i,
            0.4 * math.cos(n * math.pi / 2),
            0.4 * math.sin(n * math.pi / 2),
            n * math.pi / 2 + math.pi,
        )
    wall_x = GEOMETRY.half_length + GEOMETRY.boundary_width_goal_line
    wall_y = GEOMETRY.half_width + GEOMETRY.boundary_width
    for slot in script:
        for (color, i), sent in zip(keys, slot, strict=True):
            world.command(color, replace(sent, robot_id=i))
        for _ in range(5):
            world.step(0.04)
            truth = world.truth()
            assert truth.ball is not None
            bodies = [(r.x, r.y, r.vx, r.vy, r.theta, r.omega) for r in truth.robots]
            ball = truth.ball
            assert all(math.isfinite(v) for body in bodies for v in body)
            assert all(math.isfinite(v) for v in (ball.x, ball.y, ball.z, ball.vx, ball.vy, ball.vz))
            assert all(abs(x) < wall_x and abs(y) < wall_y for x, y, *_ in bodies)
            assert abs(ball.x) < wall_x and abs(ball.y) < wall_y and ball.z >= 0.0
            assert sum(r.has_ball for r in truth.robots) <= 1
    kicks = [e for e in world.pop_events() if isinstance(e, Kick)]
    assert all(0.0 <= k.speed <= 6.5 for k in kicks)
