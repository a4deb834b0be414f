"""``robostack vision dump`` over loopback, with a bounded sender in the test."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from robostack.cli import main
from robostack.model.world import FieldGeometry, TeamColor
from robostack.vision.codec import encode_detection, encode_geometry
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from tests.loopback import free_udp_port, sending, streaming

FRAME = DetectionFrame(
    camera_id=0,
    frame_number=9,
    t_capture=12.5,
    t_sent=12.501,
    balls=(BallDetection(1.0, 2.0, 0.2), BallDetection(-1.25, 0.5, 0.9)),
    robots=(
        RobotDetection(TeamColor.YELLOW, 3, 0.5, -0.5, 1.0, 0.95),
        RobotDetection(TeamColor.BLUE, None, -2.0, 1.0, None, 0.5),
    ),
)


def test_raw_dump_prints_one_json_line_per_frame_in_metres(capsys: pytest.CaptureFixture[str]) -> None:
    port = free_udp_port()
    traffic = [encode_detection(FRAME), b"\xffgarbage", encode_geometry(FieldGeometry.division_b())]
    with sending(port, traffic):
        code = main(
            [
                "vision",
                "dump",
                "--address",
                "127.0.0.1",
                "--port",
                str(port),
                "--frames",
                "3",
                "--timeout",
                "10",
                "--raw",
                "--json",
            ]
        )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    lines = [json.loads(line) for line in captured.out.splitlines()]
    assert len(lines) == 3
    first = lines[0]
    assert set(first) == {"t", "ball", "robots", "rejected"}
    assert first["t"] == 12.5
    assert first["ball"] == {"x": -1.25, "y": 0.5}  # the most confident ball
    assert first["robots"] == [
        {"team": "yellow", "id": 3, "x": 0.5, "y": -0.5, "theta": 1.0},
        {"team": "blue", "id": None, "x": -2.0, "y": 1.0, "theta": None},
    ]
    assert lines[-1]["rejected"] >= 1  # the garbage between frames was counted


def test_tracked_dump_merges_cameras_and_drops_what_it_cannot_track(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # Two cameras see the same robot and ball; the unidentified robot of FRAME cannot be tracked.
    frames = [
        replace(FRAME, camera_id=k % 2, frame_number=k, t_capture=12.5 + k / 120, t_sent=12.501 + k / 120)
        for k in range(300)
    ]
    port = free_udp_port()
    with streaming(port, [encode_detection(frame) for frame in frames], period_s=0.005):
        code = main(
            ["vision", "dump", "--address", "127.0.0.1", "--port", str(port), "--frames", "20", "--json"]
        )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    last = json.loads(captured.out.splitlines()[-1])
    assert set(last) == {"t", "ball", "robots", "rejected"}
    assert [(r["team"], r["id"]) for r in last["robots"]] == [("yellow", 3)]
    robot = last["robots"][0]
    assert robot["x"] == pytest.approx(0.5, abs=0.01) and robot["y"] == pytest.approx(-0.5, abs=0.01)
    assert robot["theta"] == pytest.approx(1.0, abs=0.02)
    assert last["ball"]["x"] == pytest.approx(-1.25, abs=0.01) and last["ball"]["y"] == pytest.approx(
        0.5, abs=0.01
    )
    # The tracked time is the receiver's clock, not the camera's.
    assert last["t"] != pytest.approx(frames[-1].t_capture, abs=1.0)


def test_a_timeout_before_the_frames_is_exit_1(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "vision",
            "dump",
            "--address",
            "127.0.0.1",
            "--port",
            str(free_udp_port()),
            "--frames",
            "1",
            "--timeout",
            "0.2",
        ]
    )
    assert code == 1
    assert "0 of 1" in capsys.readouterr().err


def test_a_timeout_with_nothing_received_is_exit_1_and_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    port = free_udp_port()
    assert main(["vision", "dump", "--address", "127.0.0.1", "--port", str(port), "--timeout", "0.2"]) == 1
    assert f"no line from 127.0.0.1:{port}" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--port", "70000"], "--port"),
        (["--port", "0"], "--port: expected 1..65535"),
        (["--frames", "0"], "--frames"),
        (["--timeout", "-1"], "--timeout"),
        (["--address", "nowhere", "--timeout", "1"], "nowhere"),
    ],
)
def test_option_mistakes_are_one_line_and_exit_2(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exited:
        code = main(["vision", "dump", *args])
        raise SystemExit(code)
    assert exited.value.code == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_a_port_in_use_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        assert (
            main(["vision", "dump", "--address", "127.0.0.1", "--port", str(port), "--raw", "--timeout", "1"])
            == 2
        )
    err = capsys.readouterr().err
    assert f"127.0.0.1:{port}" in err and err.count("\n") == 1


def test_an_unknown_interface_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    """The multicast path up to the join, with nothing sent: the interface name is checked before joining."""
    assert (
        main(
            [
                "vision",
                "dump",
                "--interface",
                "nonexistent0",
                "--port",
                str(free_udp_port()),
                "--raw",
                "--timeout",
                "1",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "nonexistent0" in err and err.count("\n") == 1
