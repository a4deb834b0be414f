"""The simulated base station's share of a control tick (issue 5): 11 robots over ``pair://``.

Subject: one in-process control tick with the radio in it: the 11-robot commands frame written to the
``pair://`` cable, ``Transceiver.tick`` (read, split, decode with CRC, dispatch to 11 firmware models with
limits, watchdogs, telemetry at 50 Hz) and ``SimWorld.step(0.01)``. Reference: the same commands handed to
``SimWorld.command`` directly and the same 10 ms step, with no radio at all. The ratio is what going through
the real bytes costs the in-process runner.
"""

from __future__ import annotations

from firmware_proto import RadioFrame, RobotCommand, frames
from robostack.model.world import FieldGeometry, TeamColor
from robostack.radio.pair import open_end
from sim.firmware import FirmwareConfig, motor_command
from sim.transceiver import Transceiver
from sim.world import SimWorld
from tools.benchmarks.harness import Comparison

ROBOTS = 11
TICK = 0.01


def _world() -> SimWorld:
    world = SimWorld(FieldGeometry.division_b())
    for i in range(ROBOTS):
        world.add_robot(TeamColor.BLUE, i, -4.0 + 0.7 * i, -2.0, 0.0)
    return world


def comparisons() -> list[Comparison]:
    commands = tuple(RobotCommand(i, vx=0.3 * ((i % 3) - 1), vy=0.2, omega=0.5) for i in range(ROBOTS))
    seq = [0]
    radio_world, plain_world = _world(), _world()
    transceiver = Transceiver(radio_world, TeamColor.BLUE, endpoint="memory")
    stack_end = open_end(
        transceiver.stack_url
    )  # stays open for the benchmark run (a process-lifetime fixture)

    def with_radio() -> None:
        seq[0] = (seq[0] + 1) & 0xFFFF
        stack_end.write(frames.encode(RadioFrame(seq[0], commands)))
        transceiver.tick(radio_world.time)
        radio_world.step(TICK)
        stack_end.read(stack_end.in_waiting)  # the telemetry the stack would read

    motor = [motor_command(c, FirmwareConfig())[0] for c in commands]

    def physics_only() -> None:
        for command in motor:
            plain_world.command(TeamColor.BLUE, command)
        plain_world.step(TICK)

    return [
        Comparison(
            f"sim control tick, {ROBOTS} robots",
            "frame over pair:// + Transceiver.tick + world.step",
            with_radio,
            "world.command + world.step (no radio)",
            physics_only,
            unit="tick",
        )
    ]
