"""``robostack log info`` on an MCAP recording: finished, and cut short by a kill."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.recording import Recorder, channels
from tests.recording.test_recorder import ManualClock, _wait_for, referee_datagram, wrapper_datagram


def _record(path: Path, *, finish: bool) -> Path:
    """Three vision datagrams and one Referee over 2 s; unfinished: the file as a kill after a flush leaves it."""
    clock = ManualClock()
    recorder = Recorder(str(path), clock=clock, flush_interval=0.5)
    vision = recorder.channel("/vision/wrapper", channels()["/vision/wrapper"])
    referee = recorder.channel("/referee", channels()["/referee"])
    for t in (0.5, 1.5, 2.5):
        recorder.record(vision, round(t * 1e9), wrapper_datagram())
    recorder.record(referee, 1_000_000_000, referee_datagram())
    _wait_for(lambda: recorder.written == 4)
    flushed = (
        recorder.flushes
    )  # the chunks that ended by log time; the last one ends when the stream is quiet
    clock.t = 10.0
    _wait_for(lambda: recorder.flushes > flushed)
    if finish:
        recorder.close()
        return path
    cut = path.with_name("cut.mcap")
    shutil.copyfile(path, cut)
    recorder.close()
    return cut


@pytest.mark.parametrize("finish", [True, False], ids=["finished", "cut"])
def test_log_info_reads_a_recording(tmp_path: Path, capsys: pytest.CaptureFixture[str], finish: bool) -> None:
    path = _record(tmp_path / "r.mcap", finish=finish)
    assert main(["log", "info", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert report["format"] == "mcap" and report["finished"] is finish
    assert report["messages"] == 4 and report["duration_s"] == pytest.approx(2.0)
    assert [(c["topic"], c["messages"], c["schema"]) for c in report["channels"]] == [
        ("/referee", 1, "Referee"),
        ("/vision/wrapper", 3, "SSL_WrapperPacket"),
    ]
    assert ("not finished" in captured.err) is not finish
    assert main(["log", "info", str(path)]) == 0
    text = capsys.readouterr().out
    assert (
        "MCAP, 4 messages, 2.000 s" in text
        and "/vision/wrapper" in text
        and "SSL_WrapperPacket (protobuf)" in text
    )


def _ssl_log(path: Path) -> Path:
    from robostack.ssllog import LogWriter, MessageType

    with LogWriter(path) as writer:
        writer.write(7, MessageType.SSL_REFBOX_2013, referee_datagram())
    return path


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "empty.mcap: format: expected an MCAP file (magic \\x89MCAP0), got b''"),
        (b"\xcb\xfe" * 100, "empty.mcap: format: expected an MCAP file (magic \\x89MCAP0), got b'\\xcb\\xfe"),
    ],
    ids=["empty", "garbage"],
)
def test_a_broken_mcap_file_is_blamed_as_mcap(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes, message: str
) -> None:
    path = tmp_path / "empty.mcap"
    path.write_bytes(content)
    assert main(["log", "info", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "SSL_LOG_FILE" not in err


def test_log_info_picks_the_format_by_the_content(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import gzip

    log = _ssl_log(tmp_path / "match.log")
    renamed = tmp_path / "match.mcap"  # a .log.gz renamed: gzip's magic says what it is
    renamed.write_bytes(gzip.compress(log.read_bytes()))
    assert main(["log", "info", str(renamed), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["messages"]["refbox2013"] == 1
    magic = tmp_path / "magic.mcap"  # the MCAP magic and nothing else: an MCAP file cut right after it
    magic.write_bytes(b"\x89MCAP0\r\n")
    assert main(["log", "info", str(magic), "--json"]) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert report["format"] == "mcap" and report["finished"] is False and report["messages"] == 0
    assert "not finished" in captured.err
