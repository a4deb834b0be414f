"""SimProtocolPorts on loopback: datagrams in on three ports, answers back to the sender, counts, clean closing."""

from __future__ import annotations

import math
import socket
import time
from collections.abc import Iterator

import pytest

from robostack.errors import ConfigError
from robostack.model.world import FieldGeometry, TeamColor
from robostack.proto.ssl_simulation_control_pb2 import SimulatorResponse
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from sim import SimWorld
from sim.simproto_server import MAX_PER_POLL, SimProtocolPorts
from tests.wire import f32, nested, uint

LOOPBACK = "127.0.0.1"


@pytest.fixture
def client() -> Iterator[socket.socket]:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind((LOOPBACK, 0))
    sock.settimeout(2.0)
    yield sock
    sock.close()


def ports_for(world: SimWorld) -> SimProtocolPorts:
    return SimProtocolPorts(world, control_port=0, blue_port=0, yellow_port=0, clock=lambda: 0.0)


def poll_until(ports: SimProtocolPorts, count: int) -> int:
    """Poll until ``count`` datagrams were handled or 2 s passed (loopback delivery is not instant)."""
    handled, deadline = 0, time.monotonic() + 2.0
    while handled < count and time.monotonic() < deadline:
        handled += ports.poll()
        if handled < count:
            time.sleep(0.001)
    return handled


def test_robot_control_round_trip_moves_the_robot_and_answers_the_sender(client):
    world = SimWorld(FieldGeometry.division_b())
    world.add_robot(TeamColor.YELLOW, 5, 0.0, 0.0)
    with ports_for(world) as ports:
        move = nested(2, nested(2, f32(1, 1.0) + f32(2, 0.0) + f32(3, 0.0)))
        client.sendto(nested(1, uint(1, 5) + move), (LOOPBACK, ports.ports["yellow"]))
        assert poll_until(ports, 1) == 1
        response = RobotControlResponse()
        response.ParseFromString(client.recv(65535))
        assert [f.id for f in response.feedback] == [5] and not response.errors
        assert ports.counts["yellow_datagrams"] == 1
    world.step(1.0)
    robot = world.truth().robot(TeamColor.YELLOW, 5)
    assert robot is not None and robot.vx == pytest.approx(1.0, abs=0.01)


def test_control_port_teleports_and_hands_the_speed_to_the_loop(client):
    world = SimWorld(FieldGeometry.division_b())
    with ports_for(world) as ports:
        client.sendto(nested(1, nested(1, f32(1, 1.5)) + f32(3, 4.0)), (LOOPBACK, ports.ports["control"]))
        assert poll_until(ports, 1) == 1
        response = SimulatorResponse()
        response.ParseFromString(client.recv(65535))
        assert not response.errors
        assert ports.take_speed_request() == 4.0 and ports.take_speed_request() is None
    ball = world.truth().ball
    assert ball is not None and ball.x == 1.5


def test_garbage_is_answered_with_an_error_and_counted_by_kind(client):
    world = SimWorld(FieldGeometry.division_b())
    with ports_for(world) as ports:
        client.sendto(b"\xff\xff\xff", (LOOPBACK, ports.ports["blue"]))
        client.sendto(nested(1, uint(1, 9)), (LOOPBACK, ports.ports["blue"]))
        assert poll_until(ports, 2) == 2
        codes = []
        for _ in range(2):
            response = RobotControlResponse()
            response.ParseFromString(client.recv(65535))
            codes += [error.code for error in response.errors]
        assert codes == ["DECODE_FAILED", "UNKNOWN_ROBOT"]
        assert ports.counts["DECODE_FAILED"] == 1 and ports.counts["UNKNOWN_ROBOT"] == 1
        assert ports.counts["blue_datagrams"] == 2


