"""``robostack log convert``: an official SSL log into a recording with our channels and schemas, the records'
times as log times, the kinds without a channel counted, a damaged log converted around its damage."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from robostack.cli import main
from robostack.proto import ssl_vision_wrapper_legacy_pb2 as legacy_pb2
from robostack.recording import channels
from robostack.recording.convert import convert
from robostack.recording.schemas import legacy_vision
from robostack.ssllog import LogWriter, MessageType
from robostack.vision.codec import decode_vision
from tests.recording.test_recorder import _message_class, referee_datagram, wrapper_datagram

T0 = 1_700_000_000_000_000_000  # ns: a competition's receive times are Unix times


def _legacy_geometry() -> bytes:
    packet = legacy_pb2.SSL_WrapperPacket()
    size = packet.geometry.field
    for name, value in {
        "line_width": 10,
        "field_length": 6050,
        "field_width": 4050,
        "boundary_width": 250,
        "referee_width": 425,
        "goal_width": 700,
        "goal_depth": 180,
        "goal_wall_width": 20,
        "center_circle_radius": 500,
        "defense_radius": 800,
        "defense_stretch": 350,
        "free_kick_from_defense_dist": 200,
        "penalty_spot_from_field_line_dist": 750,
        "penalty_line_from_spot_dist": 400,
    }.items():
        setattr(size, name, value)
    return packet.SerializeToString()


def _log(path: Path) -> list[tuple[str, int, bytes]]:
    """A small competition log: every kind of record; the (topic, log time, bytes) a conversion must give."""
    vision, referee, legacy = wrapper_datagram(), referee_datagram(), _legacy_geometry()
    expected = []
    with LogWriter(path) as writer:
        for step in range(20):
            t = T0 + step * 16_000_000
            writer.write(t, MessageType.SSL_VISION_2014, vision)
            expected.append(("/vision/wrapper", t, vision))
            if step % 5 == 0:
                writer.write(t + 1, MessageType.SSL_REFBOX_2013, referee)
                expected.append(("/referee", t + 1, referee))
                writer.write(t + 2, MessageType.SSL_VISION_TRACKER_2020, b"\x0a\x01x")
        writer.write(
            T0 + 400_000_000, MessageType.SSL_VISION_2010, vision
        )  # detection only: a modern wrapper
        expected.append(("/vision/wrapper", T0 + 400_000_000, vision))
        writer.write(T0 + 400_000_001, MessageType.SSL_VISION_2010, legacy)
        expected.append(("/vision/legacy", T0 + 400_000_001, legacy))
        writer.write(T0 + 400_000_002, MessageType.UNKNOWN, referee)  # settled by parsing: a Referee
        expected.append(("/referee", T0 + 400_000_002, referee))
        writer.write(T0 + 400_000_003, MessageType.BLANK, b"")
        writer.write(T0 + 400_000_004, 42, b"from a newer recorder")
    return expected


def _messages(path: Path) -> list[tuple[str, int, bytes]]:
    with path.open("rb") as file:
        reader = make_reader(file)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None  # finished and indexed
        return [
            (channel.topic, message.log_time, message.data)
            for _, channel, message in reader.iter_messages(log_time_order=False)
        ]


def test_a_log_becomes_our_channels_with_our_schemas(tmp_path: Path) -> None:
    log, out = tmp_path / "match.log", tmp_path / "match.mcap"
    expected = _log(log)
    conversion = convert(log, out)
    assert _messages(out) == expected
    assert conversion.records == 33 and conversion.total == len(expected)
    assert dict(conversion.without_channel) == {"vision_tracker2020": 4, "blank": 1, "type 42": 1}
    assert conversion.guessed == 1 and conversion.gaps == 0 and conversion.truncated_at is None
    with out.open("rb") as file:
        summary = make_reader(file).get_summary()
    assert summary is not None
    ours = {**channels(), "/vision/legacy": legacy_vision()}
    for channel in summary.channels.values():
        schema, spec = summary.schemas[channel.schema_id], ours[channel.topic]
        assert (channel.message_encoding, schema.name, schema.encoding, schema.data) == (
            spec.message_encoding,
            spec.schema_name,
            spec.schema_encoding,
            spec.schema_data,
        )
    # What replay will do with it: the recorded schema decodes the datagrams, and so does the stack's decoder.
    for topic, _, data in expected:
        spec = ours[topic]
        assert _message_class(spec.schema_name, spec.schema_data).FromString(data).IsInitialized()
        if topic == "/vision/wrapper":
            assert decode_vision(data).detection is not None


def test_converting_twice_gives_the_same_bytes(tmp_path: Path) -> None:
    log = tmp_path / "match.log"
    _log(log)
    convert(log, tmp_path / "a.mcap")
    convert(log, tmp_path / "b.mcap")
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()


@pytest.mark.parametrize("name", ["damaged.log", "damaged.log.gz"])
def test_a_damaged_log_is_converted_around_the_damage(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    """A flipped bit in a size field costs that record (skipped bytes reported); a cut tail costs the record
    it cut."""
    plain = tmp_path / "plain.log"
    expected = _log(plain)
    data = bytearray(plain.read_bytes())
    size = len(wrapper_datagram())
    data[16 + 16 + size + 12] ^= 0x40  # the size of the second record (the first Referee)
    damaged = bytes(data[:-5])  # and the last record (type 42) cut
    path = tmp_path / name
    path.write_bytes(gzip.compress(damaged) if name.endswith("gz") else damaged)
    out = tmp_path / "damaged.mcap"
    assert main(["log", "convert", str(path), "-o", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert _messages(out) == [expected[0], *expected[2:]]  # the Referee of the flipped size is lost
    assert report["skipped"] == {"gaps": 1, "bytes": 16 + len(referee_datagram())}
    assert report["truncated_at"] is not None and report["messages"] == len(expected) - 1
    assert report["without_channel"] == {"blank": 1, "vision_tracker2020": 4}
    assert "corrupt: skipped" in captured.err and "truncated at byte" in captured.err
    assert main(["log", "convert", str(path), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "not converted (no channel): 1 blank, 4 vision_tracker2020" in text and "/vision/legacy" in text
    assert f"{len(expected) - 1} messages" in text


def test_log_convert_refuses_with_one_line_naming_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "match.log"
    _log(log)
    not_a_log = tmp_path / "notes.txt"
    not_a_log.write_text("hello\n")
    missing, unwritable = tmp_path / "missing.log", tmp_path / "no" / "dir" / "x.mcap"
    for args, named in (
        ([str(missing), "-o", str(tmp_path / "x.mcap")], str(missing)),
        ([str(not_a_log), "-o", str(tmp_path / "x.mcap")], str(not_a_log)),
        ([str(log), "-o", str(unwritable)], str(unwritable)),
        ([str(log), "-o", str(log)], str(log)),
    ):
        assert main(["log", "convert", *args]) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and named in lines[0], lines
    assert log.read_bytes().startswith(b"SSL_LOG_FILE")  # -o the log itself: refused before it is truncated
