"""``Daemon``: the field loop — datagrams in from two sockets, one ``TeamPipeline``, radio frames out.

Each pass of the loop waits (``wait``: ``select`` on the vision and referee sockets and the link's descriptor,
where it has one) until input arrives or the next deadline comes, then drains the referee socket, the vision
socket and the link's telemetry, and ticks when a tick is due:

- **A vision tick** follows a drain that brought at least one new detection frame (the pipeline's ``vision``
  says so; a geometry packet or a datagram it refuses does not count). A drain takes everything the kernel
  holds, so the cameras' datagrams of one frame that arrive together (the sim sends them back to back, and
  SSL-Vision cameras often nearly so) merge into one tick. A detection that arrives sooner than
  ``min_tick_interval`` after the previous tick waits for it: cameras on their own phases merge too, and the
  tick rate stays bounded (200 Hz by default) however many cameras there are.
- **A fallback tick** comes ``fallback_interval`` after the previous tick of either kind when no detection
  came: vision gone silent still ticks, so the safety layer's stale-vision stop (``stale_vision_s``, 0.1 s)
  goes out within one fallback interval of the vision going stale, and a referee HALT reaches the robots within
  one as well. The robots' watchdogs (100 ms in the firmware model) stay fed.

Everything is on the clock passed in (the CLI's is ``time.monotonic_ns() / 1e9``, whose floats are whole ns and
so come back exactly from the recording's ns log times: the replay's byte identity needs that), and the
sockets stamp their datagrams with it; ``wait`` is passed in too, so unit tests drive the loop with a fake
clock, fake sockets and an in-process link. :meth:`stop` only sets a flag (it is what a signal handler calls);
the loop leaves at the next pass, at most one fallback interval later, and :meth:`close` stops the robots
(the link's stop frames), finishes the recording, stops the live view (``live``: a Foxglove server fed the
recording's messages) and releases the sockets.
"""

from __future__ import annotations

import math
import select
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

from robostack.config import check, setting
from robostack.daemon.health import HealthMeter, LatencyWindow, Status
from robostack.daemon.radio import LinkKeeper
from robostack.pipeline import TeamPipeline
from robostack.radio import LinkError
from robostack.radio.stats import Clock
from robostack.recording import MessageSink, Recorder, TeamRecorder, Tee

if TYPE_CHECKING:  # the foxglove-sdk loads only when a live view is asked for
    from robostack.recording.live import LiveView

Wait = Callable[[Sequence[int], float], object]
"""Block up to ``timeout`` s until one of the descriptors is readable (``select``); the result is not used."""


class DatagramSource(Protocol):
    """A receive-only socket as :class:`robostack.net.udp.UdpReceiver` is one: ``poll`` never blocks."""

    def poll(self, max_datagrams: int = 256) -> list[tuple[float, bytes]]: ...

    def fileno(self) -> int: ...

    def close(self) -> None: ...


def select_wait(descriptors: Sequence[int], timeout: float) -> object:
    """The real ``wait``: ``select`` on the descriptors (retried by Python after a signal, PEP 475)."""
    return select.select(list(descriptors), [], [], max(0.0, timeout))


@dataclass(frozen=True)
class DaemonTiming:
    """When the loop ticks and reports; see the module docstring."""

    fallback_interval: float = setting(0.02, minimum=0.001, maximum=0.1)  # s: 50 Hz without vision
    min_tick_interval: float = setting(0.005, minimum=0.0, maximum=0.1)  # s between two vision ticks
    status_interval: float = setting(5.0, minimum=0.1, maximum=3600.0)  # s between two health reports

    def __post_init__(self) -> None:
        check(self)


