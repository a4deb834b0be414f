"""``robostack replay FILE.mcap --check`` on a recorded in-process match: identical tick for tick; a damaged or
incomplete recording is a named difference (exit 1), never a crash; a file that is no recording is exit 2."""

from __future__ import annotations

import base64
import json
from collections.abc import Callable
from pathlib import Path

import pytest
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import Writer

from tests.replay.conftest import TICKS, run

# (topic, index of the message on its topic, payload) -> the payload to write, or None to leave it out
Edit = Callable[[str, int, bytes], bytes | None]


def rewrite(source: Path, target: Path, edit: Edit, rename: Callable[[str], str] = str) -> Path:
    """A copy of ``source`` written with the mcap writer, each message passed through ``edit`` in file order,
    each topic through ``rename``."""
    counts: dict[str, int] = {}
    with open(source, "rb") as file_in, open(target, "wb") as file_out:
        writer = Writer(file_out, chunk_size=32_768)  # many chunks, as the recorder writes: a cut keeps most
        writer.start()
        schemas: dict[int, int] = {}
        channels: dict[int, tuple[int, str]] = {}
        for record in StreamReader(file_in, skip_magic=False).records:
            if isinstance(record, Schema):
                schemas[record.id] = writer.register_schema(record.name, record.encoding, record.data)
            elif isinstance(record, Channel):
                channel = writer.register_channel(
                    rename(record.topic), record.message_encoding, schemas.get(record.schema_id, 0)
                )
                channels[record.id] = (channel, record.topic)
            elif isinstance(record, Message):
                channel, topic = channels[record.channel_id]
                index = counts[topic] = counts.get(topic, -1) + 1
                data = edit(topic, index, record.data)
                if data is not None:
                    writer.add_message(channel, record.log_time, data, record.publish_time)
        writer.finish()
    return target


def yellow_only(edit: Edit | None = None) -> Edit:
    """Blue's topics left out (its replay costs most of the time), the rest through ``edit``."""

    def only(topic: str, index: int, data: bytes) -> bytes | None:
        if topic.startswith("/blue/"):
            return None
        return data if edit is None else edit(topic, index, data)

    return only


def test_a_recorded_match_replays_identically(recording: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, str(recording), "--check")
    assert code == 0, out
    assert f"yellow: identical {TICKS}/{TICKS} ticks, close identical" in out
    assert f"blue: identical {TICKS}/{TICKS} ticks, close identical" in out
    assert "recorded s per wall s" in out


