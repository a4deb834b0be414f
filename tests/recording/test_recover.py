"""``robostack log recover``: a recording cut anywhere becomes a finished, indexed file holding every message
that was flushed before the cut — no more, no fewer, bytes and times unchanged."""

from __future__ import annotations

import io
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Footer
from mcap.records import Message as McapMessage
from mcap.stream_reader import StreamReader, breakup_chunk

from robostack.cli import main
from robostack.model.world import TeamColor
from robostack.recording import Recorder, TeamRecorder
from robostack.recording.recover import recover
from robostack.recording.summary import summarize
from sim.runner import MATCHES, InProcessMatch, MatchOptions

Message = tuple[str, int, int, bytes]  # topic, log time, publish time, data


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    """A finished recording of a short 2v2, both teams, flushed often (many chunks). Any prefix of it is what
    a kill at that moment leaves on disk: the writer only appends."""
    path = tmp_path_factory.mktemp("recover") / "match.mcap"
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=0.6, seed=3)) as match:
        recorder = Recorder(str(path), clock=match._clock, flush_interval=0.05, chunk_size=16_384)
        teams = [
            TeamRecorder(
                recorder, match.pipelines[color], clock=match._clock, prefix=f"/{color.name.lower()}"
            ).attach()
            for color in (TeamColor.YELLOW, TeamColor.BLUE)
        ]
        match.run()
        for team in teams:
            team.detach()
        recorder.close()
    return path.read_bytes()


def _chunks(data: bytes) -> list[tuple[int, int, list[Message]]]:
    """Each whole chunk of ``data``: its first and end byte offsets and its messages (a cut one is left out)."""
    stream = io.BytesIO(data)
    topics: dict[int, str] = {}
    chunks = []
    start = stream.tell()
    records = StreamReader(stream, emit_chunks=True).records
    try:
        for record in records:
            if isinstance(record, Chunk):
                messages = []
                for inner in breakup_chunk(record, validate_crc=True):
                    if isinstance(inner, Channel):
                        topics[inner.id] = inner.topic
                    elif isinstance(inner, McapMessage):
                        messages.append(
                            (topics[inner.channel_id], inner.log_time, inner.publish_time, inner.data)
                        )
                chunks.append((start, stream.tell(), messages))
            if isinstance(record, Footer):
                break
            start = stream.tell()
    except Exception:  # a file cut by a kill: the record it ends in
        pass
    return chunks


def _flushed_before(chunks: list[tuple[int, int, list[Message]]], cut: int) -> list[Message]:
    return [message for _, end, messages in chunks if end <= cut for message in messages]


def _read_indexed(path: Path) -> list[Message]:
    with path.open("rb") as file:
        reader = make_reader(file)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        messages = [
            (channel.topic, message.log_time, message.publish_time, message.data)
            for _, channel, message in reader.iter_messages(log_time_order=False)
        ]
        assert summary.statistics.message_count == len(messages)
        assert bool(summary.chunk_indexes) is bool(messages)
    return messages


def _indexed(path: Path) -> bool:
    """Whether ``mcap``'s indexed reader finds a summary (on a cut file it fails on the bytes it takes for
    a footer, or finds none)."""
    with path.open("rb") as file:
        try:
            return make_reader(file).get_summary() is not None
        except McapError:
            return False


def test_the_fixture_has_many_chunks(recording: bytes) -> None:
    assert len(_chunks(recording)) >= 8