def test_one_poll_handles_a_bounded_number_per_socket(client):
    with ports_for(SimWorld(FieldGeometry.division_b())) as ports:
        for _ in range(MAX_PER_POLL + 3):
            client.sendto(b"", (LOOPBACK, ports.ports["control"]))
        time.sleep(0.05)
        assert ports.poll() == MAX_PER_POLL
        assert poll_until(ports, 3) == 3


def test_nothing_waiting_returns_at_once():
    with ports_for(SimWorld(FieldGeometry.division_b())) as ports:
        assert ports.poll() == 0
        assert len(set(ports.ports.values())) == 3 and all(port > 0 for port in ports.ports.values())


def test_close_is_safe_twice_and_binds_loopback_only():
    ports = ports_for(SimWorld(FieldGeometry.division_b()))
    assert {sock.getsockname()[0] for _, sock in ports._sockets} == {LOOPBACK}
    ports.close()
    ports.close()
    assert ports.poll() == 0


@pytest.mark.parametrize("host", ["0.0.0.0", "192.168.1.2", "224.5.23.2", "localhost-ish"])
def test_only_a_loopback_host_is_accepted(host):
    with pytest.raises(ConfigError, match="host"):
        SimProtocolPorts(SimWorld(FieldGeometry.division_b()), host=host, clock=lambda: 0.0)


@pytest.mark.parametrize("port", [-1, 70000, math.pi])
def test_a_wrong_port_names_the_key(port):
    with pytest.raises(ConfigError, match="blue_port"):
        SimProtocolPorts(SimWorld(FieldGeometry.division_b()), blue_port=port, clock=lambda: 0.0)


def test_a_port_in_use_closes_what_was_already_bound(client):
    taken = client.getsockname()[1]
    with pytest.raises(OSError):
        SimProtocolPorts(
            SimWorld(FieldGeometry.division_b()),
            control_port=0,
            blue_port=0,
            yellow_port=taken,
            clock=lambda: 0.0,
        )


def test_refusals_are_logged_at_most_once_per_second_per_kind(client, caplog):
    now = [0.0]
    world = SimWorld(FieldGeometry.division_b())
    with SimProtocolPorts(world, control_port=0, blue_port=0, yellow_port=0, clock=lambda: now[0]) as ports:
        for at in (0.0, 0.5, 1.2):
            now[0] = at
            client.sendto(b"\xff", (LOOPBACK, ports.ports["control"]))
            assert poll_until(ports, 1) == 1
            client.recv(65535)
    logged = [record for record in caplog.records if "DECODE_FAILED" in record.getMessage()]
    assert len(logged) == 2 and ports.counts["DECODE_FAILED"] == 3


def test_tournament_mode_answers_a_second_address_not_admitted_and_changes_nothing(client):
    from sim.admission import Admission
    from tests.sim.test_simproto import command, local

    world = SimWorld(FieldGeometry.division_b())
    world.add_robot(TeamColor.BLUE, 1, 0.0, 0.0, 0.0)
    with (
        SimProtocolPorts(
            world, control_port=0, blue_port=0, yellow_port=0, clock=lambda: 0.0, admission=Admission()
        ) as ports,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as other,
    ):
        other.bind(("127.0.0.2", 0))
        other.settimeout(2.0)
        client.sendto(command(1, local(1.0, 0.0, 0.0)), (LOOPBACK, ports.ports["blue"]))
        assert poll_until(ports, 1) == 1 and not RobotControlResponse.FromString(client.recv(65535)).errors
        other.sendto(command(1, local(-1.0, 0.0, 0.0)), (LOOPBACK, ports.ports["blue"]))
        other.sendto(b"", (LOOPBACK, ports.ports["control"]))
        assert poll_until(ports, 2) == 2
        codes = [
            error.code for _ in range(2) for error in SimulatorResponse.FromString(other.recv(65535)).errors
        ]
        assert codes == ["NOT_ADMITTED", "NOT_ADMITTED"] and ports.counts["NOT_ADMITTED"] == 2
        assert world.last_command(TeamColor.BLUE, 1).vx == 1.0
