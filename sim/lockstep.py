"""Lockstep: one team's stack in a process of its own, stepped with the field tick by tick (issue 12).

An in-process match (:mod:`sim.runner`) runs the field and both stacks on one core; the machine has two. Here
one team's ``TeamPipeline`` lives in a worker process and the other, with the field, in the match's process. The
two stacks never share anything, so each tick's two halves can run at once:

    match process                                        worker process (``colour``)
    ─────────────                                        ──────────────
    send "tick(now)" ─────────────────────────────────>  pipeline.tick(now) → the radio frame's bytes
    the other team's tick                                     │
    wait for the bytes <──────────────────────────────────────┘
    the bytes into the base station's cable, field.advance()
    send "inputs(now, datagrams, telemetry bytes)" ────>  pipeline.vision / referee, the link drained
    the other team's inputs, its link drained

Each pipeline sees exactly what it sees in the in-process match, in the same order and at the same sim times:
the same datagrams, the same telemetry bytes (read from the base station's cable in the match process and
written into the worker's own ``pair://`` cable, where its link reads them), its link's clock the sim time of
the message. So one seed plays the same match byte for byte, in process or in lockstep (a test holds them
equal); only the wall time differs.

The worker is forked: the team object travels as it is (an ordering's control laws need no pickling) and
nothing is imported twice. Per tick one message goes each way and one more to the worker. What comes back is
the radio frame's bytes and the tick's decisions as plain tuples (the EA shares need them; a ``RobotDecision``
is rebuilt here); the whole ``Tick`` only when asked (``full_ticks``: the fault meter reads the world the stack
saw and its commands), since pickling one costs ≈ 0.1 ms for 2v2 and ≈ 0.35 ms for 11v11, up to half a tick.
Not with a recording or a live view (their taps would have to live in the worker) nor on a transport other than
``pair``: the match refuses them.
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.connection
import os
import traceback
from dataclasses import dataclass
from typing import Any

from firmware_proto import TelemetryFrame
from robostack.model.health import Alert
from robostack.model.world import TeamColor
from robostack.pipeline import PipelineConfig, TeamPipeline, Tick
from robostack.radio import open_link
from robostack.radio.pair import PairSerial, open_end
from robostack.radio.stats import LinkStats
from robostack.soccer.team import RobotDecision, Team

REPLY_TIMEOUT = 60.0  # s the match waits for the worker's answer before it calls the worker dead
MAX_DRAIN = 10_000  # frames taken from the link per tick (sim.runner.MAX_DRAIN)


class WorkerError(RuntimeError):
    """The worker process failed or stopped answering; the message carries its traceback when it had one."""


@dataclass(frozen=True)
class Counts:
    """What the match reports of the worker's stack: rejected inputs, alerts, link figures, late hand-offs."""

    rejected: dict[str, dict[str, int]]
    alerts: tuple[Alert, ...]
    link: LinkStats
    late: int


class _Worker:
    """The worker's side: its pipeline on its own ``pair://`` cable, whose far end stands in for the radio."""

    def __init__(
        self, config: PipelineConfig, team: Team, robots: int, color: TeamColor, full_ticks: bool
    ) -> None:
        self.now = 0.0
        self.full_ticks = full_ticks
        url = f"pair://lockstep-{os.getpid()}-{color.name.lower()}"
        self.link = open_link(url, clock=self._clock, stop_robots=range(robots))
        self.radio: PairSerial = open_end(url)  # what the base station would read and write
        self.pipeline = TeamPipeline(config, team, self.link)
        self.heard = 0  # telemetry frames the link decoded so far
        self.late = 0

    def _clock(self) -> float:
        return self.now

    def tick(self, now: float) -> tuple[bytes, int, Tick | tuple[Decision, ...]]:
        self.now = now
        tick = self.pipeline.tick(now)
        return self._sent(), self.link.frames_sent, tick if self.full_ticks else _plain(tick.decisions)

    def inputs(self, now: float, vision: list[bytes], referee: list[bytes], radio: bytes, due: int) -> None:
        """The datagrams of the field's step and its base station's bytes, as ``InProcessMatch.step`` gives
        them: datagrams first, then the link drained (``InProcessMatch._drain``)."""
        self.now = now
        pipeline = self.pipeline
        for datagram in vision:
            pipeline.vision(datagram, now)
        for datagram in referee:
            pipeline.referee(datagram, now)
        self.radio.write(radio)
        for _ in range(MAX_DRAIN):
            frame = self.link.recv(0.0)
            if frame is None:
                break
            if isinstance(frame, TelemetryFrame):
                self.heard += 1
        if self.heard < due:  # the cable loses nothing; a base station's frame cut short would show here
            self.late += 1
            self.heard = due

    def counts(self) -> Counts:
        return Counts(self.pipeline.rejected(), tuple(self.pipeline.alerts), self.link.stats(), self.late)

    def close(self) -> tuple[bytes, int, Counts]:
        """Stop every robot (the link's stop frames) and release the cable."""
        self.pipeline.close()
        sent, counts = self._sent(), self.counts()
        self.radio.close()
        return sent, counts.link.frames_sent, counts

    def _sent(self) -> bytes:
        return self.radio.read(self.radio.in_waiting)


