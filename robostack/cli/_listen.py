"""The listening loop the ``dump`` commands share: bounded by ``--frames`` and ``--timeout``, never blocking
for long, reading the wall clock on the pipeline's behalf (the CLI is the one place allowed to)."""

from __future__ import annotations

import argparse
import logging
import time
from collections.abc import Callable
from typing import Any, TypeVar

from robostack.cli._common import print_json, stderr
from robostack.net.decoding import Datagram, DecodingReceiver
from robostack.net.udp import ReceiverError, is_multicast

T = TypeVar("T")
WAKE_S = 0.25  # how often the loop looks at the clock while nothing arrives


def add_listen_options(parser: argparse.ArgumentParser, address: str, port: int) -> None:
    parser.add_argument(
        "--address", default=address, help=f"multicast group or unicast address (default {address})"
    )
    parser.add_argument("--port", type=int, default=port, help=f"UDP port (default {port})")
    parser.add_argument(
        "--interface", help="multicast only: the interface (address or name) facing the field"
    )
    parser.add_argument("--frames", type=int, help="stop after N lines")
    parser.add_argument(
        "--timeout", type=float, help="stop after S seconds (exit 1 if no line came, or fewer than --frames)"
    )
    parser.add_argument("--json", action="store_true", help="JSON lines instead of text")


def check_listen_options(args: argparse.Namespace, parser: argparse.ArgumentParser) -> None:
    if not 1 <= args.port <= 65_535:  # 0 would listen on a port the system picks, where nothing is sent
        parser.error(f"--port: expected 1..65535, got {args.port}")
    if args.frames is not None and args.frames < 1:
        parser.error(f"--frames: expected a count >= 1, got {args.frames}")
    if args.timeout is not None and not args.timeout > 0:
        parser.error(f"--timeout: expected seconds > 0, got {args.timeout}")
    try:
        multicast = is_multicast(args.address)
    except ReceiverError:
        parser.error(f"--address: expected an IPv4 address, got {args.address!r}")
    if args.interface is not None and not multicast:
        parser.error(f"--interface: only for a multicast --address, got {args.address}")


def emit(line: dict[str, Any], as_json: bool, text: Callable[[dict[str, Any]], str]) -> None:
    if as_json:
        print_json(line)
    else:
        print(text(line), flush=True)


def listen(
    args: argparse.Namespace,
    prog: str,
    open_receiver: Callable[..., DecodingReceiver[T]],
    handle: Callable[[Datagram[T], DecodingReceiver[T]], bool],
    on_open: Callable[[], None] | None = None,
) -> int:
    """Receive until ``--frames`` lines were printed (``handle`` returns True per line) or ``--timeout``.

    Exit codes: 0 done, 1 the timeout came before ``--frames`` (or, without ``--frames``, before any line),
    2 the socket could not be opened.
    """
    # Dropped datagrams are reported by the receivers' loggers (rate-limited); show them as one-line notes.
    logging.basicConfig(level=logging.WARNING, format=f"{prog}: %(message)s")
    clock = time.monotonic
    deadline = None if args.timeout is None else clock() + args.timeout
    printed = 0
    try:
        receiver = open_receiver(args.address, args.port, args.interface, clock=clock)
    except ReceiverError as error:
        stderr(f"{prog}: {error}")
        return 2
    if on_open is not None:
        on_open()
    with receiver:
        while args.frames is None or printed < args.frames:
            wait = WAKE_S if deadline is None else min(WAKE_S, deadline - clock())
            if wait <= 0:
                break
            if not receiver.wait(wait):
                continue
            for datagram in receiver.poll():
                if handle(datagram, receiver):
                    printed += 1
                    if args.frames is not None and printed >= args.frames:
                        break
    if args.frames is not None and printed < args.frames:
        stderr(f"{prog}: timeout after {args.timeout} s with {printed} of {args.frames} lines")
        return 1
    if printed == 0:
        stderr(f"{prog}: timeout after {args.timeout} s with no line from {args.address}:{args.port}")
        return 1
    return 0
