"""Recording's cost per control tick (issue 11: at most 5 % of the tick), for the order-based team.

A 2v2 and an 11v11 in-process match play 8 s, into running play (the order-based team yellow against the
baseline); then yellow's last tick, with the datagrams and radio frames that came since the tick before, is
measured three ways:

- reference: the stack's tick, ``TeamPipeline.tick`` (tracker snapshot, game state, the order-based team's
  decision, safety, wire conversion; the link detached, and no datagram decoded — so the tick is the smaller
  and the ratio the more conservative);
- the control loop's share: ``TeamRecorder``'s taps for the tick's datagrams, tick and radio frames, each
  handed over to a queue — what the loop pays, since the recorder encodes and writes on its own thread. The
  target, ratio ≥ 20, is the issue's "≤ 5 % of the tick"; the same through a ``Tee`` to two queues is what
  the loop pays with the live view on as well (``--record`` and ``--foxglove``);
- all of it on one thread: the taps plus what the writer thread does for them — the JSON encoding,
  ``mcap``'s ``add_message``, and a zstd chunk finished every 50 ticks (0.5 s at 100 Hz). The CPU the
  recording takes in all; on the field it runs while the loop waits for the next camera frame. ``extra``:
  the bytes recorded per tick.
"""

from __future__ import annotations

import io
from collections import deque
from collections.abc import Callable
from functools import partial

from mcap.writer import CompressionType, Writer

from robostack.model.world import TeamColor
from robostack.pipeline import TeamPipeline, Tick
from robostack.recording import TeamRecorder, Tee
from robostack.recording.handover import Payload
from robostack.recording.recorder import QUEUE_SIZE
from robostack.recording.schemas import ChannelSpec
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from tools.benchmarks.harness import Comparison

FLUSH_EVERY = 50  # ticks per finished chunk: 0.5 s at 100 Hz


class InlineSink:
    """The recorder's work on the caller's thread: the hand-over (a deque, as ``Recorder.record``), the
    encoding, MCAP writing, chunks; with ``write=False`` the hand-over alone."""

    def __init__(self, *, write: bool = True) -> None:
        self.dropped = 0
        self.bytes = 0
        self._write = write
        self._queue: deque[tuple[int, int, Payload]] = deque()
        self._stream = io.BytesIO()
        self._writer = Writer(self._stream, compression=CompressionType.ZSTD)
        self._writer.start(profile="robostack", library="bench")
        self._channels: list[int] = []

    def channel(self, topic: str, spec: ChannelSpec) -> int:
        schema = self._writer.register_schema(spec.schema_name, spec.schema_encoding, spec.schema_data)
        self._channels.append(self._writer.register_channel(topic, spec.message_encoding, schema))
        return len(self._channels) - 1

    def record(self, channel: int, log_time_ns: int, payload: Payload) -> bool:
        if len(self._queue) >= QUEUE_SIZE:  # as Recorder.record
            self.dropped += 1
            return False
        self._queue.append((channel, log_time_ns, payload))
        handle, log_time, payload = self._queue.popleft()  # the writer thread's side
        if not self._write:
            return True
        data = payload if isinstance(payload, bytes) else payload()
        self.bytes += len(data)
        self._writer.add_message(self._channels[handle], log_time=log_time, data=data, publish_time=log_time)
        return True

    def flush(self) -> None:
        self._writer.flush()  # type: ignore[no-untyped-call]
        self._stream.seek(0)
        self._stream.truncate()


