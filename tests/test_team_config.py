"""The team file: examples/team.toml shows every key truthfully, and every mistake names its key."""

from __future__ import annotations

import dataclasses
import re
import tomllib
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.config import load, to_table, to_toml
from robostack.core.planfile import load_phase_orderings
from robostack.errors import ConfigError
from robostack.model.rules import Division
from robostack.model.world import FieldGeometry, TeamColor
from robostack.safety import SafetyConfig
from robostack.soccer.motion import MotionLimits
from robostack.soccer.ordered import PAPER_ORDERING, OrderedTeam
from robostack.team_config import RadioConfig, TeamConfig, UdpInput, load_team
from robostack.vision.filters import NoiseModel
from robostack.vision.tracker_config import TrackerConfig
from tests.test_config import configs

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "team.toml"
EXAMPLE_ORDERING = EXAMPLE.parent / "order.toml"
SETTING = re.compile(r"^# ([a-z_]+ = \S.*)$")  # a key shown commented out, with its default


def write(tmp_path: Path, text: str, name: str = "team.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_the_example_loads_with_its_ordering_resolved_next_to_it() -> None:
    team = load_team(EXAMPLE)
    assert (team.name, team.color, team.division, team.robots) == (
        "robostack",
        None,
        Division.A,
        (0, 1, 2, 3, 4, 5),
    )
    assert team.ordering == str(EXAMPLE_ORDERING)
    assert team.vision.host_port == ("224.5.23.2", 10006) and team.referee.host_port == ("224.5.23.1", 10003)
    assert team.radio.url == "serial:///dev/ttyUSB0?baud=921600"
    pipeline = team.pipeline()
    assert pipeline.game.our_name == "robostack" and pipeline.robot_ids == team.robots
    assert pipeline.geometry == FieldGeometry.division_a() and pipeline.tracker == TrackerConfig()


def test_the_example_builds_the_order_based_team_from_its_ordering_the_shipped_one() -> None:
    team = load_team(EXAMPLE).team()
    assert isinstance(team, OrderedTeam) and team.source == str(EXAMPLE_ORDERING)
    # The example is a copy of the shipped ordering to edit: it plays the same orderings.
    assert load_phase_orderings(EXAMPLE_ORDERING) == load_phase_orderings(PAPER_ORDERING)
    assert [action.name for action in team.policies["running"].actions][-1] == "shoot"


def test_without_an_ordering_the_team_plays_the_shipped_one(tmp_path: Path) -> None:
    config = load_team(write(tmp_path, 'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n'))
    assert config.ordering is None and config.team().source == str(PAPER_ORDERING)


@pytest.mark.parametrize(
    ("old", "new", "message", "got"),
    [
        (
            '"acquire_for_passing",',
            '"acquire_to_pass",',
            "order[3]: expected an EA this team knows (",
            "acquire_to_pass",
        ),
        ('stop = ["keep_distance"', 'stop = ["x"', "phases.stop[0]: expected an EA this team knows (", "x"),
        ('halt = ["halt"]\n', "", "phases.halt: expected an ordering for this game phase (none given)", None),
    ],
)
def test_an_ordering_the_team_refuses_is_refused_when_the_team_file_loads(
    tmp_path: Path, old: str, new: str, message: str, got: str | None
) -> None:
    text = EXAMPLE_ORDERING.read_text(encoding="utf-8")
    assert old in text
    ordering = write(tmp_path, text.replace(old, new, 1), "mine.toml")
    team = write(tmp_path, 'color = "blue"\nrobots = [1]\nordering = "mine.toml"\n[radio]\nurl = "loop://"\n')
    with pytest.raises(ConfigError) as raised:
        load_team(team)
    error = str(raised.value)
    assert "\n" not in error and error.startswith(f"{ordering}: {message}")
    assert got is None or error.endswith(f", got {got!r}")


def test_the_example_shows_every_key_and_the_true_defaults() -> None:
    lines = EXAMPLE.read_text(encoding="utf-8").splitlines()
    overrides = lines.index("[tracker]")
    uncommented = lines[:overrides] + [SETTING.sub(r"\1", line) for line in lines[overrides:]]
    data = tomllib.loads("\n".join(uncommented))
    team = load(TeamConfig, data)
    assert (team.tracker, team.safety, team.motion) == (TrackerConfig(), SafetyConfig(), MotionLimits())
    assert set(data["tracker"]["robot_noise"]) == set(data["tracker"]["ball_noise"]) == _names(NoiseModel)
    assert set(data["tracker"]) == _names(TrackerConfig)
    assert (set(data["safety"]), set(data["motion"])) == (_names(SafetyConfig), _names(MotionLimits))
    shown = {match.split(" = ")[0] for line in lines if (match := SETTING.sub(r"\1", line)) != line}
    assert _names(TeamConfig) <= set(data) | shown
    assert _names(UdpInput) <= set(data["vision"]) | shown and _names(RadioConfig) == set(data["radio"])


def _names(cls: type) -> set[str]:
    return {field.name for field in dataclasses.fields(cls)}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "robots: expected an array (an integer in [0, 15] each) (required)"),
        ('color = "blue"\nrobots = [1]\n', "radio: expected a table (required)"),
        ('[radio]\nurl = "loop://"\n', "robots: expected an array (an integer in [0, 15] each) (required)"),
        ('robots = [1]\n[radio]\nurl = "loop://"\n', "name/color: expected exactly one of them"),
        ('name = " "\nrobots = [1]\n[radio]\nurl = "loop://"\n', "name: expected a non-empty team name"),
        (
            'color = "green"\nrobots = [1]\n[radio]\nurl = "loop://"\n',
            'color: expected one of "yellow", "blue"',
        ),
        (
            'color = "blue"\nrobots = [1, 1]\n[radio]\nurl = "loop://"\n',
            "robots: expected one or more distinct",
        ),
        ('color = "blue"\nrobots = []\n[radio]\nurl = "loop://"\n', "robots: expected one or more distinct"),
        ('color = "blue"\nrobots = [1]\n[radio]\nurl = ""\n', "radio.url: expected a serial device path"),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "tcp://x"\n',
            "radio.url: expected a device path or one",
        ),
        ('color = "blue"\nrobots = [1]\n[radio]\n', "radio.url: expected a string (required)"),
        (
            'color = "blue"\nrobots = [1]\nordering = "none.toml"\n[radio]\nurl = "loop://"\n',
            "ordering: expected an",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[vision]\naddress = "224.5.23.2"\n',
            "vision.address",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[referee]\naddress = "udp://x:1"\n',
            "referee.address",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[referee]\naddress = "udp://1.2.3.4"\n',
            "referee.address",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[referee]\ninterface = ""\n',
            "referee.interface",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[motion]\nmax_speed = 0\n',
            "motion.max_speed",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[safety]\nspeed_margin = 1\n',
            "safety.speed_margin",
        ),
        (
            'color = "blue"\nrobots = [1]\n[radio]\nurl = "loop://"\n[game_state]\n',
            "game_state: expected a known key",
        ),
        (
            'robots = [1]\ncolor = "blue\n',
            "expected valid TOML (Illegal character '\\n' (at line 2, column 14))",
        ),
        ("robots = " + "[" * 50_000 + "]" * 50_000, "expected a TOML file nested less deeply"),
        ("robots = [" + "9" * 5000 + "]", "expected a TOML file of sane numbers"),
    ],
)
def test_every_mistake_in_a_team_file_is_one_line_naming_its_key(
    tmp_path: Path, text: str, message: str
) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as raised:
        load_team(path)
    assert "\n" not in str(raised.value) and str(raised.value).startswith(f"{path}: {message}")


