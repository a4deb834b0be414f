"""``robostack radio``: encode/decode, vectors --check, ping over loop://, and one-line user errors."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from robostack.cli import main

EXAMPLE = (
    '{"seq": 17, "commands": [{"robot_id": 3, "vx": 1.25, "vy": -0.5, "omega": 2.0, "kick": "none",'
    ' "kick_speed": 0.0, "dribbler": 0.5, "stop": false, "estop": false}]}'
)
EXAMPLE_HEX = "04010111080103e204834f1f0664ceedf1d800"


def test_encode_and_decode_round_trip(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["radio", "encode", EXAMPLE]) == 0
    assert capsys.readouterr().out.strip() == EXAMPLE_HEX
    assert main(["radio", "decode", EXAMPLE_HEX]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(EXAMPLE)
    assert main(["radio", "encode", "--can", EXAMPLE]) == 0
    can_frames = capsys.readouterr().out.split()
    assert can_frames == ["100#01110001", "113#03E204834F1F0064"]
    assert main(["radio", "decode", "--can", *can_frames]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(EXAMPLE)
    assert main(["radio", "encode", "--json", EXAMPLE]) == 0
    assert json.loads(capsys.readouterr().out) == {"hex": EXAMPLE_HEX, "bytes": 19}
    assert main(["radio", "encode", "--json", "--can", EXAMPLE]) == 0
    assert json.loads(capsys.readouterr().out) == {"can": can_frames}


@pytest.mark.parametrize(
    ("argv", "names"),
    [
        (
            ["encode", '{"seq": 1, "commands": [{"robot_id": 3, "vx": 7.0}]}'],
            ["frame", "commands[0].vx", "-5..5"],
        ),
        (["encode", '{"seq": 1, "commands": [{"robot_id": 3, "vx": NaN}]}'], ["commands[0].vx", "finite"]),
        (
            ["encode", '{"seq": 1, "commands": [{"robot_id": 3, "omgea": 1}]}'],
            ["commands[0].omgea", "unknown key"],
        ),
        (["encode", "{not json"], ["frame", "JSON"]),
        (["encode", '{"seq": 1}'], ["frame: commands: expected the key, which is required"]),
        (["encode", '{"seq": 1, "commands": [{}]}'], ["commands[0].robot_id: expected the key"]),
        (["decode", "zz"], ["hex", "hex digits"]),
        (["decode", EXAMPLE_HEX[:-4] + "ff00"], ["hex", "crc"]),
        (["decode", "--can", "113#03E204834F1F0064"], ["can frames", "can_id"]),
        (["ping", "--url", "nosuch://x"], ["nosuch://x", "scheme"]),
        (["ping", "--url", "loop://", "--count", "0"], ["--count"]),
        (["ping", "--url", "loop://", "--timeout", "nan"], ["--timeout"]),
    ],
)
def test_user_mistakes_exit_2_with_one_line(
    argv: list[str], names: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert _run(["radio", *argv]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    for name in names:
        assert name in err


def _run(argv: list[str]) -> int:
    """The exit code, whether the command returned it or argparse exited with it."""
    try:
        return main(argv)
    except SystemExit as exiting:
        return int(exiting.code or 0)


def test_vectors_check_runs_both_codecs(capsys: pytest.CaptureFixture[str], fwproto_binary: object) -> None:
    assert main(["radio", "vectors", "--check", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["ok"] is True
    assert [entry["codec"].split()[0] for entry in report["codecs"]] == ["python", "c"]
    assert all(entry["compared"] > 100 and not entry["mismatches"] for entry in report["codecs"])


def test_ping_over_loop_measures_the_echo(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["radio", "ping", "--url", "loop://", "--count", "3", "--interval", "0", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["sent"] == report["received"] == 3
    assert [p["echo"] for p in report["pings"]] == ["own frame heard back"] * 3
    assert report["rtt_ms"]["max"] < 1000
    assert report["link"]["frames_sent"] >= 3


def test_ping_without_an_echo_times_out_and_stops(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["radio", "ping", "--url", "can://virtual/robostack-cli-ping", "--count", "2", "--timeout", "0.05"]
    assert main([*argv, "--interval", "0"]) == 1
    assert "0/2 answered" in capsys.readouterr().out


class _PtyRobot:
    """A robot behind a pty: answers every commands frame with a telemetry echoing its seq (like the sim)."""

    def __init__(self) -> None:
        import os
        import pty
        import threading

        self.master, self.slave = pty.openpty()
        self.path = os.ttyname(self.slave)
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, name="pty-robot")
        self.thread.start()

    def _run(self) -> None:
        import os
        import select

        from firmware_proto import RadioFrame, StreamDecoder, Telemetry, TelemetryFrame, frames

        decoder = StreamDecoder()
        while not self.stop.is_set():
            if not select.select([self.master], [], [], 0.05)[0]:
                continue
            for frame in decoder.feed(os.read(self.master, 4096)):
                if isinstance(frame, RadioFrame):
                    os.write(
                        self.master, frames.encode(TelemetryFrame(Telemetry(6, frame.seq, battery=15.5)))
                    )

    def close(self) -> None:
        import os

        self.stop.set()
        self.thread.join(5.0)
        os.close(self.master)
        os.close(self.slave)


def test_ping_against_a_robot_measures_the_telemetry_echo(capsys: pytest.CaptureFixture[str]) -> None:
    robot = _PtyRobot()
    try:
        argv = [
            "radio",
            "ping",
            "--url",
            f"{robot.path}?baud=115200",
            "--count",
            "3",
            "--interval",
            "0",
            "--json",
        ]
        assert main(argv) == 0
    finally:
        robot.close()
    report = json.loads(capsys.readouterr().out)
    assert report["received"] == 3
    assert [p["echo"] for p in report["pings"]] == ["telemetry from robot 6"] * 3
    assert report["link"]["telemetry_received"] >= 3 and report["link"]["rtt"]["samples"] == 3


def test_the_readme_decodes_the_frame_it_encodes(capsys: pytest.CaptureFixture[str]) -> None:
    """README.md's "Radio" block: `radio decode HEX` gives back the first `radio encode` line's frame."""
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    encoded = re.search(r"^robostack radio encode '(\{.*\})'$", text, re.MULTILINE)
    decoded = re.search(r"^robostack radio decode ([0-9a-f]+)\b", text, re.MULTILINE)
    assert encoded and decoded
    assert main(["radio", "encode", encoded.group(1)]) == 0
    assert capsys.readouterr().out.strip() == decoded.group(1)
