"""The SSL simulation protocol's three UDP ports on loopback, polled by the simulator's loop.

``SimProtocolPorts`` owns three non-blocking sockets bound to 127.0.0.1: simulator control (10300), blue robot
control (10301) and yellow robot control (10302). :meth:`SimProtocolPorts.poll` drains what is waiting, applies
each datagram with ``sim.simproto`` and answers the sender, so the loop (``robostack sim serve``) calls it once
per tick and never blocks. Only a loopback host is accepted: the protocol lets a client teleport robots and
stop the game, which is for programs on this machine, not for the network.

Counts by kind (``counts``): datagrams received per port, each ``SimulatorError`` code, and socket failures;
each kind is logged at most once per second of ``clock`` (``sim.input_summary.CountedLog``). In tournament mode
an ``Admission`` (``sim.admission``) decides which sender may control each team and the simulation; a datagram
it refuses is answered with one ``NOT_ADMITTED`` error and changes nothing.
"""

from __future__ import annotations

import ipaddress
import logging
import socket
from collections import Counter
from collections.abc import Callable

from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.proto.ssl_simulation_control_pb2 import SimulatorResponse
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from robostack.resources import Resource
from sim.admission import Admission
from sim.input_summary import CountedLog
from sim.simproto import DEFAULT_LIMITS, ControlLimits, apply_robot_control, apply_simulator_command
from sim.simproto_errors import ErrorCode, refuse
from sim.world import SimWorld

_log = logging.getLogger(__name__)

MAX_DATAGRAM = 65_535
"""Bytes read per datagram: the largest a UDP datagram can be, so nothing is silently cut."""
MAX_PER_POLL = 64
"""Datagrams handled per socket per poll, so a flooding client cannot starve the simulation loop."""


class SimProtocolPorts(Resource):
    """Simulator control and the two teams' robot control, answered on the socket each datagram came in on."""

    def __init__(
        self,
        world: SimWorld,
        *,
        control_port: int = 10300,
        blue_port: int = 10301,
        yellow_port: int = 10302,
        host: str = "127.0.0.1",
        clock: Callable[[], float],
        limits: ControlLimits = DEFAULT_LIMITS,
        admission: Admission | None = None,
    ) -> None:
        check_loopback("SimProtocolPorts", host)
        for name, port in (
            ("control_port", control_port),
            ("blue_port", blue_port),
            ("yellow_port", yellow_port),
        ):
            check_port("SimProtocolPorts", name, port)
        self.world = world
        self.limits = limits
        self.admission = admission
        self._log = CountedLog("simulation protocol", _log, clock)
        self.counts: Counter[str] = self._log.counts
        self._speed: float | None = None
        self._sockets: list[tuple[str, socket.socket]] = []
        try:
            for kind, port in (("control", control_port), ("blue", blue_port), ("yellow", yellow_port)):
                self._sockets.append((kind, bind_udp(host, port)))
        except OSError:
            self.close()
            raise

    @property
    def ports(self) -> dict[str, int]:
        """The bound ports by kind (``control``, ``blue``, ``yellow``): the real ones when 0 was asked for."""
        return {kind: int(sock.getsockname()[1]) for kind, sock in self._sockets}

    def take_speed_request(self) -> float | None:
        """The simulation speed a client asked for since the last call (``None``: no request), for the loop."""
        speed, self._speed = self._speed, None
        return speed

    def poll(self) -> int:
        """Handle every datagram waiting (up to ``MAX_PER_POLL`` per socket); returns how many were handled."""
        handled = 0
        for kind, sock in self._sockets:
            for _ in range(MAX_PER_POLL):
                try:
                    datagram, sender = sock.recvfrom(MAX_DATAGRAM)
                except (BlockingIOError, InterruptedError):
                    break
                except OSError as error:  # e.g. ICMP port unreachable from an earlier reply, on some systems
                    self._log.note("receive_failed", f"{kind}: {error}")
                    break
                handled += 1
                self.counts[f"{kind}_datagrams"] += 1
                self._reply(sock, sender, self._answer(kind, datagram, sender[0]), kind)
        return handled

    def _answer(self, kind: str, datagram: bytes, address: str) -> bytes:
        errors: Counter[str] = Counter()
        if self.admission is not None and not self.admission.admit(kind, address):
            return self._not_admitted(kind, address)
        if kind == "control":
            response, speed = apply_simulator_command(self.world, datagram, counts=errors)
            if speed is not None:
                self._speed = speed
        else:
            color = TeamColor.BLUE if kind == "blue" else TeamColor.YELLOW
            response = apply_robot_control(self.world, color, datagram, limits=self.limits, counts=errors)
        for code, count in errors.items():
            self._log.note(code, f"{kind}: {count} refused in one datagram", count)
        return response

    def _not_admitted(self, kind: str, address: str) -> bytes:
        """Tournament mode refused the sender: one error in the reply kind of the port, nothing applied."""
        errors: list[SimulatorError] = []
        refuse(errors, None, ErrorCode.NOT_ADMITTED, f"{kind} is not controlled from {address} here")
        response = (
            SimulatorResponse(errors=errors) if kind == "control" else RobotControlResponse(errors=errors)
        )
        self._log.note(ErrorCode.NOT_ADMITTED.value, f"{kind} from {address}")
        return response.SerializeToString()

    def _reply(self, sock: socket.socket, sender: tuple[str, int], response: bytes, kind: str) -> None:
        try:
            sock.sendto(response, sender)
        except OSError as error:  # the client's buffer is full or it is gone: drop the reply, keep running
            self._log.note("send_failed", f"{kind} to {sender}: {error}")

    def _release(self) -> None:
        """Close the sockets (a poll after it handles nothing)."""
        sockets, self._sockets = self._sockets, []
        for _, sock in sockets:
            sock.close()


def check_loopback(owner: str, host: str) -> None:
    """Refuse a host that is not a loopback address: the ports teleport robots and stop the game."""
    try:
        loopback = ipaddress.ip_address(host).is_loopback
    except ValueError:
        loopback = False
    if not loopback:
        raise ConfigError(owner, "host", "a loopback address such as 127.0.0.1", host)


def check_port(owner: str, name: str, port: object) -> None:
    if not isinstance(port, int) or not 0 <= port <= 65_535:
        raise ConfigError(owner, name, "a UDP port 0..65535 (0: any free one)", port)


def bind_udp(host: str, port: int) -> socket.socket:
    """A non-blocking UDP socket bound to ``host``:``port`` (0: any free port)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    try:
        sock.setblocking(False)
        sock.bind((host, port))
    except OSError as error:  # EADDRINUSE says neither which address nor which port
        sock.close()
        raise OSError(error.errno, f"{host}:{port}: {error.strerror}") from error
    return sock
