"""Counting and rate-limited logging of dropped or unusual input, by kind.

Bad input never stops the loop (shared/DESIGN.md §4): an adapter that drops a detection, a frame or a packet,
or that notices something a person should know (a robot re-initialised after a teleport, a camera whose clock
was reset), calls :meth:`InputStats.count` with a short *kind* ("non_finite", "duplicate_robot_id", ...). It
keeps a total per kind, so tests and dashboards can read what was dropped, and logs at most one line per kind
per ``log_interval`` seconds *of the caller's clock*: a hostile stream at 1 kHz fills no disk, and a replay
logs the same lines as the live run, since no wall clock is read here.
"""

from __future__ import annotations

import logging
from collections import Counter


class InputStats:
    """Counts input events by kind and logs each kind at a bounded rate.

    Args:
        logger: where the lines go.
        log_interval: minimum seconds (caller's clock) between two lines of the same kind; the line that ends a
            quiet spell says how many were suppressed in between.
    """

    def __init__(self, logger: logging.Logger, log_interval: float = 5.0) -> None:
        self.counts: Counter[str] = Counter()
        self._logger = logger
        self._log_interval = log_interval
        self._last_logged: dict[str, float] = {}
        self._suppressed: Counter[str] = Counter()

    def count(self, kind: str, now: float, detail: str = "") -> None:
        """Count one event of ``kind`` at caller time ``now``; log it unless this kind logged recently."""
        self.counts[kind] += 1
        last = self._last_logged.get(kind)
        # A non-finite or backwards `now` must not silence a kind forever: log whenever the gap is not a
        # proper positive number below the interval.
        if last is not None and 0.0 <= now - last < self._log_interval:
            self._suppressed[kind] += 1
            return
        self._last_logged[kind] = now
        suppressed = self._suppressed.pop(kind, 0)
        more = f" (+{suppressed} more since the last report)" if suppressed else ""
        self._logger.warning("%s%s%s", kind, f": {detail}" if detail else "", more)

    def __getitem__(self, kind: str) -> int:
        return self.counts[kind]

    @property
    def total(self) -> int:
        return sum(self.counts.values())

    def as_dict(self) -> dict[str, int]:
        """Totals by kind, sorted by name (for JSON output and reports)."""
        return dict(sorted(self.counts.items()))
