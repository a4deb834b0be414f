"""SSL log files: golden bytes, plain and gzip round trips, the index, truncation salvage, wrong files."""

from __future__ import annotations

import gzip
import json
import struct
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.cli import main
from robostack.errors import ConfigError
from robostack.referee.codec import encode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage, TeamInfo
from robostack.ssllog import LogFormatError, LogReader, LogRecord, LogWriter, MessageType

HEADER = b"SSL_LOG_FILE\x00\x00\x00\x01"


def _record(timestamp_ns: int, kind: int, payload: bytes) -> bytes:
    return struct.pack(">qii", timestamp_ns, kind, len(payload)) + payload


def test_a_hand_built_file_reads_back_big_endian(tmp_path: Path) -> None:
    path = tmp_path / "golden.log"
    path.write_bytes(HEADER + _record(1_700_000_000_000_000_001, 4, b"\x0a\x00") + _record(-5, 3, b""))
    with LogReader(path) as reader:
        records = list(reader)
    assert records == [
        LogRecord(1_700_000_000_000_000_001, MessageType.SSL_VISION_2014, b"\x0a\x00"),
        LogRecord(-5, MessageType.SSL_REFBOX_2013, b""),
    ]
    assert not reader.truncated


def test_the_writer_writes_exactly_the_documented_bytes(tmp_path: Path) -> None:
    path = tmp_path / "out.log"
    with LogWriter(path) as writer:
        writer.write(7, MessageType.SSL_VISION_2014, b"abc")
        writer.write(8, 99, b"")  # a type newer than us is written and read back as its number
    assert path.read_bytes() == HEADER + _record(7, 4, b"abc") + _record(8, 99, b"")
    with LogReader(path) as reader:
        assert [record.type for record in reader] == [MessageType.SSL_VISION_2014, 99]


records_st = st.lists(
    st.builds(
        LogRecord,
        timestamp_ns=st.integers(-(2**63), 2**63 - 1),
        type=st.sampled_from(list(MessageType)[:6]),
        payload=st.binary(max_size=300),
    ),
    max_size=20,
)


@pytest.mark.parametrize("name", ["match.log", "match.log.gz"])
@given(records=records_st)
def test_records_survive_a_file_plain_and_gzip(
    tmp_path_factory: pytest.TempPathFactory, name: str, records: list[LogRecord]
) -> None:
    path = tmp_path_factory.mktemp("log") / name
    with LogWriter(path) as writer:
        for record in records:
            writer.write_record(record)
    if name.endswith(".gz"):
        assert gzip.decompress(path.read_bytes()).startswith(
            HEADER
        )  # the whole file is gzip, header included
    with LogReader(path) as reader:
        assert list(reader) == records
        assert reader.records_read == len(records) and not reader.truncated


def test_filtering_by_type_skips_the_others(tmp_path: Path) -> None:
    path = tmp_path / "mixed.log.gz"
    with LogWriter(path) as writer:
        for index in range(10):
            writer.write(
                index,
                MessageType.SSL_VISION_2014 if index % 3 else MessageType.SSL_REFBOX_2013,
                bytes([index]),
            )
    with LogReader(path) as reader:
        got = list(reader.records(types=[MessageType.SSL_REFBOX_2013]))
    assert [record.payload for record in got] == [b"\x00", b"\x03", b"\x06", b"\x09"]


def test_the_index_lists_every_record_offset(tmp_path: Path) -> None:
    path = tmp_path / "indexed.log"
    payloads = [b"a" * 5, b"", b"b" * 300]
    with LogWriter(path, index=True) as writer:
        for index, payload in enumerate(payloads):
            writer.write(index + 1, MessageType.SSL_VISION_2014, payload)
    data = path.read_bytes()
    assert data.endswith(b"INDEXED")
    seek_back = struct.unpack(">q", data[-15:-7])[0]
    assert seek_back == 16 + 8 * 3 + 15
    with LogReader(path) as reader:
        offsets = reader.index()
        assert offsets == [16, 16 + 16 + 5, 16 + 16 + 5 + 16]
        assert [reader.record_at(offset).payload for offset in offsets] == payloads
        records = list(reader)
    assert records[-1].type is MessageType.SSL_INDEX_2021 and records[-1].timestamp_ns == 0
    assert [record.payload for record in records[:-1]] == payloads


