"""Golden vectors for both codecs, and the C <-> Python cross-check on thousands of random frames."""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any

import pytest

from robostack.radio import vectors

SEED = 20261214


def test_python_codec_reproduces_the_vectors() -> None:
    compared, mismatches = vectors.check(vectors.python_codec)
    assert compared > 100
    assert not mismatches, "\n".join(map(str, mismatches))


def test_c_codec_reproduces_the_vectors(fwproto_binary: Path) -> None:
    compared, mismatches = vectors.check(vectors.c_codec(fwproto_binary))
    assert compared > 100
    assert not mismatches, "\n".join(map(str, mismatches))


def test_vectors_cover_every_frame_kind_and_error_kind() -> None:
    from firmware_proto import ErrorKind

    rejected = vectors.load("rejected.json")
    kinds = {entry["error"] for group in ("encode", "decode", "decode_can") for entry in rejected[group]}
    assert kinds == {kind.value for kind in ErrorKind}
    assert len(vectors.load("commands.json")["vectors"]) >= 10
    assert len(vectors.load("telemetry.json")["vectors"]) >= 3


def _value(rng: random.Random, low: float, high: float, per_unit: int) -> float | int | str:
    roll = rng.random() * (1.0 if rng.random() < 0.02 else 0.9)  # rarely out of range: most frames are valid
    if roll < 0.45:
        return rng.uniform(low, high)
    if roll < 0.75:  # exact halves and their neighbours: where rounding rules differ
        code = rng.randint(round(low * per_unit), round(high * per_unit) - 1)
        return (code + 0.5) / per_unit
    if roll < 0.9:
        return round(rng.uniform(low, high), rng.randint(0, 4))
    if roll < 0.97:
        return rng.choice([low, high, low - 1e-9, high + 1e-9, 0, -0.0, 2 * high + 1])
    return rng.choice(["NaN", "Infinity", "-Infinity"])


def _command(rng: random.Random, robot_id: int) -> dict[str, Any]:
    command: dict[str, Any] = {
        "robot_id": robot_id,
        "vx": _value(rng, -5.0, 5.0, 1000),
        "vy": _value(rng, -5.0, 5.0, 1000),
        "omega": _value(rng, -30.0, 30.0, 250),
        "kick": rng.choice(["none", "flat", "chip"]),
        "kick_speed": _value(rng, 0.0, 6.5, 20),
        "dribbler": _value(rng, 0.0, 1.0, 50),
        "stop": rng.random() < 0.1,
        "estop": rng.random() < 0.05,
    }
    for key in rng.sample(sorted(command)[1:], rng.randint(0, 3)):
        del command[key]
    return command


def _json_line(document: dict[str, Any]) -> str:
    text = json.dumps(document)
    for literal in ("NaN", "Infinity", "-Infinity"):
        text = text.replace(f'"{literal}"', literal)
    return text


def _random_frames(rng: random.Random, count: int) -> list[str]:
    lines = []
    for _ in range(count):
        if rng.random() < 0.15:
            telemetry = {
                "robot_id": rng.randint(0, 15),
                "seq_echo": rng.randint(0, 0xFFFF),
                "battery": _value(rng, 0.0, 60.0, 1000),
                "ball_in_dribbler": rng.random() < 0.5,
                "kicker_charged": rng.random() < 0.5,
                "faults": rng.randint(0, 255),
            }
            lines.append(_json_line({"telemetry": telemetry}))
            continue
        ids = rng.sample(range(16), rng.randint(0, 16))
        lines.append(_json_line({"seq": rng.randint(0, 0xFFFF), "commands": [_command(rng, i) for i in ids]}))
    return lines


def _damaged(rng: random.Random, hex_lines: list[str]) -> list[str]:
    out = []
    for line in hex_lines:
        wire = bytearray(bytes.fromhex(line))
        roll = rng.random()
        if roll < 0.3:
            for _ in range(rng.randint(1, 6)):
                wire[rng.randrange(len(wire) - 1)] ^= 1 << rng.randrange(8)
        elif roll < 0.5:
            wire = wire[: rng.randrange(1, len(wire))] + b"\x00"
        elif roll < 0.7:
            wire = bytearray(rng.randbytes(rng.randint(1, 160)))
        elif roll < 0.85:  # a re-sealed payload with one byte changed: past the CRC, into the later checks
            from firmware_proto import cobs, frames

            payload = bytearray(cobs.decode(bytes(wire[:-1])))
            payload[rng.randrange(len(payload) - 4)] = rng.randrange(256)
            body = bytes(payload[:-4])
            wire = bytearray(cobs.encode(body + frames.crc32(body).to_bytes(4, "little")) + b"\x00")
        out.append(wire.hex())
    return out


def _same(python: list[str], c: list[str]) -> list[tuple[str, str]]:
    return [(p, q) for p, q in zip(python, c, strict=True) if vectors.outcome(p) != vectors.outcome(q)]


