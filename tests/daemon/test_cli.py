"""``robostack run``'s command line: every mistake is one line naming the flag or file and exit 2; the flags
override the team file; ``--record DIR`` names the file from the start time; a recording that fails is one
loud error while the loop goes on."""

from __future__ import annotations

import datetime
import json
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.cli.run import recording_path, udp_input
from robostack.errors import ConfigError
from tests.loopback import free_udp_port

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _exit_code(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as stop:  # argparse's usage errors
        return int(stop.code or 0)


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--robots", "0"], "--radio: expected a radio link URL, or a team file"),
        (["--robots", "0", "--radio", "loop://"], "--team: expected --team yellow|blue or --team-name NAME"),
        (["--radio", "loop://", "--team", "blue"], "--robots: expected the robot ids"),
        (["--robots", "0,x", "--radio", "loop://", "--team", "blue"], "--robots: expected comma-separated"),
        (["--robots", "0,0", "--radio", "loop://", "--team", "blue"], "--robots: expected distinct robot ids"),
        (["--robots", "16", "--radio", "loop://", "--team", "blue"], "--robots: expected distinct robot ids"),
        (["--robots", "0", "--radio", "xx://a", "--team", "blue"], "--radio: expected a device path or one of"),
        (["--robots", "0", "--radio", "loop://", "--team", "red"], "--team: invalid choice"),
        (["--robots", "0", "--radio", "loop://", "--team", "blue", "--team-name", "x"], "not allowed with"),
        (["--robots", "0", "--radio", "loop://", "--team-name", " "], "--team-name: expected a non-empty team name"),
        (["--vision", "udp://localhost:5", "--robots", "0", "--radio", "loop://", "--team", "blue"],
         "--vision: address"),
        (["--vision", "udp://127.0.0.1:5?iface=eth0", "--robots", "0", "--radio", "loop://", "--team", "blue"],
         "--vision: iface: expected no interface: only a multicast group"),
        (["--referee", "udp://224.5.23.1:10003?if=eth0", "--robots", "0", "--radio", "loop://", "--team", "blue"],
         "--referee: if: expected no query key but iface"),
        (["--order", "/no/such/order.toml", "--robots", "0", "--radio", "loop://", "--team", "blue"],
         "--order: expected an existing ordering file"),
        (["--config", "/no/such/team.toml"], "/no/such/team.toml"),
        (["--robots", "0", "--radio", "loop://", "--team", "blue", "--duration", "0"], "--duration: expected"),
        (["--robots", "0", "--radio", "loop://", "--team", "blue", "--status-interval", "0"], "--status-interval"),
    ],
)  # fmt: skip
def test_a_mistake_is_one_line_naming_the_flag(
    capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    code = _exit_code(["run", *argv])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert expected in err, err


def test_an_ordering_the_team_refuses_names_the_ordering_file(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    order = tmp_path / "order.toml"
    order.write_text((EXAMPLES / "order.toml").read_text().replace('"maneuver"', '"no_such_ea"', 1))
    code = _exit_code(["run", "--order", str(order), "--robots", "0", "--radio", "loop://", "--team", "blue"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and str(order) in err and "no_such_ea" in err, err


def test_a_port_that_cannot_be_bound_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        argv = ["run", "--vision", f"udp://127.0.0.1:{port}", "--robots", "0", "--radio", "loop://"]
        code = _exit_code([*argv, "--team", "blue", "--duration", "0.1"])
    err = capsys.readouterr().err
    assert code == 2 and "--vision udp://127.0.0.1" in err and "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith("robostack run: --vision"), err


def test_the_udp_url_takes_the_interface_from_its_query() -> None:
    source = udp_input("udp://224.5.23.2:10006?iface=eth1", "--vision")
    assert (source.address, source.interface, source.host_port) == (
        "udp://224.5.23.2:10006",
        "eth1",
        ("224.5.23.2", 10006),
    )
    with pytest.raises(ConfigError, match="--vision: iface"):
        udp_input("udp://224.5.23.2:10006?iface=", "--vision")


def test_a_directory_gets_a_file_named_from_the_start(tmp_path: Path) -> None:
    start = datetime.datetime(2026, 12, 15, 8, 15, 0, tzinfo=datetime.UTC)
    assert recording_path(str(tmp_path), start) == str(tmp_path / "robostack-20261215-081500.mcap")
    assert recording_path(str(tmp_path / "x.mcap"), start) == str(tmp_path / "x.mcap")
    made = recording_path(f"{tmp_path / 'new' / 'dir'}/", start)  # a name ending in / is made
    assert (
        made == str(tmp_path / "new" / "dir" / "robostack-20261215-081500.mcap")
        and Path(made).parent.is_dir()
    )


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (a disk that is always full)")
def test_flags_override_the_team_file_and_a_recording_that_fails_does_not_stop_the_loop(
    capsys: pytest.CaptureFixture[str], caplog: pytest.LogCaptureFixture
) -> None:
    """A path that cannot be opened is refused before the loop (tests/cli/test_bad_arguments.py); one that
    opens and then fails (/dev/full: every write is ENOSPC, as on a full disk) stops the recording alone."""
    vision, referee = free_udp_port(), free_udp_port()
    argv = ["run", "--config", str(EXAMPLES / "team.toml"), "--vision", f"udp://127.0.0.1:{vision}",
            "--referee", f"udp://127.0.0.1:{referee}", "--radio", "loop://", "--team", "blue", "--robots", "3",
            "--record", "/dev/full", "--duration", "1",
            "--status-interval", "0.1", "--status-json"]  # fmt: skip
    code = _exit_code(argv)
    captured = capsys.readouterr()
    assert code == 1, captured.err  # the recording stopped: said, and the exit status says so
    loud = [
        r for r in caplog.records if r.levelname == "ERROR" and "recording stopped: cannot write" in r.message
    ]
    assert len(loud) == 1, caplog.text
    assert "blue, robots 3; vision udp://127.0.0.1" in captured.err and "STOPPED" in captured.err
    reports = [json.loads(line) for line in captured.out.splitlines()]
    assert len(reports) >= 2 and sum(r["ticks"] for r in reports) >= 10  # it ticked on (no vision: fallback)
    assert reports[-1]["recording"]["error"] and reports[-1]["alerts"]  # vision stale at least


def test_a_live_view_port_that_is_taken_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        argv = ["run", "--vision", f"udp://127.0.0.1:{free_udp_port()}"]
        argv += ["--referee", f"udp://127.0.0.1:{free_udp_port()}", "--robots", "0", "--radio", "loop://"]
        code = _exit_code([*argv, "--team", "blue", "--duration", "0.1", "--foxglove", str(port)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err, err
    assert (
        err.strip()
        .splitlines()[-1]
        .startswith(f"robostack run: --foxglove: live view: cannot listen on 127.0.0.1:{port}")
    ), err
