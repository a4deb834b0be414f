"""The SSL simulation protocol's three UDP ports on loopback, polled by the simulator's loop.

``SimProtocolPorts`` owns three non-blocking sockets bound to 127.0.0.1: simulator control (10300), blue robot
control (10301) and yellow robot control (10302). :meth:`SimProtocolPorts.poll` drains what is waiting, applies
each datagram with ``sim.simproto`` and answers the sender, so the loop (``robostack sim serve``) calls it once
per tick and never blocks. Only a loopback host is accepted: the protocol lets a client teleport robots and
stop the game, which is for programs on this machine, not for the network.

Counts by kind (``counts``): datagrams received per port, each ``SimulatorError`` code, and socket failures;
each kind is logged at most once per ``LOG_EVERY`` seconds of ``clock``.
"""

from __future__ import annotations

import ipaddress
import logging
import math
import socket
from collections import Counter
from collections.abc import Callable

from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.resources import Resource
from sim.simproto import DEFAULT_LIMITS, ControlLimits, apply_robot_control, apply_simulator_command
from sim.world import SimWorld

_log = logging.getLogger(__name__)

MAX_DATAGRAM = 65_535
"""Bytes read per datagram: the largest a UDP datagram can be, so nothing is silently cut."""
MAX_PER_POLL = 64
"""Datagrams handled per socket per poll, so a flooding client cannot starve the simulation loop."""
LOG_EVERY = 1.0
"""Seconds between two log lines of the same kind."""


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
    ) -> None:
        try:
            loopback = ipaddress.ip_address(host).is_loopback
        except ValueError:
            loopback = False
        if not loopback:
            raise ConfigError("SimProtocolPorts", "host", "a loopback address such as 127.0.0.1", host)
        for name, port in (
            ("control_port", control_port),
            ("blue_port", blue_port),
            ("yellow_port", yellow_port),
        ):
            if not isinstance(port, int) or not 0 <= port <= 65_535:
                raise ConfigError("SimProtocolPorts", name, "a UDP port 0..65535 (0: any free one)", port)
        self.world = world
        self.limits = limits
        self.counts: Counter[str] = Counter()
        self._clock = clock
        self._logged_at: dict[str, float] = {}
        self._speed: float | None = None
        self._sockets: list[tuple[str, socket.socket]] = []
        try:
            for kind, port in (("control", control_port), ("blue", blue_port), ("yellow", yellow_port)):
                self._sockets.append((kind, _bind(host, port)))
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
                    self._note("receive_failed", f"{kind}: {error}")
                    break
                handled += 1
                self.counts[f"{kind}_datagrams"] += 1
                self._reply(sock, sender, self._answer(kind, datagram), kind)
        return handled

    def _answer(self, kind: str, datagram: bytes) -> bytes:
        errors: Counter[str] = Counter()
        if kind == "control":
            response, speed = apply_simulator_command(self.world, datagram, counts=errors)
            if speed is not None:
                self._speed = speed
        else:
            color = TeamColor.BLUE if kind == "blue" else TeamColor.YELLOW
            response = apply_robot_control(self.world, color, datagram, limits=self.limits, counts=errors)
        for code, count in errors.items():
            self._note(code, f"{kind}: {count} refused in one datagram", count)
        return response

    def _reply(self, sock: socket.socket, sender: tuple[str, int], response: bytes, kind: str) -> None:
        try:
            sock.sendto(response, sender)
        except OSError as error:  # the client's buffer is full or it is gone: drop the reply, keep running
            self._note("send_failed", f"{kind} to {sender}: {error}")

    def _note(self, kind: str, detail: str, count: int = 1) -> None:
        """Count bad things of one kind and log them at a bounded rate per kind."""
        self.counts[kind] += count
        now = self._clock()
        if not now - self._logged_at.get(kind, -math.inf) < LOG_EVERY:
            self._logged_at[kind] = now
            _log.warning("simulation protocol: %s (%d so far): %s", kind, self.counts[kind], detail)

    def _release(self) -> None:
        """Close the sockets (a poll after it handles nothing)."""
        sockets, self._sockets = self._sockets, []
        for _, sock in sockets:
            sock.close()


def _bind(host: str, port: int) -> socket.socket:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    try:
        sock.setblocking(False)
        sock.bind((host, port))
    except OSError:
        sock.close()
        raise
    return sock
