"""Tournament mode (``robostack sim serve --tournament``): who may control which team, and the simulation.

The SSL simulation protocol's Readme asks a simulator used in a tournament to accept each team's robot control
from one address only and simulation control only from localhost (or one named address). :class:`Admission`
decides that for every port that controls something: the simulation protocol's robot control (10301/10302)
and simulator control (10300), and grSim's command port (its commands per team, its replacement as simulation
control). A team is claimed by the first address that speaks for it on any of these ports, unless an address
was named for it; one address may claim both teams (one program playing both sides). Addresses are IPs, not
ports: a team's software may send from several sockets. The stack's own radio is a local pty, not a port, and
is not asked. What is refused is counted ``NOT_ADMITTED`` by the port that refused it.
"""

from __future__ import annotations

import ipaddress
import logging
from collections.abc import Mapping

from robostack.errors import ConfigError

_log = logging.getLogger(__name__)

TEAMS = ("blue", "yellow")
CONTROL = "control"
LOCALHOST = "127.0.0.1"


def _address(value: str, what: str) -> str:
    try:
        return str(ipaddress.ip_address(value))
    except ValueError:
        raise ConfigError("Admission", what, "an IP address such as 127.0.0.2", value) from None


class Admission:
    """The addresses allowed to control each team (claimed by the first to speak, or named) and the simulation."""

    def __init__(self, *, teams: Mapping[str, str] | None = None, control: str = LOCALHOST) -> None:
        named = dict(teams or {})
        for team in named:
            if team not in TEAMS:
                raise ConfigError("Admission", "teams", "blue or yellow", team)
        self.control = _address(control, "control")
        self.named = {team: _address(address, team) for team, address in named.items()}
        self._claims: dict[str, str] = dict(self.named)

    @property
    def claims(self) -> dict[str, str]:
        """Each team's address so far (named or claimed), for ``info()`` and the log."""
        return dict(self._claims)

    def admit(self, kind: str, address: str) -> bool:
        """May ``address`` do ``kind`` (``"blue"``, ``"yellow"`` or ``CONTROL``)? A team's first speaker claims it."""
        if kind == CONTROL:
            return address == self.control
        claimed = self._claims.get(kind)
        if claimed is None:
            self._claims[kind] = address
            _log.warning("tournament: %s is controlled from %s from now on", kind, address)
            return True
        return claimed == address
