"""A periodic, rate-limited summary of the bad input a served field received, and a last one at exit.

The base stations count what they reject on the radio (``Transceiver.stats.errors``: crc, cobs, ...) and the
simulation-protocol ports count what they refuse (``SimProtocolPorts.counts``); each kind also logs at a
bounded rate where it happens. A person running ``robostack sim serve`` for an hour still wants the totals:
:class:`InputSummary` logs one line per source with what it gained since the last line, at most once per
``every`` seconds of the sim clock and only when something new arrived, and the totals once at close.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping

from robostack.resources import Resource

SUMMARY_EVERY_S = 10.0
"""Seconds of sim time between two summary lines of one source."""


class InputSummary(Resource):
    """Summarise ``counts()`` (kinds of rejected input) of the source ``name``; see the module docstring."""

    def __init__(
        self,
        name: str,
        counts: Callable[[], Mapping[str, int]],
        clock: Callable[[], float],
        logger: logging.Logger,
        every: float = SUMMARY_EVERY_S,
    ) -> None:
        self.name = name
        self.lines = 0
        self._counts = counts
        self._clock = clock
        self._logger = logger
        self._every = every
        self._reported: dict[str, int] = {}
        self._last_at = clock()

    def poll(self) -> None:
        """Log what is new since the last line, if ``every`` has passed; cheap when it has not."""
        now = self._clock()
        if now - self._last_at < self._every:
            return
        self._last_at = now
        current = dict(self._counts())
        new = {kind: count - self._reported.get(kind, 0) for kind, count in current.items()}
        new = {kind: count for kind, count in sorted(new.items()) if count > 0}
        if new:
            self._reported = current
            self.lines += 1
            self._logger.warning(
                "%s: %d rejected in the last %g s (%s); %d in all",
                self.name,
                sum(new.values()),
                self._every,
                _kinds(new),
                sum(current.values()),
            )

    def _release(self) -> None:
        """The totals, once, if there were any."""
        current = {kind: count for kind, count in sorted(self._counts().items()) if count > 0}
        if current:
            self.lines += 1
            self._logger.warning(
                "%s: %d rejected in all (%s)", self.name, sum(current.values()), _kinds(current)
            )


def _kinds(counts: Mapping[str, int]) -> str:
    return ", ".join(f"{kind} {count}" for kind, count in counts.items())