class Capture:
    """A pipeline tap that keeps the last tick and the datagrams that came before it."""

    def __init__(self) -> None:
        self.vision_in: list[bytes] = []
        self.referee_in: list[bytes] = []
        self.tick: Tick | None = None
        self.radio: list[tuple[str, bytes]] = []
        self.last_vision: list[bytes] = []
        self.last_radio: list[tuple[str, bytes]] = []

    def vision(self, datagram: bytes, now: float) -> None:
        self.vision_in.append(datagram)

    def referee(self, datagram: bytes, now: float) -> None:
        self.referee_in.append(datagram)

    def ticked(self, pipeline: TeamPipeline, tick: Tick) -> None:
        # what came since the tick before: the camera datagrams, the telemetry, and this tick's frame
        self.tick, self.last_vision, self.last_radio = tick, self.vision_in, self.radio
        self.vision_in, self.radio = [], []
        self.referee_in = self.referee_in[-1:]

    def linked(self, pipeline: TeamPipeline, now: float, why: str) -> None:
        pass


def _last_tick(match_name: str) -> tuple[TeamPipeline, Capture]:
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: BaselineTeam()}
    capture = Capture()
    with InProcessMatch(MatchOptions(MATCHES[match_name], duration_s=8.0, seed=1), teams) as match:
        pipeline = match.pipelines[TeamColor.YELLOW]
        pipeline.tap = capture
        assert pipeline.link is not None
        pipeline.link.tap = lambda direction, data: capture.radio.append((direction, data))
        match.run()
        pipeline.tap = None
        pipeline.link.tap = None
    pipeline.link = None
    return pipeline, capture


def _recording(pipeline: TeamPipeline, capture: Capture, sink: InlineSink | Tee) -> Callable[[], None]:
    tick = capture.tick
    if tick is None:
        raise RuntimeError("bench_recording: the match produced no tick")
    recorder = TeamRecorder(sink, pipeline, clock=lambda: tick.t, prefix="/yellow")
    count = 0

    def record_one_tick() -> None:
        nonlocal count
        for datagram in capture.last_vision:
            recorder.vision(datagram, tick.t)
        for datagram in capture.referee_in if count % 10 == 0 else ():  # the referee's 10 Hz
            recorder.referee(datagram, tick.t)
        recorder.ticked(pipeline, tick)
        for direction, data in capture.last_radio:
            recorder.radio(direction, data)
        count += 1
        if count % FLUSH_EVERY == 0 and isinstance(sink, InlineSink):
            sink.flush()

    return record_one_tick


def comparisons() -> list[Comparison]:
    rows = []
    for match_name in ("2v2", "11v11"):
        pipeline, capture = _last_tick(match_name)
        tick = capture.tick
        if tick is None or tick.game.phase.name != "RUNNING":
            raise RuntimeError(f"bench_recording: {match_name} did not reach running play")
        the_tick = partial(pipeline.tick, tick.t)
        sink = InlineSink()
        whole = _recording(pipeline, capture, sink)
        before = sink.bytes
        for _ in range(100):
            whole()
        per_tick = (sink.bytes - before) / 100
        robots = len(tick.decisions)
        rows += [
            Comparison(
                f"recording one tick, {match_name} ({robots} order-based robots): the control loop's share",
                "TeamRecorder taps, handed to the writer's queue",
                _recording(pipeline, capture, InlineSink(write=False)),
                "the stack's tick (TeamPipeline.tick)",
                the_tick,
                unit="tick",
                target_ratio=20.0,
                key=f"recording_loop_{match_name}",
            ),
            Comparison(
                f"recording one tick, {match_name} ({robots} order-based robots): the loop's share, file + live",
                "TeamRecorder taps through a Tee to two queues (the file's, the live view's)",
                _recording(pipeline, capture, Tee(InlineSink(write=False), InlineSink(write=False))),
                "the stack's tick (TeamPipeline.tick)",
                the_tick,
                unit="tick",
                target_ratio=20.0,
            ),
            Comparison(
                f"recording one tick, {match_name} ({robots} order-based robots): all of it, one thread",
                "taps + JSON encoding + MCAP write + zstd chunks",
                whole,
                "the stack's tick (TeamPipeline.tick)",
                the_tick,
                unit="tick",
                extra={"bytes_per_tick": per_tick},
            ),
        ]
    return rows