@pytest.mark.parametrize("can", [False, True], ids=["serial", "can"])
def test_c_and_python_agree_on_thousands_of_random_frames(fwproto_binary: Path, can: bool) -> None:
    rng = random.Random(SEED + can)
    c_codec = vectors.c_codec(fwproto_binary)
    lines = _random_frames(rng, 3000)
    py_encoded = vectors.python_codec("encode", can, lines)
    c_encoded = c_codec("encode", can, lines)
    mismatches = _same(py_encoded, c_encoded)
    assert not mismatches, mismatches[:3]
    accepted = [line for line in py_encoded if not line.startswith("{")]
    assert len(accepted) > 1000  # the generator is not rejecting everything
    assert len(accepted) < len(lines)  # and it does exercise the rejections
    py_decoded = vectors.python_codec("decode", can, accepted)
    assert py_decoded == c_codec("decode", can, accepted)  # byte-identical JSON text
    if not can:
        damaged = _damaged(rng, accepted)
        mismatches = _same(vectors.python_codec("decode", False, damaged), c_codec("decode", False, damaged))
        assert not mismatches, mismatches[:3]


def test_c_and_python_stream_decoders_agree_on_damaged_streams(fwproto_binary: Path) -> None:
    """Random frames, garbage, cuts and oversized runs, in random chunks, through both stream decoders."""
    from firmware_proto import __main__ as fwproto

    rng = random.Random(SEED + 7)
    wires = [
        bytes.fromhex(line)
        for line in vectors.python_codec("encode", False, _random_frames(rng, 400))
        if not line.startswith("{")
    ]
    for trial in range(20):
        stream = bytearray()
        for wire in rng.sample(wires, 15):
            roll = rng.random()
            if roll < 0.15:
                stream += rng.randbytes(rng.randint(1, 300))  # line noise, sometimes with delimiters
            elif roll < 0.25:
                stream += wire[: rng.randrange(1, len(wire))]  # a sender reset mid-frame
            elif roll < 0.3:
                stream += b"\x55" * rng.randint(139, 400)  # oversized
            stream += wire
        cuts = sorted(rng.sample(range(1, len(stream)), 12))
        chunks = [stream[a:b].hex() for a, b in zip([0, *cuts], [*cuts, len(stream)], strict=True)]
        python = fwproto.stream_lines(chunks)
        c = vectors.c_codec(fwproto_binary)("stream", False, chunks)
        assert python == c, f"trial {trial}"
        assert json.loads(python[-1])["frames"] >= 1


def _junk_json(rng: random.Random, lines: list[str]) -> list[str]:
    junk = []
    for line in lines:
        chars = list(line)
        for _ in range(rng.randint(1, 5)):
            chars[rng.randrange(len(chars))] = rng.choice('{}[]",:0123456789.eE-+ntfaluNIy\\')
        junk.append("".join(chars))
    return [
        *junk,
        "[" * 600 + "]" * 600,
        '{"a":' * 700,
        '"\\u12',
        "-",
        "1e",
        '{"seq": 1e400, "commands": []}',
        *(f'{{"seq": 1, "commands": [{{"robot_id": {"7" * digits}}}]}}' for digits in (4300, 4301)),
    ]


def test_c_and_python_agree_on_mangled_json(fwproto_binary: Path) -> None:
    rng = random.Random(SEED + 11)
    junk = _junk_json(rng, _random_frames(rng, 1500))
    python = vectors.python_codec("encode", False, junk)
    c = vectors.c_codec(fwproto_binary)("encode", False, junk)
    mismatches = [
        (j, p, q) for j, p, q in zip(junk, python, c, strict=True) if vectors.outcome(p) != vectors.outcome(q)
    ]
    assert not mismatches, mismatches[:3]


@pytest.mark.slow
def test_the_c_codec_is_clean_under_address_and_undefined_behaviour_sanitizers() -> None:
    import subprocess

    subprocess.run(
        ["make", "-s", "-C", str(vectors.C_DIR), "sanitize"], check=True, capture_output=True, timeout=300
    )
    codec = vectors.c_codec(vectors.C_DIR / "build" / "fwproto-sanitized", timeout=300)
    assert not vectors.check(codec)[1]
    rng = random.Random(SEED + 13)
    lines = _random_frames(rng, 3000)
    encoded = codec("encode", False, lines)
    assert encoded == vectors.python_codec("encode", False, lines) or not _same(
        encoded, vectors.python_codec("encode", False, lines)
    )
    accepted = [line for line in encoded if not line.startswith("{")]
    codec("decode", False, accepted + _damaged(rng, accepted))
    codec("encode", False, _junk_json(rng, lines))
    codec("encode", True, lines)
    codec("stream", False, [rng.randbytes(rng.randint(1, 400)).hex() for _ in range(500)])


def test_the_firmware_example_in_the_spec_compiles(fwproto_binary: Path, tmp_path: Path) -> None:
    """SPEC.md §11's robot-side loop is real code against fwproto.h, not a sketch that drifts."""
    import re
    import subprocess

    spec = (vectors.PACKAGE_DIR / "SPEC.md").read_text()
    example = re.search(r"## 11\..*?```c\n(.*?)```", spec, re.DOTALL)
    assert example, "SPEC.md §11 has no C example"
    robot = (
        "#define MY_ROBOT_ID 3u\n"
        + example.group(1).replace(
            '#include "fwproto.h"\n',
            '#include "fwproto.h"\nstatic void apply_command(const fwp_command *c) { (void)c; }\n',
        )
        + "int main(void) { fwp_stream_init(&rx); on_uart_byte(0); return (int)last_seq; }\n"
    )
    (tmp_path / "robot.c").write_text(robot)
    flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", f"-I{vectors.C_DIR}"]
    library = vectors.C_DIR / "build" / "libfwproto.a"
    subprocess.run(
        ["cc", *flags, str(tmp_path / "robot.c"), str(library), "-o", str(tmp_path / "robot")],
        check=True,
        capture_output=True,
        timeout=60,
    )
