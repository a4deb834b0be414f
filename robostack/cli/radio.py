"""``robostack radio``: encode and decode frames, check the golden vectors, ping a link.

The wire format is firmware_proto (SPEC.md beside it); these commands are its handles for people: what
bytes does this command become, what does this hex say, do both codecs still agree, how long is a round trip.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from firmware_proto import FrameError, TelemetryFrame, can_mapping, frames, jsonio
from firmware_proto import __main__ as fwproto
from robostack.cli._common import Parser, print_json
from robostack.errors import ConfigError

if TYPE_CHECKING:
    from robostack.radio import RadioLink

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "radio frames: encode, decode, golden vectors, ping a link"


def _input_error(source: str, what: str, error: FrameError) -> ConfigError:
    """A codec rejection of something the user typed, as the one-line ``ConfigError`` the CLI prints."""
    if error.detail.startswith("expected "):
        return ConfigError(source, error.field or error.kind.value, error.detail.removeprefix("expected "))
    if error.detail == "missing":  # a required key of the JSON frame
        return ConfigError(source, error.field or "", f"the key, which is required ({what})")
    return ConfigError(source, error.field or "", f"{what} ({error.kind.value}: {error.detail})")


def _encode(args: argparse.Namespace) -> int:
    try:
        frame = jsonio.loads(args.frame)
        can_frames = [str(c) for c in can_mapping.encode(frame)] if args.can else None
        wire = frames.encode(frame)
    except FrameError as error:
        raise _input_error("frame", "a JSON frame as in firmware_proto/SPEC.md §8", error) from error
    if args.json:
        print_json({"can": can_frames} if can_frames is not None else {"hex": wire.hex(), "bytes": len(wire)})
    else:
        print(" ".join(can_frames) if can_frames is not None else wire.hex())
    return 0


def _decode(args: argparse.Namespace) -> int:
    try:
        if args.can:
            frame = can_mapping.decode([can_mapping.CanFrame.parse(token) for token in args.hex])
        else:
            frame = frames.decode(fwproto.parse_hex("".join(args.hex)))
    except FrameError as error:
        raise _input_error("can frames" if args.can else "hex", "a valid frame", error) from error
    print(jsonio.dumps(jsonio.to_json(frame)))
    return 0


def _vectors(args: argparse.Namespace) -> int:
    import subprocess

    from robostack.radio import vectors

    directory = vectors.require_directory(Path(args.dir) if args.dir else vectors.VECTORS_DIR)
    if not args.check:
        for path in sorted(directory.glob("*.json")):
            print(path)
        return 0
    codecs: list[tuple[str, vectors.Codec | str]] = [("python", vectors.python_codec)]
    if not args.no_c:
        try:
            binary = vectors.require_program(Path(args.c)) if args.c else vectors.build_c()
            codecs.append((f"c ({binary})", vectors.c_codec(binary)))
        except (OSError, subprocess.SubprocessError) as error:
            codecs.append(("c", f"cannot build the C codec (make -C {vectors.C_DIR}): {error}"))
    report: list[dict[str, Any]] = []
    ok = True
    for name, codec in codecs:
        if isinstance(codec, str):
            report.append({"codec": name, "compared": 0, "mismatches": [codec]})
            ok = False
            continue
        compared, mismatches = vectors.check(codec, directory)
        ok &= not mismatches and compared > 0
        report.append({"codec": name, "compared": compared, "mismatches": [str(m) for m in mismatches]})
    if args.json:
        print_json({"ok": ok, "codecs": report})
    else:
        for entry in report:
            print(f"{entry['codec']}: {entry['compared']} checks, {len(entry['mismatches'])} mismatches")
            for line in entry["mismatches"][:20]:
                print(f"  {line}")
    return 0 if ok else 1


def _ping(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from robostack.radio import LinkError, open_link

    if args.count < 1:
        parser.error(f"--count: expected a number of pings >= 1, got {args.count}")
    if not (math.isfinite(args.timeout) and args.timeout > 0):
        parser.error(f"--timeout: expected seconds > 0, got {args.timeout}")
    if not (math.isfinite(args.interval) and args.interval >= 0):
        parser.error(f"--interval: expected seconds >= 0, got {args.interval}")
    clock = time.monotonic
    rtts: list[float] = []
    results = []
    try:
        with open_link(args.url, clock=clock, loss_timeout=max(args.timeout, 0.5)) as link:
            for index in range(args.count):
                if index:
                    time.sleep(args.interval)
                seq, echo, started = _ping_once(link, clock, args.timeout)
                rtt = clock() - started if echo else None
                if rtt is not None:
                    rtts.append(rtt)
                results.append({"seq": seq, "rtt_s": rtt, "echo": echo})
                if not args.json:
                    print(
                        f"seq={seq} " + (f"rtt={rtt * 1e3:.3f} ms ({echo})" if rtt is not None else "timeout")
                    )
            stats = link.stats().as_dict()
    except LinkError as error:
        raise ConfigError(args.url, "url", f"a link that opens ({error})") from error
    summary = {
        "url": args.url,
        "sent": args.count,
        "received": len(rtts),
        "loss": 1 - len(rtts) / args.count,
        "rtt_ms": _summary_ms(rtts),
        "link": stats,
    }
    if args.json:
        print_json({**summary, "pings": results})
    else:
        line = f"{args.url}: {len(rtts)}/{args.count} answered"
        if rtts:
            ms = summary["rtt_ms"]
            line += f", rtt min/median/max {ms['min']:.3f}/{ms['median']:.3f}/{ms['max']:.3f} ms"
        print(line)
    return 0 if rtts else 1


def _ping_once(link: RadioLink, clock: Callable[[], float], timeout: float) -> tuple[int, str | None, float]:
    """Send an empty frame (a keep-alive that moves no robot) and wait for its echo: (seq, echo, sent at)."""
    started = clock()
    seq = link.send([])
    deadline = started + timeout
    while clock() < deadline:
        frame = link.recv(timeout=max(0.0, deadline - clock()))
        if isinstance(frame, TelemetryFrame) and frame.telemetry.seq_echo == seq:
            return seq, f"telemetry from robot {frame.telemetry.robot_id}", started
        if isinstance(frame, frames.RadioFrame) and frame.seq == seq:
            return seq, "own frame heard back", started
    return seq, None, started


def _summary_ms(rtts: list[float]) -> dict[str, float] | None:
    if not rtts:
        return None
    ordered = sorted(rtts)
    return {
        "min": ordered[0] * 1e3,
        "median": ordered[len(ordered) // 2] * 1e3,
        "max": ordered[-1] * 1e3,
    }


def main(argv: Sequence[str], prog: str) -> int:
    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    encode = commands.add_parser("encode", help="a JSON frame -> its wire bytes as hex (or CAN frames)")
    encode.add_argument(
        "frame", metavar="JSON", help='e.g. \'{"seq": 1, "commands": [{"robot_id": 3, "vx": 1.0}]}\''
    )
    encode.add_argument("--can", action="store_true", help="print the CAN frames (cansend notation)")
    encode.add_argument(
        "--json", action="store_true", help='print {"hex": ..., "bytes": n} (or {"can": [...]})'
    )
    encode.set_defaults(run=_encode)

    decode = commands.add_parser("decode", help="wire bytes as hex (or CAN frames) -> the JSON frame")
    decode.add_argument(
        "hex", nargs="+", metavar="HEX", help="one serial frame, delimiter included; --can: ID#DATA ..."
    )
    decode.add_argument("--can", action="store_true", help="the arguments are CAN frames, header first")
    decode.set_defaults(run=_decode)

    vectors = commands.add_parser("vectors", help="list the golden vectors; --check runs both codecs on them")
    vectors.add_argument("--check", action="store_true", help="Python and C codecs against every vector")
    vectors.add_argument("--c", metavar="FWPROTO", help="the C program (default: build firmware_proto/c)")
    vectors.add_argument("--no-c", action="store_true", help="check the Python codec only")
    vectors.add_argument("--dir", metavar="DIR", help="another vectors directory")
    vectors.add_argument("--json", action="store_true", help="print JSON instead of text")
    vectors.set_defaults(run=_vectors)

    ping = commands.add_parser(
        "ping",
        help="round trips over a link that echoes (loop://: the frame itself; a robot: its telemetry)",
    )
    ping.add_argument(
        "--url", required=True, help="loop://, /dev/ttyUSB0?baud=921600, can://virtual/ch0, ..."
    )
    ping.add_argument("--count", type=int, default=4, help="pings to send (default 4)")
    ping.add_argument("--timeout", type=float, default=1.0, help="seconds to wait for each echo (default 1)")
    ping.add_argument("--interval", type=float, default=0.1, help="seconds between pings (default 0.1)")
    ping.add_argument("--json", action="store_true", help="print JSON instead of text")
    ping.set_defaults(run=lambda args: _ping(args, ping))

    args = parser.parse_args(argv)
    code: int = args.run(args)
    return code