Decision = tuple[int, tuple[str, ...], str | None, float, bool | None, bool, str, bool | None]
"""A ``RobotDecision``'s fields in order: what pickles in one C call (a dataclass pickles field by field)."""


def _plain(decisions: tuple[RobotDecision, ...]) -> tuple[Decision, ...]:
    return tuple(
        (
            d.robot_id,
            d.admissible,
            d.active,
            d.active_for,
            d.postcondition,
            d.mission,
            d.ordering,
            d.handed_over,
        )
        for d in decisions
    )


def _serve(connection: multiprocessing.connection.Connection, worker_args: tuple[Any, ...]) -> None:
    """The worker process: answer the match's messages until "close" (or the pipe closes)."""
    try:
        worker = _Worker(*worker_args)
        while True:
            try:
                kind, *args = connection.recv()
            except EOFError:  # the match process went away
                return
            if kind == "tick":
                connection.send(("ok", worker.tick(*args)))
            elif kind == "inputs":
                worker.inputs(*args)
            elif kind == "counts":
                connection.send(("ok", worker.counts()))
            elif kind == "close":
                connection.send(("ok", worker.close()))
                return
    except BaseException:  # everything goes back to the match, which raises it there
        connection.send(("error", traceback.format_exc()))
    finally:
        connection.close()


class RemoteTeam:
    """The match's handle on one team's stack in a worker process, and on its base station's cable.

    ``tick`` / ``result`` split a tick so that the caller works meanwhile; ``inputs`` never waits.
    """

    def __init__(
        self,
        color: TeamColor,
        config: PipelineConfig,
        team: Team,
        robots: int,
        stack_url: str,
        *,
        full_ticks: bool = False,
    ) -> None:
        self.color = color
        self.radio: PairSerial = open_end(stack_url)  # the stack's end of the base station's cable
        context = multiprocessing.get_context("fork")
        self._connection, child = context.Pipe()
        self.process = context.Process(
            target=_serve,
            args=(child, (config, team, robots, color, full_ticks)),
            name=f"robostack lockstep {color.name.lower()}",
            daemon=True,  # never outlives the match's process
        )
        self.process.start()
        child.close()
        self.frames_sent = 0
        self.final: Counts | None = None
        self.failed = False  # the worker raised or stopped answering: nothing more is asked of it

    def tick(self, now: float) -> None:
        """Ask for the tick at ``now``; :meth:`result` collects it."""
        self._send("tick", now)

    def result(self) -> tuple[tuple[RobotDecision, ...], Tick | None]:
        """The tick asked for: its radio bytes go into the base station's cable; its decisions are returned,
        with the whole ``Tick`` when the team was made with ``full_ticks``."""
        sent, self.frames_sent, tick = self._reply()
        self.radio.write(sent)
        if isinstance(tick, Tick):
            return tick.decisions, tick
        return tuple(RobotDecision(*decision) for decision in tick), None

    def inputs(self, now: float, vision: list[bytes], referee: list[bytes], due: int) -> None:
        """The step's datagrams and what the base station sent since the last call (read here)."""
        radio = self.radio.read(self.radio.in_waiting)
        self._send("inputs", now, vision, referee, radio, due)

    def counts(self) -> Counts:
        if self.final is not None:
            return self.final
        self._send("counts")
        counts = self._reply()
        assert isinstance(counts, Counts)
        return counts

    def close(self) -> None:
        """Stop the stack's robots (its stop frames go into the cable) and end the worker. Safe twice.

        A worker that failed sends no stop frames: its robots' firmware watchdogs stop them, as on the field
        when a stack dies."""
        try:
            if self.final is None and not self.failed and self.process.is_alive():
                self._send("close")
                sent, self.frames_sent, self.final = self._reply()
                self.radio.write(sent)
        finally:
            self._release()

    def _release(self) -> None:
        if self._connection.closed:
            return
        self.process.join(timeout=REPLY_TIMEOUT)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        self._connection.close()
        if self.radio.is_open:
            self.radio.close()

    def _send(self, *message: object) -> None:
        try:
            self._connection.send(message)
        except OSError:  # the worker is gone (its error, if it sent one, is in the pipe)
            self.failed = True
            raise WorkerError(f"the {self.color.name.lower()} team's worker ended") from None

    def _reply(self) -> Any:
        name = self.color.name.lower()
        self.failed = True  # until an answer came
        if not self._connection.poll(REPLY_TIMEOUT):
            raise WorkerError(f"the {name} team's worker did not answer in {REPLY_TIMEOUT:g} s")
        try:
            status, value = self._connection.recv()
        except (EOFError, OSError):
            raise WorkerError(f"the {name} team's worker ended") from None
        if status == "error":
            raise WorkerError(f"the {name} team's worker failed:\n{value}")
        self.failed = False
        return value
