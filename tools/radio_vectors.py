"""Regenerate ``firmware_proto/vectors/*.json`` from the Python codec: ``python -m tools.radio_vectors``.

The vectors pin the wire format: once committed, both codecs must reproduce them byte for byte
(``robostack radio vectors --check``, tests/firmware_proto/test_vectors.py). Regenerate only on purpose,
when the format changes and PROTOCOL_VERSION with it; the diff is the review.
"""

from __future__ import annotations

import json
import sys
import zlib
from pathlib import Path
from typing import Any

from firmware_proto import __main__ as fwproto
from firmware_proto import cobs

OUT = Path(__file__).resolve().parents[1] / "firmware_proto" / "vectors"


def _cmd(robot_id: int, **values: Any) -> dict[str, Any]:
    return {"robot_id": robot_id, **values}


VALID_COMMANDS: list[tuple[str, dict[str, Any]]] = [
    (
        "the issue's example",
        {
            "seq": 17,
            "commands": [
                {
                    "robot_id": 3,
                    "vx": 1.25,
                    "vy": -0.5,
                    "omega": 2.0,
                    "kick": "none",
                    "kick_speed": 0.0,
                    "dribbler": 0.5,
                    "stop": False,
                    "estop": False,
                }
            ],
        },
    ),
    ("no commands (a keep-alive)", {"seq": 0, "commands": []}),
    ("all zero: COBS replaces every 0x00", {"seq": 256, "commands": [_cmd(0)]}),
    (
        "every field at its maximum",
        {
            "seq": 65535,
            "commands": [
                _cmd(
                    15,
                    vx=5.0,
                    vy=5.0,
                    omega=30.0,
                    kick="chip",
                    kick_speed=6.5,
                    dribbler=1.0,
                    stop=True,
                    estop=True,
                )
            ],
        },
    ),
    ("every field at its minimum", {"seq": 1, "commands": [_cmd(0, vx=-5.0, vy=-5.0, omega=-30.0)]}),
    (
        "halves round away from zero",
        {
            "seq": 2,
            "commands": [
                _cmd(1, vx=0.0005, vy=-0.0005, omega=0.002, kick="flat", kick_speed=0.025, dribbler=0.01)
            ],
        },
    ),
    (
        "just below a half rounds down",
        {"seq": 3, "commands": [_cmd(2, vx=0.00049, vy=-0.00049, omega=-0.0019)]},
    ),
    (
        "integers where numbers are expected",
        {"seq": 4, "commands": [_cmd(4, vx=1, vy=-2, omega=3, kick_speed=2)]},
    ),
    ("only robot_id given: the rest is zero", {"seq": 5, "commands": [{"robot_id": 9}]}),
    ("stop and emergency stop", {"seq": 6, "commands": [_cmd(5, stop=True), _cmd(6, estop=True)]}),
    (
        "a full field: 11 robots",
        {
            "seq": 4242,
            "commands": [
                _cmd(
                    i,
                    vx=round(0.37 * i - 2, 3),
                    vy=round(1.1 - 0.21 * i, 3),
                    omega=round(2.5 * i - 12, 3),
                    dribbler=0.3,
                )
                for i in range(11)
            ],
        },
    ),
    (
        "16 robots, the largest frame",
        {
            "seq": 777,
            "commands": [
                _cmd(15 - i, vx=4.999, vy=-4.999, omega=29.996, kick="flat", kick_speed=6.45, dribbler=0.98)
                for i in range(16)
            ],
        },
    ),
]

VALID_TELEMETRY: list[tuple[str, dict[str, Any]]] = [
    (
        "healthy robot",
        {"telemetry": {"robot_id": 3, "seq_echo": 17, "battery": 16.2, "kicker_charged": True}},
    ),
    (
        "ball held, seq wrapped",
        {"telemetry": {"robot_id": 0, "seq_echo": 65535, "battery": 0.0, "ball_in_dribbler": True}},
    ),
    ("every fault", {"telemetry": {"robot_id": 15, "seq_echo": 0, "battery": 60.0, "faults": 255}}),
    (
        "radio timeout, low battery",
        {"telemetry": {"robot_id": 7, "seq_echo": 1234, "battery": 13.999, "faults": 40}},
    ),
]