def test_json_says_the_same(recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    copy = rewrite(recording, tmp_path / "yellow.mcap", yellow_only())
    code, out, _ = run(capsys, str(copy), "--check", "--json")
    report = json.loads(out)
    assert code == 0
    assert report["identical"] is True
    assert [(team["team"], team["identical_ticks"], team["ticks"]) for team in report["teams"]] == [
        ("yellow", TICKS, TICKS)
    ]
    assert report["speed"] > 0


def test_a_flipped_byte_names_its_tick(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def flip(topic: str, index: int, data: bytes) -> bytes:
        if topic != "/yellow/radio/tx" or index != 199:  # the frame of tick 200, t = 1.99 s
            return data
        message = json.loads(data)
        frame = bytearray(base64.b64decode(message["data"]))
        frame[6] ^= 0x01
        message["data"] = base64.b64encode(bytes(frame)).decode()
        return json.dumps(message).encode()

    damaged = rewrite(recording, tmp_path / "flipped.mcap", yellow_only(flip))
    code, out, _ = run(capsys, str(damaged), "--check")
    assert code == 1, out
    assert f"yellow: identical {TICKS - 1}/{TICKS} ticks, close identical" in out
    assert "yellow: first difference at tick 200 (t = 1.990 s): byte 6:" in out
    assert "recorded frame: does not decode" in out


def test_a_one_team_file_under_no_prefix(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The field daemon's file: one team, the issue's bare topics."""
    bare = rewrite(
        recording, tmp_path / "bare.mcap", yellow_only(), rename=lambda t: t.removeprefix("/yellow")
    )
    code, out, _ = run(capsys, str(bare), "--check")
    assert code == 0, out
    assert f"team: identical {TICKS}/{TICKS} ticks, close identical" in out


@pytest.mark.parametrize("removed", ["/yellow/referee", "/yellow/vision/wrapper"])
def test_a_missing_input_is_a_difference_not_a_crash(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], removed: str
) -> None:
    def without(topic: str, index: int, data: bytes) -> bytes | None:
        return None if topic == removed else data

    incomplete = rewrite(recording, tmp_path / "incomplete.mcap", yellow_only(without))
    code, out, err = run(capsys, str(incomplete), "--check")
    assert code == 1, out + err
    assert "yellow: first difference at tick " in out
    assert "Traceback" not in err


def test_a_file_that_is_no_recording_is_one_line_and_exit_2(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "text.mcap").write_text("not mcap\n")
    no_config = rewrite(recording, tmp_path / "no_config.mcap", yellow_only(_without_config))
    for path, expected in [
        (tmp_path / "missing.mcap", "file: expected a readable MCAP file"),
        (tmp_path / "text.mcap", "format: expected an MCAP file"),
        (no_config, "/yellow/config: expected the team's recorded configuration"),
    ]:
        code, out, err = run(capsys, str(path), "--check")
        assert code == 2, (path, out, err)
        assert out == ""
        assert len(err.strip().splitlines()) == 1, err
        assert str(path) in err and expected in err, err


def _without_config(topic: str, index: int, data: bytes) -> bytes | None:
    return None if topic.endswith("/config") else data


def test_without_check_there_is_nothing_to_do(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        run(capsys, "some.mcap")
    assert exit_.value.code == 2
    assert "--check" in capsys.readouterr().err


def test_from_and_to_compare_a_window(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    copy = rewrite(recording, tmp_path / "yellow.mcap", yellow_only())
    code, out, _ = run(capsys, str(copy), "--check", "--from", "1.005", "--to", "2.005")
    assert code == 0, out
    assert "yellow: identical 100/100 ticks, close not compared (--to)" in out


def test_a_missing_stop_frame_is_a_difference_at_the_close(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def without_last_stop(topic: str, index: int, data: bytes) -> bytes | None:
        return None if topic == "/yellow/radio/tx" and index == TICKS + 2 else data  # the third stop frame

    damaged = rewrite(recording, tmp_path / "two_stops.mcap", yellow_only(without_last_stop))
    code, out, _ = run(capsys, str(damaged), "--check")
    assert code == 1, out
    assert f"yellow: identical {TICKS}/{TICKS} ticks, close different" in out
    assert "yellow: first difference at the close (t = 5.000 s): recorded 2 frames, replayed 3 frames" in out


def test_a_killed_recording_replays_up_to_its_cut(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    whole = rewrite(recording, tmp_path / "yellow.mcap", yellow_only()).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(whole[: len(whole) // 2])
    code, out, _ = run(capsys, str(cut), "--check")
    assert code == 0, out
    assert "not finished (killed?)" in out
    assert "close not recorded (file not finished)" in out
    ticks = int(out.split("yellow: identical ")[1].split("/")[0])
    assert 0 < ticks < TICKS


def _random_yellow(topic: str, index: int, data: bytes) -> bytes | None:
    if topic != "/yellow/config":
        return data
    document = json.loads(data)
    document["team"]["type"] = "robostack.soccer.simple_teams.RandomTeam"  # its seed is not recorded
    return json.dumps(document).encode()


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_team_no_replay_can_rebuild_is_one_line_and_exit_2_whatever_the_jobs(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], jobs: str
) -> None:
    """Checked before any team replays, in this process: a forked worker's error would be a traceback."""
    random = rewrite(recording, tmp_path / "random.mcap", _random_yellow)
    code, out, err = run(capsys, str(random), "--check", "--jobs", jobs)
    assert code == 2 and out == "", out + err
    assert len(err.strip().splitlines()) == 1, err
    assert "/yellow/config: team.type: expected a team a replay can rebuild" in err
    assert "RandomTeam" in err and "Traceback" not in err
    code, out, _ = run(capsys, str(random), "--check", "--team", "blue", "--jobs", jobs, "--to", "0.5")
    assert code == 0 and "blue: identical 51/51 ticks" in out, out


@pytest.mark.parametrize(
    ("window", "expected"),
    [
        (["--from", "100"], "--from: expected a window with a recorded tick (yellow's ticks: 0 to 4.990 s"),
        (["--from", "1.001", "--to", "1.005"], "--from/--to: expected a window with a recorded tick"),
    ],
)
def test_a_window_without_a_tick_is_one_line_and_exit_2(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], window: list[str], expected: str
) -> None:
    """Not ``identical 0/0 ticks`` and exit 0: nothing compared is no success."""
    copy = rewrite(recording, tmp_path / "yellow.mcap", yellow_only())
    code, out, err = run(capsys, str(copy), "--check", *window)
    assert code == 2 and out == "", out + err
    assert len(err.strip().splitlines()) == 1, err
    assert expected in err, err


def test_from_after_to_is_a_usage_error(recording: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        run(capsys, str(recording), "--check", "--from", "3", "--to", "1")
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert "--from/--to: expected --from S at or before --to S, got --from 3 after --to 1" in err, err
