"""``RadioLink``: the one interface the stack talks to, whatever carries the bytes (python-can's ``BusABC``).

The public methods do the work every transport shares: sequence numbers, the bounded send queue and its
writer thread (so ``send`` never blocks the control loop), statistics, rate-limited logging of bad input,
link-loss detection and the stop-on-close. A backend fills four private methods: ``_encode`` (pure
framing, from firmware_proto), ``_write`` (blocking, on the writer thread), ``_recv_internal`` and
``_close_transport``.
"""

from __future__ import annotations

import logging
import threading
import weakref
from abc import abstractmethod
from collections import Counter, deque
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, ClassVar

from firmware_proto import (
    ErrorKind,
    Frame,
    FrameError,
    RadioFrame,
    RobotCommand,
    RobotFault,
    TelemetryFrame,
    encode,
    frames,
)
from robostack.model.health import LinkState
from robostack.radio.errors import LinkError, RadioFrameError
from robostack.radio.stats import Clock, LinkHealth, LinkStats, RateLimitedLog, RttTracker
from robostack.resources import Resource

log = logging.getLogger(__name__)

ALL_ROBOTS = tuple(range(16))
MAX_READS = 1000  # backend reads per recv() or drain() call
MAX_DRAIN = 10_000  # frames one drain() call returns by default
LOOPBACK_RESPONDER = -1  # the RTT responder id of our own frames heard back (loop://)

_RADIO_TIMEOUT = int(RobotFault.RADIO_TIMEOUT)  # a plain int: IntFlag's own operators are Python code

FrameTap = Callable[[str, bytes], None]
"""Told of every frame: ``("tx", bytes)`` as sent, ``("rx", bytes)`` as received (serial framing, SPEC.md §5)."""


