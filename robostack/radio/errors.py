"""The radio's errors: leaves of ``RobostackError`` that also inherit the matching builtin (STYLE §5).

firmware_proto raises its own ``FrameError``; where one surfaces through robostack it becomes a
``RadioFrameError`` (``raise ... from``), so callers catch one root and still see the codec's ``kind``.
"""

from __future__ import annotations

from firmware_proto import ErrorKind, FrameError
from robostack.errors import RobostackError


class RadioError(RobostackError):
    """Root of the radio link's errors."""


class RadioFrameError(RadioError, ValueError):
    """A frame that cannot be encoded (or, where one is decoded on request, was rejected)."""

    def __init__(self, message: str, kind: ErrorKind, field: str | None = None) -> None:
        super().__init__(message)
        self.kind = kind
        self.field = field

    @classmethod
    def from_frame_error(cls, error: FrameError) -> RadioFrameError:
        return cls(str(error), error.kind, error.field)


class LinkError(RadioError, ConnectionError):
    """The port or bus cannot be opened, written or read, or the link is closed."""


class LinkTimeoutError(RadioError, TimeoutError):
    """Nothing arrived in time where something had to (``ping``)."""
