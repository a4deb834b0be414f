"""``robostack replay`` on a converted SSL log: our stack plays the logged datagrams as the team we say we are,
one tick per camera frame (at most 100 Hz); ``-o`` writes a recording that ``--check`` replays identically;
``--check`` on the log itself has nothing to compare with (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from robostack.recording.convert import convert
from robostack.replay.inputs import with_ticks
from robostack.replay.log import Event, TeamLog
from robostack.ssllog import LogWriter, MessageType
from tests.replay.conftest import run

T0 = 1_700_000_000_000_000_000  # ns: a competition's receive times are Unix times
KINDS = {
    "/yellow/vision/wrapper": MessageType.SSL_VISION_2014,
    "/yellow/referee": MessageType.SSL_REFBOX_2013,
}


@pytest.fixture(scope="module")
def converted(recording: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The datagrams yellow's stack received in the first 3 s of the recorded match, as an official SSL log
    (LogWriter), converted by ``log convert``: what a competition log gives."""
    folder = tmp_path_factory.mktemp("converted")
    log = folder / "match.log"
    with open(recording, "rb") as file, LogWriter(log) as writer:
        for _, channel, message in make_reader(file).iter_messages(topics=list(KINDS), log_time_order=False):
            if message.log_time <= 3_000_000_000:
                writer.write(T0 + message.log_time, KINDS[channel.topic], message.data)
    convert(log, folder / "match.mcap")
    return folder / "match.mcap"


def test_our_stack_plays_a_converted_log_and_its_recording_replays_identically(
    converted: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    played = tmp_path / "played.mcap"
    code, out, err = run(capsys, str(converted), "--team", "yellow", "-o", str(played), "--json")
    assert code == 0, out + err
    report = json.loads(out)
    (team,) = report["teams"]
    assert report["inputs_only"] is True and report["we"] == "yellow"
    assert 150 < team["ticks"] <= 300  # one per camera frame, at most 100 Hz, over 3 s
    assert team["decided_ticks"] == team["ticks"] and team["our_color"] == "yellow"
    assert "goalkeeper" in team["ea_share"] and abs(sum(team["ea_share"].values()) - 1) < 1e-9
    assert report["output"]["messages"] > 0 and report["output"]["dropped"] == 0
    with open(played, "rb") as file:
        times = {channel.topic: message.log_time for _, channel, message in make_reader(file).iter_messages()}
    assert times["/config"] >= T0  # within the log's span (Unix times), not at 0: a 54-year file

    code, out, err = run(capsys, str(played), "--check")
    assert code == 0, out + err
    assert f"team: identical {team['ticks']}/{team['ticks']} ticks, close identical" in out


def test_the_text_report_and_a_team_named_by_the_referee(
    converted: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, str(converted), "--team-name", "robostack yellow", "--to", "2")
    assert code == 0, out
    assert "datagrams only (a converted SSL log): our stack played the team named 'robostack yellow'" in out
    assert "decided, as yellow) under " in out and "team: EA share: " in out
    code, out, err = run(capsys, str(converted), "--team-name", "Nobody", "--to", "2")
    assert code == 2 and out == "", out + err
    assert len(err.strip().splitlines()) == 1, err
    expected = "--team-name: expected a team the log's referee names ('robostack yellow', 'robostack blue')"
    assert f"{expected}, got 'Nobody'" in err, err
    code, out, _ = run(capsys, str(converted), "--team-name", "  ROBOSTACK Blue ", "--to", "0.5")
    assert code == 0 and "decided, as blue) under " in out, out  # matched as the game state matches it


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--check"], "--check: expected a recording of our stack"),
        (["--order", "paper.toml"], "--team: expected exactly one of --team yellow|blue or --team-name NAME"),
        (["--team", "blue", "--team-name", "Blue"], "--team: expected exactly one of"),
        (
            ["--team", "yellow", "--from", "10"],
            "--from: expected a window with a recorded tick (team's ticks: 0 to",
        ),
    ],
)
def test_what_a_converted_log_cannot_do_is_one_line_and_exit_2(
    converted: Path, capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    code, out, err = run(capsys, str(converted), *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1, err
    assert expected in err, err


def test_a_tick_follows_a_camera_frame_at_most_every_10_ms() -> None:
    ms = 1_000_000
    events = [Event("/vision/wrapper", t * ms, b"") for t in (0, 4, 10, 12, 25)]
    events.insert(2, Event("/referee", 5 * ms, b""))
    ticked = with_ticks(TeamLog("", events=events))
    marks = [event.log_time // ms for event in ticked.events if event.topic == "/world"]
    assert marks == [0, 10, 25]
    assert ticked.marks == {"/world": 3}
    assert [event.topic for event in ticked.events][:4] == [
        "/vision/wrapper",
        "/world",
        "/vision/wrapper",
        "/referee",
    ]
