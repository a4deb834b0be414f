"""Golden-vector checks: run a codec over ``firmware_proto/vectors/*.json`` and list what it gets wrong.

A codec is anything that behaves like the ``fwproto`` filter: ``(command, can, lines) -> output lines``.
``python_codec`` runs firmware_proto in-process; ``c_codec`` pipes the lines through the compiled C program,
so the same check pins both (``robostack radio vectors --check``, and the test suite).
"""

from __future__ import annotations

import json
import subprocess
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import firmware_proto
from firmware_proto import __main__ as fwproto

Codec = Callable[[str, bool, Sequence[str]], list[str]]

PACKAGE_DIR = Path(firmware_proto.__file__).resolve().parent
VECTORS_DIR = PACKAGE_DIR / "vectors"
C_DIR = PACKAGE_DIR / "c"
C_BINARY = C_DIR / "build" / "fwproto"


def python_codec(command: str, can: bool, lines: Sequence[str]) -> list[str]:
    convert = fwproto.encode_line if command == "encode" else fwproto.decode_line
    return [convert(line, can) for line in lines]


def build_c(source_dir: Path = C_DIR, timeout: float = 120.0) -> Path:
    """``make -C firmware_proto/c``; the path of ``fwproto``. Raises ``subprocess`` errors on failure."""
    subprocess.run(["make", "-s", "-C", str(source_dir)], check=True, capture_output=True, timeout=timeout)  # noqa: S603, S607
    return source_dir / "build" / "fwproto"


def c_codec(binary: Path = C_BINARY, timeout: float = 60.0) -> Codec:
    def run(command: str, can: bool, lines: Sequence[str]) -> list[str]:
        argv = [str(binary), command, *(["--can"] if can else [])]  # command: encode, decode or stream
        done = subprocess.run(  # noqa: S603 (our own binary, fixed arguments)
            argv,
            input="".join(f"{line}\n" for line in lines),
            capture_output=True,
            text=True,
            timeout=timeout,
            check=True,
        )
        return done.stdout.splitlines()

    return run


@dataclass(frozen=True)
class Mismatch:
    file: str
    name: str
    what: str
    expected: object
    got: object

    def __str__(self) -> str:
        return f"{self.file}: {self.name!r}: {self.what}: expected {self.expected!r}, got {self.got!r}"


def outcome(line: str) -> Any:
    """A decoder's output line as data; error messages are free text and not compared."""
    try:
        result = json.loads(line)
    except json.JSONDecodeError:
        return line
    if isinstance(result, dict):
        result.pop("message", None)
    return result


def load(name: str, directory: Path = VECTORS_DIR) -> dict[str, Any]:
    document: dict[str, Any] = json.loads((directory / name).read_text())
    return document


def check(codec: Codec, directory: Path = VECTORS_DIR) -> tuple[int, list[Mismatch]]:
    """Run every vector through ``codec``: the number of comparisons made, and the ones that failed."""
    mismatches: list[Mismatch] = []
    compared = 0

    def compare(
        file: str, entries: list[dict[str, Any]], command: str, can: bool, *, key: str, want: Any
    ) -> None:
        nonlocal compared
        lines = [entry[key] if isinstance(entry[key], str) else json.dumps(entry[key]) for entry in entries]
        outputs = codec(command, can, lines)
        if len(outputs) != len(entries):
            mismatches.append(Mismatch(file, "*", f"{command} line count", len(entries), len(outputs)))
            return
        for entry, output in zip(entries, outputs, strict=True):
            compared += 1
            expected = want(entry)
            got = output if isinstance(expected, str) else outcome(output)
            if got != expected:
                mismatches.append(
                    Mismatch(file, entry["name"], f"{command}{' --can' if can else ''}", expected, got)
                )

    def errors(entry: dict[str, Any]) -> dict[str, Any]:
        return {key: entry[key] for key in ("error", "field") if key in entry}

    commands = load("commands.json", directory)["vectors"]
    compare("commands.json", commands, "encode", False, key="frame", want=lambda e: e["hex"])
    compare("commands.json", commands, "decode", False, key="hex", want=lambda e: e["decoded"])
    can = load("can.json", directory)["vectors"]
    compare("can.json", can, "encode", True, key="frame", want=lambda e: e["can"])
    compare("can.json", can, "decode", True, key="can", want=lambda e: e["decoded"])
    telemetry = load("telemetry.json", directory)["vectors"]
    compare("telemetry.json", telemetry, "encode", False, key="frame", want=lambda e: e["hex"])
    compare("telemetry.json", telemetry, "encode", True, key="frame", want=lambda e: e["can"])
    compare("telemetry.json", telemetry, "decode", False, key="hex", want=lambda e: e["decoded"])
    compare("telemetry.json", telemetry, "decode", True, key="can", want=lambda e: e["decoded"])
    rejected = load("rejected.json", directory)
    compare("rejected.json", rejected["encode"], "encode", False, key="json", want=errors)
    compare("rejected.json", rejected["decode"], "decode", False, key="hex", want=errors)
    compare("rejected.json", rejected["decode_can"], "decode", True, key="can", want=errors)
    return compared, mismatches
