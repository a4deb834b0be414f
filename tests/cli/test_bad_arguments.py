"""Mistakes on the command line and in the files it names: one line on stderr and exit 2, never a traceback.

Each case was a traceback (or a silent exit 0) before issue 10.
"""

from __future__ import annotations

import shutil
import socket
import stat
from pathlib import Path
from typing import NoReturn

import pytest

from robostack.cli import main
from robostack.core.planfile import load_plans
from robostack.radio import vectors
from tests.loopback import free_udp_port


def _exit_code(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as stop:  # argparse's usage errors
        return int(stop.code or 0)


def _one_line(capsys: pytest.CaptureFixture[str], argv: list[str], *expected: str) -> None:
    code = _exit_code(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err
    for text in expected:
        assert text in err, err


SEEDED = [
    ["sim"],
    ["sim", "serve"],
    ["analyze", "simulate", "--p", "0.9", "--theta", "1"],
    ["tournament", "--home", "idle", "--away", "idle"],
    ["search", "--plans", "plans.toml", "--p-file", "p.toml"],
]
SEEDED_IDS = ["sim", "serve", "analyze", "tournament", "search"]


@pytest.mark.parametrize("command", SEEDED, ids=SEEDED_IDS)
def test_a_negative_seed_is_refused(capsys: pytest.CaptureFixture[str], command: list[str]) -> None:
    _one_line(capsys, [*command, "--seed", "-1"], "--seed", "expected a seed >= 0, got -1")


@pytest.mark.parametrize("command", SEEDED, ids=SEEDED_IDS)
def test_a_seed_that_is_not_a_number_is_refused_alike(
    capsys: pytest.CaptureFixture[str], command: list[str]
) -> None:
    """``tournament`` and ``search`` said argparse's ``invalid int value`` where the others say this."""
    _one_line(capsys, [*command, "--seed", "x"], "--seed: expected a whole number >= 0, got 'x'")


DEPTH = 3_000  # beyond the interpreter's recursion limit (1000)
DEEP = ".".join(["a"] * DEPTH)  # tables nested by dotted keys: tomllib reads them without recursing


def test_deeply_nested_toml_is_one_line_in_every_toml_command(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    examples = Path(__file__).resolve().parents[2] / "examples"
    plans = tmp_path / "plans.toml"
    plans.write_text('mission = "m"\n[plans]\nA = ["x"]\n')
    order = tmp_path / "order.toml"
    order.write_text('order = ["x"]\n')
    deep_plans = tmp_path / "deep_plans.toml"
    deep_plans.write_text(plans.read_text() + f"[implies]\n{DEEP} = 1\n")
    deep_order = tmp_path / "deep_order.toml"
    deep_order.write_text(f'order = ["x"]\nphases.{DEEP} = 1\n')
    deep_p = tmp_path / "deep_p.toml"
    deep_p.write_text(f"{DEEP} = 1\n")
    team = tmp_path / "team.toml"
    team.write_text(
        (examples / "team.toml").read_text().replace('ordering = "order.toml"', f'ordering = "{deep_order}"')
    )
    deep_team = tmp_path / "deep_team.toml"
    deep_team.write_text((examples / "team.toml").read_text() + f"\n[motion]\n{DEEP} = 1\n")
    arrays = tmp_path / "arrays.toml"
    arrays.write_text("order = " + "[" * 5_000 + "]" * 5_000 + "\n")  # this one tomllib recurses into
    _one_line(capsys, ["plan", "merge", str(deep_plans)], str(deep_plans), "implies.a")
    _one_line(capsys, ["plan", "check", str(deep_order), "--plans", str(plans)], str(deep_order), "phases.a")
    _one_line(capsys, ["plan", "check", str(order), "--plans", str(deep_plans)], str(deep_plans))
    _one_line(capsys, ["plan", "merge", str(plans), "--p-file", str(deep_p)], str(deep_p))
    _one_line(capsys, ["config", "check", str(team)], str(deep_order))
    _one_line(capsys, ["config", "check", str(deep_team)], str(deep_team))
    for command in (["config", "check"], ["plan", "merge"], ["plan", "check", str(order), "--plans"]):
        _one_line(capsys, [*command, str(arrays)], str(arrays), "nested less deeply")


@pytest.fixture
def vector_copy(tmp_path: Path) -> Path:
    directory = tmp_path / "vectors"
    shutil.copytree(vectors.VECTORS_DIR, directory)
    return directory


def test_radio_vectors_refuses_a_missing_or_wrong_directory(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, vector_copy: Path
) -> None:
    missing = str(tmp_path / "missing")
    _one_line(capsys, ["radio", "vectors", "--dir", missing], missing, "no such directory")  # was: exit 0
    _one_line(capsys, ["radio", "vectors", "--check", "--no-c", "--dir", missing], missing)
    a_file = str(vector_copy / "can.json")
    _one_line(capsys, ["radio", "vectors", "--check", "--no-c", "--dir", a_file], a_file, "not a file")
    (vector_copy / "telemetry.json").unlink()
    _one_line(
        capsys,
        ["radio", "vectors", "--check", "--no-c", "--dir", str(vector_copy)],
        "(missing: telemetry.json)",
    )
    shutil.copy(vectors.VECTORS_DIR / "telemetry.json", vector_copy)
    (vector_copy / "can.json").write_text("[1")
    _one_line(
        capsys, ["radio", "vectors", "--check", "--no-c", "--dir", str(vector_copy)], "can.json", "JSON"
    )
    (vector_copy / "can.json").write_text('{"vectors": 3}')
    _one_line(
        capsys, ["radio", "vectors", "--check", "--no-c", "--dir", str(vector_copy)], "can.json", "format"
    )
    (vector_copy / "can.json").write_text('{"vectors": [{"frame": {}}]}')
    _one_line(capsys, ["radio", "vectors", "--check", "--no-c", "--dir", str(vector_copy)], "can.json")


def test_radio_vectors_refuses_a_missing_failing_or_non_executable_program(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    check = ["radio", "vectors", "--check", "--c"]
    _one_line(capsys, [*check, str(tmp_path / "nothing")], "nothing", "no such file")
    _one_line(capsys, [*check, str(tmp_path)], str(tmp_path), "not a file")
    plain = tmp_path / "plain"
    plain.write_text("#!/bin/sh\nexit 0\n")
    _one_line(capsys, [*check, str(plain)], "plain", "not executable")
    failing = tmp_path / "failing"
    failing.write_text("#!/bin/sh\necho broken >&2\nexit 3\n")
    failing.chmod(failing.stat().st_mode | stat.S_IXUSR)
    _one_line(capsys, [*check, str(failing)], "failing", "exit status 3: broken")


def test_an_endless_or_huge_toml_file_is_refused_unread(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """``plan merge /dev/zero`` read until the memory ran out."""
    huge = tmp_path / "huge.toml"
    huge.write_text("# " + "x" * (5 * 2**20) + "\n")
    for file in ("/dev/zero", str(huge)):
        _one_line(capsys, ["plan", "merge", file], file, "at most 4 MiB")
        _one_line(capsys, ["config", "check", file], file, "at most 4 MiB")


@pytest.mark.parametrize(
    ("flags", "expected"),
    [
        (["--grsim-port", "70000"], "--grsim-port: expected a UDP port 0..65535"),
        (["--grsim-blue-status-port", "0"], "--grsim-blue-status-port: expected a UDP port 1..65535"),
        (
            ["--tournament", "--team-address", "red=127.0.0.2"],
            "--team-address: expected blue=IP or yellow=IP",
        ),
        (["--tournament", "--team-address", "blue=nowhere"], "--team-address: expected an IP address"),
        (["--tournament", "--control-address", "10.0.0.300"], "--control-address: expected an IP address"),
        (["--team-address", "blue=127.0.0.2"], "only with --tournament"),
        (["--field-lines", "rules"], "--field-lines"),
        (
            ["--radio", "foo"],
            "robostack sim serve: error: argument --radio: expected pty, can or "
            "can://virtual/<channel>, got 'foo'",
        ),
        (["--radio", "memory"], "--radio: expected pty, can or can://virtual/<channel>, got 'memory'"),
        (["--radio", "pair://x"], "--radio: expected pty, can or can://virtual/<channel>, got 'pair://x'"),
        (["--radio", "can://socketcan/can0"], "--radio: expected pty, can or can://virtual/<channel>"),
        (["--radio", "can://virtual/"], "--radio: expected pty, can or can://virtual/<channel>"),
        (
            ["--simulation-port", "65535"],
            "--simulation-port: expected a UDP port 1..65533 (+1 blue, +2 yellow)",
        ),
        (
            ["--simulation-port", "10005"],
            "--vision-port and --simulation-port + 1 (blue): expected different ports, got 10006 for both",
        ),
        (
            ["--vision-port", "10020", "--referee-port", "10020"],
            "--vision-port and --referee-port: expected different ports, got 10020 for both",
        ),
        (
            ["--grsim-port", "10301"],
            "--simulation-port + 1 (blue) and --grsim-port: expected different ports",
        ),
        (
            ["--grsim-port", "0", "--grsim-yellow-status-port", "10003"],
            "--referee-port and --grsim-yellow-status-port: expected different ports, got 10003 for both",
        ),
    ],
)
@pytest.mark.usefixtures("nothing_starts")
def test_serving_options_name_the_flag(
    capsys: pytest.CaptureFixture[str], flags: list[str], expected: str
) -> None:
    _one_line(capsys, ["sim", "serve", *flags], expected)


PLANS = Path(__file__).resolve().parents[2] / "robostack" / "soccer" / "orderings" / "plans.toml"
RUN = ["run", "--vision", "udp://127.0.0.1:9", "--referee", "udp://127.0.0.1:9", "--robots", "0", "--radio"]
RUN += ["loop://", "--team", "blue"]


@pytest.fixture
def nothing_starts(monkeypatch: pytest.MonkeyPatch) -> None:
    """What each command would start after its checks fails the test at once (an endless match otherwise)."""

    def started(*args: object, **kwargs: object) -> NoReturn:
        raise AssertionError("started: the mistake was not refused up front")

    for target in ("sim.cli.InProcessMatch", "sim.serve.FieldServer", "sim.tournament_cli.play"):
        monkeypatch.setattr(target, started)
    monkeypatch.setattr("sim.search_cli.play", started)
    monkeypatch.setattr("robostack.cli.run._run", started)


@pytest.mark.usefixtures("nothing_starts")
@pytest.mark.parametrize("value", ["inf", "-inf", "nan", "1e999", "0", "x"])
@pytest.mark.parametrize(
    ("command", "seconds"),
    [
        (["sim"], "seconds of sim time"),
        (["sim", "serve"], "seconds of sim time"),
        (["tournament", "--home", "idle", "--away", "idle"], "seconds of sim time"),
        (["search", "--plans", str(PLANS), "--p-file", "P_HAT"], "seconds of sim time"),
        (RUN, "seconds"),
    ],
    ids=["sim", "serve", "tournament", "search", "run"],
)
def test_every_duration_is_finite_and_positive(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, command: list[str], seconds: str, value: str
) -> None:
    """``tournament --duration inf`` passed the check, and MatchConfig's refusal in a worker broke the pool."""
    p_hat = tmp_path / "p.toml"
    p_hat.write_text("".join(f"{name} = 0.5\n" for name in load_plans(str(PLANS)).actions))
    argv = [str(p_hat) if item == "P_HAT" else item for item in command]
    _one_line(capsys, [*argv, f"--duration={value}"], f"--duration: expected {seconds} > 0 (finite), got")


@pytest.mark.usefixtures("nothing_starts")
def test_a_recording_that_cannot_be_written_is_refused_before_anything_starts(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """``sim --record /tmp`` played the whole match, then said ``recorded 0 messages (STOPPED: Is a directory)``."""
    a_file = tmp_path / "file"
    a_file.write_text("")
    missing = tmp_path / "no" / "such" / "x.mcap"
    for target, why in ((tmp_path, "Is a directory"), (missing, "No such file or directory")):
        _one_line(
            capsys,
            ["sim", "--record", str(target)],
            f"{target}: --record: expected a writable file, got {why!r}",
        )
    for target, why in ((missing, "No such file or directory"), (a_file / "x.mcap", "Not a directory")):
        _one_line(
            capsys,
            [*RUN, "--record", str(target)],
            f"{target}: --record: expected a writable file, got {why!r}",
        )
    assert sorted(path.name for path in tmp_path.iterdir()) == ["file"]  # nothing made by the checks
    taken = tmp_path / "games" / "game-001-seed-1.mcap"
    taken.mkdir(parents=True)  # where the second game's file goes
    tournament = [
        "tournament",
        "--home",
        "idle",
        "--away",
        "idle",
        "--games",
        "2",
        "--record",
        str(taken.parent),
    ]
    _one_line(capsys, tournament, f"{taken}: --record: expected a writable file, got 'Is a directory'")
    assert [path.name for path in taken.parent.iterdir()] == [taken.name]


def test_a_serving_port_in_use_is_named(capsys: pytest.CaptureFixture[str]) -> None:
    """It said ``cannot open the simulated field: [Errno 98] Address already in use``, without the port."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        argv = ["sim", "serve", "--no-simulation-protocol", "--duration", "0.1", "--grsim-port", str(port)]
        argv += ["--vision-port", str(free_udp_port()), "--referee-port", str(free_udp_port())]
        _one_line(
            capsys, argv, "cannot open the simulated field", f"127.0.0.1:{port}", "Address already in use"
        )
