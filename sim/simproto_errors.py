"""The ``SimulatorError`` side of the SSL simulation protocol: the codes this simulator sends, and how a refused
part of a datagram becomes one (counted by code)."""

from __future__ import annotations

import math
from collections import Counter
from enum import StrEnum

from robostack.proto.ssl_simulation_error_pb2 import SimulatorError


class ErrorCode(StrEnum):
    """The ``SimulatorError.code`` strings this simulator sends (and counts by)."""

    DECODE_FAILED = "DECODE_FAILED"
    MISSING_FIELD = "MISSING_FIELD"
    NOT_FINITE = "NOT_FINITE"
    UNKNOWN_ROBOT = "UNKNOWN_ROBOT"
    DUPLICATE_ROBOT = "DUPLICATE_ROBOT"
    TOO_MANY = "TOO_MANY"
    BAD_KICK_ANGLE = "BAD_KICK_ANGLE"
    BAD_TELEPORT = "BAD_TELEPORT"
    BAD_SIMULATION_SPEED = "BAD_SIMULATION_SPEED"
    UNSUPPORTED_BY_FORCE = "UNSUPPORTED_BY_FORCE"
    UNSUPPORTED_TELEPORT_SAFELY = "UNSUPPORTED_TELEPORT_SAFELY"
    UNSUPPORTED_CONFIG = "UNSUPPORTED_CONFIG"


class Refused(Exception):  # noqa: N818  -- control flow inside sim.simproto*, never escapes it
    """One part of a datagram cannot be applied: becomes a ``SimulatorError``."""

    def __init__(self, code: ErrorCode, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


def refuse(errors: list[SimulatorError], counts: Counter[str] | None, code: ErrorCode, message: str) -> None:
    """Report and count one refused part."""
    errors.append(SimulatorError(code=code.value, message=message))
    if counts is not None:
        counts[code.value] += 1


def finite(what: str, *values: float) -> None:
    if not all(math.isfinite(value) for value in values):
        raise Refused(ErrorCode.NOT_FINITE, f"{what}: every value must be finite, got {values!r}")
