"""The robot firmware model (sim.firmware): limits, stop/estop, watchdog, telemetry, kicks."""

from __future__ import annotations

import math

import pytest

from firmware_proto import Kick, RobotCommand, RobotFault
from robostack.errors import ConfigError
from robostack.model.command import KickKind
from robostack.model.world import FieldGeometry, TeamColor
from sim import KickerConfig, WorldConfig
from sim.firmware import FirmwareConfig, RobotFirmware, motor_command
from sim.world import SimWorld

BLUE = TeamColor.BLUE
TICK = 0.01


def make(config: FirmwareConfig | None = None, theta: float = 0.0) -> tuple[SimWorld, RobotFirmware]:
    config = config or FirmwareConfig()
    world = SimWorld(FieldGeometry.division_b())
    world.add_robot(BLUE, 4, 0.0, 0.0, theta)
    return world, RobotFirmware(BLUE, 4, world, config)


def speed(world: SimWorld) -> float:
    robot = world.truth().robot(BLUE, 4)
    assert robot is not None
    return robot.speed


def drive(
    world: SimWorld, firmware: RobotFirmware, command: RobotCommand, start: float, seconds: float
) -> float:
    """Command every tick for ``seconds``; the sim time at the end."""
    t = start
    for _ in range(round(seconds / TICK)):
        firmware.on_command(command, t)
        firmware.tick(t)
        world.step(TICK)
        t = round(t + TICK, 9)
    return t


def test_a_command_drives_the_robot_in_its_own_frame() -> None:
    world, firmware = make(theta=math.pi / 2)  # facing +y: forward is +y on the field
    drive(world, firmware, RobotCommand(4, vx=1.0), 0.0, 1.0)
    robot = world.truth().robot(BLUE, 4)
    assert robot is not None
    assert robot.vy == pytest.approx(1.0, abs=0.02) and abs(robot.vx) < 0.02
    assert firmware.commands == 100 and not firmware.clamps


def test_limits_clamp_to_the_hardware_keep_the_direction_and_are_counted() -> None:
    config = FirmwareConfig(max_speed=2.0, max_omega=5.0, max_kick_speed=4.0)
    motor, clamps = motor_command(
        RobotCommand(1, vx=3.0, vy=4.0, omega=-7.0, kick=Kick.FLAT, kick_speed=6.0), config
    )
    assert (motor.vx, motor.vy) == pytest.approx((1.2, 1.6))  # 5 m/s scaled to 2, same direction
    assert motor.omega == -5.0 and motor.kick_speed == 4.0 and motor.kick is KickKind.FLAT
    assert clamps == ("speed", "omega", "kick_speed")
    motor, clamps = motor_command(RobotCommand(1, vx=1.0, omega=2.0, kick_speed=6.0), config)
    assert clamps == () and motor.kick_speed == 0.0  # no kick: its speed is ignored, not clamped
    world, firmware = make(config)
    drive(world, firmware, RobotCommand(4, vx=3.0), 0.0, 0.05)
    assert firmware.clamps == {"speed": 5}


def test_a_chip_passes_its_launch_speed_and_the_angle_must_match_the_world() -> None:
    motor, _ = motor_command(RobotCommand(1, kick=Kick.CHIP, kick_speed=4.0), FirmwareConfig())
    assert motor.kick is KickKind.CHIP and motor.kick_speed == 4.0
    assert FirmwareConfig().chip_distance(4.0) == pytest.approx(16.0 / 9.81)
    world = SimWorld(FieldGeometry.division_b(), config=WorldConfig(kicker=KickerConfig(chip_angle=0.5)))
    world.add_robot(BLUE, 1, 0.0, 0.0)
    with pytest.raises(ConfigError, match="chip_angle"):
        RobotFirmware(BLUE, 1, world, FirmwareConfig())
    RobotFirmware(BLUE, 1, world, FirmwareConfig(chip_angle=0.5))


@pytest.mark.parametrize("flag", ["stop", "estop"])
def test_stop_and_estop_brake_at_once_whatever_the_velocity_fields_say(flag: str) -> None:
    world, firmware = make()
    t = drive(world, firmware, RobotCommand(4, vx=2.0), 0.0, 1.0)
    assert speed(world) == pytest.approx(2.0, abs=0.02)
    halt = RobotCommand(4, vx=2.0, kick=Kick.FLAT, kick_speed=5.0, **{flag: True})
    t = drive(world, firmware, halt, t, 0.6)  # 2 m/s at 4 m/s² brakes in 0.5 s
    assert speed(world) < 0.05
    assert firmware.estopped is (flag == "estop")
    assert firmware.kicker_charged(t) is (flag == "stop")  # estop: the kicker is made safe
    drive(world, firmware, RobotCommand(4, vx=1.0), t, 0.5)
    assert speed(world) > 0.9 and not firmware.estopped  # the next plain command drives again


