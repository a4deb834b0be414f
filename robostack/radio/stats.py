"""Link statistics: counters, round-trip times from the sequence echo, telemetry age and link loss.

Everything here is plain bookkeeping fed by the link with times from its injected clock, so it is tested
with a fake clock and behaves the same in a replay.
"""

from __future__ import annotations

import logging
import math
from collections import OrderedDict, deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from firmware_proto import RobotFault
from robostack.input_stats import InputStats
from robostack.model.health import LinkState

Clock = Callable[[], float]

SEQ_MEMORY = 512  # send times kept for RTT; at 100 Hz this covers 5 s, far above any sane round trip
RTT_WINDOW = 1000  # samples the percentiles are computed over (the most recent ones)


@dataclass(frozen=True)
class RttSummary:
    """Round-trip time percentiles in seconds over the most recent samples."""

    samples: int
    p50: float
    p90: float
    p99: float
    max: float


def percentile(sorted_values: list[float], q: float) -> float:
    """Nearest-rank percentile (no interpolation: every reported number was measured)."""
    rank = max(1, math.ceil(q / 100 * len(sorted_values)))
    return sorted_values[rank - 1]


class RttTracker:
    """Send times by sequence number; one RTT sample per (responder, seq) the first time it is echoed.

    A robot echoes the last seq it heard in every telemetry until a newer frame arrives, so only the first
    echo of a seq from a robot measures a round trip; the later ones would measure the telemetry period.
    """

    def __init__(self) -> None:
        self._sent: OrderedDict[int, float] = OrderedDict()
        self._echoed: dict[int, int] = {}  # responder -> last seq sampled
        self._samples: deque[float] = deque(maxlen=RTT_WINDOW)

    def sent(self, seq: int, at: float) -> None:
        self._sent.pop(seq, None)  # the seq wrapped around: the new send time replaces the old
        self._sent[seq] = at
        while len(self._sent) > SEQ_MEMORY:
            self._sent.popitem(last=False)

    def echoed(self, responder: int, seq: int, at: float) -> float | None:
        """Record an echo; the RTT sample it gives, or ``None`` (unknown seq, or not the first echo)."""
        sent_at = self._sent.get(seq)
        if sent_at is None or self._echoed.get(responder) == seq:
            return None
        self._echoed[responder] = seq
        sample = max(0.0, at - sent_at)
        self._samples.append(sample)
        return sample

    def summary(self) -> RttSummary | None:
        if not self._samples:
            return None
        values = sorted(self._samples)
        return RttSummary(
            len(values), percentile(values, 50), percentile(values, 90), percentile(values, 99), values[-1]
        )


@dataclass(frozen=True, slots=True)
class LinkHealth:
    """What the control loop asks a link every tick (``RadioLink.health()``): its state, the robots that stopped
    answering, and the fault bits each answering robot reports (``RADIO_TIMEOUT`` included)."""

    state: LinkState
    silent: tuple[int, ...] = ()
    faults: Mapping[int, RobotFault] = field(default_factory=dict)


@dataclass(frozen=True)
class LinkStats:
    """A snapshot of a link's health (``RadioLink.stats()``)."""

    url: str
    frames_sent: int
    frames_dropped: int  # overwritten in the send queue because the link stalled
    write_errors: int
    telemetry_received: int
    echoes_received: int  # commands frames heard back (loop://, a bus monitor)
    errors: Mapping[str, int]  # rejected incoming frames by ErrorKind (crc, cobs, ...)
    rtt: RttSummary | None
    telemetry_age: Mapping[int, float]  # robot id -> seconds since its last telemetry
    lost_robots: tuple[int, ...]  # robots silent for longer than the loss timeout
    link_lost: bool  # frames were sent, and nothing has been heard for the loss timeout

    def as_dict(self) -> dict[str, Any]:
        return {
            "url": self.url,
            "frames_sent": self.frames_sent,
            "frames_dropped": self.frames_dropped,
            "write_errors": self.write_errors,
            "telemetry_received": self.telemetry_received,
            "echoes_received": self.echoes_received,
            "errors": dict(self.errors),
            "rtt": None if self.rtt is None else self.rtt.__dict__.copy(),
            "telemetry_age": {str(robot): age for robot, age in sorted(self.telemetry_age.items())},
            "lost_robots": list(self.lost_robots),
            "link_lost": self.link_lost,
        }


class RateLimitedLog:
    """Log a message per kind at most once per ``interval`` seconds of ``clock``, saying how many were held back.

    The counting and the rate limit are ``InputStats``' (one mechanism for every adapter); this only reads the
    link's clock and formats the message.
    """

    def __init__(self, logger: logging.Logger, clock: Clock, interval: float = 5.0) -> None:
        self._clock = clock
        self.stats = InputStats(logger, interval)

    def warning(self, kind: str, message: str, *args: object) -> None:
        self.stats.count(kind, self._clock(), message % args if args else message)