def test_an_unindexed_file_has_no_index_and_gzip_cannot_be_indexed(tmp_path: Path) -> None:
    path = tmp_path / "plain.log"
    LogWriter(path).close()
    with LogReader(path) as reader:
        assert reader.index() is None
    with pytest.raises(ConfigError, match="index"):
        LogWriter(tmp_path / "x.log.gz", index=True)


@pytest.mark.parametrize("name", ["cut.log", "cut.log.gz"])
def test_a_truncated_file_is_salvaged_up_to_the_last_whole_record(tmp_path: Path, name: str) -> None:
    whole = tmp_path / f"whole-{name}"
    rng = np.random.default_rng(3)  # incompressible payloads, so a cut in the gzip file cuts records too
    with LogWriter(whole) as writer:
        for index in range(50):
            writer.write(index, MessageType.SSL_VISION_2014, rng.bytes(100))
    data = whole.read_bytes()
    raw_size = 16 + 50 * 116
    for cut in (len(data) - 1, len(data) - 60, len(data) // 2):
        path = tmp_path / name
        path.write_bytes(data[:cut])
        with LogReader(path) as reader:
            records = list(reader)
        assert reader.truncated, cut
        assert 0 < len(records) <= 50  # cutting only the gzip trailer keeps every record
        assert [record.timestamp_ns for record in records] == list(range(len(records)))
        assert reader.truncated_at == 16 + 116 * len(records) <= raw_size


def test_a_file_cut_inside_the_record_header_is_salvaged(tmp_path: Path) -> None:
    path = tmp_path / "cut.log"
    path.write_bytes(HEADER + _record(1, 4, b"x") + _record(2, 4, b"y")[:10])
    with LogReader(path) as reader:
        assert [record.payload for record in reader] == [b"x"]
        assert reader.truncated and reader.truncated_at == 33


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        (
            "notes.log",
            b"hello, this is not a log file",
            "expected a SSL log file starting with 'SSL_LOG_FILE'",
        ),
        ("empty.log", b"", "SSL_LOG_FILE"),
        ("old.log", b"SSL_LOG_FILE\x00\x00\x00\x02", "expected format version 1, got 2"),
        ("empty.log.gz", b"", "expected a gzip-compressed SSL log file"),  # the name says gzip
        ("notes.log.gz", b"hello, this is not a log file", "expected a gzip-compressed SSL log file"),
    ],
)
def test_a_file_that_is_not_a_log_names_itself_and_the_expectation(
    tmp_path: Path, name: str, content: bytes, message: str
) -> None:
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(LogFormatError) as caught:
        LogReader(path)
    assert str(path) in str(caught.value) and message in str(caught.value)
    assert isinstance(caught.value, ValueError)


@pytest.mark.parametrize("name", ["plain.log.gz", "zipped.log", "zipped.mcap"])
def test_the_content_says_whether_a_log_is_compressed_whatever_its_name(tmp_path: Path, name: str) -> None:
    import gzip

    data = HEADER + _record(1, 4, b"x")
    path = tmp_path / name
    path.write_bytes(gzip.compress(data) if name.startswith("zipped") else data)
    with LogReader(path) as reader:
        assert reader.compressed is name.startswith("zipped")
        assert [record.payload for record in reader] == [b"x"]


def test_a_negative_record_size_is_a_corrupt_stretch_not_a_failure(tmp_path: Path) -> None:
    path = tmp_path / "bad.log"
    t = 1_700_000_000_000_000_000
    path.write_bytes(
        HEADER + _record(t, 4, b"x") + struct.pack(">qii", t + 1, 4, -3) + _record(t + 2, 4, b"z")
    )
    with LogReader(path) as reader:
        assert [record.payload for record in reader] == [b"x", b"z"]
        assert (reader.gaps, reader.skipped_bytes, reader.truncated) == (1, 16, False)


