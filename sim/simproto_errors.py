"""The ``SimulatorError`` side of the SSL simulation protocol: the codes this simulator sends, and how a refused
part of a datagram becomes one (counted by code).

A datagram is parsed with ``robostack.proto.parse``, the one parse step of every SSL decoder in the project;
what does not parse is refused as ``DECODE_FAILED`` and the datagram reads as an empty message, so the reply
still goes out (:func:`decode`).
"""

from __future__ import annotations

import math
from collections import Counter
from enum import StrEnum
from typing import TypeVar

from google.protobuf.message import Message

from robostack.errors import DecodeError
from robostack.proto import parse
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError

M = TypeVar("M", bound=Message)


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
    NOT_ADMITTED = "NOT_ADMITTED"
    """Tournament mode: the sender's address may not control this team, or the simulation (``sim.admission``)."""
    CLAMPED = "CLAMPED"
    """grSim commands only (never sent: grSim has no reply): a speed past the robot model's limit, applied at it."""
    # synchronous stepping (sim.simproto_sync)
    WRONG_MESSAGE = "WRONG_MESSAGE"
    BAD_SIM_STEP = "BAD_SIM_STEP"
    UNSUPPORTED_IN_SYNC = "UNSUPPORTED_IN_SYNC"


class Refused(Exception):  # noqa: N818  -- control flow inside sim.simproto*, never escapes it
    """One part of a datagram cannot be applied: becomes a ``SimulatorError``."""

    def __init__(self, code: ErrorCode, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


class SimulationDecodeError(DecodeError):
    """A simulation-protocol datagram that does not parse (kind ``not_protobuf``); never escapes :func:`decode`."""


def decode(message: M, datagram: bytes, errors: list[SimulatorError], counts: Counter[str] | None) -> M:
    """``datagram`` parsed into ``message``; one that does not parse is refused and reads as the empty message.

    Zero bytes are a valid empty message, and required fields are checked part by part by the caller, so that
    one robot's incomplete command does not refuse the others' (``parse``'s two flags).
    """
    try:
        return parse(message, datagram, SimulationDecodeError, allow_empty=True, check_required=False)
    except SimulationDecodeError as error:
        refuse(errors, counts, ErrorCode.DECODE_FAILED, f"not a {message.DESCRIPTOR.name}: {error.detail}")
        message.Clear()
        return message


def refuse(errors: list[SimulatorError], counts: Counter[str] | None, code: ErrorCode, message: str) -> None:
    """Report and count one refused part."""
    errors.append(SimulatorError(code=code.value, message=message))
    if counts is not None:
        counts[code.value] += 1


def finite(what: str, *values: float) -> None:
    if not all(math.isfinite(value) for value in values):
        raise Refused(ErrorCode.NOT_FINITE, f"{what}: every value must be finite, got {values!r}")