def test_the_watchdog_halts_once_after_100_ms_and_sets_the_fault_until_a_frame_comes() -> None:
    world, firmware = make()
    t = drive(world, firmware, RobotCommand(4, vx=2.0), 0.0, 1.0)
    last = t - TICK
    while t < last + 0.099:
        firmware.tick(t)
        assert not firmware.timed_out
        world.step(TICK)
        t = round(t + TICK, 9)
    assert speed(world) > 1.9  # still driving its last command at 90 ms
    for _ in range(60):
        firmware.tick(t)
        world.step(TICK)
        t = round(t + TICK, 9)
    assert firmware.timed_out and firmware.watchdog_stops == 1
    assert speed(world) < 0.05
    assert firmware.telemetry(7).faults & RobotFault.RADIO_TIMEOUT
    firmware.heard(t)  # a keep-alive
    assert firmware.telemetry(7).faults == RobotFault.NONE


def test_a_robot_that_never_hears_a_frame_times_out_after_boot() -> None:
    _world, firmware = make()
    firmware.tick(5.0)
    firmware.tick(5.05)
    assert not firmware.timed_out
    firmware.tick(5.1)
    assert firmware.timed_out


def test_telemetry_reports_seq_battery_light_barrier_and_kicker() -> None:
    world, firmware = make()
    firmware.tick(0.0)
    report = firmware.telemetry(1234)
    assert report.robot_id == 4 and report.seq_echo == 1234
    assert report.battery == pytest.approx(16.8) and not report.kicker_charged
    assert not report.ball_in_dribbler
    firmware.tick(0.2)
    assert firmware.telemetry(0).kicker_charged  # charge_time_s after boot
    front = world.config.robot.front_distance + world.geometry.ball_radius
    world.set_ball(front, 0.0)
    assert firmware.telemetry(0).ball_in_dribbler
    full = firmware.battery
    drive(world, firmware, RobotCommand(4, vx=1.0), 0.3, 2.0)
    # idle 0.5 mV/s and 2 mV per metre of commanded travel: about 2 m and 2 s
    assert full - firmware.battery == pytest.approx(2.0 * 0.0005 + 2.0 * 0.002, rel=0.05)
    low = FirmwareConfig(
        battery_full_v=14.5, battery_low_v=14.4, battery_empty_v=14.0, idle_drain_v_per_s=1.0
    )
    world, firmware = make(low)
    firmware.tick(0.0)
    firmware.tick(0.5)
    assert firmware.battery == pytest.approx(14.0)  # never below empty
    assert firmware.faults & RobotFault.BATTERY_LOW


def test_a_kick_discharges_the_kicker_for_its_charge_time() -> None:
    world, firmware = make()
    firmware.tick(0.0)
    world.step(0.3)
    front = world.config.robot.front_distance + world.geometry.ball_radius
    world.set_ball(front, 0.0)
    firmware.on_command(RobotCommand(4, kick=Kick.FLAT, kick_speed=3.0), 0.3)
    firmware.tick(0.3)
    assert not firmware.kicker_charged(0.3)
    assert firmware.kicker_charged(0.5)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("watchdog_s", 0.0),
        ("max_speed", math.nan),
        ("charge_time_s", -1.0),
        ("chip_angle", 2.0),
        ("battery_low_v", 20.0),
    ],
)
def test_a_bad_firmware_config_names_its_key(key: str, value: float) -> None:
    with pytest.raises(ConfigError, match=key):
        FirmwareConfig(**{key: value})


@pytest.mark.parametrize("low_battery", [False, True])
def test_the_telemetry_word_is_the_report_s_word_in_every_state(low_battery: bool) -> None:
    """What the base station sends (``telemetry_word``) is ``telemetry(...).word()``: booting, driving with the
    ball at the bar, timed out, estopped, with a low battery, dead."""
    config = FirmwareConfig(battery_low_v=16.79 if low_battery else 14.4, drive_drain_v_per_m=0.5)
    world, firmware = make(config)
    world.set_ball(0.09 + 0.0215, 0.0)
    states = [firmware.telemetry_word(7) == firmware.telemetry(7).word()]  # never ticked
    t = drive(world, firmware, RobotCommand(4, vx=0.3, dribbler=1.0), 0.0, 0.5)
    states.append(firmware.telemetry_word(8) == firmware.telemetry(8).word())
    for _ in range(20):  # no frames: the watchdog sets RADIO_TIMEOUT
        firmware.tick(t)
        t = round(t + TICK, 9)
    assert firmware.timed_out and firmware.faults & RobotFault.RADIO_TIMEOUT
    states.append(firmware.telemetry_word(0xFFFF) == firmware.telemetry(0xFFFF).word())
    firmware.on_command(RobotCommand(4, estop=True), t)
    states.append(firmware.telemetry_word(9) == firmware.telemetry(9).word())
    assert bool(firmware.faults & RobotFault.BATTERY_LOW) is low_battery
    firmware.kill(t)
    firmware.tick(t)
    states.append(firmware.telemetry_word(9) == firmware.telemetry(9).word())
    assert all(states)
