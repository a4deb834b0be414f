"""Golden-vector checks: run a codec over ``firmware_proto/vectors/*.json`` and list what it gets wrong.

A codec is anything that behaves like the ``fwproto`` filter: ``(command, can, lines) -> output lines``.
``python_codec`` runs firmware_proto in-process; ``c_codec`` pipes the lines through the compiled C program,
so the same check pins both (``robostack radio vectors --check``, and the test suite).

What a user hands in is checked where it is used, as a ``ConfigError`` naming it: a vectors directory that
is missing, a file, or holds files that are not vectors (:func:`require_directory`, :func:`check`), and a C
program that is missing, not executable, or fails on the vectors (:func:`require_program`, :func:`c_codec`).
"""

from __future__ import annotations

import json
import os
import subprocess
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import firmware_proto
from firmware_proto import __main__ as fwproto
from robostack.errors import ConfigError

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


VECTOR_FILES = ("commands.json", "can.json", "telemetry.json", "rejected.json")


def require_directory(directory: Path) -> Path:
    """``directory``, if it is a directory holding every vector file; else a ``ConfigError`` naming it."""
    if not directory.exists():
        raise ConfigError(str(directory), "--dir", "a directory of golden vectors (no such directory)")
    if not directory.is_dir():
        raise ConfigError(str(directory), "--dir", "a directory of golden vectors, not a file")
    missing = [name for name in VECTOR_FILES if not (directory / name).is_file()]
    if missing:
        raise ConfigError(
            str(directory),
            "--dir",
            f"the vector files {', '.join(VECTOR_FILES)} (missing: {', '.join(missing)})",
        )
    return directory


def require_program(binary: Path) -> Path:
    """``binary``, if it is an executable file; else a ``ConfigError`` naming it."""
    if not binary.is_file():
        problem = "no such file" if not binary.exists() else "not a file"
        raise ConfigError(str(binary), "--c", f"the fwproto program ({problem})")
    if not os.access(binary, os.X_OK):
        raise ConfigError(str(binary), "--c", "the fwproto program (not executable: chmod +x)")
    return binary


def c_codec(binary: Path = C_BINARY, timeout: float = 60.0) -> Codec:
    def run(command: str, can: bool, lines: Sequence[str]) -> list[str]:
        argv = [str(binary), command, *(["--can"] if can else [])]  # command: encode, decode or stream
        try:
            done = subprocess.run(  # noqa: S603 (our own binary, fixed arguments)
                argv,
                input="".join(f"{line}\n" for line in lines),
                capture_output=True,
                text=True,
                timeout=timeout,
                check=True,
            )
        except subprocess.CalledProcessError as error:
            said = (error.stderr or "").strip().splitlines()
            detail = f"exit status {error.returncode}" + (f": {said[0][:200]}" if said else "")
            raise ConfigError(str(binary), "--c", f"a program that runs '{command}' ({detail})") from None
        except subprocess.TimeoutExpired:
            raise ConfigError(
                str(binary), "--c", f"a program that answers '{command}' in {timeout:g} s"
            ) from None
        except (OSError, UnicodeDecodeError) as error:
            raise ConfigError(str(binary), "--c", f"a program that runs '{command}' ({error})") from None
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
    path = directory / name
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise ConfigError(str(path), "", f"a readable vector file ({error.strerror or error})") from None
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as error:
        raise ConfigError(str(path), "", f"a JSON vector file ({str(error)[:120]})") from None
    if not isinstance(document, dict):
        raise ConfigError(str(path), "", "a JSON object of vectors", type(document).__name__)
    return document


@contextmanager
def _vector_file(path: Path) -> Iterator[None]:
    """Turn a vector file of the wrong shape (a missing key, a number where a list belongs) into a
    ``ConfigError`` naming the file."""
    try:
        yield
    except (KeyError, TypeError, AttributeError, IndexError) as error:
        what = f"key {error}" if isinstance(error, KeyError) else str(error)[:120]
        raise ConfigError(str(path), "", f"vectors in the documented format ({what})") from None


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

    with _vector_file(directory / "commands.json"):
        commands = load("commands.json", directory)["vectors"]
        compare("commands.json", commands, "encode", False, key="frame", want=lambda e: e["hex"])
        compare("commands.json", commands, "decode", False, key="hex", want=lambda e: e["decoded"])
    with _vector_file(directory / "can.json"):
        can = load("can.json", directory)["vectors"]
        compare("can.json", can, "encode", True, key="frame", want=lambda e: e["can"])
        compare("can.json", can, "decode", True, key="can", want=lambda e: e["decoded"])
    with _vector_file(directory / "telemetry.json"):
        telemetry = load("telemetry.json", directory)["vectors"]
        compare("telemetry.json", telemetry, "encode", False, key="frame", want=lambda e: e["hex"])
        compare("telemetry.json", telemetry, "encode", True, key="frame", want=lambda e: e["can"])
        compare("telemetry.json", telemetry, "decode", False, key="hex", want=lambda e: e["decoded"])
        compare("telemetry.json", telemetry, "decode", True, key="can", want=lambda e: e["decoded"])
    with _vector_file(directory / "rejected.json"):
        rejected = load("rejected.json", directory)
        compare("rejected.json", rejected["encode"], "encode", False, key="json", want=errors)
        compare("rejected.json", rejected["decode"], "decode", False, key="hex", want=errors)
        compare("rejected.json", rejected["decode_can"], "decode", True, key="can", want=errors)
    return compared, mismatches
