"""``Recorder``: an MCAP file written on a thread of its own, so that the control loop never waits for a disk.

The caller's side (:meth:`Recorder.channel`, :meth:`Recorder.record`) only appends a tuple to a bounded queue:
it never blocks and never raises. A full queue drops the message and counts it (:attr:`Recorder.dropped`); the
writer thread takes the messages in order, encodes the ones given as a function (so that turning a tick into
JSON costs the control loop nothing but the hand-over), and writes them with ``mcap``'s ``Writer``: chunked,
zstd-compressed. It finishes the chunk in progress (``Writer.flush``) before the first message that comes
``flush_interval`` seconds of log time after the chunk's first, and when the stream has been quiet that long
on the recorder's clock, so that a process killed outright loses at most that much: the stream reader still
reads every chunk before the cut. Where chunks end is a function of the messages, so the same messages give
the same file. ``close()`` drains the queue and finishes the file
with its index and summary.

A file that cannot be opened or written (an unwritable path, a full disk) stops the recording with one error,
logged once and kept in :attr:`Recorder.error`; the caller's loop goes on, and every later message is counted
as lost. Nothing here reads the wall clock; log times are the caller's (the stack's clock, in ns).
"""

from __future__ import annotations

import contextlib
import logging
import threading
from collections.abc import Callable
from typing import IO, Protocol

from mcap.writer import CompressionType, Writer

from robostack.recording.handover import Handover, Payload
from robostack.recording.schemas import ChannelSpec
from robostack.resources import Resource

log = logging.getLogger(__name__)

Clock = Callable[[], float]

PROFILE = "robostack"
LIBRARY = "robostack recording"
QUEUE_SIZE = 16_384  # messages waiting for the writer: ≈ 10 s of a 2v2 team at 100 Hz
CHUNK_SIZE = 1 << 20  # bytes of uncompressed messages per chunk (a chunk ends earlier at each flush)
FLUSH_INTERVAL = 0.5  # s of the recorder's clock between two finished chunks


class MessageSink(Protocol):
    """Where a :class:`~robostack.recording.team.TeamRecorder` puts its messages: a :class:`Recorder`, a
    :class:`~robostack.recording.live.LiveView`, both through a :class:`~robostack.recording.tee.Tee`, or a
    benchmark's inline writer. ``record`` never blocks and never raises; a payload given as a function is
    called on the sink's own thread."""

    @property
    def dropped(self) -> int:
        """Messages refused because the sink's queue was full."""

    def channel(self, topic: str, spec: ChannelSpec) -> int: ...

    def record(self, channel: int, log_time_ns: int, payload: Payload) -> bool: ...


