"""``GrsimPorts`` on real loopback sockets: packets applied and counted, the status sent, tournament admission."""

from __future__ import annotations

import math
import socket
import time
from collections import Counter
from collections.abc import Iterator

import pytest

from robostack.errors import ConfigError
from robostack.proto.grSim_Robotstatus_pb2 import Robots_Status
from sim import SimWorld
from sim.admission import Admission
from sim.grsim import apply_grsim_packet
from sim.grsim_server import GrsimPorts
from sim.simproto_server import MAX_PER_POLL
from tests.budgets import budgets
from tests.fuzz.mutations import hostile
from tests.proto.test_grsim import commands, replace_ball, replace_robot, robot_command
from tests.sim.test_grsim import at_bar
from tests.sim.test_simproto import BLUE, YELLOW, command, local, world_with

LOOPBACK = "127.0.0.1"


def _udp(address: str = LOOPBACK) -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind((address, 0))
    sock.settimeout(1.0)
    return sock


@pytest.fixture
def status() -> Iterator[socket.socket]:
    with _udp() as sock:
        yield sock


def ports_for(world: SimWorld, status_port: int = 9, **kwargs) -> GrsimPorts:
    return GrsimPorts(
        world,
        command_port=0,
        status_ports={BLUE: status_port, YELLOW: status_port},
        clock=lambda: world.time,
        **kwargs,
    )


def poll_until(ports: GrsimPorts, count: int) -> int:
    """The kernel hands a loopback datagram over at once almost always; wait a little when it did not."""
    handled, deadline = 0, time.monotonic() + 2.0
    while handled < count and time.monotonic() < deadline:
        handled += ports.poll()
    return handled


def test_a_packet_drives_a_robot_and_its_kick_reaches_the_status_port(status):
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    world.set_ball(at_bar(world), 0.0)
    with ports_for(world, status.getsockname()[1]) as ports, _udp() as client:
        assert ports.send_status() == 1  # the ball at the bar: infrared on
        client.sendto(commands(robot_command(0, forward=0.5, x=2.0)), (LOOPBACK, ports.ports["commands"]))
        assert poll_until(ports, 1) == 1 and ports.counts == Counter(datagrams=1)
        world.step(0.02)
        assert ports.send_status() == 1
        infrared, kicked = (Robots_Status.FromString(status.recv(65535)).robots_status[0] for _ in range(2))
        assert infrared.infrared and not infrared.flat_kick
        assert kicked.flat_kick and not kicked.infrared and ports.status_sent == 2
        assert world.last_command(BLUE, 0).vx == 0.5


@budgets(quick=120, long=3000)
def test_hostile_datagrams_are_each_handled_and_every_refusal_counted(budget):
    world, twin = (world_with((BLUE, 0, 0.0, 0.0, 0.0), (YELLOW, 1, 1.0, 0.0, 0.0)) for _ in range(2))
    valid = [commands(robot_command(0, forward=1.0)), replace_robot(1, 0.5, 0.5, 30.0, yellow=True)]
    others = [
        command(0, local(1.0, 0.0, 0.0)),
        commands(robot_command(1, forward=math.nan), robot_command(42)),
    ]
    datagrams = hostile(valid, others, budget, seed=11)
    expected: Counter[str] = Counter()
    for datagram in datagrams:  # what the same datagrams refuse on a twin of the world
        apply_grsim_packet(twin, datagram, counts=expected)
    with ports_for(world) as ports, _udp() as client:
        for start in range(0, len(datagrams), 40):
            chunk = datagrams[start : start + 40]  # well under the socket's buffer
            for datagram in chunk:
                client.sendto(datagram, (LOOPBACK, ports.ports["commands"]))
            assert poll_until(ports, len(chunk)) == len(
                chunk
            )  # in order, one socket: the twin's world states
    assert ports.counts["datagrams"] == len(datagrams)
    assert Counter({k: n for k, n in ports.counts.items() if k != "datagrams"}) == expected and expected


def test_tournament_admission_refuses_a_second_address_and_control_from_elsewhere():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    admission = Admission()
    with ports_for(world, admission=admission) as ports, _udp() as first, _udp("127.0.0.2") as second:
        target = (LOOPBACK, ports.ports["commands"])
        first.sendto(commands(robot_command(0, forward=1.0)), target)
        assert poll_until(ports, 1) == 1
        second.sendto(commands(robot_command(0, forward=-1.0)), target)
        second.sendto(replace_ball(x=1.0), target)
        assert poll_until(ports, 2) == 2
        assert ports.counts["NOT_ADMITTED"] == 2 and world.last_command(BLUE, 0).vx == 1.0
        assert admission.claims == {"blue": LOOPBACK}
        first.sendto(replace_ball(x=1.0), target)  # localhost is the control address
        assert poll_until(ports, 1) == 1 and ports.counts["NOT_ADMITTED"] == 2


def test_a_named_team_address_is_the_only_one_and_bad_addresses_name_the_key():
    admission = Admission(teams={"yellow": "127.0.0.2"}, control="127.0.0.3")
    assert not admission.admit("yellow", LOOPBACK) and admission.admit("yellow", "127.0.0.2")
    assert admission.admit("control", "127.0.0.3") and not admission.admit("control", LOOPBACK)
    with pytest.raises(ConfigError, match="control"):
        Admission(control="localhost-ish")
    with pytest.raises(ConfigError, match="teams"):
        Admission(teams={"red": LOOPBACK})


def test_one_poll_is_bounded_and_the_sockets_stay_on_loopback():
    world = world_with()
    ports = ports_for(world)
    with _udp() as client:
        for _ in range(MAX_PER_POLL + 3):
            client.sendto(b"", (LOOPBACK, ports.ports["commands"]))
        time.sleep(0.05)
        assert ports.poll() == MAX_PER_POLL and poll_until(ports, 3) == 3
    assert {sock.getsockname()[0] for sock in ports._sockets} == {LOOPBACK}
    ports.close()
    ports.close()
    assert ports.poll() == 0 and ports.send_status() == 0


@pytest.mark.parametrize("host", ["0.0.0.0", "192.168.1.2"])
def test_only_a_loopback_host_is_accepted(host):
    with pytest.raises(ConfigError, match="host"):
        GrsimPorts(world_with(), host=host, clock=lambda: 0.0)
