"""The team file: everything that describes one team on a field, in one TOML file (``examples/team.toml``).

Who we are (the name the game controller knows us by, or a fixed colour), which robots we command, where the
cameras' and the referee's datagrams arrive, which radio link reaches the robots, which ordering the policy
plays (:meth:`TeamConfig.team` builds the order-based team from it), and overrides of the tracker, safety and
motion defaults. :func:`load_team` reads it through the one configuration mechanism (:mod:`robostack.config`),
so every mistake is one line naming the file and the key.

It lives apart from :mod:`robostack.config` because it composes the layers' configurations (tracker, safety,
motion) and those declare theirs with the mechanism: the mechanism stays at the bottom, the team file on top.
"""

from __future__ import annotations

import ipaddress
import os
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

from robostack.config import check, load, setting
from robostack.core.planfile import read_toml
from robostack.errors import ConfigError
from robostack.model.rules import Division
from robostack.model.world import FieldGeometry, TeamColor
from robostack.pipeline import PipelineConfig
from robostack.radio.url import check_url
from robostack.referee.receiver import REFEREE_ADDRESS, REFEREE_PORT
from robostack.referee.state_machine import GameStateConfig
from robostack.safety import SafetyConfig
from robostack.soccer.motion import MotionLimits
from robostack.soccer.ordered import PAPER_ORDERING, OrderedTeam
from robostack.vision.receiver import VISION_ADDRESS, VISION_PORT
from robostack.vision.tracker_config import TrackerConfig

_ADDRESS = "udp://<IPv4 address>:<port 1..65535>"


@dataclass(frozen=True, slots=True)
class UdpInput:
    """Where a stream of datagrams arrives: ``udp://224.5.23.2:10006``. A multicast group is joined on
    ``interface`` (a name such as ``eth0``, or the interface's address; unset: the kernel's choice); a unicast
    address (``udp://127.0.0.1:10006``, a simulator on this machine) is simply bound."""

    address: str
    interface: str | None = None

    def __post_init__(self) -> None:
        check(self)
        host, _ = self.host_port
        if self.interface is not None:
            if not self.interface.strip():
                raise ConfigError("UdpInput", "interface", "an interface name or address", self.interface)
            if not ipaddress.IPv4Address(host).is_multicast:
                expected = f"no interface: only a multicast group joins one ({host} is unicast)"
                raise ConfigError("UdpInput", "interface", expected, self.interface)

    @property
    def host_port(self) -> tuple[str, int]:
        """The IPv4 address and the port, as ``robostack.net.udp.UdpReceiver`` takes them."""
        try:
            parts = urlsplit(self.address)
            port = parts.port
            host = str(ipaddress.IPv4Address(parts.hostname or ""))
        except ValueError:  # a port out of range, or a host that is no IPv4 address
            raise ConfigError("UdpInput", "address", _ADDRESS, self.address) from None
        if parts.scheme != "udp" or not port or parts.path or parts.query or parts.fragment:
            raise ConfigError("UdpInput", "address", _ADDRESS, self.address)
        return host, port


@dataclass(frozen=True, slots=True)
class RadioConfig:
    """The link to the robots, by URL as :func:`robostack.radio.open_link` takes it (``serial:///dev/ttyUSB0
    ?baud=921600``, a pty path, ``can://socketcan/can0``, ``pair://name``). Checked here as far as it can be
    without opening it: a device that is not there is found when the link opens."""

    url: str

    def __post_init__(self) -> None:
        check(self)
        try:
            check_url(self.url)
        except ConfigError as error:
            raise ConfigError("RadioConfig", "url", error.expected, self.url) from None


@dataclass(frozen=True, slots=True, kw_only=True)
class TeamConfig:
    """One team: see the module docstring and ``examples/team.toml``, which shows every key.

    Give exactly one of ``name`` (the colour then follows the referee's ``TeamInfo.name``, even when the
    teams swap colours) or ``color``. ``ordering`` is the order-based team's ordering file, a path (the loader
    resolves it relative to the team file); ``None``: the shipped ``robostack/soccer/orderings/paper.toml``.
    ``robots`` always get a command, a stop when nothing else applies.
    """

    name: str | None = None
    color: TeamColor | None = setting(None, choices=(TeamColor.YELLOW, TeamColor.BLUE))
    division: Division = Division.A
    robots: tuple[int, ...] = setting(minimum=0, maximum=15)
    we_attack_positive_x: bool = True
    ordering: str | None = None
    vision: UdpInput = field(default_factory=lambda: UdpInput(f"udp://{VISION_ADDRESS}:{VISION_PORT}"))
    referee: UdpInput = field(default_factory=lambda: UdpInput(f"udp://{REFEREE_ADDRESS}:{REFEREE_PORT}"))
    radio: RadioConfig
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    motion: MotionLimits = field(default_factory=MotionLimits)

    def __post_init__(self) -> None:
        check(self)
        if (self.name is None) == (self.color is None):
            raise ConfigError("TeamConfig", "name/color", "exactly one of them", None)
        if self.name is not None and not self.name.strip():
            raise ConfigError("TeamConfig", "name", "a non-empty team name", self.name)
        if not self.robots or len(set(self.robots)) != len(self.robots):
            raise ConfigError("TeamConfig", "robots", "one or more distinct robot ids", list(self.robots))

    def game_state(self) -> GameStateConfig:
        return GameStateConfig(
            our_color=self.color,
            our_name=self.name,
            division=self.division,
            we_attack_positive_x=self.we_attack_positive_x,
        )

    def team(self) -> OrderedTeam:
        """The order-based team that plays ``ordering``: a new one each call (it keeps per-match state).

        Raises:
            ConfigError: the ordering file names an EA the team does not know, or lacks a game phase's ordering
                (the error names the ordering file, the key such as ``order[3]``, and the name).
        """
        return OrderedTeam(PAPER_ORDERING if self.ordering is None else self.ordering)

    def pipeline(self) -> PipelineConfig:
        """The pipeline's configuration; the field geometry is the division's until vision sends its own."""
        geometry = FieldGeometry.division_a() if self.division is Division.A else FieldGeometry.division_b()
        return PipelineConfig(
            self.game_state(),
            tracker=self.tracker,
            safety=self.safety,
            geometry=geometry,
            robot_ids=self.robots,
        )


def load_team(path: str | Path) -> TeamConfig:
    """Read a team file; any mistake (no such file, bad TOML, unknown key, value out of range, an ordering
    file that is not there) is a ``ConfigError`` naming the file and the key.

    The ordering is read here too, as the team will play it (:meth:`TeamConfig.team`), so that an ordering the
    team refuses (an EA name it does not know, a game phase without an ordering) is refused at start: then the
    error names the ordering file, the key in it (``order[3]``, ``phases.stop[0]``) and the name.
    """
    source = str(path)
    data = read_toml(path)
    ordering = data.get("ordering")
    if isinstance(ordering, str) and ordering:
        data["ordering"] = os.path.abspath(Path(path).parent / ordering)  # relative to the team file
    team = load(TeamConfig, data, source)
    if team.ordering is not None and not Path(team.ordering).is_file():
        raise ConfigError(source, "ordering", "an existing ordering file", team.ordering)
    team.team()
    return team


__all__ = ["RadioConfig", "TeamConfig", "UdpInput", "load_team"]
