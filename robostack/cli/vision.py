"""``robostack vision``: look at what SSL-Vision sends (``dump``)."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from robostack.cli._common import Parser
from robostack.cli._listen import add_listen_options, check_listen_options, emit, listen

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "SSL-Vision input: dump what the cameras send"


def _dump(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    check_listen_options(args, parser)
    from robostack.model.world import FieldGeometry
    from robostack.net.decoding import Datagram, DecodingReceiver
    from robostack.vision.codec import VisionPacket
    from robostack.vision.dump import FrameView, RawView, TrackedView, text_line
    from robostack.vision.receiver import open_vision
    from robostack.vision.tracker import Tracker
    from robostack.vision.tracker_config import TrackerConfig

    # Until a geometry packet arrives the tracker assumes the larger Division A field: it only bounds
    # what counts as "far outside the field".
    tracker = None if args.raw else Tracker(TrackerConfig(), FieldGeometry.division_a())
    view: FrameView = RawView() if tracker is None else TrackedView(tracker)

    def handle(datagram: Datagram[VisionPacket], receiver: DecodingReceiver[VisionPacket]) -> bool:
        packet = datagram.message
        if packet is None:
            return False
        if packet.geometry is not None and tracker is not None:
            tracker.set_geometry(packet.geometry)
        if packet.detection is None:
            return False
        view.update(packet.detection, datagram.receive_time)
        emit({**view.line(), "rejected": receiver.rejections.total}, args.json, text_line)
        return True

    return listen(args, parser.prog, open_vision, handle)


def main(argv: Sequence[str], prog: str) -> int:
    from robostack.vision.receiver import VISION_ADDRESS, VISION_PORT

    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    dump = commands.add_parser(
        "dump", help="one line per camera frame: ball and robots in metres, SSL-Vision frame, team colours"
    )
    add_listen_options(dump, VISION_ADDRESS, VISION_PORT)
    dump.add_argument("--raw", action="store_true", help="each camera frame as detected, not tracked")
    dump.set_defaults(run=_dump, parser=dump)
    args = parser.parse_args(list(argv))
    code: int = args.run(args, args.parser)
    return code