REJECTED_ENCODE: list[tuple[str, str]] = [
    ("NaN", '{"seq": 1, "commands": [{"robot_id": 1, "vx": NaN}]}'),
    ("+inf", '{"seq": 1, "commands": [{"robot_id": 1, "vy": Infinity}]}'),
    ("-inf", '{"seq": 1, "commands": [{"robot_id": 1, "omega": -Infinity}]}'),
    ("overflow to inf", '{"seq": 1, "commands": [{"robot_id": 1, "vx": 1e999}]}'),
    ("vx just above 5", '{"seq": 1, "commands": [{"robot_id": 1, "vx": 5.0001}]}'),
    ("omega below -30", '{"seq": 1, "commands": [{"robot_id": 1, "omega": -30.5}]}'),
    ("negative kick speed", '{"seq": 1, "commands": [{"robot_id": 1, "kick": "flat", "kick_speed": -0.1}]}'),
    ("kick speed above 6.5", '{"seq": 1, "commands": [{"robot_id": 1, "kick": "chip", "kick_speed": 6.6}]}'),
    ("dribbler above 1", '{"seq": 1, "commands": [{"robot_id": 1, "dribbler": 1.5}]}'),
    ("robot id 16", '{"seq": 1, "commands": [{"robot_id": 16}]}'),
    ("robot id as a float", '{"seq": 1, "commands": [{"robot_id": 3.0}]}'),
    ("robot id as a bool", '{"seq": 1, "commands": [{"robot_id": true}]}'),
    ("vx as a string", '{"seq": 1, "commands": [{"robot_id": 1, "vx": "1.0"}]}'),
    ("stop as a number", '{"seq": 1, "commands": [{"robot_id": 1, "stop": 1}]}'),
    ("unknown kick", '{"seq": 1, "commands": [{"robot_id": 1, "kick": "lob"}]}'),
    ("kick as a number", '{"seq": 1, "commands": [{"robot_id": 1, "kick": 1}]}'),
    ("seq -1", '{"seq": -1, "commands": []}'),
    ("seq 65536", '{"seq": 65536, "commands": []}'),
    ("the structure is checked before seq", '{"seq": "x", "commands": [{"robot_id": 1, "omgea": 1}]}'),
    ("17 commands", json.dumps({"seq": 1, "commands": [{"robot_id": i % 16} for i in range(17)]})),
    ("robot commanded twice", '{"seq": 1, "commands": [{"robot_id": 4}, {"robot_id": 4}]}'),
    ("a typo in a key", '{"seq": 1, "commands": [{"robot_id": 1, "omgea": 1.0}]}'),
    ("missing robot_id", '{"seq": 1, "commands": [{"vx": 1.0}]}'),
    ("missing seq", '{"commands": []}'),
    ("repeated key", '{"seq": 1, "commands": [{"robot_id": 1, "vx": 1.0, "vx": 2.0}]}'),
    ("commands not a list", '{"seq": 1, "commands": {"robot_id": 1}}'),
    ("a command not an object", '{"seq": 1, "commands": [7]}'),
    ("top level is a list", '[{"seq": 1}]'),
    ("not JSON", "seq=1 vx=2"),
    ("trailing garbage", '{"seq": 1, "commands": []} x'),
    ("telemetry: battery above 60", '{"telemetry": {"robot_id": 1, "seq_echo": 1, "battery": 60.5}}'),
    ("telemetry: faults 256", '{"telemetry": {"robot_id": 1, "seq_echo": 1, "faults": 256}}'),
    ("telemetry: missing seq_echo", '{"telemetry": {"robot_id": 1}}'),
    ("telemetry beside commands", '{"seq": 1, "commands": [], "telemetry": {"robot_id": 1, "seq_echo": 1}}'),
]


def _wire(payload: bytes) -> str:
    return (cobs.encode(payload) + b"\x00").hex()


def _sealed(body: bytes) -> bytes:
    return body + zlib.crc32(body).to_bytes(4, "little")


def _command_word(**codes: int) -> bytes:
    layout = {"robot_id": 0, "kick": 4, "stop": 6, "estop": 7, "vx": 8, "vy": 22, "omega": 36}
    widths = {"robot_id": 4, "kick": 2, "stop": 1, "estop": 1, "vx": 14, "vy": 14, "omega": 14}
    word = 0
    for name, code in codes.items():
        word |= (code & ((1 << widths[name]) - 1)) << layout[name]
    return word.to_bytes(8, "little")