def _flip_one_bit(data: bytes, rng: np.random.Generator, start: int) -> bytes:
    flipped = bytearray(data)
    bit = int(rng.integers(start * 8, len(data) * 8))
    flipped[bit // 8] ^= 1 << (bit % 8)
    return bytes(flipped)


def _vision_like_log(path: Path, rng: np.random.Generator, records: int) -> list[bytes]:
    payloads = [rng.bytes(int(rng.integers(20, 400))) for _ in range(records)]
    with LogWriter(path) as writer:
        for index, payload in enumerate(payloads):
            writer.write(1_700_000_000_000_000_000 + index * 16_000_000, MessageType.SSL_VISION_2014, payload)
    return payloads


def test_one_flipped_size_bit_loses_one_record_not_the_rest(tmp_path: Path) -> None:
    path = tmp_path / "flip.log"
    payloads = _vision_like_log(path, np.random.default_rng(1), 200)
    data = bytearray(path.read_bytes())
    offset = 16 + sum(16 + len(payload) for payload in payloads[:50])  # the header of record 50
    data[offset + 12] ^= 0x40  # a high bit of its size: 16 kB more than the truth
    path.write_bytes(bytes(data))
    with LogReader(path) as reader:
        read = [record.payload for record in reader]
    assert read == payloads[:50] + payloads[51:]
    assert reader.gaps == 1 and reader.skipped_bytes == 16 + len(payloads[50]) and not reader.truncated


@pytest.mark.parametrize("name", ["flips.log", "flips.log.gz"])
def test_random_bit_flips_leave_most_records_readable(tmp_path: Path, name: str) -> None:
    """Seeded flips anywhere in the records (size, type, time or payload): each costs at most a few records."""
    rng = np.random.default_rng(7)
    path = tmp_path / name
    survived = []
    for _ in range(20):
        raw = tmp_path / "raw.log"
        payloads = _vision_like_log(raw, rng, 100)
        flipped = raw.read_bytes()
        for _ in range(3):
            flipped = _flip_one_bit(flipped, rng, start=16)
        path.write_bytes(gzip.compress(flipped) if name.endswith("gz") else flipped)
        with LogReader(path) as reader:
            read = {record.payload for record in reader}
        survived.append(sum(payload in read for payload in payloads) / len(payloads))
    assert np.mean(survived) > 0.95 and min(survived) > 0.9, survived


# --- robostack log info ---------------------------------------------------------------------------------------


def _referee(yellow: str, blue: str) -> bytes:
    return encode_referee(
        RefereeMessage(
            1.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 1, 1.0, TeamInfo(yellow), TeamInfo(blue)
        )
    )


def _match(path: Path, index: bool = False) -> None:
    with LogWriter(path, index=index) as writer:
        writer.write(1_000_000_000, MessageType.SSL_REFBOX_2013, _referee("TIGERs Mannheim", "ER-Force"))
        for step in range(5):
            writer.write(1_000_000_000 + step * 16_000_000, MessageType.SSL_VISION_2014, b"\x0a\x00")
        writer.write(1_100_000_000, MessageType.SSL_VISION_TRACKER_2020, b"")
        writer.write(3_500_000_000, MessageType.SSL_REFBOX_2013, _referee("TIGERs Mannheim", "KIKS"))
        writer.write(3_500_000_001, MessageType.SSL_REFBOX_2013, b"\xff\xff")  # garbage: counted, no team


def test_log_info_json_has_exactly_the_promised_keys(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "match.log"
    _match(path, index=True)
    assert main(["log", "info", str(path), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) == {"duration_s", "messages", "teams"}
    assert result["duration_s"] == pytest.approx(2.500000001)  # the index record (timestamp 0) does not count
    assert result["messages"] == {
        "blank": 0, "unknown": 0, "vision2010": 0, "refbox2013": 3, "vision2014": 5,
        "vision_tracker2020": 1, "index": 1,
    }  # fmt: skip
    assert result["teams"] == ["TIGERs Mannheim", "ER-Force", "KIKS"]


def test_log_info_text_and_a_truncated_gzip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "match.log.gz"
    _match(path)
    path.write_bytes(path.read_bytes()[:-12])  # lose the gzip trailer and the end of the stream
    assert main(["log", "info", str(path)]) == 0
    captured = capsys.readouterr()
    assert "truncated" in captured.err
    assert "vision2014" in captured.out and "TIGERs Mannheim" in captured.out


def test_log_info_on_a_wrong_file_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "notes.txt"
    path.write_text("not a log")
    assert main(["log", "info", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(path) in err and "SSL_LOG_FILE" in err
    assert main(["log", "info", str(tmp_path / "missing.log")]) == 2
    assert "missing.log" in capsys.readouterr().err


def test_a_filtered_read_of_a_truncated_file_still_reports_the_cut(tmp_path: Path) -> None:
    path = tmp_path / "cut.log"
    path.write_bytes(HEADER + _record(1, 3, b"ref") + _record(2, 4, b"vision payload")[:-3])
    with LogReader(path) as reader:
        assert [record.payload for record in reader.records(types=[MessageType.SSL_REFBOX_2013])] == [b"ref"]
        assert reader.truncated and reader.truncated_at == 16 + 19


def test_log_info_reports_a_corrupt_stretch_and_a_non_utf8_team_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "match.log"
    t = 1_700_000_000_000_000_000
    garbled = _referee("ABCD", "ER-Force").replace(b"ABCD", b"\xff\xfeAB")
    with LogWriter(path) as writer:
        writer.write(t, MessageType.SSL_REFBOX_2013, garbled)
        for step in range(5):
            writer.write(t + step, MessageType.SSL_VISION_2014, b"\x0a\x00")
    data = bytearray(path.read_bytes())
    data[16 + 16 + len(garbled) + 12] ^= 0x10  # the size of the first vision record
    path.write_bytes(bytes(data))
    assert main(["log", "info", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result["skipped"] == {"gaps": 1, "bytes": 18} and result["messages"]["vision2014"] == 4
    assert result["teams"] == ["\ufffd\ufffdAB", "ER-Force"] and "corrupt" in captured.err
    assert main(["log", "info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "18 bytes skipped in 1 stretches" in out and "\ufffd\ufffdAB" in out


@pytest.mark.parametrize("name", ["tail.log", "tail.log.gz"])
def test_a_record_before_megabytes_of_garbage_is_kept_whole(tmp_path: Path, name: str) -> None:
    """The scan for the next record reads on past the window's chunk; the record before it must survive."""
    t = 1_700_000_000_000_000_000
    raw = HEADER + _record(t, 4, b"kept" * 25) + b"\xff" * (3 << 20)
    path = tmp_path / name
    path.write_bytes(gzip.compress(raw) if name.endswith("gz") else raw)
    with LogReader(path) as reader:
        assert [record.payload for record in reader] == [b"kept" * 25]
    assert (reader.gaps, reader.skipped_bytes, reader.truncated) == (1, 3 << 20, False)


def test_a_stretch_of_zeros_after_a_corrupt_header_is_skipped_quickly(tmp_path: Path) -> None:
    """Zeros match the type and size bytes of a header at every position; the time's top byte does not."""
    t = 1_700_000_000_000_000_000
    corrupt = struct.pack(">qii", t + 1, 4, -7) + bytes(3 << 20)
    path = tmp_path / "zeros.log"
    path.write_bytes(HEADER + _record(t, 4, b"a" * 50) + corrupt + _record(t + 2, 4, b"b" * 50))
    with LogReader(path) as reader:
        assert [record.payload for record in reader] == [b"a" * 50, b"b" * 50]
    assert (reader.gaps, reader.skipped_bytes) == (1, len(corrupt))
