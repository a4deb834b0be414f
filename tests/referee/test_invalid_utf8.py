"""A Referee packet whose strings are not UTF-8 (proto2 lets a sender do it; upb hands back ``bytes``).

The packet is kept, its strings repaired with U+FFFD and the repaired fields named, so the pipeline counts
``referee_invalid_utf8`` and still obeys the command; ``referee dump`` prints it as text and JSON.
"""

from __future__ import annotations

import json

import pytest

from robostack.cli import main
from robostack.model.game import GamePhase
from robostack.model.world import TeamColor
from robostack.pipeline import PipelineConfig, TeamPipeline
from robostack.referee.codec import decode_referee, encode_referee
from robostack.referee.messages import GameEvent, RefereeCommand, RefereeMessage, Stage, TeamInfo
from robostack.referee.state_machine import GameStateConfig
from robostack.soccer.simple_teams import IdleTeam
from tests.loopback import free_udp_port, sending

BAD = b"\xff\xfe\xc0"  # no UTF-8 sequence starts with 0xff, 0xfe or 0xc0


def garbled(command: RefereeCommand = RefereeCommand.HALT, counter: int = 1) -> bytes:
    """A packet whose yellow name, source identifier, status message and event origin are not UTF-8."""
    message = RefereeMessage(
        packet_timestamp=1000.0,
        stage=Stage.NORMAL_FIRST_HALF,
        command=command,
        command_counter=counter,
        command_timestamp=1000.0,
        yellow=TeamInfo("YYYY"),
        blue=TeamInfo("Blues"),
        source_identifier="SSSS",
        status_message="MMMM",
        game_events=(GameEvent(type="GOAL", origin=("OOOO",)),),
    )
    datagram = encode_referee(message)
    for placeholder in (b"YYYY", b"SSSS", b"MMMM", b"OOOO"):
        datagram = datagram.replace(placeholder, BAD + b"x")
    return datagram


def test_decode_repairs_every_string_and_names_the_fields() -> None:
    message = decode_referee(garbled())
    assert message.yellow.name == "\ufffd\ufffd\ufffdx" and message.blue.name == "Blues"
    assert message.source_identifier == message.status_message == "\ufffd\ufffd\ufffdx"
    assert message.game_events[0].origin == ("\ufffd\ufffd\ufffdx",)
    assert message.invalid_text == (
        "yellow.name",
        "source_identifier",
        "status_message",
        "game_events[0].origin",
    )
    assert decode_referee(encode_referee(message)).invalid_text == ()  # repaired text is valid UTF-8
    assert decode_referee(garbled()) == message  # the same bytes give the same text: no restart seen


def test_the_pipeline_counts_the_repair_and_still_obeys_the_command() -> None:
    for config in (GameStateConfig(our_color=TeamColor.YELLOW), GameStateConfig(our_name="Blues")):
        stack = TeamPipeline(PipelineConfig(config, robot_ids=(0, 1)), IdleTeam())
        stack.referee(garbled(RefereeCommand.STOP), 0.0)
        tick = stack.tick(0.01)
        assert stack.stats["referee_invalid_utf8"] == 1
        assert tick.game.phase is GamePhase.STOP


def test_referee_dump_prints_a_garbled_packet_as_text_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    for extra in (["--json"], []):
        port = free_udp_port()
        argv = ["referee", "dump", "--address", "127.0.0.1", "--port", str(port), "--frames", "1"]
        with sending(port, [garbled()]):
            code = main([*argv, "--timeout", "10", "--raw", *extra])
        captured = capsys.readouterr()
        assert code == 0, captured.err
        if extra:
            line = json.loads(captured.out.splitlines()[-1])
            assert line["yellow"]["name"] == "\ufffd\ufffd\ufffdx" and "yellow.name" in line["invalid_text"]
        else:
            assert "\ufffd\ufffd\ufffdx" in captured.out