def _rejected_decode() -> list[tuple[str, str]]:
    good = bytes.fromhex(fwproto.encode_line(json.dumps(VALID_COMMANDS[0][1])))
    payload = cobs.decode(good[:-1])
    flipped = bytearray(payload)
    flipped[6] ^= 0x10
    header = bytes((1, 1, 9, 0))
    return [
        ("a lone delimiter is too short", "00"),
        ("no delimiter at the end", good[:-1].hex()),
        ("one bit flipped", _wire(bytes(flipped))),
        ("CRC bytes swapped", _wire(payload[:-4] + payload[-4:][::-1])),
        ("COBS block runs past the end", "0a01020300"),
        ("0x00 inside the frame", good[:5].hex() + "00" + good[5:].hex()),
        ("shorter than the smallest frame", _wire(_sealed(bytes((1, 1, 0))))),
        ("longer than the longest frame", "ff" * 140 + "00"),
        ("version 2", _wire(_sealed(bytes((2, 1, 0, 0, 0))))),
        ("unknown frame kind", _wire(_sealed(bytes((1, 7, 0, 0, 0))))),
        ("17 robots announced", _wire(_sealed(bytes((1, 1, 0, 0, 17))))),
        (
            "count says 2, one command follows",
            _wire(_sealed(header + bytes((2,)) + _command_word(robot_id=1))),
        ),
        ("vx code 5001", _wire(_sealed(header + bytes((1,)) + _command_word(robot_id=1, vx=5001)))),
        ("vy code -5001", _wire(_sealed(header + bytes((1,)) + _command_word(robot_id=1, vy=-5001)))),
        ("omega code 7501", _wire(_sealed(header + bytes((1,)) + _command_word(robot_id=1, omega=7501)))),
        ("kick code 3 is reserved", _wire(_sealed(header + bytes((1,)) + _command_word(robot_id=1, kick=3)))),
        (
            "one robot twice",
            _wire(
                _sealed(header + bytes((2,)) + _command_word(robot_id=5) + _command_word(robot_id=5, vx=1))
            ),
        ),
        ("telemetry one byte short", _wire(_sealed(bytes((1, 2)) + bytes(5)))),
        ("telemetry reserved bit 6", _wire(_sealed(bytes((1, 2, 0x40)) + bytes(5)))),
        (
            "telemetry battery code 60001",
            _wire(_sealed(bytes((1, 2, 1, 0, 0)) + (60001).to_bytes(2, "little") + b"\0")),
        ),
        ("not hex", "zz00"),
        ("odd number of hex digits", "0a0"),
    ]


REJECTED_CAN: list[tuple[str, str]] = [
    ("command before any header", "113#03E204834F1F0064"),
    ("robot id disagrees with the arbitration id", "100#01110001 114#03E204834F1F0064"),
    ("telemetry id disagrees with its robot id", "126#25FFFF543D09"),
    ("header with 3 data bytes", "100#011100"),
    ("command with 7 data bytes", "100#01110001 113#03E204834F1F00"),
    ("telemetry with 8 data bytes", "125#25FFFF543D090000"),
    ("header version 2", "100#02110001"),
    ("17 robots announced", "100#01110011"),
    ("count says 2, one command follows", "100#01110002 113#03E204834F1F0064"),
    ("a telemetry frame inside a commands frame", "100#01110001 125#25FFFF543D09"),
    ("kick code 3 is reserved", "100#01110001 113#33E204834F1F0064"),
    ("one robot twice", "100#01110002 113#03E204834F1F0064 113#03E204834F1F0064"),
    ("unknown arbitration id", "7FF#00"),
    ("not cansend notation", "100-01110001"),
    ("odd number of data digits", "100#0111000"),
]


def _entry(name: str, **fields: Any) -> dict[str, Any]:
    return {"name": name, **fields}


def build() -> dict[str, dict[str, Any]]:
    def outcome(line: str) -> dict[str, Any]:
        result: dict[str, Any] = json.loads(line)
        result.pop("message", None)
        return result

    commands = [
        _entry(
            name,
            frame=frame,
            hex=fwproto.encode_line(json.dumps(frame)),
            decoded=json.loads(fwproto.decode_line(fwproto.encode_line(json.dumps(frame)))),
        )
        for name, frame in VALID_COMMANDS
    ]
    telemetry = [
        _entry(
            name,
            frame=frame,
            hex=fwproto.encode_line(json.dumps(frame)),
            can=fwproto.encode_line(json.dumps(frame), can=True),
            decoded=json.loads(fwproto.decode_line(fwproto.encode_line(json.dumps(frame)))),
        )
        for name, frame in VALID_TELEMETRY
    ]
    can = []
    for name, frame in VALID_COMMANDS:
        line = fwproto.encode_line(json.dumps(frame), can=True)
        can.append(
            _entry(name, frame=frame, can=line, decoded=json.loads(fwproto.decode_line(line, can=True)))
        )
    rejected = {
        "encode": [
            _entry(name, json=line, **outcome(fwproto.encode_line(line))) for name, line in REJECTED_ENCODE
        ],
        "decode": [
            _entry(name, hex=text, **outcome(fwproto.decode_line(text))) for name, text in _rejected_decode()
        ],
        "decode_can": [
            _entry(name, can=text, **outcome(fwproto.decode_line(text, can=True)))
            for name, text in REJECTED_CAN
        ],
    }
    for group in rejected.values():
        for entry in group:
            if "error" not in entry:
                raise SystemExit(f"vector {entry['name']!r} is meant to be rejected but decodes")
    note = (
        "Generated by tools/radio_vectors.py from the Python codec; both codecs must reproduce every entry."
    )
    return {
        "commands.json": {"note": note, "vectors": commands},
        "telemetry.json": {"note": note, "vectors": telemetry},
        "can.json": {"note": note, "vectors": can},
        "rejected.json": {"note": note, **rejected},
    }


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, document in build().items():
        (OUT / name).write_text(json.dumps(document, indent=1, ensure_ascii=False) + "\n")
        print(f"wrote {OUT / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
