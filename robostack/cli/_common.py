"""What every command group shares: a parser whose errors are one line, and JSON/table output."""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, NoReturn

from robostack.errors import ConfigError

if TYPE_CHECKING:
    from robostack.recording.live import LiveView

FOXGLOVE_PORT = (
    8765  # Foxglove's default WebSocket port (robostack.recording.live.DEFAULT_PORT, not imported:
)
# the foxglove-sdk loads only when --foxglove is given)


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose usage errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def float_list(text: str) -> list[float]:
    """An argparse ``type`` for a comma-separated list of finite numbers, e.g. ``--p 0.9,0.8`` (argparse names
    the flag in the message)."""
    values = []
    for item in text.split(","):
        try:
            value = float(item)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated numbers, got {item.strip()!r}"
            ) from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"expected finite numbers, got {item.strip()!r}")
        values.append(value)
    return values


def seconds(what: str) -> Any:
    """An argparse ``type`` for a duration (``--duration``): finite seconds > 0, ``what`` says on which clock.

    ``float`` reads ``inf`` and ``nan`` too; an endless run is what leaving the flag out (or Ctrl-C) is for.
    """

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what} > 0 (finite), got {text!r}") from None
        if not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"expected {what} > 0 (finite), got {value:g}")
        return value

    return parse


def seed(text: str) -> int:
    """An argparse ``type`` for ``--seed``: a whole number >= 0 (numpy's generators refuse negative seeds)."""
    return _whole(text, 0, None, "a whole number >= 0", "a seed >= 0")


def tcp_port(text: str) -> int:
    """An argparse ``type`` for a TCP port to listen on (``--foxglove PORT``): 0..65535, 0 for any free one."""
    return _whole(text, 0, 65_535, "a TCP port 0..65535", "a TCP port 0..65535")


def add_foxglove_option(parser: argparse.ArgumentParser, what: str) -> None:
    """``--foxglove [PORT]``: the live view of ``robostack sim`` and ``robostack run`` (:func:`live_view`)."""
    parser.add_argument(
        "--foxglove",
        nargs="?",
        const=FOXGLOVE_PORT,
        type=tcp_port,
        metavar="PORT",
        help=f"watch live: a Foxglove WebSocket server on 127.0.0.1:PORT (default {FOXGLOVE_PORT}; 0: any free "
        f"port, printed on stderr) with the channels --record writes{what}",
    )


def live_view(port: int | None, prog: str, *, verbose: bool, pace: str) -> LiveView | None:
    """The live view ``--foxglove`` asked for, said on stderr with where to connect (``None`` without it).

    Raises:
        LiveViewError: the server cannot listen there (the caller prints the one line and exits 2).
    """
    if port is None:
        return None
    if not verbose:  # the SDK logs a viewer that went away without closing once per message it could not send
        logging.getLogger("foxglove").setLevel(logging.CRITICAL)
    from robostack.recording.live import LiveView

    live = LiveView.start(port)
    stderr(
        f"{prog}: live view on {live.url} ({pace}): in Foxglove, Open connection → Foxglove WebSocket → "
        f"{live.url}; layout tools/foxglove/robostack-layout.json"
    )
    return live


def _whole(text: str, low: int, high: int | None, number: str, in_range: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {number}, got {text!r}") from None
    if value < low or (high is not None and value > high):
        raise argparse.ArgumentTypeError(f"expected {in_range}, got {value}")
    return value


def jsonable(value: Any) -> Any:
    """Replace non-finite floats by ``None`` so the output is strict JSON (``json`` would write Infinity)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: jsonable(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(item) for item in value]
    return value


def print_json(value: Any) -> None:
    """One line of strict JSON, flushed: a reader on a pipe (a supervisor, a dump consumer) gets it at once."""
    print(json.dumps(jsonable(value), allow_nan=False), flush=True)


def print_result(result: dict[str, Any], *, as_json: bool) -> None:
    """A flat result: one JSON object, or one ``key  value`` line per entry."""
    if as_json:
        print_json(result)
    else:
        print_table(list(result.items()))


def print_table(rows: Sequence[Sequence[object]], header: Sequence[str] | None = None) -> None:
    """Print rows as left-aligned columns; floats with 6 significant digits."""

    def cell(item: object) -> str:
        if isinstance(item, float):
            return f"{item:.6g}"
        return str(item)

    text = [[cell(item) for item in row] for row in ([header] if header else []) + list(rows)]
    if not text:
        return
    widths = [max(len(row[col]) for row in text if col < len(row)) for col in range(max(map(len, text)))]
    for row in text:
        print("  ".join(item.ljust(width) for item, width in zip(row, widths, strict=False)).rstrip())


def require(condition: bool, source: str, key: str, expected: str, got: object = None) -> None:
    """Raise a ``ConfigError`` naming source, key and expectation unless ``condition`` holds."""
    if not condition:
        raise ConfigError(source, key, expected, got)


def stderr(message: str) -> None:
    print(message, file=sys.stderr)
