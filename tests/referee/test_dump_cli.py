"""``robostack referee dump`` over loopback, with a bounded sender in the test."""

from __future__ import annotations

import json

import pytest

from robostack.cli import main
from robostack.referee.codec import encode_referee
from robostack.referee.messages import Command, RefereeMessage, Stage, TeamInfo
from tests.loopback import free_udp_port, sending

MESSAGE = RefereeMessage(
    packet_timestamp=1_700_000_000.5,
    stage=Stage.NORMAL_SECOND_HALF,
    command=Command.BALL_PLACEMENT_BLUE,
    command_counter=12,
    command_timestamp=1_700_000_000.0,
    yellow=TeamInfo("TIGERs Mannheim", 1),
    blue=TeamInfo("ER-Force", 2),
    designated_position=(1.5, -2.0),
    next_command=Command.DIRECT_FREE_BLUE,
)


def test_referee_dump_prints_decoded_packets_as_json_lines(capsys: pytest.CaptureFixture[str]) -> None:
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


def test_referee_dump_text(capsys: pytest.CaptureFixture[str]) -> None:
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
                ]
            )
            == 0
        )
    out = capsys.readouterr().out
    assert "BALL_PLACEMENT_BLUE#12 at (+1.500,-2.000)" in out and "TIGERs Mannheim 1:2 ER-Force" in out