def test_overrides_merge_onto_the_defaults_and_paths_resolve_next_to_the_file(tmp_path: Path) -> None:
    (tmp_path / "plans").mkdir()
    write(tmp_path / "plans", EXAMPLE_ORDERING.read_text(encoding="utf-8"), "order.toml")
    text = (
        'color = "Yellow"\ndivision = "b"\nrobots = [3, 1]\nordering = "plans/order.toml"\n'
        '[vision]\naddress = "udp://127.0.0.1:10006"\n[referee]\ninterface = "eth0"\n'
        '[radio]\nurl = "can://virtual/ch0"\n[tracker.robot_noise]\nposition_sigma = 0.005\n'
    )
    team = load_team(write(tmp_path, text))
    assert (team.color, team.division, team.robots) == (TeamColor.YELLOW, Division.B, (3, 1))
    assert team.ordering == str(tmp_path / "plans" / "order.toml")
    assert team.referee == UdpInput("udp://224.5.23.1:10003", "eth0")
    assert team.tracker.robot_noise == dataclasses.replace(TrackerConfig().robot_noise, position_sigma=0.005)
    assert (
        team.pipeline().geometry == FieldGeometry.division_b()
        and team.game_state().our_color is TeamColor.YELLOW
    )


def teams() -> st.SearchStrategy[TeamConfig]:
    address = st.sampled_from(["udp://224.5.23.2:10006", "udp://127.0.0.1:1"]).map(UdpInput)
    url = st.sampled_from(["loop://", "can://virtual/ch0", "/dev/ttyUSB0", "pair://x"]).map(RadioConfig)
    return configs(TeamConfig, vision=address, referee=address, radio=url)


@given(team=teams())
def test_a_resolved_team_written_as_toml_loads_to_an_equal_team(team: TeamConfig) -> None:
    assert load(TeamConfig, tomllib.loads(to_toml(to_table(team)))) == team
