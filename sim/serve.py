"""The simulated field for a stack in another process: UDP datagrams to 127.0.0.1, radio bytes on a pty.

``FieldServer`` wraps the same ``SimulatedField`` the in-process match uses. Each ``step`` runs one control
period and sends what came due — SSL-Vision to the vision port, Referee to the referee port, both on
127.0.0.1 only — and answers the SSL simulation protocol (robot control on 10301/10302, simulator control on
10300) and, when asked for, grSim's command port (20011, robot status to 30011/30012; ``sim.grsim_server``) so
another team's software can drive our robots. A tournament's ``Admission`` (``sim.admission``) says which
sender may control each team and the simulation on both. The base stations listen on one pty per team (the
stack opens the printed path as its radio URL), or on a python-can virtual channel per team, which only
reaches a stack in this same process. Pacing against the wall clock is the caller's (``robostack sim serve``).

Every socket binds 127.0.0.1, the sender too (unbound, its first send would bind 0.0.0.0). What the base
stations reject on the radio and what the simulation ports refuse is summarised every 10 s of sim time when
something new came, and once more at close (``sim.input_summary``).
"""

from __future__ import annotations

import logging
import socket

from robostack.model.world import TeamColor
from robostack.resources import Resource
from sim.admission import Admission
from sim.grsim_server import GrsimPorts
from sim.input_summary import InputSummary
from sim.runner import COLORS, MatchOptions, SimulatedField
from sim.simproto_server import SimProtocolPorts

log = logging.getLogger(__name__)

LOOPBACK = "127.0.0.1"


def _radio_spec(radio: str, color_name: str) -> str:
    """One endpoint per team: a pty each, or the named cable or virtual CAN channel with the team's name
    appended (one ``pair://`` name for both was one cable, each end a team's base station)."""
    return f"{radio}-{color_name}" if radio.startswith(("can://", "pair://")) else radio


class FieldServer(Resource):
    """The simulated field served over loopback; see the module docstring. A context manager."""

    def __init__(
        self,
        options: MatchOptions,
        *,
        vision_port: int = 10006,
        referee_port: int = 10003,
        radio: str = "pty",
        simulation_port: int | None = 10300,
        grsim_port: int | None = None,
        grsim_status_ports: dict[TeamColor, int] | None = None,
        admission: Admission | None = None,
    ) -> None:
        self.vision_port = vision_port
        self.referee_port = referee_port
        self.field = SimulatedField(options, radio=radio, radio_spec=lambda color: _radio_spec(radio, color))
        self._sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sent = {"vision": 0, "referee": 0}
        self.simulation: SimProtocolPorts | None = None
        self.grsim: GrsimPorts | None = None
        self.admission = admission
        self.summaries: list[InputSummary] = []
        try:
            # Bound before the first send, which would otherwise bind the wildcard address (0.0.0.0).
            self._sender.bind((LOOPBACK, 0))
            if simulation_port is not None:
                ports = (
                    (simulation_port, simulation_port + 1, simulation_port + 2)
                    if simulation_port
                    else (0, 0, 0)
                )
                self.simulation = SimProtocolPorts(
                    self.field.world,
                    control_port=ports[0],
                    blue_port=ports[1],
                    yellow_port=ports[2],
                    host=LOOPBACK,
                    clock=lambda: self.field.time,
                    admission=admission,
                )
            if grsim_port is not None:
                self._open_grsim(grsim_port, grsim_status_ports)
            self.summaries += [
                InputSummary(
                    f"radio {color.name.lower()}",
                    lambda station=self.field.stations[color]: station.stats.errors,  # type: ignore[misc]
                    lambda: self.field.time,
                    log,
                )
                for color in COLORS
            ]
            if self.simulation is not None:
                protocol = self.simulation
                self.summaries.append(
                    InputSummary(
                        "simulation protocol",
                        lambda: {k: n for k, n in protocol.counts.items() if not k.endswith("_datagrams")},
                        lambda: self.field.time,
                        log,
                    )
                )
        except BaseException:
            self.close()
            raise

    def _open_grsim(self, port: int, status_ports: dict[TeamColor, int] | None) -> None:
        """grSim's command port on 127.0.0.1 (0: any free one) and its bad-input summary."""
        grsim = self.grsim = GrsimPorts(
            self.field.world,
            command_port=port,
            status_ports=status_ports,
            host=LOOPBACK,
            clock=lambda: self.field.time,
            admission=self.admission,
        )
        self.summaries.append(
            InputSummary(
                "grSim commands",
                lambda: {k: n for k, n in grsim.counts.items() if k != "datagrams"},
                lambda: self.field.time,
                log,
            )
        )

    @property
    def time(self) -> float:
        return self.field.time

    def info(self) -> dict[str, object]:
        """What a stack needs to connect: where the datagrams go and which radio URL reaches each team."""
        return {
            "vision": {"address": LOOPBACK, "port": self.vision_port},
            "referee": {"address": LOOPBACK, "port": self.referee_port},
            "radio": {color.name.lower(): self.field.stations[color].stack_url for color in COLORS},
            "simulation": None if self.simulation is None else self.simulation.ports,
            "grsim": None if self.grsim is None else self.grsim.ports,
            "tournament": None
            if self.admission is None
            else {"control": self.admission.control, "teams": self.admission.named},
            "control_hz": self.field.options.control_hz,
        }

    def step(self) -> float | None:
        """One control period; returns a simulation speed another program asked for, if any."""
        vision, referee = self.field.advance()
        for datagram in vision:
            self._sender.sendto(datagram, (LOOPBACK, self.vision_port))
        for datagram in referee:
            self._sender.sendto(datagram, (LOOPBACK, self.referee_port))
        self.sent["vision"] += len(vision)
        self.sent["referee"] += len(referee)
        speed = None
        if self.simulation is not None:
            self.simulation.poll()
            speed = self.simulation.take_speed_request()
        if self.grsim is not None:
            self.grsim.poll()
            self.grsim.send_status()
        for summary in self.summaries:
            summary.poll()
        return speed

    def _release(self) -> None:
        """Summarise the bad input one last time, then release the sockets and the base stations."""
        for summary in self.summaries:
            summary.close()
        self._sender.close()
        if self.simulation is not None:
            self.simulation.close()
        if self.grsim is not None:
            self.grsim.close()
        self.field.close()