@pytest.mark.parametrize("where", [0.03, 0.25, 0.5, 0.77, 0.99])
def test_a_cut_inside_a_chunk_keeps_every_chunk_before_it(
    recording: bytes, tmp_path: Path, where: float
) -> None:
    chunks = _chunks(recording)
    first, end, _ = chunks[int(where * (len(chunks) - 1))]
    for cut in (first + 1, (first + end) // 2, end - 1, end):  # its opcode, its middle, its last byte, whole
        broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
        broken.write_bytes(recording[:cut])
        recovery = recover(broken, fixed)
        expected = _flushed_before(chunks, cut)
        assert _read_indexed(fixed) == expected
        assert recovery.total == len(expected) and not recovery.end.finished
        assert recovery.end.size == cut and recovery.end.whole_until <= cut
        assert summarize(broken).messages == len(expected)  # log info agrees, cut mid-chunk too


def test_a_cut_in_the_summary_or_at_the_start(recording: bytes, tmp_path: Path) -> None:
    chunks = _chunks(recording)
    everything = _flushed_before(chunks, len(recording))
    assert len(everything) == sum(len(messages) for _, _, messages in chunks)
    broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
    for cut, expected in ((len(recording) - 20, everything), (8, []), (12, []), (len(recording), everything)):
        broken.write_bytes(recording[:cut])
        recovery = recover(broken, fixed)
        assert _read_indexed(fixed) == expected
        assert recovery.end.finished is (cut == len(recording))


def test_recovering_is_deterministic_and_keeps_the_schemas(recording: bytes, tmp_path: Path) -> None:
    broken = tmp_path / "broken.mcap"
    broken.write_bytes(recording[: len(recording) * 2 // 3])
    recover(broken, tmp_path / "a.mcap")
    recover(broken, tmp_path / "b.mcap")
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()
    with io.BytesIO(recording) as original, (tmp_path / "a.mcap").open("rb") as fixed:
        before, after = make_reader(original).get_summary(), make_reader(fixed).get_summary()
        assert before is not None and after is not None
        schemas = {(s.name, s.encoding, s.data) for s in before.schemas.values()}
        assert {(s.name, s.encoding, s.data) for s in after.schemas.values()} == schemas
        channels = {
            (c.topic, c.message_encoding, before.schemas[c.schema_id].name) for c in before.channels.values()
        }
        recovered = {
            (c.topic, c.message_encoding, after.schemas[c.schema_id].name) for c in after.channels.values()
        }
        assert recovered == channels


def test_log_recover_reports_what_it_salvaged(
    recording: bytes, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    chunks = _chunks(recording)
    cut = (chunks[5][0] + chunks[5][1]) // 2
    broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
    broken.write_bytes(recording[:cut])
    expected = _flushed_before(chunks, cut)
    assert main(["log", "recover", str(broken), "-o", str(fixed), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (
        report["finished"] is False
        and report["size"] == cut
        and report["cut"] == "the file ends inside a record"
    )
    assert report["salvaged_bytes"] == chunks[5][0] and report["lost_bytes"] == cut - chunks[5][0]
    assert report["messages"] == len(expected)
    counts: dict[str, int] = {}
    for topic, *_ in expected:
        counts[topic] = counts.get(topic, 0) + 1
    assert {topic: n for topic, n in report["topics"].items() if n} == counts
    assert main(["log", "recover", str(broken), "-o", str(fixed)]) == 0
    text = capsys.readouterr().out
    assert f"cut at byte {cut}" in text and f"{len(expected)} messages" in text and "/yellow/world" in text
    assert main(["log", "info", str(fixed), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["finished"] is True and info["messages"] == len(expected)


@pytest.mark.parametrize("where", ["chunk", "magic"])
def test_a_cut_between_records_is_reported_as_losing_nothing(
    recording: bytes, tmp_path: Path, capsys: pytest.CaptureFixture[str], where: str
) -> None:
    cut = _chunks(recording)[5][1] if where == "chunk" else 8  # after a whole chunk; after the magic alone
    broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
    broken.write_bytes(recording[:cut])
    assert main(["log", "recover", str(broken), "-o", str(fixed), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["finished"] is report["source_finished"] is False
    assert (report["size"], report["salvaged_bytes"], report["lost_bytes"]) == (cut, cut, 0)
    assert report["cut"] == "the file ends where a record would begin, with no summary or footer"
    assert main(["log", "recover", str(broken), "-o", str(fixed)]) == 0
    source, output = capsys.readouterr().out.splitlines()[:2]
    assert source == (
        f"{broken}: not finished, cut at byte {cut}: salvaged every record, lost nothing "
        "(the file ends where a record would begin, with no summary or footer)"
    )
    assert output.startswith(f"{fixed}: ") and output.endswith(", finished and indexed")


def test_log_recover_refuses_with_one_line_naming_the_file(
    recording: bytes, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = tmp_path / "broken.mcap"
    broken.write_bytes(recording[:1000])
    not_mcap = tmp_path / "notes.txt"
    not_mcap.write_text("hello, not a recording\n")
    missing = tmp_path / "missing.mcap"
    unwritable = tmp_path / "no" / "such" / "dir.mcap"
    cases = [
        ([str(missing), "-o", str(tmp_path / "x.mcap")], str(missing)),
        ([str(not_mcap), "-o", str(tmp_path / "x.mcap")], str(not_mcap)),
        ([str(broken), "-o", str(unwritable)], str(unwritable)),
        ([str(broken), "-o", str(broken)], str(broken)),
    ]
    for args, named in cases:
        assert main(["log", "recover", *args]) == 2
        captured = capsys.readouterr()
        lines = captured.err.strip().splitlines()
        assert len(lines) == 1 and named in lines[0], captured.err
    assert broken.read_bytes() == recording[:1000]  # -o the input itself: refused before it is truncated


def test_a_recording_killed_by_sigkill_is_recovered(tmp_path: Path) -> None:
    """``robostack sim --record`` killed outright mid-match: the file has no summary; recovered, it has an
    index and every message of the chunks that were on disk."""
    path, fixed = tmp_path / "killed.mcap", tmp_path / "fixed.mcap"
    command = [
        sys.executable,
        "-m",
        "robostack.cli",
        "sim",
        "--match",
        "2v2",
        "--duration",
        "600",
        "--record",
    ]
    process = subprocess.Popen([*command, str(path)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 30
        while not (
            path.exists() and path.stat().st_size > 200_000
        ):  # several flushes (one per 0.5 s of sim time)
            assert process.poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
    finally:
        process.send_signal(signal.SIGKILL)
        process.wait()
    data = path.read_bytes()
    assert not _indexed(path)  # the kill left it without a footer and a summary
    recovery = recover(path, fixed)
    assert not recovery.end.finished and recovery.total > 0
    assert _read_indexed(fixed) == _flushed_before(_chunks(data), len(data))
