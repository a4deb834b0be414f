"""The JSON form of frames that ``fwproto`` (C) and ``python -m firmware_proto`` read and write.

``{"seq": 17, "commands": [{"robot_id": 3, "vx": 1.25, ...}]}`` is a commands frame and
``{"telemetry": {"robot_id": 3, "seq_echo": 17, ...}}`` a telemetry frame. Only ``robot_id`` (and ``seq`` /
``seq_echo``) are required; a missing field takes its zero value. Unknown or repeated keys are errors, so a
typo (``"omgea"``) cannot silently send 0. Both codecs implement exactly these rules (SPEC.md §8).
"""

from __future__ import annotations

import json
from typing import Any

from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.frames import Frame, RadioFrame, TelemetryFrame
from firmware_proto.records import Kick, RobotCommand, RobotFault, Telemetry

_COMMAND_KEYS = ("robot_id", "vx", "vy", "omega", "kick", "kick_speed", "dribbler", "stop", "estop")
_TELEMETRY_KEYS = ("robot_id", "seq_echo", "battery", "ball_in_dribbler", "kicker_charged", "faults")
_KICKS = {kick.name.lower(): kick for kick in Kick}


def _no_repeats(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    result: dict[str, Any] = {}
    for key, value in pairs:
        if key in result:
            raise FrameError(ErrorKind.JSON, f"key {key!r} appears twice", key)
        result[key] = value
    return result


def loads(text: str) -> Frame:
    """Parse one JSON frame; ``FrameError`` (``json`` or ``value``) naming the key that is wrong."""
    try:
        document = json.loads(text, object_pairs_hook=_no_repeats)
    except FrameError:  # a repeated key, from _no_repeats
        raise
    except (ValueError, RecursionError) as error:  # ValueError: also integers beyond 4300 digits
        raise FrameError(ErrorKind.JSON, f"not JSON: {error}") from None
    return from_json(document)


def _object(value: object, keys: tuple[str, ...], path: str, required: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise FrameError(ErrorKind.JSON, f"expected an object, got {value!r}", path or None)
    for key in value:
        if key not in keys:
            raise FrameError(
                ErrorKind.JSON, f"unknown key; expected one of {', '.join(keys)}", _join(path, key)
            )
    for key in required:
        if key not in value:
            raise FrameError(ErrorKind.JSON, "missing", _join(path, key))
    return value


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def from_json(document: object) -> Frame:
    if isinstance(document, dict) and "telemetry" in document:
        _object(document, ("telemetry",), "", ("telemetry",))
        fields = _object(document["telemetry"], _TELEMETRY_KEYS, "telemetry", ("robot_id", "seq_echo"))
        telemetry = Telemetry(
            robot_id=fields["robot_id"],
            seq_echo=fields["seq_echo"],
            battery=fields.get("battery", 0.0),
            ball_in_dribbler=fields.get("ball_in_dribbler", False),
            kicker_charged=fields.get("kicker_charged", False),
            faults=fields.get("faults", RobotFault.NONE),  # Telemetry.pack checks type and range
        )
        frame: Frame = TelemetryFrame(telemetry)
    else:
        fields = _object(document, ("seq", "commands"), "", ("seq", "commands"))
        if not isinstance(fields["commands"], list):
            raise FrameError(ErrorKind.JSON, f"expected a list, got {fields['commands']!r}", "commands")
        commands = [_command(item, f"commands[{index}]") for index, item in enumerate(fields["commands"])]
        frame = RadioFrame(fields["seq"], tuple(commands))
    frame.pack()  # every value check happens here, naming the field
    return frame


def _command(item: object, path: str) -> RobotCommand:
    fields = _object(item, _COMMAND_KEYS, path, ("robot_id",))
    kick = fields.get("kick", "none")
    if not isinstance(kick, str) or kick not in _KICKS:
        raise FrameError(ErrorKind.VALUE, f"expected none, flat or chip, got {kick!r}", f"{path}.kick")
    return RobotCommand(
        robot_id=fields["robot_id"],
        vx=fields.get("vx", 0.0),
        vy=fields.get("vy", 0.0),
        omega=fields.get("omega", 0.0),
        kick=_KICKS[kick],
        kick_speed=fields.get("kick_speed", 0.0),
        dribbler=fields.get("dribbler", 0.0),
        stop=fields.get("stop", False),
        estop=fields.get("estop", False),
    )


def to_json(frame: Frame) -> dict[str, Any]:
    """The JSON object of a decoded frame; every field is present."""
    if isinstance(frame, TelemetryFrame):
        t = frame.telemetry
        return {
            "telemetry": {
                "robot_id": t.robot_id,
                "seq_echo": t.seq_echo,
                "battery": t.battery,
                "ball_in_dribbler": t.ball_in_dribbler,
                "kicker_charged": t.kicker_charged,
                "faults": int(t.faults),
            }
        }
    return {
        "seq": frame.seq,
        "commands": [
            {
                "robot_id": c.robot_id,
                "vx": c.vx,
                "vy": c.vy,
                "omega": c.omega,
                "kick": Kick(c.kick).name.lower(),
                "kick_speed": c.kick_speed,
                "dribbler": c.dribbler,
                "stop": c.stop,
                "estop": c.estop,
            }
            for c in frame.commands
        ],
    }


def error_json(error: FrameError) -> dict[str, str]:
    """``{"error": kind, "field": ..., "message": ...}``: what ``fwproto`` prints for a rejected frame."""
    result = {"error": error.kind.value}
    if error.field:
        result["field"] = error.field
    result["message"] = str(error)
    return result


def dumps(document: dict[str, Any]) -> str:
    return json.dumps(document, separators=(", ", ": "), allow_nan=False)
