"""``LinkKeeper``: the field daemon's radio link, kept open — a failed port is reported, closed and reopened.

A base station unplugged, a pty whose other end went away, a USB dongle that reset: the link's port fails
(``LinkError`` from ``drain``, or writes that keep failing while no frame goes out). The keeper reports it once,
closes the link (on a thread of its own: closing sends stop frames, which a dead port may take its write
timeout to refuse, and the control loop must not wait for that) and tries to open the URL again after a
back-off that starts at ``backoff_min`` and doubles up to ``backoff_max``. While the link is down a line says
so at most every ``report_interval`` s. The back-off starts again from ``backoff_min`` once a link has stayed
up for ``backoff_max``, so a link that flaps is not retried faster than one that stays down.

Everything runs on the caller's thread and clock; ``open`` is the caller's (the CLI binds ``open_link``'s
clock and options), so tests drive the keeper with a fake clock and a link that fails on demand. ``tap`` (the
recorder's) is set on every link the keeper opens.
"""

from __future__ import annotations

import logging
import math
import threading
from collections.abc import Callable

from robostack.radio import LinkError, RadioLink
from robostack.radio.link import FrameTap
from robostack.radio.stats import Clock

log = logging.getLogger(__name__)

BACKOFF_MIN = 0.25  # s before the first reopen
BACKOFF_MAX = 4.0  # s between two tries at most
WRITE_FAILURES = 5  # writes failed in a row, with no frame gone out, that make the port failed
REPORT_INTERVAL = 10.0  # s between two lines that say the link is still down
MAX_DRAIN = 1000  # frames taken per drain, so that a flood cannot hold the loop
CLOSE_JOIN = 2.0  # s the keeper waits at its own close for the failed links' closing threads


class LinkKeeper:
    """The link ``url`` names, reopened with back-off when it fails; see the module docstring."""

    def __init__(
        self,
        url: str,
        open_link: Callable[[str], RadioLink],
        *,
        clock: Clock,
        backoff_min: float = BACKOFF_MIN,
        backoff_max: float = BACKOFF_MAX,
        write_failures: int = WRITE_FAILURES,
        report_interval: float = REPORT_INTERVAL,
    ) -> None:
        if not 0 < backoff_min <= backoff_max or write_failures < 1 or not report_interval > 0:
            raise ValueError("0 < backoff_min <= backoff_max, write_failures >= 1, report_interval > 0")
        self.url = url
        self._open = open_link
        self._clock = clock
        self._backoff_min = backoff_min
        self._backoff_max = backoff_max
        self._write_failures = write_failures
        self._report_interval = report_interval
        self.link: RadioLink | None = None
        self.tap: FrameTap | None = None
        self.failures = 0  # the link failed, or could not be opened
        self.opened = 0  # links opened (the first one included)
        self.telemetry = 0  # frames received over every link
        self.error: str | None = None  # why the link is down now (None while it is up)
        self._backoff = backoff_min
        self._retry_at = -math.inf
        self._opened_at = 0.0
        self._down_since: float | None = None
        self._reported_at = -math.inf
        self._progress = (0, 0)  # (frames_sent, write_errors) when a frame last went out
        self._closing: list[threading.Thread] = []

    @property
    def state(self) -> str:
        """``"open"``, or ``"down"`` while the keeper waits to reopen."""
        return "open" if self.link is not None else "down"

    def ensure(self, now: float) -> RadioLink | None:
        """The open link; while it is down and the back-off has passed, one try to open it."""
        if self.link is not None or now < self._retry_at:
            return self.link
        try:
            link = self._open(self.url)
        except (LinkError, OSError) as error:  # a URL the user got wrong (ConfigError) was refused at start
            self._down(now, str(error))  # LinkError says "cannot open"
            return None
        link.tap = self.tap
        self.link, self.opened, self.error = link, self.opened + 1, None
        self._opened_at, self._progress = now, (link.frames_sent, link.write_errors)
        if self._down_since is not None:
            log.warning("radio %s: reopened after %.2f s down", self.url, now - self._down_since)
            self._down_since = None
        return link

    def drain(self, now: float) -> int:
        """Take every frame the link holds, at most :data:`MAX_DRAIN` (``RadioLink.drain``: telemetry; the link
        updates its RTT and health); how many. A port that fails (``LinkError``) fails the link: 0."""
        link = self.link
        if link is None:
            return 0
        try:
            taken = len(link.drain(MAX_DRAIN))  # one clock reading and one loss check per read, not per frame
        except LinkError as error:
            self.fail(now, str(error))
            return 0
        self.telemetry += taken
        return taken

    def check(self) -> None:
        """After a tick's send: fail the link when writes pile up failed while no frame goes out."""
        link = self.link
        if link is None:
            return
        sent, errors = link.frames_sent, link.write_errors
        if sent != self._progress[0]:
            self._progress = (sent, errors)
        elif errors - self._progress[1] >= self._write_failures:
            self.fail(
                self._clock(), f"{self.url}: {errors - self._progress[1]} writes failed, no frame went out"
            )

    def fail(self, now: float, why: str) -> None:
        """The link's port failed: close it (in the background) and reopen after the back-off."""
        link, self.link = self.link, None
        if link is None:
            return
        link.tap = None  # its stop frames are not the recording's: the pipeline goes on with the next link
        if now - self._opened_at >= self._backoff_max:  # it had worked a while: not a flapping port
            self._backoff = self._backoff_min
        closing = threading.Thread(target=_close_quietly, args=(link,), name=f"radio close {self.url}")
        closing.daemon = True
        closing.start()
        self._closing = [thread for thread in self._closing if thread.is_alive()] + [closing]
        self._down(now, why)

    def _down(self, now: float, why: str) -> None:
        self.failures += 1
        self.error = why
        delay = self._backoff
        self._retry_at = now + delay
        self._backoff = min(2 * delay, self._backoff_max)
        if self._down_since is None:
            self._down_since = now
            self._reported_at = now
            log.error(
                "radio: %s; reopening in %.2f s (back-off doubling to %g s)",
                why,
                delay,
                self._backoff_max,
            )
        elif now - self._reported_at >= self._report_interval:
            self._reported_at = now
            log.error(
                "radio %s: still down after %.1f s (%d failures so far): %s",
                self.url,
                now - self._down_since,
                self.failures,
                why,
            )

    def close(self) -> None:
        """Close the link (it sends its stop frames) and wait, bounded, for the failed ones' closing."""
        link, self.link = self.link, None
        if link is not None:
            link.close()
        for thread in self._closing:
            thread.join(CLOSE_JOIN)


def _close_quietly(link: RadioLink) -> None:
    try:
        link.close()
    except Exception as error:  # a port that is gone may refuse its close too; nothing more to do
        log.warning("radio %s: closing the failed link: %s", link.url, error)
