"""The radio link: robot commands out, telemetry in, over serial (pyserial URLs) or CAN (python-can).

``open_link(url, clock=...)`` is the whole interface the stack needs; the wire format is ``firmware_proto``.
"""

from robostack.radio.errors import LinkError, LinkTimeoutError, RadioError, RadioFrameError
from robostack.radio.link import RadioLink
from robostack.radio.stats import LinkStats, RttSummary
from robostack.radio.url import open_link

__all__ = [
    "LinkError",
    "LinkStats",
    "LinkTimeoutError",
    "RadioError",
    "RadioFrameError",
    "RadioLink",
    "RttSummary",
    "open_link",
]
