"""What differs between the radio frames a recording holds and those a replay sent, in the robots' terms.

Identity is byte identity of the serial frames (firmware_proto SPEC.md §5): the same number of frames, each
the same bytes. When they differ, both frames are decoded with firmware_proto so that the difference is
named as a field — ``seq``, a robot commanded in one and not the other, or ``robot 1 vx: recorded 0.25 m/s,
replayed 0.26 m/s`` — and a frame that does not decode (a recording damaged on disk) is said to be so, with
the first byte that differs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from firmware_proto import FrameError, RadioFrame, RobotCommand, frames

UNITS = {"vx": "m/s", "vy": "m/s", "omega": "rad/s", "kick_speed": "m/s"}


def first_difference(recorded: Sequence[bytes], replayed: Sequence[bytes]) -> str | None:
    """``None`` if the frames are byte for byte the same, else one phrase naming the first difference."""
    for index, (ours, theirs) in enumerate(zip(recorded, replayed, strict=False)):
        if ours != theirs:
            where = f"frame {index + 1} of {len(recorded)}: " if len(recorded) > 1 else ""
            return where + frame_difference(ours, theirs)
    if len(recorded) != len(replayed):
        return f"recorded {_frames(len(recorded))}, replayed {_frames(len(replayed))}"
    return None


def _frames(count: int) -> str:
    return f"{count} frame{'' if count == 1 else 's'}"


def frame_difference(recorded: bytes, replayed: bytes) -> str:
    """The first field in which two serial frames differ (both decoded), or the first byte if one does not
    decode."""
    decoded: list[RadioFrame | str] = []
    for wire in (recorded, replayed):
        try:
            frame = frames.decode(wire)
        except FrameError as error:
            decoded.append(f"does not decode ({error})")
            continue
        decoded.append(frame if isinstance(frame, RadioFrame) else "a telemetry frame, not commands")
    ours, theirs = decoded
    if isinstance(ours, RadioFrame) and isinstance(theirs, RadioFrame):
        named = _field_difference(ours, theirs)
        if named is not None:
            return named
    offset = next(
        (i for i, (a, b) in enumerate(zip(recorded, replayed, strict=False)) if a != b),
        min(len(recorded), len(replayed)),
    )
    said = [item if isinstance(item, str) else f"seq {item.seq}" for item in decoded]
    return (
        f"byte {offset}: recorded {_byte(recorded, offset)} vs replayed {_byte(replayed, offset)} "
        f"(recorded frame: {said[0]}; replayed frame: {said[1]})"
    )


def _byte(data: bytes, offset: int) -> str:
    return f"0x{data[offset]:02x}" if offset < len(data) else "(end)"


def _field_difference(recorded: RadioFrame, replayed: RadioFrame) -> str | None:
    if recorded.seq != replayed.seq:
        return f"seq: recorded {recorded.seq} vs replayed {replayed.seq}"
    ours = {command.robot_id: command for command in recorded.commands}
    theirs = {command.robot_id: command for command in replayed.commands}
    for robot in sorted(ours.keys() | theirs.keys()):
        if robot not in theirs:
            return f"robot {robot}: commanded in the recording, not in the replay"
        if robot not in ours:
            return f"robot {robot}: commanded in the replay, not in the recording"
        named = _command_difference(ours[robot], theirs[robot])
        if named is not None:
            return f"robot {robot} {named}"
    order = [c.robot_id for c in recorded.commands], [c.robot_id for c in replayed.commands]
    if order[0] != order[1]:
        return f"the robots' order: recorded {order[0]} vs replayed {order[1]}"
    return None


def _command_difference(recorded: RobotCommand, replayed: RobotCommand) -> str | None:
    for item in dataclasses.fields(RobotCommand):
        ours, theirs = getattr(recorded, item.name), getattr(replayed, item.name)
        if ours != theirs:
            unit = f" {UNITS[item.name]}" if item.name in UNITS else ""
            return f"{item.name}: recorded {_shown(ours)}{unit} vs replayed {_shown(theirs)}{unit}"
    return None


def _shown(value: object) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}"
    name = getattr(value, "name", None)
    return str(name).lower() if name is not None else str(value)