class RadioLink(Resource):
    """Send ``RobotCommand`` frames, receive ``Telemetry``, report ``LinkStats``; close with stop commands.

    ``queue_size`` frames wait for the writer; when the link stalls the oldest is dropped and counted (a
    stale command is worse than none). A robot that sent telemetry is *lost* after ``loss_timeout`` seconds
    of silence; the link is lost when frames were sent and nothing came back for that long. The *downlink* is
    lost when telemetry still comes but no answering robot hears us: each reports ``RADIO_TIMEOUT`` (its
    watchdog stopped it) or has echoed the same sequence number for ``loss_timeout`` while we kept sending
    (:meth:`health`). ``close()`` sends
    ``stop_repeats`` stop frames to ``stop_robots`` (all 16 ids by default) and waits up to ``close_timeout``.

    One thread uses a link (the control loop); the link's own writer thread is the only other one. A backend
    whose writes cannot block (``pair://``, an in-process pipe) passes ``inline_writes=True``: frames are then
    written on the caller's thread, with no writer thread and no queue, which keeps an in-process simulation
    free of thread hand-offs and deterministic.

    ``tap`` (a recorder) is called on the caller's thread with every frame sent — the bytes written, for a
    serial link; the frame's serial encoding for a transport with another framing (CAN) — and every frame
    received, re-encoded (a frame that did not decode is counted in ``stats().errors``, not tapped). It must
    not block or raise.
    """

    _open_links: ClassVar[weakref.WeakSet[RadioLink]] = weakref.WeakSet()

    def __init__(
        self,
        url: str,
        *,
        clock: Clock,
        queue_size: int = 4,
        loss_timeout: float = 0.3,
        stop_robots: Iterable[int] = ALL_ROBOTS,
        stop_repeats: int = 3,
        close_timeout: float = 1.0,
        inline_writes: bool = False,
    ) -> None:
        if queue_size < 1 or stop_repeats < 1 or loss_timeout <= 0 or close_timeout <= 0:
            raise ValueError("queue_size and stop_repeats >= 1, loss_timeout and close_timeout > 0")
        self.url = url
        self._clock = clock
        self._loss_timeout = loss_timeout
        self._stop_robots = tuple(stop_robots)
        self._stop_repeats = stop_repeats
        self._close_timeout = close_timeout
        self._queue: deque[tuple[int, Any]] = deque(maxlen=queue_size)
        self._wakeup = threading.Condition()
        self._lock = threading.Lock()  # the counters below, shared with the writer thread
        self._seq = 0
        self._sent = 0
        self._dropped = 0
        self._write_errors = 0
        self._telemetry = 0
        self._echoes = 0
        self._first_send: float | None = None
        self._last_heard: float | None = None
        self._last_telemetry: dict[int, float] = {}
        self._robot_faults: dict[int, int] = {}  # the latest telemetry's fault bits per robot (as an int)
        self._echo_since: dict[int, tuple[int, float]] = {}  # robot -> (seq it echoes, when that echo began)
        self._last_write: float | None = None
        self._lost: set[int] = set()
        self._link_lost = False
        self._rtt = RttTracker()
        self._last_health = LinkHealth(LinkState.UNKNOWN)
        self._errors_seen: Counter[ErrorKind] = Counter()
        self._pending: deque[Frame] = deque()
        self._log = RateLimitedLog(log, clock)
        self._writing = False  # the writer holds a frame it took from the queue (guarded by _wakeup)
        self._stops_queued = False  # close() has replaced the queue by its stop frames (guarded by _wakeup)
        self.tap: FrameTap | None = None
        # A transport whose writes cannot block (an in-process pipe) is written on the caller's thread: no
        # writer thread and no queue, so `send` still never blocks and `flush` has nothing to wait for.
        self._writer: threading.Thread | None = None
        if not inline_writes:
            self._writer = threading.Thread(target=self._write_loop, name=f"radio-writer {url}", daemon=True)
            self._writer.start()
        RadioLink._open_links.add(self)

    # ---- what a backend provides ----

    _exhausted = False
    """Set by ``_recv_internal`` when it read the port empty (so :meth:`drain` need not read again)."""

    @abstractmethod
    def _encode(self, frame: RadioFrame) -> Any:
        """The wire units for one frame (bytes, CAN messages); pure, called on the caller's thread."""

    def _encode_commands(
        self, seq: int, commands: tuple[RobotCommand, ...], words: Sequence[int | None] | None = None
    ) -> Any:
        """``_encode(RadioFrame(seq, commands))``; a backend whose wire is the serial framing overrides it with
        ``frames.encode_commands``, which skips building the frame (and packing the ``words`` given)."""
        return self._encode(RadioFrame(seq, commands))

    @abstractmethod
    def _write(self, encoded: Any) -> None:
        """Put one encoded frame on the wire; may block (bounded by the backend's write timeout)."""

    @abstractmethod
    def _recv_internal(self, timeout: float) -> tuple[list[Frame], bool]:
        """Wait up to ``timeout`` s for input: the frames it completed, and whether any input arrived."""

    @abstractmethod
    def _decode_errors(self) -> Mapping[ErrorKind, int]:
        """The backend decoder's running error counts by kind."""

    @abstractmethod
    def _close_transport(self) -> None:
        """Release the port or bus; safe to call once."""

    # ---- sending ----

    def send(self, commands: Iterable[RobotCommand], words: Sequence[int | None] | None = None) -> int:
        """Queue one frame for the given commands and return its seq; never blocks.

        Raises ``RadioFrameError`` naming the field when a command cannot be encoded (nothing is queued) and
        ``LinkError`` once the link is closing. ``words``, from a caller that made the records and packed them
        already (``WireConverter.frame``), are the records' words: ``RobotCommand.word()`` of each, in order.
        """
        if self._closed:
            raise LinkError(f"{self.url}: the link is closed")
        with self._lock:
            seq = self._seq
            self._seq = (seq + 1) & 0xFFFF
        records = commands if isinstance(commands, tuple) else tuple(commands)
        try:
            encoded = self._encode_commands(seq, records, words)
        except FrameError as error:
            raise RadioFrameError.from_frame_error(error) from error
        if self.tap is not None:
            self._tapped(seq, records, encoded)
        if self._writer is None:
            self._write_one(seq, encoded)
        else:
            self._enqueue(seq, encoded)
        return seq

    def _tapped(self, seq: int, commands: tuple[RobotCommand, ...], encoded: Any) -> None:
        tap = self.tap
        if tap is not None:
            tap("tx", encoded if isinstance(encoded, bytes) else frames.encode_commands(seq, commands))

    def _enqueue(self, seq: int, encoded: Any) -> None:
        if self._writer is None:
            self._write_one(seq, encoded)
            return
        with self._wakeup:
            if len(self._queue) == self._queue.maxlen:
                with self._lock:
                    self._dropped += 1
                self._log.warning("dropped", "%s: link stalled, dropped the oldest queued frame", self.url)
            self._queue.append((seq, encoded))
            self._wakeup.notify()

    def _write_loop(self) -> None:
        while True:
            with self._wakeup:
                while not self._queue and not self._stops_queued:
                    self._wakeup.wait()
                if not self._queue:
                    return
                seq, encoded = self._queue.popleft()
                self._writing = True
                self._wakeup.notify_all()  # close() waits for the queue to drain
            try:
                self._write_one(seq, encoded)
            finally:
                with self._wakeup:
                    self._writing = False
                    self._wakeup.notify_all()  # flush() waits for the frame to be written

    def _write_one(self, seq: int, encoded: Any) -> None:
        now = self._clock()
        with self._lock:  # before the write: the echo may come back before _write returns
            self._rtt.sent(seq, now)
        try:
            self._write(encoded)
        except Exception as error:  # a failing port must not kill the writer
            with self._lock:
                self._write_errors += 1
            self._log.warning("write", "%s: write failed: %s", self.url, error)
            return
        with self._lock:
            self._sent += 1
            self._last_write = now
            if self._first_send is None:
                self._first_send = now

    def flush(self, timeout: float) -> bool:
        """Wait until every queued frame has been handed to the transport; False if ``timeout`` s ran out.

        The in-process simulator calls it after ``send`` so that the base station's next poll sees the bytes
        (the writer thread would otherwise race it). It waits on the writer, not on a clock: ``timeout`` only
        bounds the wait when the transport stalls. A frame whose write failed counts as handed over.
        """
        if not timeout >= 0:
            raise ValueError(f"timeout: expected seconds >= 0, got {timeout!r}")
        if self._writer is None:  # inline writes: every frame was written before send returned
            return True
        with self._wakeup:
            return self._wakeup.wait_for(lambda: not self._queue and not self._writing, timeout)

    # ---- receiving ----

    def recv(self, timeout: float = 0.0) -> Frame | None:
        """The next incoming frame (``TelemetryFrame``, or a ``RadioFrame`` heard back), or ``None``.

        Waits at most ``timeout`` seconds. Malformed input is counted, logged at a bounded rate and dropped,
        never raised; a port that fails raises ``LinkError``. Also updates RTT and link-loss state.
        """
        if self._stops_queued:
            raise LinkError(f"{self.url}: the link is closed")
        if not timeout >= 0:
            raise ValueError(f"timeout: expected seconds >= 0, got {timeout!r}")
        deadline = self._clock() + timeout
        remaining = timeout
        for _ in range(MAX_READS):  # bounded even if input trickles in forever and the clock stands still
            if self._pending:
                break
            frames, any_input = self._recv_internal(remaining)
            self._note_errors()
            now = self._clock()
            if frames:
                self._account(frames, now)
                self._pending.extend(frames)
            remaining = deadline - now
            if not any_input or remaining <= 0:
                break
        now = self._clock()
        with self._lock:
            self._check_loss(now)
        return self._pending.popleft() if self._pending else None

    def drain(self, limit: int = MAX_DRAIN) -> list[Frame]:
        """Every frame that has come in, up to ``limit``, without waiting: what ``recv(0.0)`` returns call by
        call until it returns ``None``, in one call (one clock reading and one loss check per read, not per
        frame). Frames beyond ``limit`` wait for the next call; bad input and a failing port as in :meth:`recv`.
        """
        if self._stops_queued:
            raise LinkError(f"{self.url}: the link is closed")
        out: list[Frame] = []
        pending = self._pending
        while pending and len(out) < limit:
            out.append(pending.popleft())
        now = None
        for _ in range(MAX_READS):
            if len(out) >= limit:
                break
            self._exhausted = False
            frames, _ = self._recv_internal(0.0)
            self._note_errors()
            if not frames:  # recv(0.0) would return None here
                break
            now = self._clock()
            self._account(frames, now)
            room = limit - len(out)
            out += frames[:room]
            pending.extend(frames[room:])
            if self._exhausted:  # the backend saw its port empty: another read would find nothing
                break
        if now is None:
            now = self._clock()
        with self._lock:
            self._check_loss(now)
        return out

    def _account(self, frames: list[Frame], now: float) -> None:
        """Tap and count the frames one read gave, heard at ``now``."""
        tap = self.tap
        if tap is not None:
            for frame in frames:
                tap("rx", encode(frame))
        rtt = self._rtt
        with self._lock:
            self._last_heard = now
            for frame in frames:
                if not isinstance(frame, TelemetryFrame):
                    self._echoes += 1
                    rtt.echoed(LOOPBACK_RESPONDER, frame.seq, now)
                    continue
                telemetry = frame.telemetry
                robot, echoed = telemetry.robot_id, telemetry.seq_echo
                self._telemetry += 1
                self._last_telemetry[robot] = now
                self._robot_faults[robot] = int(telemetry.faults)
                echo = self._echo_since.get(robot)
                if echo is None or echo[0] != echoed:
                    self._echo_since[robot] = (echoed, now)
                if robot in self._lost:
                    self._lost.discard(robot)
                    log.info("%s: robot %d is back", self.url, robot)
                rtt.echoed(robot, echoed, now)

    def _note_errors(self) -> None:
        errors = self._decode_errors()
        if not errors:
            return
        for kind, count in errors.items():
            new = count - self._errors_seen[kind]
            if new > 0:
                self._errors_seen[kind] = count
                self._log.warning(
                    f"frame:{kind}", "%s: dropped %d malformed frame(s): %s", self.url, new, kind.value
                )

    def _check_loss(self, now: float) -> None:
        """Mark the robots and the link silent for the loss timeout (under the lock)."""
        last_telemetry, timeout = self._last_telemetry, self._loss_timeout
        # the oldest report decides whether any robot is overdue: now - t only grows as t falls
        if last_telemetry and now - min(last_telemetry.values()) > timeout:
            for robot, last in last_telemetry.items():
                if now - last > timeout and robot not in self._lost:
                    self._lost.add(robot)
                    log.warning("%s: robot %d silent for %.3f s", self.url, robot, now - last)
        heard = self._last_heard if self._last_heard is not None else self._first_send
        lost = heard is not None and now - heard > timeout
        if lost != self._link_lost:
            self._link_lost = lost
            (log.warning if lost else log.info)("%s: link %s", self.url, "lost" if lost else "restored")

    def health(self) -> LinkHealth:
        """The link's state now, the robots that stopped answering and what the others report; cheap enough
        for every control tick."""
        now = self._clock()
        with self._lock:
            self._check_loss(now)
            lost = self._lost
            if lost:
                silent = tuple(sorted(lost))
                answering = [robot for robot in sorted(self._last_telemetry) if robot not in lost]
            else:
                silent, answering = (), sorted(self._last_telemetry)
            bits = self._robot_faults
            faults = (
                {robot: RobotFault(bits[robot]) for robot in answering if bits[robot]}
                if any(bits.values())
                else {}
            )
            if self._first_send is None:
                state = LinkState.UNKNOWN
            elif self._link_lost:
                state = LinkState.LOST
            else:
                state = LinkState.DOWNLINK_LOST if answering else LinkState.OK
                for robot in answering:  # downlink lost when every answering robot is deaf
                    if not self._deaf(robot, now):
                        state = LinkState.OK
                        break
            last = self._last_health
            if last.state is state and last.silent == silent and not faults and not last.faults:
                return last  # the same answer as last tick (nearly always): the record is immutable, reused
            self._last_health = health = LinkHealth(state, silent, faults)
            return health

    def _deaf(self, robot: int, now: float) -> bool:
        """Does an answering robot say it hears nothing (under the lock)?"""
        if self._robot_faults.get(robot, 0) & _RADIO_TIMEOUT:
            return True
        echo = self._echo_since.get(robot)
        if echo is None or self._last_write is None:
            return False
        # we kept sending for the loss timeout after its echo froze, and still it echoes the same frame
        return self._last_write - echo[1] > self._loss_timeout and now - echo[1] > self._loss_timeout

    # ---- statistics ----

    @property
    def frames_sent(self) -> int:
        """Frames handed to the transport so far: ``stats().frames_sent`` without building the snapshot (an
        in-process simulator asks every tick how many frames its base station should have)."""
        with self._lock:
            return self._sent

    @property
    def write_errors(self) -> int:
        """Writes the transport refused so far (``stats().write_errors``, as cheap as :attr:`frames_sent`): the
        field daemon watches both to tell a port that failed under it."""
        with self._lock:
            return self._write_errors

    def fileno(self) -> int:
        """A file descriptor that turns readable when input arrives, for ``select``; -1 when the transport has
        none (an in-process cable, CAN): the caller then polls :meth:`recv` on its own schedule."""
        return -1

    def stats(self) -> LinkStats:
        now = self._clock()
        with self._lock:
            self._check_loss(now)
            return LinkStats(
                url=self.url,
                frames_sent=self._sent,
                frames_dropped=self._dropped,
                write_errors=self._write_errors,
                telemetry_received=self._telemetry,
                echoes_received=self._echoes,
                errors={kind.value: count for kind, count in sorted(self._decode_errors().items()) if count},
                rtt=self._rtt.summary(),
                telemetry_age={robot: now - last for robot, last in self._last_telemetry.items()},
                lost_robots=tuple(sorted(self._lost)),
                link_lost=self._link_lost,
            )

    # ---- shutdown ----

    def _release(self) -> None:
        """Send stop commands to every robot, drain the queue, stop the writer, release the port (``close()``)."""
        try:
            self._send_stops()
            with self._wakeup:
                self._stops_queued = True
                self._wakeup.notify_all()
            if self._writer is not None:
                self._writer.join(self._close_timeout)
            if self._writer is not None and self._writer.is_alive():
                log.error(
                    "%s: writer still blocked after %.1f s; closing the port under it",
                    self.url,
                    self._close_timeout,
                )
        finally:
            self._stops_queued = True
            self._close_transport()
            if self._writer is not None:
                self._writer.join(self._close_timeout)
            RadioLink._open_links.discard(self)

    def shutdown(self) -> None:
        """python-can's name for :meth:`close`."""
        self.close()

    def _send_stops(self) -> None:
        stops = tuple([RobotCommand.halt(robot) for robot in self._stop_robots])
        with self._wakeup:
            with self._lock:
                self._dropped += len(self._queue)  # stale commands must not go out after the stop
            self._queue.clear()
        for _ in range(self._stop_repeats):
            with self._lock:
                seq = self._seq
                self._seq = (seq + 1) & 0xFFFF
            encoded = self._encode_commands(seq, stops)
            self._tapped(seq, stops, encoded)
            self._enqueue(seq, encoded)
            with self._wakeup:  # wait for room: every stop frame must go out, none may be dropped
                self._wakeup.wait_for(
                    lambda: len(self._queue) < (self._queue.maxlen or 1), self._close_timeout
                )

    @property
    def closed(self) -> bool:
        """True once ``close()`` has replaced the queue by its stop frames: nothing else will go out."""
        return self._stops_queued

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.url!r})"

    @classmethod
    def open_links(cls) -> list[RadioLink]:
        """Links not yet closed (tests use it to fail a leak)."""
        return [link for link in cls._open_links if not link.closed]
