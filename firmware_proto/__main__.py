"""``python -m firmware_proto encode|decode [--can]`` (and ``stream``): the same filter as the C ``fwproto``.

encode: one JSON frame a line on stdin, its wire bytes as hex a line on stdout (``--can``: the CAN frames in
cansend notation, space-separated). decode: the reverse, one JSON a line. A rejected line prints
``{"error": kind, "field": ..., "message": ...}`` and the filter carries on, so a vector file can be piped
through both codecs and the outputs compared line by line. stream: every line is the next hex chunk of one
serial byte stream; each decoded frame prints as it completes, and a last line gives the frame and error counts.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Iterable, Sequence
from typing import TextIO

from firmware_proto import can_mapping, frames, jsonio
from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.stream import StreamDecoder

USAGE = "usage: python -m firmware_proto encode|decode [--can] < lines, or stream < hex chunks"


def encode_line(line: str, can: bool = False) -> str:
    """One output line for one JSON frame."""
    try:
        frame = jsonio.loads(line)
        if can:
            return " ".join(str(can_frame) for can_frame in can_mapping.encode(frame))
        return frames.encode(frame).hex()
    except FrameError as error:
        return jsonio.dumps(jsonio.error_json(error))


def parse_hex(text: str) -> bytes:
    text = text.strip()
    try:
        if any(ch not in "0123456789abcdefABCDEF" for ch in text):
            raise ValueError(text)
        return bytes.fromhex(text)
    except ValueError:
        raise FrameError(ErrorKind.HEX, f"expected an even number of hex digits, got {text[:40]!r}") from None


def decode_line(line: str, can: bool = False) -> str:
    """One output line for one hex frame (or one line of cansend frames with ``can``)."""
    try:
        if can:
            frame = can_mapping.decode([can_mapping.CanFrame.parse(token) for token in line.split()])
        else:
            frame = frames.decode(parse_hex(line))
        return jsonio.dumps(jsonio.to_json(frame))
    except FrameError as error:
        return jsonio.dumps(jsonio.error_json(error))


def stream_lines(lines: Iterable[str]) -> list[str]:
    """The ``stream`` filter: decoded frames as they complete, then ``{"frames": n, "errors": {...}}``."""
    decoder = StreamDecoder()
    out = []
    for line in lines:
        try:
            chunk = parse_hex(line)
        except FrameError as error:
            out.append(jsonio.dumps(jsonio.error_json(error)))
            continue
        out += [jsonio.dumps(jsonio.to_json(frame)) for frame in decoder.feed(chunk)]
    errors = {kind.value: decoder.errors[kind] for kind in ErrorKind if decoder.errors[kind]}
    out.append(jsonio.dumps({"frames": decoder.frames, "errors": errors}))
    return out


def run(command: str, can: bool, lines: TextIO, out: TextIO) -> None:
    if command == "stream":
        for line in stream_lines(lines):
            out.write(line + "\n")
        return
    convert = encode_line if command == "encode" else decode_line
    for line in lines:
        if line.strip():
            out.write(convert(line, can) + "\n")


def main(argv: Sequence[str]) -> int:
    args = list(argv)
    can = "--can" in args
    rest = [arg for arg in args if arg != "--can"]
    if len(rest) != 1 or rest[0] not in ("encode", "decode", "stream") or (can and rest[0] == "stream"):
        print(USAGE, file=sys.stderr)
        return 2
    # Bytes that are not UTF-8 become U+FFFD instead of stopping the filter.
    run(rest[0], can, io.TextIOWrapper(sys.stdin.buffer, encoding="utf-8", errors="replace"), sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
