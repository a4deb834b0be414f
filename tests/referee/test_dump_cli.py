"""``robostack referee dump`` over loopback, with a bounded sender in the test."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from robostack.cli import main
from robostack.referee.codec import encode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage, TeamInfo
from tests.loopback import free_udp_port, sending

MESSAGE = RefereeMessage(
    packet_timestamp=1_700_000_000.5,
    stage=Stage.NORMAL_SECOND_HALF,
    command=RefereeCommand.BALL_PLACEMENT_BLUE,
    command_counter=12,
    command_timestamp=1_700_000_000.0,
    yellow=TeamInfo("TIGERs Mannheim", 1),
    blue=TeamInfo("ER-Force", 2),
    designated_position=(1.5, -2.0),
    next_command=RefereeCommand.DIRECT_FREE_BLUE,
)


def test_raw_referee_dump_prints_decoded_packets_as_json_lines(capsys: pytest.CaptureFixture[str]) -> None:
    port = free_udp_port()
    with sending(port, [b"\x08", encode_referee(MESSAGE)]):
        code = main(
            [
                "referee",
                "dump",
                "--address",
                "127.0.0.1",
                "--port",
                str(port),
                "--frames",
                "2",
                "--timeout",
                "10",
                "--raw",
                "--json",
            ]
        )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    lines = [json.loads(line) for line in captured.out.splitlines()]
    assert len(lines) == 2
    line = lines[-1]
    assert (line["stage"], line["command"], line["next_command"]) == (
        "NORMAL_SECOND_HALF",
        "BALL_PLACEMENT_BLUE",
        "DIRECT_FREE_BLUE",
    )
    assert line["designated_position"] == [1.5, -2.0]
    assert line["blue"]["name"] == "ER-Force" and line["yellow"]["score"] == 1
    assert line["rejected"] >= 1


def test_raw_referee_dump_text(capsys: pytest.CaptureFixture[str]) -> None:
    port = free_udp_port()
    with sending(port, [encode_referee(MESSAGE)]):
        assert (
            main(
                [
                    "referee",
                    "dump",
                    "--address",
                    "127.0.0.1",
                    "--port",
                    str(port),
                    "--frames",
                    "1",
                    "--timeout",
                    "10",
                    "--raw",
                ]
            )
            == 0
        )
    out = capsys.readouterr().out
    assert "BALL_PLACEMENT_BLUE#12 at (+1.500,-2.000)" in out and "TIGERs Mannheim 1:2 ER-Force" in out


def dump(port: int, *extra: str) -> int:
    argv = ["referee", "dump", "--address", "127.0.0.1", "--port", str(port), "--timeout", "10", *extra]
    return main(argv)


def test_referee_dump_shows_the_game_in_our_terms(capsys: pytest.CaptureFixture[str]) -> None:
    # ER-Force (blue) is placing the ball; blue's goal is at +x, so ER-Force attacks -x and the target flips.
    port = free_udp_port()
    message = replace(MESSAGE, blue_team_on_positive_half=True)
    with sending(port, [encode_referee(message)]):
        code = dump(port, "--frames", "1", "--our-name", "ER-Force", "--json")
    captured = capsys.readouterr()
    assert code == 0, captured.err
    line = json.loads(captured.out)
    assert (line["phase"], line["side"], line["ready"]) == ("BALL_PLACEMENT", "US", False)
    assert line["our_color"] == "BLUE" and line["we_attack_positive_x"] is False
    assert line["ball_placement_target"] == pytest.approx([-1.5, 2.0])
    assert (line["our_score"], line["their_score"], line["their_name"]) == (2, 1, "TIGERs Mannheim")
    assert (line["next_phase"], line["next_side"]) == ("FREE_KICK", "US")
    assert {"t", "max_speed", "ball_distance", "rejected"} <= set(line)


def test_referee_dump_text_names_phase_side_and_limits(capsys: pytest.CaptureFixture[str]) -> None:
    port = free_udp_port()
    with sending(port, [encode_referee(replace(MESSAGE, command=RefereeCommand.STOP, command_counter=13))]):
        assert dump(port, "--frames", "1", "--our-color", "yellow") == 0
    out = capsys.readouterr().out
    assert "STOP (max 1.5 m/s, 0.5 m from the ball) TIGERs Mannheim 1:2 ER-Force" in out


def test_game_state_dump_needs_to_know_our_team(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        dump(free_udp_port(), "--frames", "1")
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "--our-color or --our-name: expected exactly one" in err


def test_raw_takes_no_team_of_ours(capsys: pytest.CaptureFixture[str]) -> None:
    """--raw prints the packet as the game controller sent it; a colour or name given with it would be ignored."""
    with pytest.raises(SystemExit) as stop:
        main(["referee", "dump", "--raw", "--our-color", "blue", "--timeout", "1"])
    err = capsys.readouterr().err
    assert (
        stop.value.code == 2 and "--our-color/--our-name: only without --raw" in err and err.count("\n") == 1
    )
