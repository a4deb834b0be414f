"""Link faults for the simulated radio: loss, extra latency, bit corruption and outage windows, all seeded.

The faults act on what travels from the stack to the robots, unit by unit: a wire frame on serial (the bytes
up to and including a 0x00 delimiter) or one CAN frame. They act *before* decoding, so a corrupted serial
frame reaches the decoder and the CRC must catch it. On CAN a corrupted frame never reaches anyone: the
receivers' CRC-15 rejects it and the sender's controller retransmits it at once (SPEC.md §6), so it is counted
as ``corrupted`` and delivered intact (bit errors cost CAN bus time, never content). Outages kill the link
both ways (the transceiver asks :meth:`LinkFaults.dead` before sending telemetry); ``downlink_outages`` kill
only the commands (a base station that no longer reaches its robots, while their telemetry still comes back);
loss, latency and corruption apply to the commands only, so that "extra latency delays the robot's response by
exactly that" holds.
"""

from __future__ import annotations

from collections import Counter, deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np

from firmware_proto import CanFrame
from robostack.config import check, setting
from robostack.errors import ConfigError

U = TypeVar("U", bytes, CanFrame)
TIME_EPSILON = 1e-9  # s: tick times are sums of periods


@dataclass(frozen=True, slots=True)
class LinkFaults:
    """What goes wrong on the link. ``outages`` (both ways) and ``downlink_outages`` (commands only) are
    (start_s, end_s) sim-time windows, end exclusive."""

    loss_rate: float = setting(0.0, minimum=0.0, maximum=1.0)
    extra_latency_s: float = setting(0.0, minimum=0.0)
    bit_error_rate: float = setting(0.0, minimum=0.0, maximum=1.0)
    corrupt_probability: float = setting(0.0, minimum=0.0, maximum=1.0)
    outages: tuple[tuple[float, float], ...] = ()
    downlink_outages: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        check(self)
        for name in ("outages", "downlink_outages"):
            windows = getattr(self, name)
            if not all(start < end for start, end in windows):
                raise ConfigError("LinkFaults", name, "(start_s, end_s) windows with start < end", windows)

    def dead(self, t: float) -> bool:
        """Is the link down (both ways) at sim time ``t``?"""
        return any(start <= t < end for start, end in self.outages)

    def deaf(self, t: float) -> bool:
        """Do the robots hear nothing at sim time ``t`` (the link dead, or only its downlink)?"""
        return self.dead(t) or any(start <= t < end for start, end in self.downlink_outages)

    @property
    def any(self) -> bool:
        return bool(
            self.loss_rate
            or self.extra_latency_s
            or self.bit_error_rate
            or self.corrupt_probability
            or self.outages
            or self.downlink_outages
        )


class FaultyChannel(Generic[U]):
    """The downlink through the faults: ``send(units, t)`` what the stack wrote, ``deliver(t)`` what arrives.

    ``counts`` has ``lost``, ``corrupted``, ``outage`` (units that hit a dead link), ``downlink`` (units that hit
    a dead downlink only) and ``delayed``.
    """

    def __init__(self, faults: LinkFaults, rng: np.random.Generator) -> None:
        self.faults = faults
        self.counts: Counter[str] = Counter()
        self._rng = rng
        self._in_flight: deque[tuple[float, U]] = deque()

    def send(self, units: Sequence[U], t: float) -> None:
        faults = self.faults
        for unit in units:
            if faults.deaf(t):
                self.counts["outage" if faults.dead(t) else "downlink"] += 1
                continue
            if faults.loss_rate and self._rng.random() < faults.loss_rate:
                self.counts["lost"] += 1
                continue
            damaged = self._corrupt(unit)
            if faults.extra_latency_s:
                self.counts["delayed"] += 1
            self._in_flight.append((t + faults.extra_latency_s, damaged))

    def deliver(self, t: float) -> list[U]:
        """Units whose (extra) latency has passed by ``t``, in order; a unit landing in an outage is lost."""
        out: list[U] = []
        while self._in_flight and self._in_flight[0][0] <= t + TIME_EPSILON:
            due, unit = self._in_flight.popleft()
            if self.faults.deaf(due):
                self.counts["outage" if self.faults.dead(due) else "downlink"] += 1
                continue
            out.append(unit)
        return out

    @property
    def in_flight(self) -> int:
        return len(self._in_flight)

    def _corrupt(self, unit: U) -> U:
        faults = self.faults
        if not (faults.bit_error_rate or faults.corrupt_probability):
            return unit
        size = len(unit.data) if isinstance(unit, CanFrame) else len(unit)
        bits = 8 * size
        flips = int(self._rng.binomial(bits, faults.bit_error_rate)) if faults.bit_error_rate else 0
        if faults.corrupt_probability and self._rng.random() < faults.corrupt_probability:
            flips = max(flips, 1)
        if flips == 0 or bits == 0:
            return unit
        self.counts["corrupted"] += 1
        if isinstance(unit, CanFrame):
            return unit  # CAN's CRC-15 rejects it and the controller retransmits it
        damaged = bytearray(unit)
        for position in self._rng.integers(0, bits, size=flips):
            damaged[int(position) // 8] ^= 1 << (int(position) % 8)
        return bytes(damaged)
