"""A periodic, rate-limited summary of the bad input a served field received, and a last one at exit.

The base stations count what they reject on the radio (``Transceiver.stats.errors``: crc, cobs, ...) and the
simulation-protocol ports count what they refuse (``SimProtocolPorts.counts``); each kind also logs at a
bounded rate where it happens. A person running ``robostack sim serve`` for an hour still wants the totals:
:class:`InputSummary` logs one line per source with what it gained since the last line, at most once per
``every`` seconds of the sim clock and only when something new arrived, and the totals once at close.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Callable, Mapping

from robostack.resources import Resource

SUMMARY_EVERY_S = 10.0
"""Seconds of sim time between two summary lines of one source."""
LOG_EVERY_S = 1.0
"""Seconds of sim time between two log lines of one kind where the bad input arrives (:class:`CountedLog`)."""


class CountedLog:
    """Where a port meets bad input: ``counts`` by kind, and a warning per kind at most once per ``every`` s of
    ``clock``; :class:`InputSummary` reads the counts."""

    def __init__(
        self, name: str, logger: logging.Logger, clock: Callable[[], float], every: float = LOG_EVERY_S
    ) -> None:
        self.name = name
        self.counts: Counter[str] = Counter()
        self._logger = logger
        self._clock = clock
        self._every = every
        self._logged_at: dict[str, float] = {}

    def note(self, kind: str, detail: str, count: int = 1) -> None:
        """Count ``count`` bad things of ``kind`` and log them, unless this kind was logged less than ``every`` ago."""
        self.counts[kind] += count
        now = self._clock()
        if not now - self._logged_at.get(kind, -math.inf) < self._every:
            self._logged_at[kind] = now
            self._logger.warning("%s: %s (%d so far): %s", self.name, kind, self.counts[kind], detail)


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
