"""The field daemon's health report: what an operator reads on stderr every few seconds, and a script as JSON.

Built from counters: the ticks and datagrams since the previous report, the datagram-to-radio latencies of the
ticks since then (a bounded window: at most :data:`LATENCY_WINDOW` samples, the most recent), the pipeline's,
tracker's and game-state machine's rejected-input counts (totals since start), the link's round trip
(``RadioLink.stats().rtt``, the link's own window), the link's state and the alerts active now, and the
recorder's messages written per second with its drops. Nothing here reads a clock: the daemon passes ``now``.

The latency is the time from the receive stamp of the newest vision datagram a tick used to the moment the
tick returned with its frame handed to the link (queued for the link's writer): decode, tracking, the
decision, the safety layer, the serialiser, and whatever wait the daemon's tick rule added.
"""

from __future__ import annotations

from collections import deque
from dataclasses import asdict, dataclass
from typing import Any

from robostack.daemon.radio import LinkKeeper
from robostack.pipeline import TeamPipeline
from robostack.radio.stats import percentile
from robostack.recording import Recorder

LATENCY_WINDOW = 4096  # samples kept between two reports (the most recent): ≈ 40 s of ticks at 100 Hz


@dataclass(frozen=True)
class Status:
    """One health report; ``as_dict()`` is the ``--status-json`` line, :meth:`line` the text one."""

    uptime_s: float
    interval_s: float
    ticks: int
    tick_rate_hz: float
    vision_ticks: int
    fallback_ticks: int
    datagrams: dict[str, int]
    latency_samples: int
    latency_p50_s: float | None
    latency_p99_s: float | None
    latency_max_s: float | None
    rejected: dict[str, dict[str, int]]
    radio: dict[str, Any]
    alerts: list[str]
    recording: dict[str, Any] | None

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    def line(self) -> str:
        rejected = sum(sum(counts.values()) for counts in self.rejected.values())
        rtt = self.radio.get("rtt_p50_s")
        rtt_text = "rtt -" if rtt is None else f"rtt p50 {_ms(rtt)} p99 {_ms(self.radio['rtt_p99_s'])}"
        parts = [
            f"{self.uptime_s:.1f} s: {self.tick_rate_hz:.1f} ticks/s ({self.vision_ticks} on vision, "
            f"{self.fallback_ticks} fallback)",
            f"latency p50 {_ms(self.latency_p50_s)} p99 {_ms(self.latency_p99_s)}",
            f"datagrams vision {self.datagrams['vision']} referee {self.datagrams['referee']}",
            f"rejected {rejected} since start",
            f"radio {self.radio['state']} {rtt_text}",
            f"alerts {', '.join(self.alerts) or 'none'}",
        ]
        if self.recording is not None:
            recording = self.recording
            stopped = ", STOPPED" if recording["error"] else ""
            parts.append(
                f"recording {recording['messages_per_s']:.0f} msg/s ({recording['dropped']} dropped{stopped})"
            )
        return "; ".join(parts)


class LatencyWindow:
    """Latency samples (s) since the last :meth:`take`, at most ``size`` of them (the most recent)."""

    def __init__(self, size: int = LATENCY_WINDOW) -> None:
        self._samples: deque[float] = deque(maxlen=size)

    def add(self, seconds: float) -> None:
        self._samples.append(seconds)

    def take(self) -> dict[str, Any]:
        """``samples``, ``p50_s``, ``p99_s``, ``max_s`` (None without samples); starts the next window."""
        values = sorted(self._samples)
        self._samples.clear()
        if not values:
            return {"samples": 0, "p50_s": None, "p99_s": None, "max_s": None}
        return {
            "samples": len(values),
            "p50_s": percentile(values, 50),
            "p99_s": percentile(values, 99),
            "max_s": values[-1],
        }


def _ms(seconds: float | None) -> str:
    return "-" if seconds is None else f"{seconds * 1e3:.2f} ms"


class HealthMeter:
    """Counts what the daemon did since the previous report and makes the next :class:`Status`."""

    def __init__(self, start: float) -> None:
        self._start = start
        self._since = start
        self._ticks = self._vision_ticks = 0
        self._datagrams = {"vision": 0, "referee": 0}
        self._latencies = LatencyWindow()
        self._written = 0

    def ticked(self, latency: float | None) -> None:
        """One tick; ``latency`` (s) when it was a vision tick."""
        self._ticks += 1
        if latency is not None:
            self._vision_ticks += 1
            self._latencies.add(latency)

    @property
    def ticks_since_report(self) -> int:
        return self._ticks

    def received(self, kind: str, count: int) -> None:
        self._datagrams[kind] += count

    def report(
        self, now: float, pipeline: TeamPipeline, radio: LinkKeeper, recorder: Recorder | None
    ) -> Status:
        """The report for the time since the previous one; starts the next interval."""
        interval = max(now - self._since, 1e-9)
        latency = self._latencies.take()
        status = Status(
            uptime_s=now - self._start,
            interval_s=interval,
            ticks=self._ticks,
            tick_rate_hz=self._ticks / interval,
            vision_ticks=self._vision_ticks,
            fallback_ticks=self._ticks - self._vision_ticks,
            datagrams=dict(self._datagrams),
            latency_samples=latency["samples"],
            latency_p50_s=latency["p50_s"],
            latency_p99_s=latency["p99_s"],
            latency_max_s=latency["max_s"],
            rejected=pipeline.rejected(),
            radio=_radio(pipeline, radio),
            alerts=[
                kind.value + ("" if robot is None else f" robot {robot}")
                for kind, robot in pipeline.active_alerts
            ],
            recording=None if recorder is None else self._recording(recorder, interval),
        )
        self._since = now
        self._ticks = self._vision_ticks = 0
        self._datagrams = dict.fromkeys(self._datagrams, 0)
        return status

    def _recording(self, recorder: Recorder, interval: float) -> dict[str, Any]:
        written = recorder.written
        rate = (written - self._written) / interval
        self._written = written
        return {
            "file": recorder.name,
            "messages": written,
            "messages_per_s": rate,
            "dropped": recorder.missing,
            "error": None if recorder.error is None else str(recorder.error),
        }


def _radio(pipeline: TeamPipeline, radio: LinkKeeper) -> dict[str, Any]:
    link = radio.link
    summary: dict[str, Any] = {
        "url": radio.url,
        "state": pipeline.link_state.value if link is not None else "down",
        "failures": radio.failures,
        "opened": radio.opened,
        "error": radio.error,
        "rtt_p50_s": None,
        "rtt_p99_s": None,
        "frames_sent": 0,
        "frames_dropped": 0,
        "write_errors": 0,
        "telemetry": radio.telemetry,
    }
    if link is not None:
        stats = link.stats()
        if stats.rtt is not None and stats.rtt.samples:
            summary["rtt_p50_s"], summary["rtt_p99_s"] = stats.rtt.p50, stats.rtt.p99
        summary["frames_sent"] = stats.frames_sent
        summary["frames_dropped"] = stats.frames_dropped
        summary["write_errors"] = stats.write_errors
    return summary
