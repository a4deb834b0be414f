"""SimWorld's API: exact state in and out, errors, events, determinism, dribbler and chip physics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robostack.errors import ConfigError, RobostackError
from robostack.model.world import FieldGeometry, TeamColor
from sim import (
    Collision,
    Command,
    DuplicateRobotError,
    Kick,
    KickKind,
    MotorConfig,
    RobotConfig,
    SimWorld,
    StepError,
    Touch,
    Truth,
    UnknownRobotError,
    WorldConfig,
)
from sim.robot import f180_outline

BLUE, YELLOW = TeamColor.BLUE, TeamColor.YELLOW
FRONT = 0.075 + 0.0215


def world_b(**kwargs) -> SimWorld:
    return SimWorld(FieldGeometry.division_b(), **kwargs)


def test_set_state_reads_back_exactly_as_ground_truth():
    world = world_b()
    world.add_robot(YELLOW, 2, 1.0, 1.0)
    world.add_robot(BLUE, 7, 0.5, -0.25, 0.3)
    world.set_robot(BLUE, 7, 1.25, -0.5, 3.0, vx=0.5, vy=-0.25, omega=1.5)
    world.set_ball(-1.0, 2.0, z=0.1, vx=1.0, vy=-2.0, vz=0.5)
    truth = world.truth()
    assert truth.time == 0.0
    assert [(r.color, r.id) for r in truth.robots] == [(YELLOW, 2), (BLUE, 7)]  # ordered by colour, then id
    robot = truth.robot(BLUE, 7)
    assert robot is not None
    assert (robot.x, robot.y, robot.theta, robot.vx, robot.vy, robot.omega) == (
        1.25,
        -0.5,
        3.0,
        0.5,
        -0.25,
        1.5,
    )
    assert truth.ball is not None
    assert (truth.ball.x, truth.ball.y, truth.ball.z, truth.ball.vx, truth.ball.vy, truth.ball.vz) == (
        -1.0,
        2.0,
        0.1,
        1.0,
        -2.0,
        0.5,
    )


def test_the_clock_counts_whole_physics_steps():
    world = world_b(physics_hz=1000)
    world.step(0.25)
    world.step_to(0.5)
    assert world.time == 0.5 and world.steps == 500
    for bad in (0.0015, -0.01, math.nan, math.inf):
        with pytest.raises(StepError):
            world.step(bad)
    with pytest.raises(StepError):
        world.step_to(0.25)
    assert world.steps == 500


@pytest.mark.parametrize("call", ["command", "halt", "set_robot", "remove_robot"])
def test_an_unknown_robot_is_a_key_error_of_the_robostack_root(call):
    world = world_b()
    world.add_robot(BLUE, 1, 0.0, 0.0)
    arguments = {
        "command": (YELLOW, Command(1)),
        "halt": (BLUE, 2),
        "set_robot": (BLUE, 9, 0.0, 0.0, 0.0),
        "remove_robot": (YELLOW, 1),
    }[call]
    with pytest.raises(UnknownRobotError) as raised:
        getattr(world, call)(*arguments)
    assert isinstance(raised.value, KeyError) and isinstance(raised.value, RobostackError)


def test_robots_are_unique_and_have_ssl_ids():
    world = world_b()
    world.add_robot(BLUE, 15, 0.0, 0.0)
    with pytest.raises(DuplicateRobotError):
        world.add_robot(BLUE, 15, 1.0, 0.0)
    with pytest.raises(UnknownRobotError):
        world.add_robot(BLUE, 16, 1.0, 0.0)
    world.remove_robot(BLUE, 15)
    world.add_robot(BLUE, 15, 1.0, 0.0)
    assert world.robot_keys == ((BLUE, 15),)


def test_wrong_configuration_names_the_key():
    with pytest.raises(ConfigError, match="MotorConfig: max_speed: expected a finite number > 0, got -1"):
        MotorConfig(max_speed=-1.0)
    with pytest.raises(ConfigError, match="latency_steps"):
        MotorConfig(latency_steps=-2)
    with pytest.raises(ConfigError, match="front_distance"):
        RobotConfig(front_distance=0.1)
    with pytest.raises(StepError):
        SimWorld(FieldGeometry.division_b(), physics_hz=250, config=WorldConfig(control_hz=100))


def test_a_non_finite_command_is_counted_and_dropped_and_the_robot_keeps_its_command():
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, 0.0)
    world.command(BLUE, Command(0, vx=1.0))
    world.command(BLUE, Command(0, vx=math.nan))
    world.command(BLUE, Command(0, omega=math.inf))
    world.step(1.0)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and robot.vx == pytest.approx(1.0)
    assert world.dropped["non_finite_command"] == 2


def test_the_f180_outline_is_a_0_18_m_circle_cut_flat_at_the_dribbler():
    config = RobotConfig()
    outline = np.array(f180_outline(config))
    assert np.allclose(np.hypot(outline[:, 0], outline[:, 1]), config.radius)
    assert outline[:, 0].max() == pytest.approx(config.front_distance)
    chord = outline[outline[:, 0] > config.front_distance - 1e-9]
    assert sorted(np.round(chord[:, 1], 9)) == pytest.approx(
        [-config.dribbler_half_width, config.dribbler_half_width]
    )
    edges = np.roll(outline, -1, axis=0) - outline
    turns = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    assert (turns > 0).all()  # convex, counter-clockwise


def _random_match(seed: int, slip_noise: float) -> list[Truth]:
    config = WorldConfig(motor=MotorConfig(slip_noise=slip_noise))
    world = SimWorld(FieldGeometry.division_b(), seed=seed, config=config)
    rng = np.random.default_rng(99)  # the command sequence is the same for every world
    keys = [(color, i) for color in (BLUE, YELLOW) for i in range(3)]
    for n, (color, i) in enumerate(keys):
        world.add_robot(color, i, -1.5 + n * 0.6, 0.8 * (-1) ** n, 0.0)
    world.set_ball(0.0, 0.0, vx=2.0, vy=1.0)
    truths = []
    for tick in range(150):
        for color, i in keys:
            vx, vy, omega, dribbler = rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-6, 6), rng.random()
            kick = KickKind.CHIP if tick % 7 == 0 else KickKind.FLAT
            world.command(color, Command(i, vx, vy, omega, kick, 4.0, dribbler))
        world.step(0.02)
        truths.append(world.truth())
    return truths


def test_the_world_is_deterministic_for_a_seed():
    assert _random_match(seed=5, slip_noise=0.1) == _random_match(seed=5, slip_noise=0.1)
    assert _random_match(seed=5, slip_noise=0.1) != _random_match(seed=6, slip_noise=0.1)
    assert _random_match(seed=5, slip_noise=0.0) == _random_match(seed=6, slip_noise=0.0)  # no noise: no RNG


def _captured_ball(world: SimWorld) -> None:
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.command(BLUE, Command(0, dribbler=1.0))
    world.set_ball(0.5, 0.0, vx=-1.2)  # rolls slowly into the bar
    world.step(1.0)


def test_the_dribbler_captures_a_slow_ball_and_carries_it():
    world = world_b()
    _captured_ball(world)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and robot.has_ball
    world.command(BLUE, Command(0, vx=1.0, vy=0.3, dribbler=1.0))
    world.step(1.5)
    truth = world.truth()
    robot, ball = truth.robot(BLUE, 0), truth.ball
    assert robot is not None and ball is not None and robot.has_ball
    assert math.hypot(ball.x - robot.x, ball.y - robot.y) == pytest.approx(FRONT + 0.001)
    assert world.last_touch == (BLUE, 0)


def test_the_dribbler_loses_the_ball_when_the_robot_turns_harder_than_its_grip():
    world = world_b()
    _captured_ball(world)
    world.command(BLUE, Command(0, omega=10.0, dribbler=1.0))  # ω²·r ≈ 9.7 m/s² > 6 m/s²
    world.step(1.0)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and not robot.has_ball


def test_the_dribbler_keeps_the_ball_while_turning_gently():
    world = world_b()
    _captured_ball(world)
    world.command(BLUE, Command(0, omega=2.0, dribbler=1.0))
    world.step(1.0)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and robot.has_ball


def test_a_fast_ball_bounces_off_the_dribbler_instead_of_being_captured():
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.command(BLUE, Command(0, dribbler=1.0))
    world.set_ball(1.0, 0.0, vx=-4.0)
    world.step(0.5)
    truth = world.truth()
    robot, ball = truth.robot(BLUE, 0), truth.ball
    assert robot is not None and ball is not None
    assert not robot.has_ball and ball.vx > 0.0
    assert any(isinstance(e, Touch) and (e.color, e.robot_id) == (BLUE, 0) for e in world.pop_events())


def test_a_held_ball_is_kicked_and_released():
    world = world_b()
    _captured_ball(world)
    world.command(BLUE, Command(0, kick=KickKind.FLAT, kick_speed=5.0, dribbler=1.0))
    world.step(0.1)
    kicks = [e for e in world.pop_events() if isinstance(e, Kick)]
    truth = world.truth()
    assert len(kicks) == 1 and kicks[0].speed == 5.0
    assert truth.ball is not None and truth.ball.vx > 4.5
    robot = truth.robot(BLUE, 0)
    assert robot is not None and not robot.has_ball


def test_a_chip_flies_the_ballistic_parabola_then_bounces_lower_and_settles():
    world = SimWorld(FieldGeometry.division_a())
    world.add_robot(BLUE, 0, -3.0, 0.0, 0.0)
    world.set_ball(-3.0 + FRONT, 0.0)
    world.command(BLUE, Command(0, kick=KickKind.CHIP, kick_speed=4.0))
    heights, landings, previous_z = [], [], 0.0
    for _ in range(2000):
        world.step(world.dt)
        ball = world.truth().ball
        assert ball is not None
        heights.append(ball.z)
        if previous_z > 0.0 and ball.z == 0.0:
            landings.append(ball.x)
        previous_z = ball.z
    vz = 4.0 * math.sin(math.radians(45))
    assert max(heights) == pytest.approx(vz**2 / (2 * 9.81), abs=0.005)
    assert landings[0] - (-3.0 + FRONT + 0.001) == pytest.approx(2 * vz * vz / 9.81, abs=0.02)
    assert len(landings) >= 2 and heights[-1] == 0.0
    hops = np.diff(landings)
    assert (hops > 0).all() and (np.diff(hops) < 0).all()  # each hop shorter than the last


def test_two_robots_driven_into_each_other_report_one_collision():
    world = world_b()
    world.add_robot(YELLOW, 1, -0.5, 0.0, 0.0)
    world.add_robot(BLUE, 1, 0.5, 0.0, math.pi)
    world.set_ball(0.0, 2.0)
    world.command(YELLOW, Command(1, vx=1.5))
    world.command(BLUE, Command(1, vx=1.5))
    world.step(1.0)
    collisions = [e for e in world.pop_events() if isinstance(e, Collision)]
    assert len(collisions) >= 1
    assert (collisions[0].a, collisions[0].b) == ((YELLOW, 1), (BLUE, 1))
    assert abs(collisions[0].x) < 0.05
    assert world.pop_events() == []


@pytest.mark.parametrize(
    ("theta", "command", "direction"),
    [
        (0.0, Command(0, vx=1.0), (1.0, 0.0)),
        (math.pi / 2, Command(0, vx=1.0), (0.0, 1.0)),
        (0.0, Command(0, vy=1.0), (0.0, 1.0)),
        (math.pi, Command(0, vy=1.0), (0.0, -1.0)),
    ],
)
def test_commands_are_in_the_robot_frame_forward_and_left(theta, command, direction):
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, -1.0, theta)
    world.command(BLUE, command)
    world.step(0.5)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None
    assert (robot.vx, robot.vy) == pytest.approx(direction, abs=1e-6)


def test_speeds_are_capped_and_slip_loses_its_fraction():
    world = SimWorld(FieldGeometry.division_a(), config=WorldConfig(motor=MotorConfig(slip=0.2)))
    world.add_robot(BLUE, 0, -5.0, 0.0, 0.0)
    world.add_robot(BLUE, 1, -5.0, 2.0, 0.0)
    world.command(BLUE, Command(0, vx=2.0))
    world.command(BLUE, Command(1, vx=30.0, omega=0.0))
    world.step(2.0)
    truth = world.truth()
    slow, capped = truth.robot(BLUE, 0), truth.robot(BLUE, 1)
    assert slow is not None and capped is not None
    assert slow.speed == pytest.approx(1.6)
    assert capped.speed == pytest.approx(3.5 * 0.8)


def test_turning_is_capped_at_the_angular_speed_limit():
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.command(BLUE, Command(0, omega=-100.0))
    world.step(0.5)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and robot.omega == pytest.approx(-MotorConfig().max_angular_speed)
    assert -math.pi < robot.theta <= math.pi


def test_the_kicker_recharges_before_it_fires_again():
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.set_ball(FRONT, 0.0)
    assert world.ball_at_bar(BLUE, 0)
    world.command(BLUE, Command(0, kick=KickKind.FLAT, kick_speed=1.0))
    world.step(0.05)
    assert not world.ball_at_bar(BLUE, 0)
    world.set_ball(FRONT, 0.0)
    world.command(BLUE, Command(0, kick=KickKind.FLAT, kick_speed=1.0))
    world.step(0.15)  # re-armed, but still recharging: the ball stays
    assert world.ball_at_bar(BLUE, 0)
    world.step(0.1)  # recharged 0.2 s after the first kick: it fires
    kicks = [e for e in world.pop_events() if isinstance(e, Kick)]
    assert len(kicks) == 2
    assert kicks[0].time == pytest.approx(
        0.012
    )  # 5 steps of latency, then the first step with the ball there
    assert kicks[1].time == pytest.approx(kicks[0].time + 0.2)


def test_a_ball_bounces_off_the_boundary_wall_with_the_wall_restitution():
    geometry = FieldGeometry.division_b()
    world = SimWorld(geometry)
    wall = geometry.half_width + geometry.boundary_width
    world.set_ball(0.0, wall - 0.1, vy=2.0)
    world.step(0.02)  # about to hit: sliding at acc_slide
    before = world.truth().ball
    world.step(0.06)
    after = world.truth().ball
    assert before is not None and after is not None
    assert after.vy < 0.0
    # the bounce restarts the sliding phase; allow for the few steps of sliding around it
    assert -after.vy == pytest.approx(0.6 * before.vy, abs=0.2)


def test_a_chip_commanded_by_distance_lands_there():
    from sim import KickerConfig, chip_speed_for_distance

    speed = chip_speed_for_distance(1.5, KickerConfig().chip_angle)
    world = SimWorld(FieldGeometry.division_a())
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.set_ball(FRONT, 0.0)
    world.command(BLUE, Command(0, kick=KickKind.CHIP, kick_speed=speed))
    previous_z = 0.0
    while True:
        world.step(world.dt)
        ball = world.truth().ball
        assert ball is not None and world.time < 2.0
        if previous_z > 0.0 and ball.z == 0.0:
            break
        previous_z = ball.z
    assert ball.x - (FRONT + 0.001) == pytest.approx(1.5, abs=0.01)


def test_a_robot_leaving_the_field_drops_the_ball_it_held():
    world = world_b()
    _captured_ball(world)
    world.remove_robot(BLUE, 0)
    world.step(0.1)
    assert world.truth().robots == ()
    assert world.truth().ball is not None


def test_a_robot_driving_forward_while_turning_follows_its_circle():
    world = SimWorld(FieldGeometry.division_a())
    world.add_robot(BLUE, 0, 0.0, 0.0, 0.0)
    world.set_robot(BLUE, 0, 0.0, 0.0, 0.0, vx=1.0, omega=2.0)
    world.command(BLUE, Command(0, vx=1.0, omega=2.0))  # radius v / ω = 0.5 m around (0, 0.5)
    world.step(0.1)  # the latency (10 ms) and the first control periods
    for _ in range(300):
        world.step(0.01)
        robot = world.truth().robot(BLUE, 0)
        assert robot is not None
        assert math.hypot(robot.x, robot.y - 0.5) == pytest.approx(0.5, abs=0.002)
        assert math.remainder(math.atan2(robot.vy, robot.vx) - robot.theta, math.tau) == pytest.approx(
            0.0, abs=0.01
        )


def test_a_non_finite_state_to_set_is_refused_before_it_reaches_pymunk():
    from sim import StateError

    world = world_b()
    world.add_robot(BLUE, 0, 1.0, 1.0)
    with pytest.raises(StateError):
        world.set_ball(math.nan, 0.0)
    with pytest.raises(StateError):
        world.set_robot(BLUE, 0, 0.0, 0.0, 0.0, vx=math.inf)
    with pytest.raises(StateError):
        world.add_robot(BLUE, 1, 0.0, math.nan)
    world.step(0.1)
    truth = world.truth()
    assert truth.ball is not None and (truth.ball.x, truth.ball.y) == (0.0, 0.0)
    assert world.robot_keys == ((BLUE, 0),)


def test_last_command_is_the_newest_sent_queued_or_active_and_stop_after_halt():
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, 0.0)
    assert world.last_command(BLUE, 0) == Command(0)
    world.command(BLUE, Command(0, vx=1.0))
    world.command(BLUE, Command(0, vx=2.0))
    assert world.last_command(BLUE, 0) == Command(0, vx=2.0)  # still queued behind the latency
    world.step(0.1)
    assert world.last_command(BLUE, 0) == Command(0, vx=2.0)  # now active
    world.halt(BLUE, 0)
    assert world.last_command(BLUE, 0) == Command(0)
    with pytest.raises(UnknownRobotError):
        world.last_command(YELLOW, 0)