class Recorder(Resource):
    """One MCAP file: channels registered by topic, messages recorded with their log time in ns.

    ``output`` is a path or a binary stream (tests); ``clock`` the stack's clock (s), read by the writer thread
    to decide when to flush. One thread or several may record; the writer thread is the only one that writes.
    """

    def __init__(
        self,
        output: str | IO[bytes],
        *,
        clock: Clock,
        queue_size: int = QUEUE_SIZE,
        chunk_size: int = CHUNK_SIZE,
        flush_interval: float = FLUSH_INTERVAL,
    ) -> None:
        if queue_size < 1 or chunk_size < 1 or not flush_interval > 0:
            raise ValueError("queue_size and chunk_size >= 1, flush_interval > 0")
        self.output = output
        self._clock = clock
        self._chunk_size = chunk_size
        self._flush_interval = flush_interval
        # Not a queue.Queue: the way in is one deque append, with no lock and no notify (see handover.py).
        self._queue = Handover(queue_size)
        self._stopping = False
        self._lock = threading.Lock()  # the channel table and the counters below
        self._specs: list[tuple[str, ChannelSpec]] = []
        self._topics: dict[str, int] = {}
        self.lost = 0  # messages refused or thrown away after the recording stopped on an error
        self.written = 0  # messages in the file (the writer thread's count)
        self.unencodable = 0  # messages whose encoding function raised (a bug: logged once)
        self.flushes = 0
        self.error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name=f"recorder {self.name}", daemon=True)
        self._thread.start()

    @property
    def dropped(self) -> int:
        """Messages refused because the queue was full."""
        return self._queue.dropped

    @property
    def missing(self) -> int:
        """Messages handed to the recorder that are not in the file: :attr:`dropped` and :attr:`lost` (what
        every report of a recording counts as dropped)."""
        return self.dropped + self.lost

    @property
    def name(self) -> str:
        return self.output if isinstance(self.output, str) else getattr(self.output, "name", "<stream>")

    # ---- the caller's side: never blocks, never raises ----

    def channel(self, topic: str, spec: ChannelSpec) -> int:
        """The handle of ``topic`` (registered once; the same handle for the same topic)."""
        with self._lock:
            handle = self._topics.get(topic)
            if handle is None:
                handle = self._topics[topic] = len(self._specs)
                self._specs.append((topic, spec))
            return handle

    def record(self, channel: int, log_time_ns: int, payload: Payload) -> bool:
        """Queue one message; False when it was dropped (queue full) or the recording has stopped."""
        if self.error is not None or self._closed:
            with self._lock:
                self.lost += 1
            return False
        return self._queue.put(channel, log_time_ns, payload)

    # ---- the writer thread ----

    def _run(self) -> None:
        stream: IO[bytes] | None = None
        try:
            stream = open(self.output, "wb") if isinstance(self.output, str) else self.output  # noqa: SIM115
            writer = Writer(stream, chunk_size=self._chunk_size, compression=CompressionType.ZSTD)
            writer.start(profile=PROFILE, library=LIBRARY)
        except Exception as error:
            self._fail(error, "cannot open")
            self._discard()
            _close_quietly(stream, self.output)
            return
        try:
            self._write_loop(writer)
            writer.finish()  # type: ignore[no-untyped-call]
        except Exception as error:
            self._fail(error, "cannot write")
            self._discard()
        finally:
            _close_quietly(stream, self.output)

    def _write_loop(self, writer: Writer) -> None:
        """Write messages as they come until close(), finishing a chunk at the first message ``flush_interval``
        s of log time after the last flush, and at a look that finds the stream quiet that long on the clock.

        The first rule is a function of the messages alone, so the same messages make the same file (a match
        recorded twice is the same bytes): where a chunk ends does not hang on when this thread woke. The
        second keeps a stream that stopped (a stalled loop) from holding its last messages back."""
        registered: dict[int, int] = {}  # handle -> MCAP channel id
        schemas: dict[tuple[str, str, bytes], int] = {}
        interval_ns = self._flush_interval * 1e9
        chunk_start: int | None = None  # log time of the chunk's first message (ns)
        heard = self._now()  # the clock when a look last found messages
        pending = 0  # messages since the last flush
        while True:
            stopping = self._stopping  # read before draining: what was queued before close() is written
            taken = 0
            for handle, log_time, payload in self._queue.take():
                taken += 1
                if handle not in registered:
                    registered[handle] = self._register(writer, handle, schemas)
                try:
                    data = payload if isinstance(payload, bytes) else payload()
                except Exception as error:  # one message that cannot be encoded is lost, not the recording
                    self._unencodable(topic_of=handle, error=error)
                    continue
                if chunk_start is None or log_time < chunk_start:  # a clock that went back: a new replay
                    chunk_start = log_time
                elif pending and log_time - chunk_start >= interval_ns:
                    writer.flush()  # type: ignore[no-untyped-call]
                    self.flushes += 1
                    chunk_start, pending = log_time, 0
                writer.add_message(registered[handle], log_time=log_time, data=data, publish_time=log_time)
                pending += 1
                self.written += 1
            if stopping:
                return
            now = self._now()
            if taken:
                heard = now
            elif pending and now - heard >= self._flush_interval:
                writer.flush()  # type: ignore[no-untyped-call]
                self.flushes += 1
                chunk_start, pending = None, 0
            self._queue.wait()

    def _register(self, writer: Writer, handle: int, schemas: dict[tuple[str, str, bytes], int]) -> int:
        """The MCAP channel of ``handle``, registered with its schema (one schema record per distinct schema)."""
        with self._lock:
            topic, spec = self._specs[handle]
        key = (spec.schema_name, spec.schema_encoding, spec.schema_data)
        schema_id = schemas.get(key)
        if schema_id is None:
            schema_id = writer.register_schema(spec.schema_name, spec.schema_encoding, spec.schema_data)
            schemas[key] = schema_id
        channel_id: int = writer.register_channel(topic, spec.message_encoding, schema_id)
        return channel_id

    def _unencodable(self, topic_of: int, error: Exception) -> None:
        with self._lock:
            self.unencodable += 1
            first = self.unencodable == 1
            topic = self._specs[topic_of][0]
        if first:
            log.error(
                "recording: a message on %s could not be encoded (counted, logged once): %s", topic, error
            )

    def _now(self) -> float:
        try:
            return self._clock()
        except Exception:  # a clock that fails must not stop the recording; flush on every message instead
            return float("inf")

    def _fail(self, error: BaseException, what: str) -> None:
        self.error = error
        log.error("recording stopped: %s %s: %s", what, self.name, error)

    def _discard(self) -> None:
        """After an error: count what is queued as lost (``record`` refuses and counts the rest)."""
        discarded = self._queue.discard()
        with self._lock:
            self.lost += discarded

    # ---- closing ----

    def _release(self) -> None:
        """Write what is queued, then the index and summary; waits for the writer thread."""
        self._stopping = True
        self._queue.stop()
        self._thread.join()

    @property
    def stopped(self) -> bool:
        """True when an error stopped the recording (see :attr:`error`)."""
        return self.error is not None


def _close_quietly(stream: IO[bytes] | None, output: str | IO[bytes]) -> None:
    """Close the file we opened (a stream the caller gave stays the caller's); a full disk may refuse again."""
    if stream is None or not isinstance(output, str):
        return
    with contextlib.suppress(OSError):
        stream.close()
