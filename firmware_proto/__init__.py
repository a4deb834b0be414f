"""firmware_proto: the radio wire format shared by robostack and robot firmware.

Everything a firmware author needs is SPEC.md beside this file; this package is its Python reference codec
(stdlib only, no I/O, no clock), ``c/`` the C99 one, and ``vectors/`` the golden bytes both reproduce.
"""

from firmware_proto.can_mapping import CanAssembler, CanFrame
from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.frames import (
    MAX_COMMANDS,
    PROTOCOL_VERSION,
    Frame,
    FrameKind,
    RadioFrame,
    TelemetryFrame,
    decode,
    encode,
)
from firmware_proto.records import Kick, RobotCommand, RobotFault, Telemetry
from firmware_proto.stream import StreamDecoder

__all__ = [
    "MAX_COMMANDS",
    "PROTOCOL_VERSION",
    "CanAssembler",
    "CanFrame",
    "ErrorKind",
    "Frame",
    "FrameError",
    "FrameKind",
    "Kick",
    "RadioFrame",
    "RobotCommand",
    "RobotFault",
    "StreamDecoder",
    "Telemetry",
    "TelemetryFrame",
    "decode",
    "encode",
]
