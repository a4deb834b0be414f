"""The whole system across processes: ``robostack sim serve --radio pty`` is the field, ``robostack run`` the
stack in a process of its own on 127.0.0.1 and the printed pty; the recording it writes replays identically,
survives a SIGKILL (``robostack log recover``) and is finished by a SIGTERM."""

from __future__ import annotations

import json
import select
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

import pytest
from mcap.reader import make_reader

from firmware_proto import RadioFrame, StreamDecoder
from tests.loopback import free_udp_port

ROBOSTACK = [sys.executable, "-m", "robostack.cli"]


def _line(stream: IO[str], timeout: float) -> str:
    """One line from a child's pipe, or "" after ``timeout`` s (never a test that hangs)."""
    ready, _, _ = select.select([stream], [], [], timeout)
    return stream.readline() if ready else ""


@contextmanager
def field(duration: float) -> Iterator[dict[str, Any]]:
    """``sim serve`` on free ports for ``duration`` s of sim time at real-time speed; yields its JSON line."""
    vision, referee = free_udp_port(), free_udp_port()
    argv = [*ROBOSTACK, "sim", "serve", "--radio", "pty", "--vision-port", str(vision), "--referee-port",
            str(referee), "--simulation-port", "0", "--speed", "1", "--duration", str(duration),
            "--camera", "ideal"]  # fmt: skip
    server = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert server.stdout is not None
        line = _line(server.stdout, 20.0)
        assert line, "sim serve printed no JSON line"
        yield json.loads(line)
    finally:
        if server.poll() is None:
            server.send_signal(signal.SIGINT)
        try:
            server.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.communicate(timeout=10)


def daemon(
    info: dict[str, Any], record: Path, *extra: str, who: tuple[str, ...] = ("--team", "yellow")
) -> subprocess.Popen[str]:
    argv = [*ROBOSTACK, "run", "--vision", f"udp://127.0.0.1:{info['vision']['port']}",
            "--referee", f"udp://127.0.0.1:{info['referee']['port']}", "--radio", info["radio"]["yellow"],
            *who, "--robots", "0,1", "--division", "B", "--record", str(record),
            "--status-json", "--status-interval", "0.5", *extra]  # fmt: skip
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _reports(process: subprocess.Popen[str], count: int) -> list[dict[str, Any]]:
    """The first ``count`` health reports of a running daemon (each within 10 s)."""
    assert process.stdout is not None
    out = []
    for _ in range(count):
        line = _line(process.stdout, 10.0)
        assert line, "the daemon printed no health report"
        out.append(json.loads(line))
    return out


def _finish(process: subprocess.Popen[str], timeout: float = 20.0) -> tuple[str, str]:
    try:
        return process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.communicate(timeout=10)
        raise


def _messages(path: Path, topic: str) -> list[bytes]:
    with path.open("rb") as stream:
        return [message.data for _, channel, message in make_reader(stream).iter_messages(topics=[topic])]


def test_the_daemon_plays_the_served_field_and_its_recording_replays_identically(tmp_path: Path) -> None:
    record = tmp_path / "out.mcap"
    with field(duration=8.0) as info:
        process = daemon(info, record, "--duration", "4")
        out, err = _finish(process)
    assert process.returncode == 0, err
    reports = [json.loads(line) for line in out.splitlines()]
    assert len(reports) >= 6 and "Traceback" not in err
    steady = reports[2:-1]  # from 1 s in, before the last (a part-interval) report
    # bounds loose enough for a loaded machine: the measured figures are ≈ 100 ticks/s and p99 ≈ 1 ms
    assert all(r["tick_rate_hz"] > 30 and r["latency_p99_s"] < 0.1 for r in steady), steady
    assert sum(r["radio"]["state"] == "ok" for r in steady) >= len(steady) - 1, steady
    assert all(r["recording"]["dropped"] == 0 and r["recording"]["error"] is None for r in reports), reports
    assert reports[-1]["radio"]["frames_sent"] > 100 and reports[-1]["radio"]["rtt_p50_s"] is not None
    # the yellow robots moved: the tracked world (from the served cameras) shows them driving
    worlds = [json.loads(data) for data in _messages(record, "/world")]
    tracked = [{robot["id"]: (robot["x"], robot["y"]) for robot in w["ours"]} for w in worlds if w["ours"]]
    moved = max(
        abs(tracked[-1][i][0] - tracked[0][i][0]) + abs(tracked[-1][i][1] - tracked[0][i][1]) for i in (0, 1)
    )
    assert moved > 0.1, (tracked[0], tracked[-1])
    replay = subprocess.run(
        [*ROBOSTACK, "replay", str(record), "--check"],
        check=False,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert replay.returncode == 0, replay.stdout + replay.stderr
    ticks = len(worlds)
    assert f"team: identical {ticks}/{ticks} ticks, close identical" in replay.stdout, replay.stdout


def test_a_daemon_killed_outright_leaves_a_file_that_recovers(tmp_path: Path) -> None:
    broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
    with field(duration=8.0) as info:
        process = daemon(info, broken)
        try:
            _reports(process, 4)  # 2 s of play
            time.sleep(0.6)  # past at least one more of the recorder's 0.5 s flushes
        finally:
            process.kill()
            _finish(process)
    assert process.returncode == -signal.SIGKILL
    recover = subprocess.run(
        [*ROBOSTACK, "log", "recover", str(broken), "-o", str(fixed)],
        check=False,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert recover.returncode == 0, recover.stdout + recover.stderr
    with fixed.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None and summary.statistics is not None
    counts = {summary.channels[cid].topic: n for cid, n in summary.statistics.channel_message_counts.items()}
    assert counts.get("/world", 0) >= 150 and counts.get("/radio/tx", 0) >= 150 and counts.get("/config") == 1


@pytest.mark.parametrize(
    ("number", "who"),
    [
        (signal.SIGTERM, ("--team", "yellow")),
        (signal.SIGINT, ("--team-name", "robostack yellow")),  # the colour from the Referee's TeamInfo.name
        (signal.SIGHUP, ("--team", "yellow")),  # the SSH session it was started from went away
    ],
)
def test_a_signal_stops_the_robots_and_finishes_the_recording(
    tmp_path: Path, number: signal.Signals, who: tuple[str, ...]
) -> None:
    record = tmp_path / "term.mcap"
    with field(duration=8.0) as info:
        process = daemon(info, record, who=who)
        try:
            _reports(process, 4)
        finally:
            process.send_signal(number)
            _, err = _finish(process)
    assert process.returncode == 0, err
    assert "stopped (signal)" in err and "Traceback" not in err
    with record.open("rb") as stream:
        summary = make_reader(stream).get_summary()  # the index and summary are there: a finished file
    assert summary is not None and summary.statistics is not None and summary.statistics.message_count > 0
    decoder = StreamDecoder()
    sent = [frame for data in _messages(record, "/radio/tx") for frame in decoder.feed(json_frame(data))]
    last = sent[-3:]
    assert all(isinstance(f, RadioFrame) and [c.robot_id for c in f.commands] == [0, 1] for f in last)
    assert all(isinstance(f, RadioFrame) and all(c.stop for c in f.commands) for f in last)
    worlds = [json.loads(data) for data in _messages(record, "/world")]
    assert sum(bool(w["ours"]) for w in worlds) > len(worlds) / 2  # it knew its colour


def json_frame(data: bytes) -> bytes:
    """The frame bytes of a ``/radio/tx`` message (``{"link": ..., "data": base64}``)."""
    import base64

    return base64.b64decode(json.loads(data)["data"])