class Daemon:
    """One team's field loop; see the module docstring. ``run`` until :meth:`stop` or ``duration`` s."""

    def __init__(
        self,
        pipeline: TeamPipeline,
        vision: DatagramSource,
        referee: DatagramSource,
        radio: LinkKeeper,
        *,
        clock: Clock,
        wait: Wait = select_wait,
        timing: DaemonTiming | None = None,
        recorder: Recorder | None = None,
        live: LiveView | None = None,
        report: Callable[[Status], None] | None = None,
    ) -> None:
        self.pipeline = pipeline
        self.vision = vision
        self.referee = referee
        self.radio = radio
        self.timing = timing or DaemonTiming()
        self.recorder = recorder
        self.live = live
        self._clock = clock
        self._wait = wait
        self._report = report
        self._stopping = False
        self._closed = False
        self.stops_sent = False  # close() sent the stop frames (the link was up)
        self.start = clock()
        self.health = HealthMeter(self.start)
        self.ticks = 0
        self.last_tick = -math.inf
        self._fresh: float | None = None  # receive time of the newest detection not yet ticked on
        self._next_report = self.start + self.timing.status_interval
        self._diagnosed = LatencyWindow()
        # The file and the live view are fed the same messages (a Tee: the file first, its drops are reported).
        sinks: list[MessageSink] = [sink for sink in (recorder, live) if sink is not None]
        self._recorded = bool(sinks)
        if sinks:
            sink = sinks[0] if len(sinks) == 1 else Tee(*sinks)
            team = TeamRecorder(sink, pipeline, clock=clock, link_url=radio.url)
            team.latency = self._diagnosed.take  # /diagnostics: the latencies since the previous one
            team.attach()
            radio.tap = team.radio  # on every link the keeper opens
        # The first try at once, recorded (``/radio/link``: open, or down), so that the recording's first frames
        # name the link; one that does not open is reported lost from the start, as one that fails later is.
        if radio.ensure(self.start) is None:
            pipeline.replace_link(None, self.start, f"{radio.error}; reopening")
        self._sync_link(self.start)

    def stop(self) -> None:
        """Leave the loop at its next pass (safe from a signal handler: it only sets a flag)."""
        self._stopping = True

    @property
    def stopping(self) -> bool:
        return self._stopping

    def run(self, duration: float | None = None) -> None:
        """Loop until :meth:`stop`, or until ``duration`` s of the clock have passed since the start."""
        end = math.inf if duration is None else self.start + duration
        while not self._stopping and self._clock() < end:
            self.step(end)

    def step(self, end: float = math.inf) -> None:
        """One pass: wait for input or the next deadline (never past ``end``), drain, tick if due, report."""
        now = self._clock()
        deadline = min(self._deadline(), self._next_report, end)
        self._wait(self._descriptors(), max(0.0, deadline - now))
        for received, datagram in self.referee.poll():
            self.pipeline.referee(datagram, received)
            self.health.received("referee", 1)
        for received, datagram in self.vision.poll():
            self.health.received("vision", 1)
            if self.pipeline.vision(datagram, received):
                self._fresh = received
        now = self._clock()
        self.radio.ensure(now)
        self._sync_link(now)  # a reopened link is the pipeline's (and recorded so) before its telemetry
        self.radio.drain(now)
        self._sync_link(now)
        if self._clock() >= self._deadline():
            self._tick()
        now = self._clock()
        if now >= self._next_report:
            self._next_report = now + self.timing.status_interval
            self.report(now)

    def _deadline(self) -> float:
        """When the next tick is due: soon after a fresh detection, else the fallback."""
        if self._fresh is not None:
            return self.last_tick + self.timing.min_tick_interval
        return self.last_tick + self.timing.fallback_interval

    def _descriptors(self) -> list[int]:
        link = self.radio.link
        candidates = [self.vision.fileno(), self.referee.fileno(), -1 if link is None else link.fileno()]
        return [fd for fd in candidates if fd >= 0]

    def _tick(self) -> None:
        now = self._clock()
        try:
            self.pipeline.tick(now)
        except LinkError as error:  # the link refused the frame (closed under us): a failed port, not a crash
            self.radio.fail(now, str(error))
        handed = self._clock()
        self.ticks += 1
        self.last_tick = now
        fresh, self._fresh = self._fresh, None
        latency = None if fresh is None else handed - fresh
        self.health.ticked(latency)
        if latency is not None and self._recorded:
            self._diagnosed.add(latency)
        self.radio.check()
        self._sync_link(handed)

    def _sync_link(self, now: float) -> None:
        """The pipeline sends through the keeper's link (a new one after a reopen, none while it is down)."""
        if self.pipeline.link is not self.radio.link:
            self.pipeline.replace_link(self.radio.link, now, f"{self.radio.error}; reopening")

    def report(self, now: float) -> Status:
        """A health report now (the CLI prints it); also what :meth:`step` makes every ``status_interval``."""
        status = self.health.report(now, self.pipeline, self.radio, self.recorder)
        if self._report is not None:
            self._report(status)
        return status

    def close(self) -> None:
        """Stop every robot (the link's stop frames, recorded), finish the recording, stop the live view,
        release the sockets.

        Safe twice."""
        if self._closed:
            return
        self._closed = True
        self.stops_sent = self.radio.link is not None  # with the link down no stop frame can go out
        try:
            self.pipeline.close()
            self.radio.close()
        finally:
            if self.recorder is not None:
                self.recorder.close()
            if self.live is not None:
                self.live.close()
            self.vision.close()
            self.referee.close()
