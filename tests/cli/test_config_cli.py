"""``robostack config check``: the resolved team as JSON or TOML, exit 0; any mistake one stderr line, exit 2."""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.config import load
from robostack.team_config import TeamConfig, load_team

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "team.toml"
ORDERING = EXAMPLE.parent / "order.toml"
KEYS = [
    "name",
    "color",
    "division",
    "robots",
    "we_attack_positive_x",
    "ordering",
    "vision",
    "referee",
    "radio",
]
KEYS += ["tracker", "safety", "motion"]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def variant(tmp_path: Path, old: str, new: str) -> Path:
    """The example with one line changed, next to a copy of its ordering so the relative path still holds."""
    text = EXAMPLE.read_text(encoding="utf-8")
    assert old in text
    (tmp_path / ORDERING.name).write_text(ORDERING.read_text(encoding="utf-8"), encoding="utf-8")
    path = tmp_path / "team.toml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def test_the_example_checks_and_prints_every_default_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "config", "check", str(EXAMPLE), "--json")
    result = json.loads(out)
    assert code == 0 and not err and list(result) == KEYS
    assert result["name"] == "robostack" and result["color"] is None and result["division"] == "A"
    assert result["ordering"] == str(ORDERING)
    assert result["vision"] == {"address": "udp://224.5.23.2:10006", "interface": None}
    assert result["tracker"]["robot_noise"]["position_sigma"] == 0.003
    assert list(result["safety"]) == [
        "speed_margin",
        "distance_margin",
        "uncertainty_sigmas",
        "max_distance_margin",
        "stale_vision_s",
        "retreat_speed",
        "approach_deceleration",
        "reaction_time",
        "path_horizon",
    ]


def test_the_text_is_the_resolved_team_as_toml(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "config", "check", str(EXAMPLE))
    assert code == 0 and out.startswith(f"# {EXAMPLE}: a valid team file")
    assert load(TeamConfig, tomllib.loads(out)) == load_team(EXAMPLE)


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("# robot_gate = 0.5 ", "robot_gat = 0.5 ", "tracker.robot_gat: expected a known key (one of "),
        (
            "# robot_gate = 0.5 ",
            "robot_gate = -0.5 ",
            "tracker.robot_gate: expected a finite number > 0, got -0.5",
        ),
        (
            "# position_sigma = 0.003 ",
            "position_sigma = nan ",
            "tracker.robot_noise.position_sigma: expected a",
        ),
        (
            "# speed_margin = 0.1 ",
            "speed_margin = 1.0 ",
            "safety.speed_margin: expected a finite number in [0, 1)",
        ),
        (
            "# max_speed = 2.5 ",
            'max_speed = "fast" ',
            "motion.max_speed: expected a finite number > 0, got 'fast'",
        ),
        (
            "robots = [0, 1, 2, 3, 4, 5]",
            "robots = [0, 1, 16]",
            "robots[2]: expected an integer in [0, 15], got 16",
        ),
        ('division = "A"', 'division = "C"', 'division: expected one of "A", "B", got \'C\''),
        (
            "we_attack_positive_x = true",
            "we_attack_positive_x = 1",
            "we_attack_positive_x: expected true or false",
        ),
        ('# color = "blue"', 'color = "blue"', "name/color: expected exactly one of them"),
        ("[vision]", "[visoin]", "visoin: expected a known key (one of "),
        (
            'ordering = "order.toml"',
            'ordering = "none.toml"',
            "ordering: expected an existing",
        ),
        (
            'url = "serial:///dev/ttyUSB0?baud=921600"',
            'url = "tcp://robot"',
            "radio.url: expected a device path",
        ),
        ('name = "robostack"', 'name = "robostack', "expected valid TOML ("),
    ],
)
def test_a_mistake_exits_2_with_one_line_naming_the_key(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, old: str, new: str, key: str
) -> None:
    path = variant(tmp_path, old, new)
    code, out, err = run(capsys, "config", "check", str(path), "--json")
    assert code == 2 and not out
    assert err.count("\n") == 1 and err.startswith(f"robostack config: {path}: {key}")


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ('"maneuver",', '"manoeuvre",', "order[2]"),
        ('timeout = ["keep_distance"]', 'timeout = ["wait"]', "phases.timeout[0]"),
    ],
)
def test_an_ea_the_team_does_not_know_exits_2_naming_the_ordering_file_the_key_and_the_name(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, old: str, new: str, key: str
) -> None:
    team = variant(tmp_path, "ordering", "ordering")  # the example as it is, beside a copy of its ordering
    ordering = tmp_path / ORDERING.name
    text = ordering.read_text(encoding="utf-8")
    assert old in text
    ordering.write_text(text.replace(old, new, 1), encoding="utf-8")
    code, out, err = run(capsys, "config", "check", str(team))
    name = new.split('"')[1]
    assert (code, out, err.count("\n")) == (2, "", 1)
    assert err.startswith(f"robostack config: {ordering}: {key}: expected an EA this team knows (")
    assert err.endswith(f", got {name!r}\n")


def test_a_missing_file_exits_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, out, err = run(capsys, "config", "check", str(tmp_path / "none.toml"))
    assert (
        (code, out) == (2, "")
        and err
        == f"robostack config: {tmp_path / 'none.toml'}: expected an existing TOML file (no such file)\n"
    )


def test_the_console_script_prints_no_traceback(tmp_path: Path) -> None:
    path = variant(tmp_path, "# robot_gate = 0.5 ", "robot_gate = 1e400 ")
    done = subprocess.run(
        [sys.executable, "-m", "robostack.cli", "config", "check", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 2 and not done.stdout
    assert (
        done.stderr
        == f"robostack config: {path}: tracker.robot_gate: expected a finite number > 0, got inf\n"
    )
