"""The daemon's tests share the radio tests' fake clock and their guard against a leaked link or writer thread
(the daemon closes failed links on threads of its own: every one must be closed by the end of a test), and a
port that fails under its link."""

from __future__ import annotations

from robostack.radio import RadioLink
from tests.radio.conftest import clock, no_leaked_links

__all__ = ["clock", "fail_port", "no_leaked_links"]


def fail_port(link: RadioLink | None) -> None:
    """The port under ``link`` fails as a device that went away does: every read raises ``EIO``."""

    def read(size: int = 1) -> bytes:
        raise OSError(5, "Input/output error (test)")

    assert link is not None
    link._port.read = read  # type: ignore[attr-defined]  # a SerialLink's pyserial port
