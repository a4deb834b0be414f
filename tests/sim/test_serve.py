"""``robostack sim serve`` across processes: real datagrams on 127.0.0.1, a robot driven over its radio pty."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time

from firmware_proto import RobotCommand
from robostack.model.world import TeamColor
from robostack.radio import open_link
from robostack.referee.codec import decode_referee
from robostack.vision.codec import decode_vision
from tests.sim.test_simproto import command, local


def _receiver() -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(0.004)  # short: the loop below must feed the robot faster than its 100 ms watchdog
    return sock


def _drain(sock: socket.socket) -> list[bytes]:
    out = []
    while True:
        try:
            out.append(sock.recv(65_536))
        except TimeoutError:
            return out


def test_a_stack_in_another_process_sees_the_field_and_drives_a_robot() -> None:
    vision, referee = _receiver(), _receiver()
    argv = [sys.executable, "-m", "robostack.cli", "sim", "serve", "--duration", "4", "--speed", "2",
            "--vision-port", str(vision.getsockname()[1]), "--referee-port", str(referee.getsockname()[1]),
            "--simulation-port", "0", "--camera", "ideal"]  # fmt: skip
    server = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert server.stdout is not None
        info = json.loads(server.stdout.readline())
        assert info["vision"]["address"] == "127.0.0.1" and set(info["radio"]) == {"yellow", "blue"}
        frames, packets = [], []
        with open_link(info["radio"]["yellow"], clock=time.monotonic, stop_robots=[1]) as link:
            deadline = time.monotonic() + 10.0
            while server.poll() is None and time.monotonic() < deadline:
                link.send([RobotCommand(1, vx=1.0)])  # yellow 1 drives forward (it faces +x)
                frames += [decode_vision(d) for d in _drain(vision)]
                packets += [decode_referee(d) for d in _drain(referee)]
        server.wait(timeout=10)
    finally:
        if server.poll() is None:
            server.kill()
        _, errors = server.communicate(timeout=10)  # also closes the pipes
        vision.close()
        referee.close()
    assert server.returncode == 0, errors
    detections = [f.detection for f in frames if f.detection is not None]
    assert detections and packets
    xs = [r.x for d in detections for r in d.robots if r.color is TeamColor.YELLOW and r.robot_id == 1]
    assert xs[-1] - xs[0] > 0.5  # it drove: the radio bytes reached its firmware through the pty


def test_another_teams_software_drives_our_robot_over_the_simulation_protocol() -> None:
    vision, referee = _receiver(), _receiver()
    argv = [sys.executable, "-m", "robostack.cli", "sim", "serve", "--duration", "4", "--speed", "2",
            "--vision-port", str(vision.getsockname()[1]), "--referee-port", str(referee.getsockname()[1]),
            "--simulation-port", "0", "--camera", "ideal"]  # fmt: skip
    server = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    client = _receiver()
    try:
        assert server.stdout is not None
        blue_port = json.loads(server.stdout.readline())["simulation"]["blue"]
        frames, replies = [], []
        deadline = time.monotonic() + 10.0
        while server.poll() is None and time.monotonic() < deadline:
            # RobotControl for blue robot 1: 1 m/s forward in its own frame (it faces -x at the start).
            client.sendto(command(1, local(1.0, 0.0, 0.0)), ("127.0.0.1", blue_port))
            replies += _drain(client)
            frames += [decode_vision(d) for d in _drain(vision)]
            _drain(referee)
        server.wait(timeout=10)
    finally:
        if server.poll() is None:
            server.kill()
        _, errors = server.communicate(timeout=10)
        vision.close()
        referee.close()
        client.close()
    assert server.returncode == 0, errors
    assert replies  # every datagram is answered with a RobotControlResponse
    xs = [
        r.x
        for f in frames
        if f.detection is not None
        for r in f.detection.robots
        if r.color is TeamColor.BLUE and r.robot_id == 1
    ]
    assert xs[0] - xs[-1] > 0.5  # it drove towards -x, as commanded in its own frame


def test_a_served_field_injects_its_faults() -> None:
    """``sim serve --fault vision-outage@0.3:0.2``: the served cameras fall silent for 0.2 s (a stack in another
    process sees the gap; nothing is measured on this side)."""
    from sim.injection import parse_fault
    from sim.runner import MATCHES, MatchOptions
    from sim.serve import FieldServer

    vision = _receiver()
    options = MatchOptions(
        MATCHES["2v2"],
        duration_s=1.0,
        camera="ideal",
        inject=(parse_fault("vision-outage@0.3:0.2", "--fault"),),
    )
    sent: list[tuple[float, int]] = []
    try:
        with FieldServer(
            options, vision_port=vision.getsockname()[1], referee_port=9, radio="can", simulation_port=None
        ) as server:
            while server.time < 0.8 - 1e-9:
                before = server.sent["vision"]
                server.step()
                sent.append((server.time, server.sent["vision"] - before))
                _drain(vision)
    finally:
        vision.close()
    silent = [n for t, n in sent if 0.31 < t < 0.5]
    assert silent and not any(silent)
    assert any(n for t, n in sent if t > 0.55)


def test_a_named_radio_gives_each_team_its_own_channel() -> None:
    """``pair://x`` gave both base stations the one cable (each end a team's); ``can://virtual/x`` did not."""
    from sim.runner import MATCHES, MatchOptions
    from sim.serve import FieldServer

    options = MatchOptions(MATCHES["2v2"], duration_s=1.0)
    for radio in ("pair://x", "can://virtual/x"):
        with FieldServer(options, vision_port=9, referee_port=9, radio=radio, simulation_port=None) as server:
            scheme = radio.removesuffix("x")
            assert server.info()["radio"] == {"yellow": f"{scheme}x-yellow", "blue": f"{scheme}x-blue"}
