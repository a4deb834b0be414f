"""``robostack sim serve --grsim-port`` across processes: another team's software drives a robot with grSim packets
only, hears its robots' status, throws garbage at the port; ``--tournament`` refuses a second address."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from robostack.model.world import TeamColor
from robostack.proto.grSim_Robotstatus_pb2 import Robots_Status
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from robostack.vision.codec import decode_vision
from tests.proto.test_grsim import commands, replace_ball, replace_robot, robot_command
from tests.sim.test_serve import _drain, _receiver
from tests.sim.test_simproto import command, local


def _socket(address: str = "127.0.0.1") -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind((address, 0))
    sock.settimeout(0.004)
    return sock


@contextmanager
def serving(
    *extra: str, seconds: float = 4.0
) -> Iterator[tuple[dict[str, Any], socket.socket, subprocess.Popen[str]]]:
    """``sim serve`` at twice real time for ``seconds`` of sim time, vision to a socket of ours; yields its info."""
    vision, referee = _receiver(), _receiver()
    argv = [sys.executable, "-m", "robostack.cli", "sim", "serve", "--duration", str(seconds), "--speed", "2",
            "--vision-port", str(vision.getsockname()[1]), "--referee-port", str(referee.getsockname()[1]),
            "--simulation-port", "0", "--grsim-port", "0", "--camera", "ideal", *extra]  # fmt: skip
    server = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert server.stdout is not None
        yield json.loads(server.stdout.readline()), vision, server
        server.wait(timeout=15)
    finally:
        if server.poll() is None:
            server.kill()
        server.communicate(timeout=10)
        vision.close()
        referee.close()


def _stderr(server: subprocess.Popen[str]) -> str:
    _, errors = server.communicate(timeout=10)
    return errors


def _blue(frames: list[Any], robot_id: int) -> list[tuple[float, float]]:
    return [(r.x, r.y) for f in frames if f.detection for r in f.detection.robots
            if r.color is TeamColor.BLUE and r.robot_id == robot_id]  # fmt: skip


def _hostile(rng: np.random.Generator) -> list[bytes]:
    """Random bytes, truncated packets, another protocol's message, NaN values and unknown ids."""
    good = commands(robot_command(1, forward=1.0))
    return [
        rng.bytes(int(rng.integers(1, 200))),
        good[: int(rng.integers(1, len(good)))],
        command(1, local(1.0, 0.0, 0.0)),  # an SSL simulation protocol RobotControl
        commands(robot_command(1, forward=math.nan, angular=math.inf)),
        commands(robot_command(int(rng.integers(12, 1 << 20)), forward=1.0)),
        replace_robot(99, 0.0, 0.0, 0.0),
    ]


def test_a_team_drives_kicks_and_replaces_a_robot_with_grsim_packets_and_hears_its_status() -> None:
    status = _receiver()
    client = _socket()
    with serving("--grsim-blue-status-port", str(status.getsockname()[1])) as (info, vision, server):
        port = ("127.0.0.1", info["grsim"]["commands"])
        assert info["grsim"]["blue_status"] == status.getsockname()[1]
        # Blue 1 to (-0.6, 0) facing +x, the ball at the centre 0.6 m ahead (where the game controller places it
        # at 1 s for the kickoff anyway); then forward at 1 m/s, kicker armed: it reaches the ball before that.
        client.sendto(replace_robot(1, -0.6, 0.0, 0.0) + replace_ball(x=0.0, y=0.0, vx=0.0, vy=0.0), port)
        drive = commands(robot_command(1, forward=1.0, x=3.0))
        rng = np.random.default_rng(14)
        frames, statuses, deadline, sent = [], [], time.monotonic() + 15.0, 0
        while server.poll() is None and time.monotonic() < deadline:
            client.sendto(drive, port)
            sent += 1
            if sent % 20 == 0:  # garbage in between: the port counts it and keeps driving
                for datagram in _hostile(rng):
                    client.sendto(datagram, port)
            frames += [decode_vision(d) for d in _drain(vision)]
            statuses += [Robots_Status.FromString(d) for d in _drain(status)]
        errors = _stderr(server)
    status.close()
    client.close()
    assert server.returncode == 0, errors
    path = _blue(frames, 1)
    start = path.index(next(p for p in path if p[0] < -0.5))
    assert abs(path[start][1]) < 0.05  # replaced from its kickoff spot at (1.125, 0) to (-0.6, 0)
    assert max(x for x, _ in path[start:]) - path[start][0] > 0.5  # then drove forward
    balls = [b.x for f in frames if f.detection for b in f.detection.balls]
    assert max(balls) > 0.5  # kicked ahead of the robot (the game controller puts it back at 1 s)
    kicks = [s for packet in statuses for s in packet.robots_status if s.robot_id == 1 and s.flat_kick]
    assert kicks, statuses  # (the armed kicker fires the step the ball reaches the bar: no infrared between)
    final = next(line for line in errors.splitlines() if "grSim commands:" in line and "in all" in line)
    for code in ("DECODE_FAILED", "MISSING_FIELD", "NOT_FINITE", "UNKNOWN_ROBOT"):
        assert code in final, final


def test_tournament_mode_refuses_a_second_address_for_a_team_and_control_from_elsewhere() -> None:
    first, second = _socket("127.0.0.1"), _socket("127.0.0.2")
    with serving("--tournament", seconds=3.0) as (info, vision, server):
        grsim = ("127.0.0.1", info["grsim"]["commands"])
        simulation = info["simulation"]
        assert info["tournament"] == {"control": "127.0.0.1", "teams": {}}  # blue: the first to speak
        blue = ("127.0.0.1", simulation["blue"])
        claimed: list[bytes] = []
        deadline = time.monotonic() + 10.0
        while not claimed and time.monotonic() < deadline:  # the first address claims blue
            first.sendto(command(1, local(1.0, 0.0, 0.0)), blue)
            claimed = _drain(first)
        assert claimed and not RobotControlResponse.FromString(claimed[0]).errors
        replies: list[tuple[str, list[str]]] = []
        frames, deadline = [], time.monotonic() + 15.0
        while server.poll() is None and time.monotonic() < deadline:
            first.sendto(commands(robot_command(1, forward=1.0)), grsim)
            second.sendto(commands(robot_command(1, forward=-1.0)), grsim)  # refused: blue is claimed
            second.sendto(command(1, local(-1.0, 0.0, 0.0)), blue)  # refused, answered NOT_ADMITTED
            second.sendto(b"", ("127.0.0.1", simulation["control"]))  # control from 127.0.0.2: refused
            first.sendto(b"", ("127.0.0.1", simulation["control"]))  # from localhost: fine
            for who, sock in (("first", first), ("second", second)):
                # RobotControlResponse and SimulatorResponse both carry their errors in field 1
                replies += [
                    (who, [e.code for e in RobotControlResponse.FromString(d).errors]) for d in _drain(sock)
                ]
            frames += [decode_vision(d) for d in _drain(vision)]
        errors = _stderr(server)
    first.close()
    second.close()
    assert server.returncode == 0, errors
    assert {tuple(codes) for who, codes in replies if who == "second"} == {("NOT_ADMITTED",)}
    assert all(not codes for who, codes in replies if who == "first")
    path = _blue(frames, 1)
    assert path[0][0] - path[-1][0] > 0.5  # blue 1 faces -x: it drove forward, as the first address said
    final = next(line for line in errors.splitlines() if "grSim commands:" in line and "in all" in line)
    assert "NOT_ADMITTED" in final and "simulation protocol" in errors
