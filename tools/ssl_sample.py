"""Sample SSL traffic for trying the input side by hand, on this machine only.

python -m tools.ssl_sample send [--port 10020] [--frames 300] [--rate 60]   # vision + referee to 127.0.0.1
python -m tools.ssl_sample log FILE.log[.gz] [--seconds 10] [--index]       # a small SSL log file

``send`` sends only to 127.0.0.1 (vision on --port, Referee on --referee-port), a bounded number of frames:
a ball rolling across the field, two teams of robots circling, a geometry packet every 3 s as ssl-vision does,
one Referee packet a second, and a little garbage that the receivers must count and drop.
"""

from __future__ import annotations

import argparse
import math
import socket
import sys
import time
from collections.abc import Iterator

from robostack.model.world import FieldGeometry, TeamColor
from robostack.referee.codec import encode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage, TeamInfo
from robostack.ssllog import LogWriter, MessageType
from robostack.vision.codec import VisionSource, encode_detection, encode_geometry
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection

LOOPBACK = "127.0.0.1"


def frame(number: int, t: float) -> DetectionFrame:
    ball = BallDetection(x=-4.0 + 0.8 * (t % 10.0), y=0.5 * math.sin(t), confidence=0.93)
    robots = tuple(
        RobotDetection(
            color=color,
            robot_id=robot_id,
            x=(1 if color is TeamColor.YELLOW else -1) * (1.0 + 0.5 * robot_id) * math.cos(t / 3 + robot_id),
            y=(1.0 + 0.3 * robot_id) * math.sin(t / 3 + robot_id),
            orientation=math.remainder(t + robot_id, 2 * math.pi),
            confidence=0.9,
        )
        for color in (TeamColor.YELLOW, TeamColor.BLUE)
        for robot_id in range(6)
    )
    return DetectionFrame(0, number, t, t + 0.002, balls=(ball,), robots=robots)


def referee(t: float, counter: int) -> RefereeMessage:
    command = (RefereeCommand.STOP, RefereeCommand.FORCE_START)[counter % 2]
    return RefereeMessage(
        t,
        Stage.NORMAL_FIRST_HALF,
        command,
        counter,
        t,
        TeamInfo("Yellow Sample", 1),
        TeamInfo("Blue Sample", 0),
    )


def traffic(frames: int, rate: float, start: float) -> Iterator[tuple[float, MessageType, bytes]]:
    """(time, record type, datagram) in time order."""
    geometry = encode_geometry(FieldGeometry.division_b(), VisionSource.OTHER)
    for number in range(frames):
        t = start + number / rate
        if number % round(3 * rate) == 0:
            yield t, MessageType.SSL_VISION_2014, geometry
        if number % round(rate) == 0:
            yield t, MessageType.SSL_REFBOX_2013, encode_referee(referee(t, number // round(rate)))
        yield t, MessageType.SSL_VISION_2014, encode_detection(frame(number, t), VisionSource.OTHER)


def send(args: argparse.Namespace) -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
        sender.bind((LOOPBACK, 0))  # the sender too: nothing of the sample listens beyond this machine
        start = time.time()
        for index, (t, kind, datagram) in enumerate(traffic(args.frames, args.rate, start)):
            time.sleep(max(0.0, t - time.time()))
            port = args.referee_port if kind is MessageType.SSL_REFBOX_2013 else args.port
            sender.sendto(datagram, (LOOPBACK, port))
            if index % 50 == 7:
                sender.sendto(b"\x0a\xff garbage", (LOOPBACK, args.port))
    return 0


def log(args: argparse.Namespace) -> int:
    rate = 60.0
    with LogWriter(args.file, index=args.index) as writer:
        for t, kind, datagram in traffic(round(args.seconds * rate), rate, 1_700_000_000.0):
            writer.write(round(t * 1e9), kind, datagram)
    print(f"wrote {args.file}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.ssl_sample", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    sending = commands.add_parser("send", help="send sample vision and referee datagrams to 127.0.0.1")
    sending.add_argument("--port", type=int, default=10020, help="vision port (default 10020, as grSim)")
    sending.add_argument("--referee-port", type=int, default=10003)
    sending.add_argument("--frames", type=int, default=300)
    sending.add_argument("--rate", type=float, default=60.0, help="camera frames per second")
    sending.set_defaults(run=send)
    logging = commands.add_parser("log", help="write a small SSL log file")
    logging.add_argument("file")
    logging.add_argument("--seconds", type=float, default=10.0)
    logging.add_argument("--index", action="store_true", help="append the ssl-go-tools index")
    logging.set_defaults(run=log)
    args = parser.parse_args(argv)
    code: int = args.run(args)
    return code


if __name__ == "__main__":
    sys.exit(main())
