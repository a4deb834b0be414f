"""Another team's software, as small as it gets, for ``robostack sim serve``: ``python -m tools.other_team``.

``grsim``: drives one robot with ``grSim_Packet``s on the grSim command port (first a replacement: the robot
0.6 m behind the centre facing +x, the ball at the centre; then forward at 1 m/s with the kicker armed) and
prints the ``Robots_Status`` its team's status port hears. ``simproto``: drives one robot forward with the SSL
simulation protocol's ``RobotControl`` and prints what the answers said. Both send at 60 Hz to 127.0.0.1 for
``--seconds`` wall seconds, from ``--bind`` (a loopback address: 127.0.0.2 is another sender for
``--tournament``), and end with one summary line. The README's "Serve the field to another team" runs them.
"""

from __future__ import annotations

import argparse
import ipaddress
import socket
import sys
import time
from collections import Counter

from robostack.proto.grSim_Packet_pb2 import grSim_Packet
from robostack.proto.grSim_Robotstatus_pb2 import Robots_Status
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotControl
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse

RATE_HZ = 60.0


def grsim_packets(robot: int, yellow: bool, started: float, now: float) -> grSim_Packet:
    """The replacement first (its first tenth of a second), then forward at 1 m/s with the kicker armed."""
    packet = grSim_Packet()
    if now - started < 0.1:
        packet.replacement.robots.add(x=-0.6, y=0.0, dir=0.0, id=robot, yellowteam=yellow, turnon=True)
        packet.replacement.ball.x, packet.replacement.ball.y = 0.0, 0.0
        return packet
    packet.commands.timestamp, packet.commands.isteamyellow = now, yellow
    packet.commands.robot_commands.add(
        id=robot, kickspeedx=3.0, kickspeedz=0.0, veltangent=1.0, velnormal=0.0, velangular=0.0,
        spinner=False, wheelsspeed=False,
    )  # fmt: skip
    return packet


def _socket(address: str, port: int = 0) -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind((address, port))
    sock.setblocking(False)
    return sock


def _drain(sock: socket.socket) -> list[bytes]:
    out: list[bytes] = []
    while True:
        try:
            out.append(sock.recv(65_535))
        except BlockingIOError:
            return out


def run_grsim(args: argparse.Namespace) -> str:
    sent, statuses = 0, Counter[str]()
    with _socket(args.bind) as client, _socket("127.0.0.1", args.status_port) as status:
        started = time.monotonic()
        while (now := time.monotonic()) - started < args.seconds:
            client.sendto(grsim_packets(args.robot, args.team == "yellow", started, now).SerializeToString(),
                          ("127.0.0.1", args.port))  # fmt: skip
            sent += 1
            for data in _drain(status):
                for robot in Robots_Status.FromString(data).robots_status:
                    if robot.robot_id == args.robot:
                        kinds = [
                            kind for kind in ("infrared", "flat_kick", "chip_kick") if getattr(robot, kind)
                        ]
                        statuses.update(kinds or ["idle"])
            time.sleep(1.0 / RATE_HZ)
    heard = ", ".join(f"{kind} {count}" for kind, count in sorted(statuses.items())) or "nothing"
    return f"grsim: sent {sent} packets for {args.team} {args.robot}; its status: {heard}"


def run_simproto(args: argparse.Namespace) -> str:
    sent, answered, errors, contact = 0, 0, Counter[str](), False
    with _socket(args.bind) as client:
        started = time.monotonic()
        while time.monotonic() - started < args.seconds:
            control = RobotControl()
            move = control.robot_commands.add(id=args.robot).move_command.local_velocity
            move.forward, move.left, move.angular = 1.0, 0.0, 0.0
            client.sendto(control.SerializeToString(), ("127.0.0.1", args.port))
            sent += 1
            for data in _drain(client):
                response = RobotControlResponse.FromString(data)
                answered += 1
                errors.update(error.code for error in response.errors)
                contact |= any(feedback.dribbler_ball_contact for feedback in response.feedback)
            time.sleep(1.0 / RATE_HZ)
    refused = ", ".join(f"{code} {count}" for code, count in sorted(errors.items())) or "none"
    return f"simproto: sent {sent}, answered {answered}, refused: {refused}; ball contact seen: {contact}"


def _loopback(text: str) -> str:
    if not ipaddress.ip_address(text).is_loopback:
        raise argparse.ArgumentTypeError(f"expected a loopback address such as 127.0.0.2, got {text!r}")
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.other_team", description=__doc__)
    parser.add_argument("protocol", choices=["grsim", "simproto"])
    parser.add_argument(
        "--port", type=int, required=True, help="the grSim command port, or a team's control port"
    )
    parser.add_argument("--status-port", type=int, default=30011, help="grsim: the team's status port")
    parser.add_argument("--team", choices=["blue", "yellow"], default="blue", help="grsim: whose robot")
    parser.add_argument("--robot", type=int, default=1, help="the robot's id (default 1)")
    parser.add_argument("--seconds", type=float, default=3.0, help="wall seconds to drive (default 3)")
    parser.add_argument("--bind", type=_loopback, default="127.0.0.1", help="the address to send from")
    args = parser.parse_args(argv)
    print(run_grsim(args) if args.protocol == "grsim" else run_simproto(args))
    return 0


if __name__ == "__main__":
    sys.exit(main())
