"""Each camera's capture time on the caller's clock.

SSL-Vision stamps a frame with ``t_capture`` and ``t_sent`` on the *vision computer's* clock; the caller reads
its own clock when the datagram arrives. Their difference ``now − t_sent`` is the clock offset plus the network
delay, and the network delay is never negative, so the smallest difference seen is the best estimate of the
offset (the classic minimum filter of NTP-like schemes). It may creep up slowly (``clock_drift``) to follow a
drifting clock. ``t_capture`` plus that offset is then when the image was taken on the caller's clock, and
predicting the filters from there to "now" compensates the whole vision latency (exposure, processing, network).

A minimum filter believes one low sample for ever, so one datagram whose ``t_sent`` lies (stamped up to a second
after its capture) would shift the camera's frames into the past, where the tracker drops them as stale, until
the offset crept back. A sample more than :data:`MAX_CLOCK_JUMP` below the learned offset is therefore not
believed — the frame keeps the learned offset, and the jump is counted — unless ``reset_frames`` consecutive
samples agree on it: then the vision computer's clock really stepped, and the new offset is taken.

A frame whose capture time on the caller's clock comes out after the caller received it (beyond that jitter)
is dropped and counted: only a sample not believed gives one — a camera clock stepped forward and not yet
believed, or a hostile or corrupt ``t_capture`` far ahead. Used, it would move a robot's filter into the
future, where every true measurement after it looks stale and the track freezes while vision stays fresh;
dropped, it leaves the camera's clock and last capture time as they were, so the next true frame is used.

A camera's capture times must increase. A frame whose time goes backwards (or repeats: the same datagram
received twice) is dropped and counted; if it keeps happening the camera has restarted or a log has looped, and
the clock is learned anew.
"""

from __future__ import annotations

import math

from robostack.input_stats import InputStats
from robostack.vision.detections import DetectionFrame

_MAX_PROCESSING = 1.0  # s between capture and send beyond which t_sent is not believed
MAX_CLOCK_JUMP = 0.05  # s a sample may fall below the learned offset (network jitter only ever adds delay)


class CameraClock:
    """The clock mapping of one camera; see the module docstring."""

    __slots__ = (
        "_backwards_run",
        "_jumps",
        "_last_capture",
        "_last_now",
        "_offset",
        "_reset_frames",
        "drift",
    )

    def __init__(self, drift: float, reset_frames: int) -> None:
        self.drift = drift
        self._reset_frames = reset_frames
        self._offset: float | None = None
        self._last_capture = -math.inf
        self._last_now = -math.inf
        self._backwards_run = 0
        self._jumps: list[float] = []  # consecutive samples too far below the offset, not (yet) believed

    @property
    def offset(self) -> float | None:
        """Learned offset (caller clock − vision clock), s; ``None`` before the first frame."""
        return self._offset

    def capture_time(self, frame: DetectionFrame, now: float, stats: InputStats) -> float | None:
        """The frame's capture time on the caller's clock, or ``None`` when the frame is to be dropped.

        ``frame.t_capture`` must already be known finite.
        """
        t_capture = frame.t_capture
        if t_capture <= self._last_capture:
            self._backwards_run += 1
            if self._backwards_run < self._reset_frames:
                kind = "duplicate_frame" if t_capture == self._last_capture else "camera_time_backwards"
                stats.count(kind, now, f"camera {frame.camera_id} t_capture {t_capture:.6f}")
                return None
            stats.count("camera_reset", now, f"camera {frame.camera_id} restarted its clock")
            self._offset = None
            self._jumps.clear()
        self._backwards_run = 0
        t_sent = frame.t_sent
        if not (math.isfinite(t_sent) and t_capture <= t_sent <= t_capture + _MAX_PROCESSING):
            t_sent = t_capture
        sample = now - t_sent
        offset = self._offset
        if offset is not None:
            offset += self.drift * max(0.0, now - self._last_now)
            if sample >= offset - MAX_CLOCK_JUMP:
                self._jumps.clear()
            elif not self._stepped(sample):
                stats.count(
                    "camera_clock_jump",
                    now,
                    f"camera {frame.camera_id} t_sent {offset - sample:.3f} s off its clock: not believed",
                )
                sample = offset
        self._offset = sample if offset is None else min(offset, sample)
        self._last_now = now
        captured = t_capture + self._offset
        if captured > now + MAX_CLOCK_JUMP:  # taken after it arrived: only a clock not (yet) believed says so
            stats.count(
                "camera_time_future",
                now,
                f"camera {frame.camera_id} t_capture {captured - now:.3f} s after it arrived: dropped",
            )
            return None
        self._last_capture = t_capture
        return captured

    def _stepped(self, sample: float) -> bool:
        """Has the clock stepped? True once ``reset_frames`` consecutive low samples agree with each other."""
        jumps = self._jumps
        if jumps and abs(sample - jumps[-1]) > MAX_CLOCK_JUMP:
            jumps.clear()
        jumps.append(sample)
        if len(jumps) < self._reset_frames:
            return False
        jumps.clear()
        return True
