"""Scenario: the watchdog stops a robot whose link dies, and the robot drives again when the link comes back.

The stack side is the real ``RadioLink`` over ``pair://`` on the sim clock; the base station applies an outage
window. A robot driving at 2 m/s must be braking within 100 ms + one control tick of the link dying, stand
still (< 0.05 m/s) within the braking time of its 4 m/s² acceleration limit after that, and drive again once
the link is back.
"""

from __future__ import annotations

import pytest

from firmware_proto import RobotCommand
from robostack.model.world import FieldGeometry, TeamColor
from robostack.radio import open_link
from sim.scenario import Check, Observation, Scenario, robot_slower_than, run
from sim.transceiver import LinkFaults, Transceiver
from sim.world import SimWorld

BLUE = TeamColor.BLUE
TICK = 0.01
SPEED = 2.0
ACCELERATION = 4.0  # MotorConfig.max_acceleration: it brakes as hard as it accelerates
DIES, COMES_BACK = 1.0, 2.0
WATCHDOG = 0.1
BRAKING_BY = DIES + WATCHDOG + TICK  # the watchdog's deadline: 100 ms + one control tick
STANDSTILL_BY = BRAKING_BY + SPEED / ACCELERATION + TICK


def speed_of(seen: Observation) -> float:
    robot = seen.truth.robot(BLUE, 0)
    return robot.speed if robot is not None else float("nan")


def braking_envelope(seen: Observation) -> bool:
    """From the deadline on and while the link is dead, no faster than full braking from 2 m/s allows."""
    if not BRAKING_BY + TICK <= seen.time < COMES_BACK:
        return True
    allowed = max(0.0, SPEED - 0.9 * ACCELERATION * (seen.time - BRAKING_BY))
    return speed_of(seen) <= allowed + 0.05


@pytest.mark.parametrize("seed", [0, 1])
def test_the_watchdog_stops_a_robot_whose_link_dies(seed: int) -> None:
    world = SimWorld(FieldGeometry.division_b(), seed=seed)
    faults = LinkFaults(outages=((DIES, COMES_BACK),))
    transceiver = Transceiver(world, BLUE, endpoint="memory", faults=faults, seed=seed)
    link = open_link(transceiver.stack_url, clock=lambda: world.time)

    def stack_and_base_station(world: SimWorld) -> None:  # one control tick of the in-process loop
        link.send([RobotCommand(0, vx=SPEED)])
        assert link.flush(1.0)
        transceiver.tick(world.time)

    def setup(world: SimWorld) -> None:
        world.add_robot(BLUE, 0, -3.5, 0.0, 0.0)

    def at_speed_when_it_dies(seen: Observation) -> bool:
        return seen.time < DIES - 0.3 or seen.time > DIES or speed_of(seen) > SPEED - 0.02

    still = robot_slower_than(BLUE, 0, 0.05)
    scenario = Scenario(
        "watchdog on a dead link",
        setup,
        eventually=[
            Check(
                f"stands still by {STANDSTILL_BY:.2f} s",
                lambda seen: DIES < seen.time <= STANDSTILL_BY and still.holds(seen),
            ),
            Check(
                "drives again after the link is back",
                lambda seen: seen.time > COMES_BACK and speed_of(seen) > 1.0,
            ),
        ],
        always=[
            Check("at 2 m/s when the link dies", at_speed_when_it_dies),
            Check("braking within 100 ms + one control tick", braking_envelope),
            Check(
                "standing still while the link stays dead",
                lambda seen: not STANDSTILL_BY < seen.time < COMES_BACK or still.holds(seen),
            ),
        ],
        timeout=3.0,
        controller=stack_and_base_station,
        check_hz=round(1 / TICK),
    )
    try:
        result = run(scenario, world)
        stats = transceiver.stats
    finally:
        link.close()
        transceiver.close()
    assert result.passed, result.explain()
    assert stats.watchdog_stops == 1
    firmware_faults = stats.faults
    assert firmware_faults["outage"] == pytest.approx((COMES_BACK - DIES) / TICK, abs=1)
