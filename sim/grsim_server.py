"""grSim's command port (20011) on loopback, and the robot status it sends each team (30011 blue, 30012 yellow).

``GrsimPorts`` owns one non-blocking socket bound to 127.0.0.1 for the commands and one for sending the status;
:meth:`GrsimPorts.poll` drains what is waiting and applies each ``grSim_Packet`` with ``sim.grsim``, and
:meth:`GrsimPorts.send_status` (after each step) sends a ``Robots_Status`` to a team's status port on 127.0.0.1
when one of its robots' infrared or kick state changed, as grSim does. grSim answers nothing on its command
port, so a refusal is only counted (by the simulation protocol's ``ErrorCode``: ``counts``) and logged at a
bounded rate; the served field summarises the counts (``sim.input_summary``). In tournament mode an
``Admission`` decides who may command each team and replace robots and ball (``sim.admission``).
"""

from __future__ import annotations

import logging
import socket
from collections import Counter
from collections.abc import Callable

from robostack.model.world import TeamColor
from robostack.resources import Resource
from sim.admission import Admission
from sim.grsim import DEFAULT_GRSIM_LIMITS, GrsimLimits, RobotStatusWatch, apply_grsim_packet
from sim.input_summary import CountedLog
from sim.simproto_server import MAX_DATAGRAM, MAX_PER_POLL, bind_udp, check_loopback, check_port
from sim.world import SimWorld

_log = logging.getLogger(__name__)

COMMAND_PORT = 20011
STATUS_PORTS = {TeamColor.BLUE: 30011, TeamColor.YELLOW: 30012}
"""grSim's defaults (``src/configwidget.cpp``): where each team hears its robots' status."""


class GrsimPorts(Resource):
    """grSim's command port and status sender for one served field; see the module docstring."""

    def __init__(
        self,
        world: SimWorld,
        *,
        command_port: int = COMMAND_PORT,
        status_ports: dict[TeamColor, int] | None = None,
        host: str = "127.0.0.1",
        clock: Callable[[], float],
        limits: GrsimLimits = DEFAULT_GRSIM_LIMITS,
        admission: Admission | None = None,
    ) -> None:
        check_loopback("GrsimPorts", host)
        self.status_ports = dict(STATUS_PORTS if status_ports is None else status_ports)
        check_port("GrsimPorts", "command_port", command_port)
        for color, port in self.status_ports.items():
            check_port("GrsimPorts", f"{color.name.lower()}_status_port", port)
        self.world = world
        self.host = host
        self.limits = limits
        self.admission = admission
        self.status_sent = 0
        self._log = CountedLog("grSim commands", _log, clock)
        self.counts: Counter[str] = self._log.counts
        self._watch = RobotStatusWatch()
        self._sockets: list[socket.socket] = []
        try:
            self._commands = bind_udp(host, command_port)
            self._sockets.append(self._commands)
            self._status = bind_udp(host, 0)  # bound before its first send, which would bind 0.0.0.0
            self._sockets.append(self._status)
        except OSError:
            self.close()
            raise

    @property
    def ports(self) -> dict[str, int]:
        """The bound command port (the real one when 0 was asked for) and each team's status port."""
        ports = {"commands": int(self._commands.getsockname()[1])}
        ports |= {f"{color.name.lower()}_status": port for color, port in self.status_ports.items()}
        return ports

    def poll(self) -> int:
        """Apply every packet waiting (up to ``MAX_PER_POLL``); returns how many were handled."""
        handled = 0
        for _ in range(MAX_PER_POLL if self._sockets else 0):
            try:
                datagram, sender = self._commands.recvfrom(MAX_DATAGRAM)
            except (BlockingIOError, InterruptedError):
                break
            except OSError as error:
                self._log.note("receive_failed", str(error))
                break
            handled += 1
            self.counts["datagrams"] += 1
            address = str(sender[0])
            errors = apply_grsim_packet(
                self.world, datagram, limits=self.limits, admit=self._admitter(address)
            )
            for refused in errors:  # every refusal is one record: counted and logged here
                self._log.note(refused.code, f"from {address}: {refused.message}")
        return handled

    def _admitter(self, address: str) -> Callable[[str], bool]:
        admission = self.admission
        if admission is None:
            return lambda kind: True
        return lambda kind: admission.admit(kind, address)

    def send_status(self) -> int:
        """Send each team whose robots' infrared or kick state changed its ``Robots_Status``; returns how many."""
        sent = 0
        for color, payload in self._watch.changes(self.world).items() if self._sockets else ():
            try:
                self._status.sendto(payload, (self.host, self.status_ports[color]))
                sent += 1
            except OSError as error:  # nobody listens, or the buffer is full: drop it, keep running
                self._log.note("send_failed", f"status to {color.name}: {error}")
        self.status_sent += sent
        return sent

    def _release(self) -> None:
        sockets, self._sockets = self._sockets, []
        for sock in sockets:
            sock.close()
